/* The linear spring-dashpot law (DESIGN.md section 5, contact.h) against closed forms:
 * coefficient of restitution of a head-on impact for damping given as e and as a ratio,
 * convergence in dt; clip_attraction; the Coulomb limit in a sheared contact; the MODULUS
 * stiffness mode. Gravity is off throughout. */
#include "testutil.h"

#include <string.h>

#include "contact/law.h"
#include "core/scene.h"

Suite *linear_law_suite(void);

static const double G0[3] = {0, 0, 0}, LO[3] = {0, 0, 0}, HI[3] = {1, 1, 1};
static const double RAD = 0.01, RHO = 2650.0, KN = 1e5;

/* ---- head-on impact ------------------------------------------------------------------- */

typedef struct impact_result {
    double e;        /* measured restitution: relative normal velocity after / before */
    double tc;       /* analytic contact time, s */
    double min_fn;   /* smallest normal force on side 1 along n over the contact, N */
    double max_fn;
    int steps_in_contact;
} impact_result;

typedef struct impact_probe {
    double min_fn, max_fn;
    int in_contact;
} impact_probe;

static int probe_contact(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    impact_probe *p = user;
    adem_contact_info ci;
    size_t n = 0;
    if (adem_world_get_contacts(w, &ci, 1, &n) || n > 1) return 1;
    if (n == 1) {
        double fn = sc_dot(ci.force, ci.normal); /* > 0: repulsive on side 1 */
        if (fn < p->min_fn) p->min_fn = fn;
        if (fn > p->max_fn) p->max_fn = fn;
        p->in_contact++;
    }
    return 0;
}

/* Two equal balls approach at 1 m/s; damping `damp` in `mode`; dt = tc / steps_per_tc; they
 * touch after `phase` steps (0: exactly at t = 0). */
static impact_result impact_gap(adem_damping_mode mode, double damp, int clip,
                                double steps_per_tc, double phase)
{
    adem_world *w = sc_world(G0, LO, HI);
    int32_t m = sc_material(w, RHO);
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = KN, ld.ks = 0.0, ld.friction = 0.0;
    ld.damping_mode = mode, ld.damping = damp, ld.clip_attraction = clip;
    adem_contact_model *cm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&cm, &ld));
    sc_assign(w, m, m, cm);
    double mass = RHO * 4.0 / 3.0 * SC_PI * RAD * RAD * RAD, meff = 0.5 * mass;
    double zeta = mode == ADEM_DAMPING_RATIO
                      ? damp
                      : -log(damp) / sqrt(SC_PI * SC_PI + log(damp) * log(damp));
    double c = 2.0 * zeta * sqrt(meff * KN);
    impact_result res;
    res.tc = SC_PI / sqrt(KN / meff - (c / (2 * meff)) * (c / (2 * meff)));
    double dt = res.tc / steps_per_tc, gap = phase * dt * 1.0; /* approach speed 1 m/s */
    const double p[6] = {0.5 - RAD - 0.5 * gap, 0.5, 0.5, 0.5 + RAD + 0.5 * gap, 0.5, 0.5};
    const double r[2] = {RAD, RAD};
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, p, r, NULL));
    const double v[6] = {0.5, 0, 0, -0.5, 0, 0};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 2, v));
    ADEM_ASSERT_REL(sc_mass(w, 0), mass, 1e-14, "ball mass rho 4/3 pi r^3");
    adem_integrator *it = sc_integrator(w, dt, 0.0);
    impact_probe pr = {INFINITY, -INFINITY, 0};
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, (int64_t)(2.0 * steps_per_tc + phase) + 4,
                                              probe_contact, &pr));
    double va[3], vb[3];
    sc_get3(w, ADEM_STATE_VELOCITY, 0, va), sc_get3(w, ADEM_STATE_VELOCITY, 1, vb);
    size_t n = 9;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &n));
    ck_assert_msg(n == 0, "the balls are still in contact after two contact times");
    res.e = (vb[0] - va[0]) / -(v[3] - v[0]);
    res.min_fn = pr.min_fn, res.max_fn = pr.max_fn, res.steps_in_contact = pr.in_contact;
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return res;
}

static impact_result impact(adem_damping_mode mode, double damp, int clip, double steps_per_tc)
{
    return impact_gap(mode, damp, clip, steps_per_tc, 0.0);
}

/* Error model. The linear law's normal force jumps at first touch (to c v_0) and at
 * separation (from -c v_sep to 0), and Verlet samples those jumps at step boundaries, so the
 * restitution error is first order in dt, of size C zeta omega_0 dt with omega_0 dt =
 * pi / (N sqrt(1 - zeta^2)) at N steps per contact time; its sign flips with the number of
 * steps the contact lasts (the phase of the impact within a step). A scan over ten phases
 * and e = 0.95 .. 0.25 at N = 50 measured C <= 2.0 (C = 2.8 at e = 0.1); we allow C = 3.
 * With the balls touching exactly at t = 0 and a whole number of steps per contact time the
 * phase is the same for every dt, so the error falls like dt. */
static double first_order_bound(double zeta, double steps_per_tc)
{
    return 3.0 * SC_PI * zeta / (steps_per_tc * sqrt(1.0 - zeta * zeta));
}

/* Restitution at dt = tc/50, tc/100, tc/200: always within the first-order bound; the error
 * falls with dt by a factor 1.5 per halving at least (first order gives 2); within 1 % at
 * tc/50 where the bound is below 1 % (light damping, e >~ 0.8: measured 0.59 % at e = 0.85)
 * and otherwise at tc/100 (measured 0.69 % at e = 0.5; 1.41 % at tc/50 there, so 1 % at
 * tc/50 is out of reach for this law with e < ~0.7, see the phase scan). */
static void check_restitution(adem_damping_mode mode, double damp, double e_exact,
                              const char *what)
{
    const double spt[3] = {50, 100, 200};
    double zeta = -log(e_exact) / sqrt(SC_PI * SC_PI + log(e_exact) * log(e_exact));
    double err[3];
    for (int k = 0; k < 3; ++k) {
        impact_result r = impact(mode, damp, 0, spt[k]);
        err[k] = fabs(r.e - e_exact) / e_exact;
        sc_note("restitution %s: e %.6f measured %.6f, relative error %.2e at dt = tc/%g "
                "(first-order bound %.2e, %d steps in contact)", what, e_exact, r.e, err[k],
                spt[k], first_order_bound(zeta, spt[k]), r.steps_in_contact);
        ck_assert_msg(r.steps_in_contact >= spt[k] * 0.9, "%s: only %d steps in contact at "
                      "dt = tc/%g: the contact time is wrong", what, r.steps_in_contact, spt[k]);
        ck_assert_msg(err[k] < first_order_bound(zeta, spt[k]), "%s: restitution error %.3e "
                      "above the first-order bound %.3e at tc/%g", what, err[k],
                      first_order_bound(zeta, spt[k]), spt[k]);
    }
    int at = first_order_bound(zeta, 50) <= 0.01 ? 0 : 1;
    ck_assert_msg(err[at] < 0.01, "%s: restitution error %.3e >= 1%% at dt = tc/%g", what,
                  err[at], spt[at]);
    for (int k = 1; k < 3; ++k)
        ck_assert_msg(err[k] * 1.5 < err[k - 1], "%s: restitution error did not fall with dt: "
                      "%.3e at tc/%g, %.3e at tc/%g", what, err[k - 1], spt[k - 1], err[k],
                      spt[k]);
}

START_TEST(test_restitution_given_as_e)
{
    check_restitution(ADEM_DAMPING_RESTITUTION, 0.85, 0.85, "e = 0.85");
    check_restitution(ADEM_DAMPING_RESTITUTION, 0.5, 0.5, "e = 0.5");
}
END_TEST

START_TEST(test_restitution_given_as_ratio)
{
    const double z[2] = {0.1, 0.4};
    for (int k = 0; k < 2; ++k) {
        double e = exp(-SC_PI * z[k] / sqrt(1.0 - z[k] * z[k]));
        char what[64];
        snprintf(what, sizeof what, "ratio %.1f", z[k]);
        check_restitution(ADEM_DAMPING_RATIO, z[k], e, what);
    }
}
END_TEST

/* The first-order bound holds whatever the phase of the impact within a step: e = 0.5 at
 * tc/50 with the first touch moved through one step in tenths. */
START_TEST(test_restitution_phase_scan)
{
    const double e = 0.5, zeta = -log(e) / sqrt(SC_PI * SC_PI + log(e) * log(e));
    double worst = 0.0, lo = INFINITY, hi = -INFINITY;
    for (int p = 0; p < 10; ++p) {
        impact_result r = impact_gap(ADEM_DAMPING_RESTITUTION, e, 0, 50, 0.1 * p);
        double err = (r.e - e) / e;
        worst = fmax(worst, fabs(err)), lo = fmin(lo, err), hi = fmax(hi, err);
    }
    sc_note("restitution e = 0.5 at tc/50 over 10 phases: error from %+.2e to %+.2e (bound "
            "%.2e)", lo, hi, first_order_bound(zeta, 50));
    ck_assert_msg(worst < first_order_bound(zeta, 50), "worst restitution error %.3e over the "
                  "phases above the first-order bound %.3e", worst, first_order_bound(zeta, 50));
}
END_TEST

START_TEST(test_elastic_impact)
{
    /* e = 1 (zero damping): the spring is continuous at touch and separation, so the
     * velocity is recovered up to Verlet's O(dt^2) crossing error; 1e-3 at tc/50 */
    impact_result r = impact(ADEM_DAMPING_RESTITUTION, 1.0, 0, 50);
    sc_note("restitution e = 1: measured %.8f at dt = tc/50", r.e);
    ADEM_ASSERT_REL(r.e, 1.0, 1e-3, "undamped linear spring returns the energy");
    /* the peak force is k v_rel / omega = v sqrt(k m_eff) (2 % for the sampling of the peak
     * at 50 steps per contact: cos(pi/50) = 0.998) */
    double meff = 0.5 * RHO * 4.0 / 3.0 * SC_PI * RAD * RAD * RAD;
    ADEM_ASSERT_REL(r.max_fn, 1.0 * sqrt(KN * meff), 2e-2, "peak force v sqrt(k m_eff)");
}
END_TEST

/* ---- clip_attraction ------------------------------------------------------------------- */

START_TEST(test_clip_attraction)
{
    /* contact.h: with clip off the net normal force at the end of a damped impact is
     * attractive (spring + dashpot < 0), as in LAMMPS; with clip on it is set to zero, as in
     * YADE. Removing the attractive impulse makes the rebound faster than e. */
    const double e = 0.3;
    impact_result off = impact(ADEM_DAMPING_RESTITUTION, e, 0, 100);
    impact_result on = impact(ADEM_DAMPING_RESTITUTION, e, 1, 100);
    sc_note("clip off: min F_n %.4g N, e %.5f; clip on: min F_n %.4g N, e %.5f (target %.2f)",
            off.min_fn, off.e, on.min_fn, on.e, e);
    /* with clip off the last steps pull: at least c v_sep ~ several percent of the peak */
    ck_assert_msg(off.min_fn < -0.05 * off.max_fn, "clip off: smallest normal force %.4g N is "
                  "not attractive (peak %.4g N)", off.min_fn, off.max_fn);
    /* with clip on, never attractive: >= 0 exactly (the clip sets it to 0.0) */
    ck_assert_msg(on.min_fn >= 0.0, "clip on: attractive normal force %.17g N", on.min_fn);
    ck_assert_msg(on.e > off.e * 1.05, "clip on: rebound %.5f not faster than unclipped %.5f",
                  on.e, off.e);
    /* the unclipped law is the one whose restitution is e (1 % at tc/100) */
    ADEM_ASSERT_REL(off.e, e, 1e-2, "clip off realises the requested restitution");
}
END_TEST

/* ---- Coulomb limit ---------------------------------------------------------------------- */

typedef struct shear_probe {
    double mu, ks, v, dt;
    double worst_ratio;    /* max |F_s| / (mu |F_n|) */
    double elastic_err;    /* max relative error of |F_s| = k_s v t in the elastic stage */
    double sliding_err;    /* max relative error of |F_s| = mu |F_n| while sliding */
    double min_dir;        /* max of F_s . x (must be < 0: opposes the motion of side 1) */
    int nelastic, nsliding;
} shear_probe;

static int probe_shear(adem_world *w, int64_t step, double time, void *user)
{
    (void)step;
    shear_probe *p = user;
    adem_contact_info ci;
    size_t n = 0;
    if (adem_world_get_contacts(w, &ci, 1, &n) || n != 1) return 1;
    double fn = sc_dot(ci.force, ci.normal), fs[3];
    for (int k = 0; k < 3; ++k) fs[k] = ci.force[k] - fn * ci.normal[k];
    double s = sc_norm(fs), cap = p->mu * fabs(fn);
    if (s / cap > p->worst_ratio) p->worst_ratio = s / cap;
    /* side 1 is the moving ball when it has the larger id; the shear force on it opposes
     * its motion along +x; flip for the other case */
    double sgn = ci.body[1] == 1 ? 1.0 : -1.0;
    if (sgn * fs[0] > p->min_dir) p->min_dir = sgn * fs[0];
    double elastic = p->ks * p->v * time;
    if (elastic < 0.95 * cap) { /* clearly before the limit */
        double e = fabs(s - elastic) / elastic;
        if (e > p->elastic_err) p->elastic_err = e;
        p->nelastic++;
    } else if (elastic > 1.05 * cap) { /* clearly sliding */
        double e = fabs(s - cap) / cap;
        if (e > p->sliding_err) p->sliding_err = e;
        p->nsliding++;
    }
    return 0;
}

START_TEST(test_coulomb_limit_in_sheared_contact)
{
    /* ball 0 fixed, ball 1 fixed but moving tangentially (fixed bodies keep their velocity
     * and ignore forces): a prescribed shear of a contact with overlap 1e-4 m */
    adem_world *w = sc_world(G0, LO, HI);
    int32_t m = sc_material(w, RHO);
    const double mu = 0.4, ks = 4e4;
    sc_assign(w, m, m, sc_linear(KN, ks, mu, 0.0));
    const double d = 2 * RAD - 1e-4;
    const double p[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5 + d}, r[2] = {RAD, RAD};
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, p, r, NULL));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, 0, 1));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, 1, 1));
    const double v[3] = {0.01, 0, 0};
    sc_set3(w, ADEM_STATE_VELOCITY, 1, v);
    shear_probe pr = {mu, ks, v[0], 1e-5, 0, 0, 0, -INFINITY, 0, 0};
    adem_integrator *it = sc_integrator(w, pr.dt, 0.0);
    /* the limit mu k_n d / k_s = 1e-4 m is reached after 0.01 s = 1000 steps; run 3000 */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 3000, probe_shear, &pr));
    sc_note("Coulomb: max |F_s|/(mu|F_n|) = %.15f; elastic |F_s| = k_s v t error %.2e (%d "
            "steps); sliding |F_s| = mu F_n error %.2e (%d steps)", pr.worst_ratio,
            pr.elastic_err, pr.nelastic, pr.sliding_err, pr.nsliding);
    ck_assert_msg(pr.nelastic > 500 && pr.nsliding > 1000, "stages not sampled (%d, %d)",
                  pr.nelastic, pr.nsliding);
    /* the cap is applied by scaling the vector to mu |F_n|: rounding only, 1e-12 */
    ck_assert_msg(pr.worst_ratio <= 1.0 + 1e-12, "|F_s| exceeded mu |F_n| by a factor %.15f",
                  pr.worst_ratio);
    ck_assert_msg(pr.sliding_err < 1e-12, "sliding: |F_s| differs from mu |F_n| by %.3e",
                  pr.sliding_err);
    /* elastic stage: the increments k_s v dt add up exactly along x; the contact normal
     * turns by x / d <= 0.005 rad, which changes the projected increments at second order
     * (2.5e-5); 1e-4 allowed */
    ck_assert_msg(pr.elastic_err < 1e-4, "elastic stage: |F_s| differs from k_s v t by %.3e",
                  pr.elastic_err);
    ck_assert_msg(pr.min_dir < 0.0, "the shear force does not oppose the sliding (F_s . x = "
                  "%g on the moving ball)", pr.min_dir);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- MODULUS stiffness mode ------------------------------------------------------------- */

/* Normal force of a static overlap `ov` between spheres r1, r2 (r1 = 0: a ball on a wall). */
static double static_force(const adem_linear_def *ld, double r1, double r2, double ov)
{
    adem_world *w = sc_world(G0, LO, HI);
    int32_t m = sc_material(w, RHO);
    adem_contact_model *cm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&cm, ld));
    sc_assign(w, m, m, cm);
    if (r1 > 0) {
        const double p[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5 + r1 + r2 - ov}, r[2] = {r1, r2};
        ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, p, r, NULL));
    } else {
        adem_plane_def pd;
        adem_plane_def_init(&pd);
        pd.point[2] = 0.5, pd.material = m;
        adem_fixture *f = NULL;
        ADEM_OK_OR_FAIL(adem_fixture_plane_create(&f, w, &pd));
        const double p[3] = {0.5, 0.5, 0.5 + r2 - ov};
        ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p, r2, NULL));
    }
    adem_integrator *it = sc_integrator(w, 1e-7, 0.0);
    double dc;
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc)); /* evaluates the forces */
    double f[3];
    sc_get3(w, ADEM_STATE_FORCE, r1 > 0 ? 1 : 0, f); /* the upper ball: pushed to +z */
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return f[2];
}

START_TEST(test_modulus_mode_stiffness)
{
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.stiffness_mode = ADEM_STIFFNESS_MODULUS;
    ld.emod = 1e8;
    ld.kn = -1.0; /* ignored in MODULUS mode */
    const double ov = 1e-5;
    /* the overlap 1e-5 m is computed from coordinates ~0.5 m: rounding 1e-16 / 1e-5 = 1e-11;
     * 1e-9 allowed */
    double k_eq = ld.emod * SC_PI * RAD * RAD / (2 * RAD); /* contact.h: E* pi r^2 / (2r) */
    ADEM_ASSERT_REL(static_force(&ld, RAD, RAD, ov), k_eq * ov, 1e-9,
                    "equal balls: k_n = E* pi r^2 / (2 r)");
    double r2 = 0.004; /* unequal: r_min = r2, L = r1 + r2 */
    ADEM_ASSERT_REL(static_force(&ld, RAD, r2, ov), ld.emod * SC_PI * r2 * r2 / (RAD + r2) * ov,
                    1e-9, "unequal balls: k_n = E* pi r_min^2 / (r1 + r2)");
    ADEM_ASSERT_REL(static_force(&ld, 0.0, RAD, ov), ld.emod * SC_PI * RAD * RAD / RAD * ov,
                    1e-9, "ball on a wall: k_n = E* pi r^2 / r");
    /* CONTACT mode for comparison: k_n as given, independent of the radius */
    adem_linear_def_init(&ld);
    ld.kn = 3e5;
    ADEM_ASSERT_REL(static_force(&ld, RAD, r2, ov), 3e5 * ov, 1e-9, "CONTACT mode k_n");
}
END_TEST


/* ---- the SIMD pair kernel against the scalar law ---------------------------------------- */

/* The pair kernel (blocks of lanes, branch-free arithmetic, rare cases finished per lane) and
 * the scalar law of wall contacts (`single`) must be the same function. 70 sphere pairs with
 * random overlaps, velocities and spins, friction 0.2, moved freely for 40 steps: about 70 %
 * touch, contacts slide, and the fast ones turn their contact plane by up to ~0.1 rad a step
 * (the exact rotation factor instead of its series). Both are run on the same geometry and
 * history every step, in both stiffness modes and with clipping; the force on side 2, the
 * torques on both sides (side 1: the owner sums), the stiffness, the overlap and the stored
 * shear force must agree to 1e-13 of the force scale (observed: bit-identical with GCC, which
 * keeps the same IEEE operations in the same order; a compiler that fused a multiply-add in
 * one of them would differ by an ulp or so). */
#define KP 70
static void kernel_vs_single(const adem_linear_def *ld, int *n_touch, int *n_slip,
                             int *n_turn)
{
    adem_contact_model *cm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&cm, ld));
    const law_ops *ops = cm->ops;
    enum { NS = 2 * KP };
    double x[3 * NS], v[3 * NS], w[3 * NS], r[NS], imb[NS];
    uint32_t pi[KP], pj[KP];
    double out[PAIR_OUT * KP], kst[KP], ov[KP], pc[KP], st[3 * KP], ref_st[3 * KP],
        own[OWN_W * NS], sf[3 * NS], stq[3 * NS], skq[NS];
    uint32_t span[2 * NS];
    for (int q = 0; q < NS; ++q) span[2 * q] = 0, span[2 * q + 1] = NS - 1;
    uint64_t seed = 11;
    for (int k = 0; k < KP; ++k) {
        int a = 2 * k, b = 2 * k + 1;
        r[a] = 0.004 + 0.004 * sc_rand(&seed), r[b] = 0.004 + 0.004 * sc_rand(&seed);
        imb[a] = 1.0 / (0.001 + 0.01 * sc_rand(&seed)), imb[b] = 1.0 / (0.001 + 0.01 * sc_rand(&seed));
        double dir[3] = {sc_rand(&seed) - 0.5, sc_rand(&seed) - 0.5, sc_rand(&seed) - 0.5};
        double dn = sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
        /* centre distance: 30 % of the pairs apart (gap up to 5 % of the radii) */
        double dist = (r[a] + r[b]) * (sc_rand(&seed) < 0.7 ? 1.0 - 0.02 * sc_rand(&seed)
                                                             : 1.0 + 0.05 * sc_rand(&seed));
        double fast = k % 5 == 0 ? 20.0 : 0.2; /* every fifth pair spins its plane fast */
        for (int d = 0; d < 3; ++d) {
            x[3 * a + d] = 0.1 * k + 0.01 * d;
            x[3 * b + d] = x[3 * a + d] + dist * dir[d] / dn;
            v[3 * a + d] = fast * (sc_rand(&seed) - 0.5), v[3 * b + d] = fast * (sc_rand(&seed) - 0.5);
            w[3 * a + d] = 100.0 * (sc_rand(&seed) - 0.5), w[3 * b + d] = 100.0 * (sc_rand(&seed) - 0.5);
        }
        pi[k] = (uint32_t)a, pj[k] = (uint32_t)b;
        pc[k] = ops->pair_const(cm->params, r[a], r[b], imb[a], imb[b]);
    }
    memset(out, 0, sizeof out), memset(kst, 0, sizeof kst), memset(st, 0, sizeof st);
    memset(ref_st, 0, sizeof ref_st), memset(own, 0, sizeof own);
    for (int k = 0; k < KP; ++k) ov[k] = -1.0;
    const double dt = 1e-4;
    double worst = 0.0, fscale = 0.0;
    for (int step = 0; step < 40; ++step) {
        contact_ctx ctx = {.dt = dt, .update = step > 0, .want_stiffness = 1};
        /* one thread's way (every sum made at once) on odd steps; on even ones no sphere is
         * local (span: every sphere's owners reach beyond the thread's empty range), so the
         * owners' run sums go to own and side 2 to out only */
        const int direct = step % 2;
        memset(sf, 0, sizeof sf), memset(stq, 0, sizeof stq), memset(skq, 0, sizeof skq);
        pair_batch pb = {.x = x, .v = v, .w = w, .r = r, .inv_mb = imb, .pi = pi, .pj = pj,
                         .state = st, .out = out, .kst = kst, .ov = ov, .pc = pc, .own = own,
                         .sf = sf, .st = stq, .sk = skq, .span = direct ? NULL : span,
                         .lo = 0, .hi = 0};
        size_t act = ops->pair_kernel(cm->params, &pb, 0, KP, &ctx);
        size_t ref_act = 0;
        for (int k = 0; k < KP; ++k) {
            size_t i = pi[k], j = pj[k];
            contact_geom g;
            double d[3], d2 = 0.0;
            for (int q = 0; q < 3; ++q) d[q] = x[3 * j + q] - x[3 * i + q], d2 += d[q] * d[q];
            double dist = sqrt(d2);
            g.delta = r[i] + r[j] - dist;
            for (int q = 0; q < 3; ++q) g.n[q] = d[q] * (1.0 / dist);
            double a1 = r[i] - 0.5 * g.delta, a2 = r[j] - 0.5 * g.delta;
            double ws[3] = {a1 * w[3 * i] + a2 * w[3 * j], a1 * w[3 * i + 1] + a2 * w[3 * j + 1],
                            a1 * w[3 * i + 2] + a2 * w[3 * j + 2]};
            const double *n = g.n;
            g.vr[0] = v[3 * j] - v[3 * i] - (ws[1] * n[2] - ws[2] * n[1]);
            g.vr[1] = v[3 * j + 1] - v[3 * i + 1] - (ws[2] * n[0] - ws[0] * n[2]);
            g.vr[2] = v[3 * j + 2] - v[3 * i + 2] - (ws[0] * n[1] - ws[1] * n[0]);
            g.r1 = r[i], g.r2 = r[j], g.inv_m1 = imb[i], g.inv_m2 = imb[j], g.wall = 0;
            g.pc = NAN; /* the scalar law computes its damping coefficient itself */
            double before[3] = {ref_st[3 * k], ref_st[3 * k + 1], ref_st[3 * k + 2]};
            contact_out o;
            ops->single(cm->params, &g, ref_st + 3 * k, &ctx, &o);
            if (g.delta > 0.0) {
                ++ref_act, ++*n_touch;
                /* slid: the shear force sits on the Coulomb limit */
                double fn = o.force[0] * n[0] + o.force[1] * n[1] + o.force[2] * n[2];
                double fs2 = 0.0;
                for (int q = 0; q < 3; ++q) fs2 += ref_st[3 * k + q] * ref_st[3 * k + q];
                if (ctx.update && fs2 > 0 && fabs(sqrt(fs2) - ld->friction * fabs(fn)) <
                                                 1e-12 * fabs(fn))
                    ++*n_slip;
                /* turned: the old shear force had a normal part beyond the series' reach */
                double b2 = 0.0, bn = 0.0;
                for (int q = 0; q < 3; ++q) b2 += before[q] * before[q], bn += before[q] * n[q];
                if (ctx.update && b2 > 0 && bn * bn >= 1e-4 * b2) ++*n_turn;
            }
            double T[3] = {n[1] * o.force[2] - n[2] * o.force[1],
                           n[2] * o.force[0] - n[0] * o.force[2],
                           n[0] * o.force[1] - n[1] * o.force[0]};
            const double *F = out + PAIR_OUT * k;
            /* the owner's sums: at once into sf, st, sk, or its run sum in own */
            const double *O1 = direct ? sf + 3 * i : own + OWN_W * i;
            const double *T1 = direct ? stq + 3 * i : own + OWN_W * i + 3;
            const double K1 = direct ? skq[i] : own[OWN_W * i + 6];
            const double *t2 = direct ? stq + 3 * j : F + 3;
            const double *f2 = direct ? sf + 3 * j : F;
            for (int q = 0; q < 3; ++q) {
                fscale = fmax(fscale, fabs(o.force[q]));
                worst = fmax(worst, fabs(f2[q] - o.force[q]));          /* on side 2 */
                worst = fmax(worst, fabs(F[q] - o.force[q]));           /* reported */
                worst = fmax(worst, fabs(O1[q] + o.force[q]));          /* on side 1 */
                worst = fmax(worst, fabs(T1[q] + a1 * T[q]) / r[i]);    /* torques / arm */
                worst = fmax(worst, fabs(t2[q] + a2 * T[q]) / r[j]);
                worst = fmax(worst, fabs(st[3 * k + q] - ref_st[3 * k + q]));
            }
            ck_assert_msg(kst[k] == o.kstiff && K1 == o.kstiff, "stiffness of pair %d", k);
            if (direct) {
                ck_assert_msg(skq[j] == o.kstiff, "side-2 stiffness of pair %d", k);
            } else {
                /* a run is stored with its first pair (each owner has one pair here; a pair
                 * apart in a block of touching ones may store a run of zeros); nothing is
                 * summed at once */
                double mark = own[OWN_W * i + 7];
                ck_assert_msg(mark == k + 1.0 || (g.delta <= 0.0 && mark == 0.0),
                              "run marker %g of pair %d", mark, k);
                ck_assert_msg(sf[3 * j] == 0.0 && skq[j] == 0.0, "side 2 of pair %d summed at "
                              "once although not local", k);
            }
            ck_assert_msg(g.delta > 0.0 ? ov[k] == g.delta : ov[k] < 0.0, "overlap of pair %d",
                          k);
        }
        ck_assert_uint_eq(act, ref_act);
        memset(own, 0, sizeof own);
        for (int q = 0; q < 3 * NS; ++q) x[q] += dt * v[q]; /* free flight */
    }
    ck_assert_msg(worst <= 1e-13 * fscale, "kernel and scalar law differ by %.3e N (forces "
                  "up to %.3e N)", worst, fscale);
    sc_note("pair kernel vs scalar law: max difference %.3e N of %.3e N", worst, fscale);
    adem_contact_model_destroy(cm);
}

START_TEST(test_pair_kernel_matches_scalar_law)
{
    int touch = 0, slip = 0, turn = 0;
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.friction = 0.2, ld.damping = 0.3;
    kernel_vs_single(&ld, &touch, &slip, &turn);
    ld.clip_attraction = 1;
    kernel_vs_single(&ld, &touch, &slip, &turn);
    ld.clip_attraction = 0;
    ld.stiffness_mode = ADEM_STIFFNESS_MODULUS, ld.emod = 1e8;
    kernel_vs_single(&ld, &touch, &slip, &turn);
    sc_note("pair kernel vs scalar law: %d contact-steps, %d sliding, %d with the exact "
            "rotation", touch, slip, turn);
    /* every branch was taken often enough to matter */
    ck_assert_msg(touch > 3000 && slip > 300 && turn > 30,
                  "touching %d, sliding %d, exact rotations %d", touch, slip, turn);
}
END_TEST

Suite *linear_law_suite(void)
{
    Suite *s = suite_create("linear_law");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"restitution_given_as_e", test_restitution_given_as_e},
        {"restitution_given_as_ratio", test_restitution_given_as_ratio},
        {"restitution_phase_scan", test_restitution_phase_scan},
        {"elastic_impact", test_elastic_impact},
        {"clip_attraction", test_clip_attraction},
        {"coulomb_limit", test_coulomb_limit_in_sheared_contact},
        {"modulus_mode", test_modulus_mode_stiffness},
        {"pair_kernel_matches_scalar_law", test_pair_kernel_matches_scalar_law},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_set_timeout(tc, 60);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
