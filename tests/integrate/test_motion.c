/* The explicit integrator against closed forms (DESIGN.md sections 5 and 8): free fall,
 * energy of an undamped frictionless pack, free rotation of an asymmetric clump, PFC local
 * damping, density scaling. */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"

Suite *motion_suite(void);

/* ---- free fall ------------------------------------------------------------------------- */

START_TEST(test_free_fall)
{
    /* a ball and a clump under a skewed gravity, no contacts: velocity Verlet integrates a
     * constant acceleration exactly, so x0 + v0 t + g t^2 / 2 and v0 + g t hold up to the
     * rounding of 1000 steps (1000 ulp ~ 2e-13 relative); 1e-12 allowed */
    const double g[3] = {0.3, -0.2, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    const double x0[3] = {0.5, 0.4, 10.0}, v0[3] = {1.0, -2.0, 3.0};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, x0, 0.01, NULL));
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    const double pp[6] = {0.2, 0.2, 5.0, 0.215, 0.2, 5.0}, pr[2] = {0.01, 0.008};
    cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
    double c0[3];
    sc_get3(w, ADEM_STATE_POSITION, 1, c0);
    sc_set3(w, ADEM_STATE_VELOCITY, 0, v0);
    sc_set3(w, ADEM_STATE_VELOCITY, 1, v0);
    const double dt = 1e-3;
    const int n = 1000;
    adem_integrator *it = sc_integrator(w, dt, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, n, NULL, NULL));
    double t = n * dt, x[3], v[3], worst = 0.0;
    for (int b = 0; b < 2; ++b) {
        const double *s0 = b ? c0 : x0;
        sc_get3(w, ADEM_STATE_POSITION, b, x), sc_get3(w, ADEM_STATE_VELOCITY, b, v);
        for (int k = 0; k < 3; ++k) {
            double xe = s0[k] + v0[k] * t + 0.5 * g[k] * t * t, ve = v0[k] + g[k] * t;
            double ex = fabs(x[k] - xe) / fmax(fabs(xe), 1.0), ev = fabs(v[k] - ve) / 10.0;
            worst = fmax(worst, fmax(ex, ev));
            ck_assert_msg(ex < 1e-12, "body %d x[%d] = %.17g, want %.17g (1e-12: rounding)", b,
                          k, x[k], xe);
            ck_assert_msg(ev < 1e-12, "body %d v[%d] = %.17g, want %.17g (1e-12 of |v| ~ 10 "
                          "m/s: rounding)", b, k, v[k], ve);
        }
    }
    sc_note("free fall: worst relative error of position and velocity %.2e after %d steps",
            worst, n);
    /* the force reported is the weight */
    double f[3], mass = sc_mass(w, 0);
    sc_get3(w, ADEM_STATE_FORCE, 0, f);
    for (int k = 0; k < 3; ++k) ADEM_ASSERT_REL(f[k], mass * g[k], 1e-14, "force = m g");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- energy of an undamped frictionless pack ------------------------------------------- */

typedef struct energy_log {
    double e0, ek0, worst, first_mean, last_mean;
    int64_t nfirst, nlast, total, contacts;
} energy_log;

static int log_energy(adem_world *w, int64_t step, double time, void *user)
{
    (void)time;
    energy_log *l = user;
    if (step % 100) return 0;
    adem_world_stats st;
    if (adem_world_get_stats(w, &st)) return 1;
    double e = st.ke_trans + st.ke_rot + st.pe_gravity + st.pe_elastic - l->e0;
    l->worst = fmax(l->worst, fabs(e));
    if (step <= l->total / 10) l->first_mean += e, l->nfirst++;
    if (step > l->total - l->total / 10) l->last_mean += e, l->nlast++;
    l->contacts += st.contacts + st.wall_contacts;
    return 0;
}

START_TEST(test_energy_conserved_elastic_pack)
{
    /* 125 balls in a box, gravity on, linear springs, no damping, no friction: the total
     * energy ke + pe_gravity + pe_elastic of Verlet is conserved up to a bounded O((w dt)^2)
     * oscillation. dt = 1/100 of the ball-ball contact time. Bounds, relative to the initial
     * kinetic energy (the energy that is exchanged): every sample within 1e-3 (the shadow
     * energy's oscillation is (w dt)^2 / 8 ~ 1e-4 of the energy in the contacts), and no
     * drift: the mean of the last tenth within 2e-4 of the mean of the first tenth. */
    double tc;
    adem_world *w = sc_bouncing_pack(99, 1e4, &tc);
    double dt = tc / 100.0;
    adem_integrator *it = sc_integrator(w, dt, 0.0);
    adem_world_stats st0 = sc_stats(w);
    energy_log l = {0};
    l.e0 = st0.ke_trans + st0.ke_rot + st0.pe_gravity + st0.pe_elastic;
    l.ek0 = st0.ke_trans;
    l.total = 100000;
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, l.total, log_energy, &l));
    double drift = (l.last_mean / l.nlast - l.first_mean / l.nfirst) / l.ek0;
    sc_note("energy pack: dt = tc/100 = %.3g s, %lld steps, worst |E - E0| = %.2e Ek0, drift "
            "%.2e Ek0, %.1f contacts per sample", dt, (long long)l.total, l.worst / l.ek0,
            drift, (double)l.contacts / (l.total / 100));
    /* the scene must collide and feel gravity: contacts at most samples */
    ck_assert_msg(l.contacts > 10 * (l.total / 100), "too few contacts (%lld)",
                  (long long)l.contacts);
    ck_assert_msg(l.worst < 1e-3 * l.ek0, "energy error %.3e Ek0 >= 1e-3", l.worst / l.ek0);
    ck_assert_msg(fabs(drift) < 2e-4, "energy drift %.3e Ek0 >= 2e-4", drift);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- free rotation of an asymmetric clump ----------------------------------------------- */

static void quat_mat(const double *q, double *R)
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

/* L = R diag(I) R^T w and the body-frame angular velocity wb = R^T w. */
static void ang_mom(const adem_world *w, const double I[3], double L[3], double wb[3])
{
    double om[3], q[4], R[9];
    sc_get3(w, ADEM_STATE_ANGVEL, 0, om);
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_ORIENTATION, 0, 1, q, 4));
    quat_mat(q, R);
    double lb[3];
    for (int k = 0; k < 3; ++k) {
        wb[k] = R[k] * om[0] + R[3 + k] * om[1] + R[6 + k] * om[2];
        lb[k] = I[k] * wb[k];
    }
    for (int k = 0; k < 3; ++k)
        L[k] = R[3 * k] * lb[0] + R[3 * k + 1] * lb[1] + R[3 * k + 2] * lb[2];
}

/* Euler's equations in the body frame, RK4: the reference for the body angular velocity. */
static void euler_rhs(const double I[3], const double *wb, double *d)
{
    d[0] = (I[1] - I[2]) / I[0] * wb[1] * wb[2];
    d[1] = (I[2] - I[0]) / I[1] * wb[2] * wb[0];
    d[2] = (I[0] - I[1]) / I[2] * wb[0] * wb[1];
}

static void euler_rk4(const double I[3], double *wb, double h, long n)
{
    for (long s = 0; s < n; ++s) {
        double k1[3], k2[3], k3[3], k4[3], t[3];
        euler_rhs(I, wb, k1);
        for (int k = 0; k < 3; ++k) t[k] = wb[k] + 0.5 * h * k1[k];
        euler_rhs(I, t, k2);
        for (int k = 0; k < 3; ++k) t[k] = wb[k] + 0.5 * h * k2[k];
        euler_rhs(I, t, k3);
        for (int k = 0; k < 3; ++k) t[k] = wb[k] + h * k3[k];
        euler_rhs(I, t, k4);
        for (int k = 0; k < 3; ++k) wb[k] += h / 6.0 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
    }
}

typedef struct rot_log {
    double I[3], L0[3], E0, worst_L, worst_E, worst_stats, min_w1, max_w1;
} rot_log;

static int log_rotation(adem_world *w, int64_t step, double time, void *user)
{
    (void)time;
    rot_log *l = user;
    if (step % 50) return 0;
    double L[3], wb[3];
    ang_mom(w, l->I, L, wb);
    double dl = 0.0, e = 0.0;
    for (int k = 0; k < 3; ++k) dl = fmax(dl, fabs(L[k] - l->L0[k]));
    for (int k = 0; k < 3; ++k) e += 0.5 * l->I[k] * wb[k] * wb[k];
    l->worst_L = fmax(l->worst_L, dl / sc_norm(l->L0));
    l->worst_E = fmax(l->worst_E, fabs(e - l->E0) / l->E0);
    adem_world_stats st;
    if (adem_world_get_stats(w, &st)) return 1;
    l->worst_stats = fmax(l->worst_stats, fabs(st.ke_rot - e) / l->E0);
    l->min_w1 = fmin(l->min_w1, wb[1]), l->max_w1 = fmax(l->max_w1, wb[1]);
    return 0;
}

START_TEST(test_free_rotation_asymmetric_clump)
{
    /* three non-overlapping pebbles (exact mass properties) with principal moments in the
     * ratio ~1 : 2.2 : 2.8, spun mostly about the intermediate axis with a 5 % perturbation:
     * the unstable axis, so the body tumbles (w_body[1] changes sign) - a demanding case.
     * |w| = 2 rad/s, dt = 2e-4 s: |w| dt = 4e-4 rad per step, and the splitting's energy
     * error is O((|w| dt)^2) ~ 1e-7; 1e5 steps = 20 s = several flips.
     * Bounds: angular momentum (world frame, from ANGVEL, ORIENTATION and the moments) 1e-10
     * relative (the splitting conserves it exactly; only rounding of the read-back enters);
     * rotational energy 1e-6 relative; the body-frame angular velocity against an RK4
     * solution of Euler's equations (h = 1e-5 s, error ~1e-15) within 1e-6 relative after
     * 2 s (the splitting's phase error grows like t |w| (|w| dt)^2 ~ 1e-6; measured 6e-9). */
    const double g[3] = {0, 0, 0}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    const double pp[9] = {0.0, 0.0, 0.0, 0.05, 0.0, 0.0, 0.01, 0.03, 0.0};
    const double pr[3] = {0.012, 0.009, 0.007};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
    adem_mass_props mp;
    ADEM_OK_OR_FAIL(adem_world_body_mass_props(w, 0, &mp));
    rot_log l;
    memset(&l, 0, sizeof l);
    for (int k = 0; k < 3; ++k) l.I[k] = mp.inertia[k];
    sc_note("free rotation: principal moments %.4g %.4g %.4g kg m^2", l.I[0], l.I[1], l.I[2]);
    ck_assert_msg(l.I[1] > 1.3 * l.I[0] && l.I[2] > 1.1 * l.I[1], "moments not clearly "
                  "different: %g %g %g", l.I[0], l.I[1], l.I[2]);
    /* body-frame spin -> world frame */
    const double wb0[3] = {0.1, 2.0, 0.1};
    double R[9], om[3];
    quat_mat(mp.orientation, R);
    for (int k = 0; k < 3; ++k)
        om[k] = R[3 * k] * wb0[0] + R[3 * k + 1] * wb0[1] + R[3 * k + 2] * wb0[2];
    sc_set3(w, ADEM_STATE_ANGVEL, 0, om);
    double wb[3];
    ang_mom(w, l.I, l.L0, wb);
    for (int k = 0; k < 3; ++k) l.E0 += 0.5 * l.I[k] * wb[k] * wb[k];
    l.min_w1 = INFINITY, l.max_w1 = -INFINITY;
    adem_integrator *it = sc_integrator(w, 2e-4, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10000, log_rotation, &l));
    /* accuracy after 2 s against the RK4 reference */
    double ref[3] = {wb0[0], wb0[1], wb0[2]}, L[3];
    euler_rk4(l.I, ref, 1e-5, 200000);
    ang_mom(w, l.I, L, wb);
    double dev = 0.0;
    for (int k = 0; k < 3; ++k) dev = fmax(dev, fabs(wb[k] - ref[k]));
    dev /= sc_norm(ref);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 90000, log_rotation, &l));
    sc_note("free rotation: |dL|/|L| %.2e, |dE|/E %.2e, stats ke_rot vs 1/2 w.L %.2e, w_body "
            "vs RK4 at 2 s %.2e, w_body[1] in [%.3f, %.3f] rad/s", l.worst_L, l.worst_E,
            l.worst_stats, dev, l.min_w1, l.max_w1);
    ck_assert_msg(l.min_w1 < -1.0 && l.max_w1 > 1.0, "the body did not tumble (w_body[1] in "
                  "[%g, %g]): the test would not exercise the rotation", l.min_w1, l.max_w1);
    ck_assert_msg(l.worst_L < 1e-10, "angular momentum error %.3e >= 1e-10", l.worst_L);
    ck_assert_msg(l.worst_E < 1e-6, "rotational energy error %.3e >= 1e-6", l.worst_E);
    ck_assert_msg(l.worst_stats < 1e-12, "stats ke_rot differs from 1/2 w I w by %.3e E0",
                  l.worst_stats);
    ck_assert_msg(dev < 1e-6, "body angular velocity off the RK4 reference by %.3e", dev);
    /* no force, no torque: the centre stays put exactly */
    double x[3];
    sc_get3(w, ADEM_STATE_POSITION, 0, x);
    for (int k = 0; k < 3; ++k) ck_assert(x[k] == mp.centre[k]);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- local damping ---------------------------------------------------------------------- */

typedef struct osc_log {
    double zc, last_z, last_dz, amp[64];
    int nturn;
} osc_log;

/* Records the turning points of the ball's height (the extremes of the oscillation). */
static int log_turns(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    osc_log *l = user;
    double x[3];
    if (adem_world_get_state(w, ADEM_STATE_POSITION, 0, 1, x, 3)) return 1;
    double dz = x[2] - l->last_z;
    if (dz * l->last_dz < 0.0 && l->nturn < 64) l->amp[l->nturn++] = fabs(l->last_z - l->zc);
    if (dz != 0.0) l->last_dz = dz;
    l->last_z = x[2];
    return 0;
}

/* A ball released touching a plane (zero overlap, at rest) under gravity: it oscillates
 * about the static overlap m g / k_n with amplitude m g / k_n. Returns the turning-point
 * amplitudes. */
static osc_log drop_on_plane(double alpha, int periods)
{
    const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    const double kn = 1e5, r = 0.01;
    sc_assign(w, m, m, sc_linear(kn, 0.4 * kn, 0.5, 0.0));
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = m;
    adem_fixture *f = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&f, w, &pd));
    const double p[3] = {0.5, 0.5, r};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p, r, NULL));
    double mass = sc_mass(w, 0), T = 2 * SC_PI * sqrt(mass / kn);
    osc_log l;
    memset(&l, 0, sizeof l);
    l.zc = r - mass * 9.81 / kn, l.last_z = r;
    adem_integrator *it = sc_integrator(w, T / 1000.0, alpha);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1000 * periods, log_turns, &l));
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return l;
}

START_TEST(test_local_damping_decay)
{
    /* PFC local damping F - alpha |F| sign(v) on a linear oscillator: while the net force
     * accelerates the body it is reduced to (1 - alpha) F, while it brakes it is raised to
     * (1 + alpha) F, so from one extreme to the next the amplitude shrinks by exactly
     * sqrt((1 - alpha) / (1 + alpha)) (0.420 for alpha = 0.7). dt = T / 1000: the turning
     * points are sampled to ~(2 pi / 1000)^2 / 2 = 2e-5 of the amplitude; 1e-3 allowed on
     * the ratio. Undamped (alpha = 0), the amplitude stays within 1e-3. */
    const double alphas[2] = {0.7, 0.3};
    for (int a = 0; a < 2; ++a) {
        osc_log l = drop_on_plane(alphas[a], 3);
        double want = sqrt((1 - alphas[a]) / (1 + alphas[a]));
        ck_assert_msg(l.nturn >= 4, "alpha %g: only %d turning points", alphas[a], l.nturn);
        for (int k = 1; k < 4; ++k) {
            double ratio = l.amp[k] / l.amp[k - 1];
            ck_assert_msg(fabs(ratio - want) < 1e-3 * want, "alpha %g: amplitude ratio %d/%d = "
                          "%.6f, want sqrt((1 - a)/(1 + a)) = %.6f", alphas[a], k, k - 1, ratio,
                          want);
        }
        sc_note("local damping alpha %.1f: amplitude ratio per half period %.5f %.5f %.5f "
                "(theory %.5f)", alphas[a], l.amp[1] / l.amp[0], l.amp[2] / l.amp[1],
                l.amp[3] / l.amp[2], want);
    }
    /* time to rest: amplitude below 1 % of m g / k_n */
    osc_log d = drop_on_plane(0.7, 4), u = drop_on_plane(0.0, 4);
    int kd = 0;
    while (kd < d.nturn && d.amp[kd] > 0.01 * d.amp[0]) ++kd;
    double umin = INFINITY;
    for (int k = 0; k < u.nturn; ++k) umin = fmin(umin, u.amp[k] / u.amp[0]);
    sc_note("local damping: alpha 0.7 below 1 %% of the first amplitude after %d half "
            "periods; alpha 0 keeps >= %.6f of it over %d half periods", kd, umin, u.nturn);
    ck_assert_msg(kd <= 6, "alpha 0.7 needs %d half periods to 1 %% (theory 6)", kd);
    ck_assert_msg(u.nturn >= 7 && umin > 0.999, "alpha 0 lost amplitude (%.6f)", umin);
}
END_TEST

/* ---- density scaling -------------------------------------------------------------------- */

/* 64 balls settling in a box under gravity, integrator at factor x the critical step. */
static adem_status settle(int scaling, double factor, int64_t steps, double *floor_force,
                          double *weight, double *ke)
{
    const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {0.08, 0.08, 0.2};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.2));
    adem_fixture *box = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, lo, hi, m));
    double p[192], r[64];
    uint64_t seed = 3;
    for (int k = 0; k < 64; ++k) {
        p[3 * k] = 0.01 + 0.02 * (k % 4), p[3 * k + 1] = 0.01 + 0.02 * (k / 4 % 4);
        p[3 * k + 2] = 0.01 + 0.021 * (k / 16);
        r[k] = 0.0085 + 0.001 * sc_rand(&seed);
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 64, p, r, NULL));
    *weight = 0.0;
    for (int k = 0; k < 64; ++k) *weight += 9.81 * sc_mass(w, k);
    adem_integrator *probe = sc_integrator(w, 1e-9, 0.0);
    double dc;
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(probe, &dc));
    adem_integrator_destroy(probe);
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = factor * dc, id.density_scaling = scaling, id.local_damping = 0.7;
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    adem_status st = adem_integrator_run_steps(it, steps, NULL, NULL);
    double f[3] = {0, 0, 0};
    ADEM_OK_OR_FAIL(adem_fixture_wall_force(box, 4, f)); /* wall 4: the floor (-z) */
    *floor_force = -f[2];                                 /* the spheres push it down */
    *ke = sc_stats(w).ke_trans;
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return st;
}

START_TEST(test_density_scaling_quasi_static)
{
    /* integrator.h: with density scaling each body's inertial mass makes its critical step
     * dt / safety, so dt = 10 x the (true-mass) critical step is stable; gravity acts on
     * the true mass, so the settled pack still loads the floor with its weight. Settled:
     * the kinetic energy (true masses) below 1e-9 J, and the floor force within 1e-3 of the
     * weight (the residual dynamic part of the force ~ sqrt(ke k) is far below that). */
    double ff, wt, ke;
    adem_status st = settle(1, 10.0, 4000, &ff, &wt, &ke);
    ck_assert_msg(st == ADEM_OK, "density scaling at 10x the critical step: %s (%s)",
                  adem_status_name(st), adem_last_error());
    sc_note("density scaling: floor force %.6f N, weight %.6f N (rel %.2e), ke %.2e J", ff, wt,
            fabs(ff - wt) / wt, ke);
    ck_assert_msg(ke < 1e-9, "not settled: kinetic energy %.3e J", ke);
    ADEM_ASSERT_REL(ff, wt, 1e-3, "static floor force = weight of the true masses");
    /* the same step without scaling blows up (the balls are thrown out through the walls;
     * whether the engine notices is tested in the integrate suite): no static state */
    st = settle(0, 10.0, 4000, &ff, &wt, &ke);
    sc_note("without density scaling at 10x: %s, floor force %.4g N, ke %.4g J",
            adem_status_name(st), ff, ke);
    ck_assert_msg(st == ADEM_ERR_UNSTABLE || fabs(ff - wt) > 0.5 * wt, "10x the critical step "
                  "without scaling settled as well (floor %g N, weight %g N): the test is "
                  "trivially stable", ff, wt);
}
END_TEST

/* A heavy ball (r 0.05 m) and a light one (r 0.002 m) far apart (no contacts: each body's
 * stiffness is the floor, the stiffest contact its material can meet) under a skewed
 * gravity, external forces and torques, `steps` steps at dt = 2 x the critical step (the
 * light ball's rotational one, dc); tau = dt / safety = 10 dc. Gets the end state of both
 * balls (x, v, w: 9 each), the light ball's true mass and the scaling figures. */
typedef struct two_balls {
    double state[2][9], m_light, m_heavy, dc, dt, added, max_factor, v0[3], f_light[3];
    adem_status st;
} two_balls;

static two_balls run_two_balls(int scaling, double min_mass_factor, int steps)
{
    const double g[3] = {0.4, -0.3, -9.81}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.1));
    const double xh[3] = {0, 0, 0}, xl[3] = {0.5, 0.5, 0.5};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, xh, 0.05, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, xl, 0.002, NULL));
    two_balls r;
    memset(&r, 0, sizeof r);
    r.m_heavy = sc_mass(w, 0), r.m_light = sc_mass(w, 1);
    const double v0[3] = {0.1, -0.2, 0.3}, w0[3] = {1.0, 2.0, -3.0};
    const double fh[3] = {1.0, -2.0, 0.5}, th[3] = {1e-3, -2e-3, 5e-4};
    const double fl[3] = {1e-5, 2e-5, -1e-5}, tl[3] = {1e-9, -2e-9, 3e-9};
    for (int k = 0; k < 3; ++k) r.v0[k] = v0[k], r.f_light[k] = fl[k] + r.m_light * g[k];
    for (int b = 0; b < 2; ++b) {
        sc_set3(w, ADEM_STATE_VELOCITY, b, v0);
        sc_set3(w, ADEM_STATE_ANGVEL, b, w0);
    }
    ADEM_OK_OR_FAIL(adem_world_set_external_force(w, 0, fh, th));
    ADEM_OK_OR_FAIL(adem_world_set_external_force(w, 1, fl, tl));
    adem_integrator *probe = sc_integrator(w, 1e-9, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(probe, &r.dc));
    adem_integrator_destroy(probe);
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    r.dt = id.dt = 2.0 * r.dc;
    id.density_scaling = scaling;
    id.min_body_mass = min_mass_factor * r.m_light;
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    r.st = adem_integrator_run_steps(it, steps, NULL, NULL);
    ADEM_OK_OR_FAIL(adem_integrator_mass_scaling_get(&r.added, &r.max_factor, it));
    for (int b = 0; b < 2; ++b) {
        sc_get3(w, ADEM_STATE_POSITION, b, r.state[b]);
        sc_get3(w, ADEM_STATE_VELOCITY, b, r.state[b] + 3);
        sc_get3(w, ADEM_STATE_ANGVEL, b, r.state[b] + 6);
    }
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return r;
}

START_TEST(test_density_scaling_raise_only)
{
    /* integrator.h, ADEM_DENSITY_SCALING_RAISE: the heavy ball's critical step (125 dc) is
     * above tau = 10 dc, so its mass and inertia stay its own: its motion is bit-identical
     * to the unscaled run (exact comparison); the light ball's are raised so that its
     * critical step is tau: inertial mass K tau^2 with K = 0.4 m / dc^2 (dc is its rotational
     * step sqrt(0.4 m / K)), a factor 0.4 (tau / dc)^2 = 40. Constant forces: velocity
     * Verlet gives v0 + n dt F / m_s up to rounding (1e-12 relative). The figures of
     * adem_integrator_mass_scaling_get against the hand computation to 1e-12 (rounding of
     * 1 / (1 / m_s)). ADEM_DENSITY_SCALING_ALL lowers the heavy ball's mass instead. */
    const int n = 200;
    two_balls u = run_two_balls(0, 0.0, n), r = run_two_balls(ADEM_DENSITY_SCALING_RAISE, 0, n);
    two_balls a = run_two_balls(ADEM_DENSITY_SCALING_ALL, 0.0, n);
    ADEM_OK_OR_FAIL(u.st);
    ADEM_OK_OR_FAIL(r.st);
    ADEM_OK_OR_FAIL(a.st);
    for (int k = 0; k < 9; ++k)
        ck_assert_msg(memcmp(&u.state[0][k], &r.state[0][k], sizeof(double)) == 0,
                      "heavy ball state[%d] %.17g != unscaled %.17g (exact)", k, r.state[0][k],
                      u.state[0][k]);
    const double tau = r.dt / 0.2, want_factor = 0.4 * (tau / r.dc) * (tau / r.dc);
    double want_added = (want_factor - 1.0) * r.m_light / (r.m_light + r.m_heavy);
    sc_note("density scaling raise: light ball factor %.15g (hand %.15g), added fraction "
            "%.6e (hand %.6e); mode ALL moves the heavy ball to z %.6g instead of %.6g, factor "
            "%.4g", r.max_factor, want_factor, r.added, want_added, a.state[0][2],
            u.state[0][2], a.max_factor);
    ADEM_ASSERT_REL(r.max_factor, want_factor, 1e-12, "light ball's factor 0.4 (tau/dc)^2");
    ADEM_ASSERT_REL(r.added, want_added, 1e-12, "added fraction (f - 1) m_l / (m_l + m_h)");
    for (int k = 0; k < 3; ++k) {
        double want = r.v0[k] + n * r.dt * r.f_light[k] / (want_factor * r.m_light);
        ADEM_ASSERT_REL(r.state[1][3 + k], want, 1e-12, "v0 + n dt F / m_s");
    }
    ck_assert_msg(a.state[0][2] != u.state[0][2], "mode ALL left the heavy ball untouched");
    /* min_body_mass (density scaling off): 5 m_light for the light ball, the heavy one as is */
    two_balls mm = run_two_balls(0, 5.0, n);
    ADEM_OK_OR_FAIL(mm.st);
    for (int k = 0; k < 9; ++k) ck_assert(memcmp(&u.state[0][k], &mm.state[0][k], 8) == 0);
    ADEM_ASSERT_REL(mm.max_factor, 5.0, 1e-12, "min_body_mass / m_light");
    ADEM_ASSERT_REL(mm.added, 4.0 * r.m_light / (r.m_light + r.m_heavy), 1e-12,
                    "4 m_l / (m_l + m_h)");
    for (int k = 0; k < 3; ++k) {
        double want = mm.v0[k] + n * mm.dt * mm.f_light[k] / (5.0 * mm.m_light);
        ADEM_ASSERT_REL(mm.state[1][3 + k], want, 1e-12, "v0 + n dt F / min_body_mass");
    }
    sc_note("min_body_mass 5 m_light: factor %.15g, added fraction %.6e", mm.max_factor,
            mm.added);
    /* unscaled: 0 and 1 */
    ck_assert(u.added == 0.0 && u.max_factor == 1.0);
}
END_TEST

START_TEST(test_density_scaling_raise_stable)
{
    /* the settling pack at dt = 5 x the critical step: with ADEM_DENSITY_SCALING_RAISE every
     * light body is raised to a critical step of tau, so the run is stable and settles
     * (kinetic energy of the true masses below 1e-9 J, bounded: the scaled system is damped
     * at 0.7); without scaling it blows up (ADEM_ERR_UNSTABLE) */
    double ff, wt, ke;
    adem_status st = settle(ADEM_DENSITY_SCALING_RAISE, 5.0, 4000, &ff, &wt, &ke);
    sc_note("density scaling raise at 5x: %s, floor force %.6f N, weight %.6f N, ke %.2e J",
            adem_status_name(st), ff, wt, ke);
    ck_assert_msg(st == ADEM_OK, "raise at 5x the critical step: %s (%s)", adem_status_name(st),
                  adem_last_error());
    ck_assert_msg(ke < 1e-9, "not settled: kinetic energy %.3e J", ke);
    ADEM_ASSERT_REL(ff, wt, 1e-3, "static floor force = weight of the true masses");
    st = settle(0, 5.0, 4000, &ff, &wt, &ke);
    sc_note("without density scaling at 5x: %s", adem_status_name(st));
    ck_assert_msg(st == ADEM_ERR_UNSTABLE, "unscaled at 5x: %s, not ADEM_ERR_UNSTABLE",
                  adem_status_name(st));
}
END_TEST

Suite *motion_suite(void)
{
    Suite *s = suite_create("motion");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"free_fall", test_free_fall},
        {"energy_conserved_elastic_pack", test_energy_conserved_elastic_pack},
        {"free_rotation_asymmetric_clump", test_free_rotation_asymmetric_clump},
        {"local_damping_decay", test_local_damping_decay},
        {"density_scaling_quasi_static", test_density_scaling_quasi_static},
        {"density_scaling_raise_only", test_density_scaling_raise_only},
        {"density_scaling_raise_stable", test_density_scaling_raise_stable},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_set_timeout(tc, 120);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
