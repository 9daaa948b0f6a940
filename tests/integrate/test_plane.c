/* Plane mode (adem_integrator_def.plane_axis, integrator.h): bodies keep their coordinate
 * along the section normal and turn only about it; clumps rotate about the fixed world axis
 * with their moment of inertia about it. The section normal is y (axis 1) throughout. */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"
#include "world/world_priv.h"

Suite *plane_suite(void);

static adem_integrator *plane_integrator(adem_world *w, double dt, int axis)
{
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = dt, id.plane_axis = axis;
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    return it;
}

START_TEST(test_plane_axis_default_and_bad)
{
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    ck_assert_int_eq(id.plane_axis, -1);
    const double g[3] = {0, 0, 0}, lo[3] = {0, 0, 0}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    const int bad[3] = {-2, 3, 100};
    for (int k = 0; k < 3; ++k) {
        id.plane_axis = bad[k];
        adem_integrator *it = (adem_integrator *)&id;
        ck_assert_int_eq(adem_integrator_create(&it, w, &id), ADEM_ERR_INVALID);
        ck_assert_ptr_null(it);
        ck_assert_msg(strstr(adem_last_error(), "plane_axis") &&
                          strstr(adem_last_error(), "adem_integrator_create"),
                      "message: %s", adem_last_error());
    }
    adem_world_destroy(w);
}
END_TEST

/* ---- balls ------------------------------------------------------------------------------ */

typedef struct ball_log {
    double y0[2];
    int64_t contacts;
    int bad_y, bad_v, bad_w; /* steps where a ball left its plane or turned across y */
    double max_wy;
} ball_log;

static int log_balls(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    ball_log *l = user;
    for (int b = 0; b < 2; ++b) {
        double x[3], v[3], om[3];
        sc_get3(w, ADEM_STATE_POSITION, b, x), sc_get3(w, ADEM_STATE_VELOCITY, b, v);
        sc_get3(w, ADEM_STATE_ANGVEL, b, om);
        l->bad_y += x[1] != l->y0[b];
        l->bad_v += v[1] != 0.0;
        l->bad_w += om[0] != 0.0 || om[2] != 0.0;
        l->max_wy = fmax(l->max_wy, fabs(om[1]));
    }
    l->contacts += sc_stats(w).contacts;
    return 0;
}

START_TEST(test_plane_ball_keeps_y)
{
    /* two balls at different y collide (the contact normal and the friction have y parts),
     * under a gravity with a y part, an external force along y and torques about every axis,
     * both started with velocities and spins out of the plane: plane mode keeps y exactly
     * (v_y is 0 to the bit, so x_y + dt 0 = x_y: no tolerance), and w has only its y part
     * (exact zeros) */
    const double g[3] = {0.5, -3.0, -9.81}, lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.1));
    const double xa[3] = {0.0, 0.003, 0.0}, xb[3] = {0.025, -0.004, 0.001};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, xa, 0.01, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, xb, 0.012, NULL));
    const double va[3] = {0.5, 0.7, 0.05}, vb[3] = {-0.4, -0.3, 0.0};
    const double wa[3] = {3.0, -2.0, 5.0}, wb[3] = {-1.0, 4.0, 2.0};
    sc_set3(w, ADEM_STATE_VELOCITY, 0, va), sc_set3(w, ADEM_STATE_VELOCITY, 1, vb);
    sc_set3(w, ADEM_STATE_ANGVEL, 0, wa), sc_set3(w, ADEM_STATE_ANGVEL, 1, wb);
    const double fe[3] = {0.01, 0.5, 0.02}, te[3] = {1e-4, 2e-5, -3e-4};
    ADEM_OK_OR_FAIL(adem_world_set_external_force(w, 0, fe, te));
    ball_log l = {{xa[1], xb[1]}, 0, 0, 0, 0, 0.0};
    adem_integrator *it = plane_integrator(w, 1e-5, 1);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 2000, log_balls, &l));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 2000, NULL, NULL)); /* the chained path */
    log_balls(w, 0, 0.0, &l);
    double x[3];
    sc_get3(w, ADEM_STATE_POSITION, 0, x);
    sc_note("plane ball: %lld contact-steps, |w_y| up to %.3g rad/s, ball 0 at x %.4f z %.4f "
            "(y %.17g), steps off the plane %d, v_y != 0 %d, w across y %d",
            (long long)l.contacts, l.max_wy, x[0], x[2], x[1], l.bad_y, l.bad_v, l.bad_w);
    ck_assert_msg(l.contacts > 50, "the balls did not collide (%lld contact-steps)",
                  (long long)l.contacts);
    ck_assert_msg(l.max_wy > 0.1, "no spin about y (%g rad/s): the test exercises nothing",
                  l.max_wy);
    ck_assert_msg(fabs(x[2]) > 1e-3, "ball 0 did not fall in z (%g)", x[2]);
    ck_assert_msg(l.bad_y == 0, "a ball left its y at %d samples (exact)", l.bad_y);
    ck_assert_msg(l.bad_v == 0, "v_y != 0 at %d samples (exact)", l.bad_v);
    ck_assert_msg(l.bad_w == 0, "w_x or w_z != 0 at %d samples (exact)", l.bad_w);
    /* the reported totals are what plane mode keeps */
    double f[3], t[3];
    sc_get3(w, ADEM_STATE_FORCE, 0, f), sc_get3(w, ADEM_STATE_TORQUE, 0, t);
    ck_assert(f[1] == 0.0 && t[0] == 0.0 && t[2] == 0.0);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- clumps ----------------------------------------------------------------------------- */

/* Three pebbles of different radii, spread over x, y and z: principal axes far from y. */
static adem_world *clump_world(const double g[3], adem_mass_props *mp)
{
    const double lo[3] = {-1, -1, -1}, hi[3] = {1, 1, 1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    const double pp[9] = {0.0, 0.0, 0.0, 0.05, 0.015, 0.01, 0.01, 0.03, -0.02};
    const double pr[3] = {0.012, 0.009, 0.007};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
    ADEM_OK_OR_FAIL(adem_world_body_mass_props(w, 0, mp));
    return w;
}

static void quat_rows(const double *q, double *R)
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

/* I_yy = sum_k R[1][k]^2 I_k of the initial orientation */
static double moment_yy(const adem_mass_props *mp)
{
    double R[9];
    quat_rows(mp->orientation, R);
    return R[3] * R[3] * mp->inertia[0] + R[4] * R[4] * mp->inertia[1] +
           R[5] * R[5] * mp->inertia[2];
}

typedef struct clump_log {
    double R0y[3], c0[3], wy0, Iyy, T;
    double worst_axis, worst_wy, worst_closed, max_perp, turned;
    int bad_w, bad_x;
} clump_log;

static int log_clump(adem_world *w, int64_t step, double time, void *user)
{
    (void)step;
    clump_log *l = user;
    double q[4], R[9], om[3], x[3];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_ORIENTATION, 0, 1, q, 4));
    sc_get3(w, ADEM_STATE_ANGVEL, 0, om), sc_get3(w, ADEM_STATE_POSITION, 0, x);
    quat_rows(q, R);
    /* the rotated body axes' y components (row 1 of R) */
    for (int k = 0; k < 3; ++k) l->worst_axis = fmax(l->worst_axis, fabs(R[3 + k] - l->R0y[k]));
    l->turned = fmax(l->turned, fabs(R[0] - 1.0)); /* (only a measure that it turned) */
    l->bad_w += om[0] != 0.0 || om[2] != 0.0;
    l->bad_x += x[0] != l->c0[0] || x[1] != l->c0[1] || x[2] != l->c0[2];
    l->max_perp = fmax(l->max_perp, fmax(fabs(om[0]), fabs(om[2])));
    if (l->wy0 != 0.0) l->worst_wy = fmax(l->worst_wy, fabs(om[1] - l->wy0) / fabs(l->wy0));
    if (l->T != 0.0) {
        double want = l->T * time / l->Iyy;
        l->worst_closed = fmax(l->worst_closed, fabs(om[1] - want) / fabs(want));
    }
    return 0;
}

static clump_log clump_start(const adem_mass_props *mp)
{
    clump_log l;
    memset(&l, 0, sizeof l);
    double R[9];
    quat_rows(mp->orientation, R);
    for (int k = 0; k < 3; ++k) l.R0y[k] = R[3 + k], l.c0[k] = mp->centre[k];
    l.Iyy = moment_yy(mp);
    return l;
}

START_TEST(test_plane_clump_turns_about_y)
{
    /* an asymmetric clump under a torque about every axis and a force along y, gravity along
     * y only: plane mode drops the force along y and the torque across it, so the centre
     * stays put exactly, w has only a y part (exact zeros), and the orientation stays a
     * rotation about y of the initial one: the body axes' y components (row 1 of the
     * rotation matrix) stay constant up to the rounding of 4000 quaternion products and
     * normalisations (~1e-15 each): 1e-12 */
    const double g[3] = {0.0, -9.81, 0.0};
    adem_mass_props mp;
    adem_world *w = clump_world(g, &mp);
    clump_log l = clump_start(&mp);
    const double fe[3] = {0.0, 3.0, 0.0}, te[3] = {2e-4, 5e-4, -3e-4};
    ADEM_OK_OR_FAIL(adem_world_set_external_force(w, 0, fe, te));
    adem_integrator *it = plane_integrator(w, 1e-4, 1);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 2000, log_clump, &l));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 2000, NULL, NULL));
    log_clump(w, 0, 0.0, &l);
    double om[3];
    sc_get3(w, ADEM_STATE_ANGVEL, 0, om);
    sc_note("plane clump: I = %.4g %.4g %.4g, I_yy %.4g kg m^2, w_y %.4g rad/s, |R00 - 1| up "
            "to %.3f, body axes' y components off by %.2e", mp.inertia[0], mp.inertia[1],
            mp.inertia[2], l.Iyy, om[1], l.turned, l.worst_axis);
    ck_assert_msg(l.turned > 0.5, "the clump hardly turned (%g)", l.turned);
    ck_assert_msg(l.bad_w == 0, "w_x or w_z != 0 at %d samples (exact)", l.bad_w);
    ck_assert_msg(l.bad_x == 0, "the centre moved at %d samples (exact)", l.bad_x);
    ck_assert_msg(l.worst_axis < 1e-12, "body axes' y components drift by %.3e", l.worst_axis);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_plane_clump_free_spin)
{
    /* no torque, spin about y: in plane mode L_y is constant to the bit (L_y + dt/2 0, no
     * tolerance) and w_y = L_y / I_yy with I_yy recomputed from the turned orientation at
     * every step, whose rounding (~1e-16 a step) random-walks over the 20000 steps: w_y
     * constant to 1e-13 relative (measured 1.2e-14), w_x = w_z = 0 exactly. The same clump and spin in 3-D precesses: its principal axes are not
     * along y, so w = I^-1 L leaves the y axis (|w_x|, |w_z| reach a good fraction of |w|) */
    const double g[3] = {0, 0, 0};
    adem_mass_props mp;
    adem_world *w = clump_world(g, &mp);
    clump_log l = clump_start(&mp);
    const double om0[3] = {0.0, 5.0, 0.0};
    sc_set3(w, ADEM_STATE_ANGVEL, 0, om0);
    l.wy0 = om0[1];
    const double Ly0 = w->s.cL[1]; /* (set from w: the run zeroes only L_x and L_z) */
    adem_integrator *it = plane_integrator(w, 1e-4, 1);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 20000, log_clump, &l));
    ck_assert_msg(w->s.cL[1] == Ly0, "L_y %.17g changed from %.17g (exact)", w->s.cL[1], Ly0);
    ck_assert(w->s.cL[0] == 0.0 && w->s.cL[2] == 0.0);
    sc_note("plane free spin: w_y constant to %.2e relative over 2 s (%.1f turns), w across y "
            "!= 0 at %d samples, body axes' y components off by %.2e", l.worst_wy,
            5.0 * 2.0 / (2 * SC_PI), l.bad_w, l.worst_axis);
    ck_assert_msg(l.bad_w == 0, "w_x or w_z != 0 at %d samples (exact)", l.bad_w);
    ck_assert_msg(l.worst_wy < 1e-13, "w_y off by %.3e relative", l.worst_wy);
    ck_assert_msg(l.worst_axis < 1e-12, "body axes' y components drift by %.3e", l.worst_axis);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    /* 3-D */
    w = clump_world(g, &mp);
    clump_log d = clump_start(&mp);
    d.wy0 = om0[1];
    sc_set3(w, ADEM_STATE_ANGVEL, 0, om0);
    it = plane_integrator(w, 1e-4, -1);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 20000, log_clump, &d));
    sc_note("3-D free spin of the same clump: |w_x|, |w_z| up to %.3f rad/s, w_y off by up to "
            "%.3f relative, body axes' y components off by up to %.3f", d.max_perp, d.worst_wy,
            d.worst_axis);
    ck_assert_msg(d.max_perp > 0.1 * om0[1] && d.worst_axis > 0.1, "the 3-D run did not "
                  "precess (|w_perp| %g, axes %g): the clump's axes are too close to y",
                  d.max_perp, d.worst_axis);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_plane_clump_constant_torque)
{
    /* a constant torque T about y from rest: L_y = T t and I_yy is constant, so w_y(t) =
     * T t / I_yy; the only error is rounding (L summed over 2 x 10000 half kicks, ~1e-16
     * each, and I_yy recomputed from the turned orientation): 1e-12 relative (measured
     * 2.6e-13). Also with
     * torque components across y, which plane mode drops. */
    const double g[3] = {0, 0, 0};
    adem_mass_props mp;
    adem_world *w = clump_world(g, &mp);
    clump_log l = clump_start(&mp);
    l.T = 2e-5;
    const double fe[3] = {0, 0, 0}, te[3] = {-1e-5, l.T, 4e-5};
    ADEM_OK_OR_FAIL(adem_world_set_external_force(w, 0, fe, te));
    adem_integrator *it = plane_integrator(w, 1e-4, 1);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10000, log_clump, &l));
    double om[3];
    sc_get3(w, ADEM_STATE_ANGVEL, 0, om);
    sc_note("plane constant torque: w_y(1 s) = %.15g rad/s, T t / I_yy = %.15g, worst relative "
            "error over the run %.2e", om[1], l.T * 1.0 / l.Iyy, l.worst_closed);
    ck_assert_msg(l.worst_closed < 1e-12, "w_y off T t / I_yy by %.3e relative", l.worst_closed);
    ck_assert_msg(l.bad_w == 0, "w_x or w_z != 0 at %d samples (exact)", l.bad_w);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- a pack falling onto a floor --------------------------------------------------------- */

#define PNX 24
#define PNZ 10
#define PNY 3

typedef struct pack_result {
    uint64_t hash;
    int64_t contacts;
    int off_plane; /* bodies whose y changed */
    int nclumps;
} pack_result;

static int count_pack(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    ((pack_result *)user)->contacts += sc_stats(w).contacts;
    return 0;
}

static pack_result run_pack(int threads)
{
    /* a section 3 spheres thick (y staggered, so contacts have y parts) of balls and some
     * 3-pebble clumps spinning about every axis, falling into a box */
    const double L = 0.0082;
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.hi[0] = PNX * L, wd.hi[1] = PNY * L, wd.hi[2] = 2 * PNZ * L;
    wd.threads = threads;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    w->rebuild_min = 0, w->chain_min = 0; /* teams of threads even for these few spheres */
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(2e4, 8e3, 0.5, 0.1));
    adem_fixture *box = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, wd.lo, wd.hi, m));
    uint64_t seed = 7;
    pack_result r = {0, 0, 0, 0};
    for (int iz = 0; iz < PNZ; ++iz)
        for (int iy = 0; iy < PNY; ++iy)
            for (int ix = 0; ix < PNX; ++ix) {
                double c[3] = {(ix + 0.5) * L, (iy + 0.5) * L, (iz + 0.5) * L};
                c[0] += 0.0005 * (iy - 1); /* staggered in x across the section */
                int64_t id;
                if ((ix * 7 + iy * 3 + iz * 5) % 23 == 0) {
                    double pp[9], pr[3] = {0.0025, 0.0022, 0.002};
                    const double off[9] = {-0.0015, 0, 0, 0.0015, 0.0005, 0, 0, -0.001, 0.0015};
                    for (int k = 0; k < 9; ++k) pp[k] = c[k % 3] + off[k];
                    adem_clump_def cd;
                    adem_clump_def_init(&cd);
                    cd.material = m, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
                    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, &id));
                    const double wv[3] = {30.0, -20.0, 10.0};
                    sc_set3(w, ADEM_STATE_ANGVEL, id, wv);
                    r.nclumps++;
                    continue;
                }
                ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, c, 0.0034 + 0.0006 * sc_rand(&seed),
                                                    &id));
                double v[3];
                for (int k = 0; k < 3; ++k) v[k] = 2.0 * (sc_rand(&seed) - 0.5);
                sc_set3(w, ADEM_STATE_VELOCITY, id, v);
            }
    int64_t nb = adem_world_body_count(w);
    double *y0 = malloc((size_t)nb * 3 * sizeof *y0), *x = malloc((size_t)nb * 3 * sizeof *x);
    ck_assert(y0 && x);
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_POSITION, 0, nb, y0, (size_t)nb * 3));
    adem_integrator *it = plane_integrator(w, 1e-5, 1);
    /* the chained steps (one team), then step by step with a callback */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 600, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 600, count_pack, &r));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_POSITION, 0, nb, x, (size_t)nb * 3));
    for (int64_t b = 0; b < nb; ++b) r.off_plane += x[3 * b + 1] != y0[3 * b + 1];
    r.hash = adem_world_state_hash(w);
    free(y0), free(x);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return r;
}

START_TEST(test_plane_pack_deterministic)
{
    /* bit-identical states for 1, 2 and 3 threads (exact hash equality, as the determinism
     * suite), and every body's y unchanged to the bit */
    pack_result r1 = run_pack(1), r2 = run_pack(2), r3 = run_pack(3);
    sc_note("plane pack: %d clumps, %lld contact-steps, hash %016llx (1 thread), bodies off "
            "their y %d %d %d", r1.nclumps, (long long)r1.contacts, (unsigned long long)r1.hash,
            r1.off_plane, r2.off_plane, r3.off_plane);
    ck_assert_msg(r1.contacts > 1000, "the pack hardly collided (%lld)", (long long)r1.contacts);
    ck_assert_msg(r1.hash == r2.hash && r1.hash == r3.hash, "hashes differ: %016llx %016llx "
                  "%016llx", (unsigned long long)r1.hash, (unsigned long long)r2.hash,
                  (unsigned long long)r3.hash);
    ck_assert_int_eq(r1.off_plane + r2.off_plane + r3.off_plane, 0);
}
END_TEST

Suite *plane_suite(void)
{
    Suite *s = suite_create("plane");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"plane_axis_default_and_bad", test_plane_axis_default_and_bad},
        {"plane_ball_keeps_y", test_plane_ball_keeps_y},
        {"plane_clump_turns_about_y", test_plane_clump_turns_about_y},
        {"plane_clump_free_spin", test_plane_clump_free_spin},
        {"plane_clump_constant_torque", test_plane_clump_constant_torque},
        {"plane_pack_deterministic", test_plane_pack_deterministic},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_set_timeout(tc, 120);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
