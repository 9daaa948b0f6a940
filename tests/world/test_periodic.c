/* Periodic boundaries (world_def.periodic): a ball crossing keeps its velocity and reappears
 * on the other side (positions reported wrapped into [lo, hi), displacements unwrapped), and
 * contacts across the boundary give the force of the same contact inside the domain. */
#include "testutil.h"

#include "core/scene.h"

Suite *periodic_suite(void);

static adem_world *periodic_world(int px, int py, int pz)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = 0.0;
    wd.periodic[0] = px, wd.periodic[1] = py, wd.periodic[2] = pz;
    wd.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    return w;
}

START_TEST(test_ball_crosses_and_wraps)
{
    adem_world *w = periodic_world(1, 1, 0);
    int32_t m = sc_material(w, 2650.0);
    /* ball 0 crosses +x and -y once; ball 1 crosses +x 2.5 periods (several rebuilds) */
    const double p[6] = {0.95, 0.03, 0.5, 0.5, 0.5, 0.5}, r[2] = {0.01, 0.01};
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, p, r, NULL));
    const double v[6] = {1.0, -0.5, 0.0, 25.0, 0.0, 0.0};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 2, v));
    adem_integrator *it = sc_integrator(w, 1e-3, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 100, NULL, NULL));
    double x[6], vv[6], dx[6];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_POSITION, 0, 2, x, 6));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_VELOCITY, 0, 2, vv, 6));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_DISPLACEMENT, 0, 2, dx, 6));
    /* no force acts (no gravity, no contact model): the velocity is kept bit for bit */
    for (int k = 0; k < 6; ++k) ck_assert_msg(vv[k] == v[k], "v[%d] %.17g changed", k, vv[k]);
    /* t = 0.1 s: 100 drifts of dt v, summed in double (rounding ~100 ulp of 1 m: 1e-13) */
    const double want[6] = {0.05, 0.98, 0.5, 0.0, 0.5, 0.5}; /* 0.5 + 2.5 = 3.0 -> 0.0 */
    const double wantd[6] = {0.1, -0.05, 0.0, 2.5, 0.0, 0.0};
    for (int k = 0; k < 6; ++k) {
        ck_assert_msg(x[k] >= 0.0 && x[k] < 1.0, "x[%d] = %.17g not wrapped into [0, 1)", k,
                      x[k]);
        double e = fabs(x[k] - want[k]);
        if (k == 3) e = fmin(e, fabs(x[k] - 1.0)); /* 3.0 may round to just below a period */
        ck_assert_msg(e < 1e-12, "x[%d] = %.17g, want %.17g (1e-12: rounding of 100 drifts)",
                      k, x[k], want[k]);
        ck_assert_msg(fabs(dx[k] - wantd[k]) < 1e-12,
                      "displacement[%d] = %.17g, want %.17g unwrapped (1e-12, rounding)", k,
                      dx[k], wantd[k]);
    }
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* Force on body `id` after the set-up force evaluation (no step taken). */
static void setup_forces(adem_world *w)
{
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    double dc = 0.0;
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc)); /* evaluates the forces */
    adem_integrator_destroy(it);
}

START_TEST(test_contact_across_x_equals_inside)
{
    adem_world *w = periodic_world(1, 0, 0);
    int32_t m = sc_material(w, 2650.0);
    const double kn = 1e5, d = 0.0199, r = 0.01; /* overlap 1e-4 m */
    sc_assign(w, m, m, sc_linear(kn, 0.3 * kn, 0.5, 0.1));
    /* A near lo, B's image at A - d (B itself near hi); C inside with D at C - d */
    const double p[12] = {0.004, 0.5, 0.5, 0.004 - d + 1.0, 0.5, 0.5,
                          0.5,   0.25, 0.5, 0.5 - d,       0.25, 0.5};
    const double rr[4] = {r, r, r, r};
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 4, p, rr, NULL));
    /* the same approach velocity for both pairs, so that the dashpot and the tangential
     * spring take part as well */
    const double v[12] = {-0.01, 0.02, 0, 0.01, -0.02, 0, -0.01, 0.02, 0, 0.01, -0.02, 0};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 4, v));
    setup_forces(w);
    double fa[3], fb[3], fc[3], fd[3];
    sc_get3(w, ADEM_STATE_FORCE, 0, fa), sc_get3(w, ADEM_STATE_FORCE, 1, fb);
    sc_get3(w, ADEM_STATE_FORCE, 2, fc), sc_get3(w, ADEM_STATE_FORCE, 3, fd);
    /* the overlap 1e-4 m comes from coordinates of order 1 m (rounding 1e-16 m), so forces
     * agree to ~1e-12 relative; 1e-9 leaves room and still catches a wrong image */
    ck_assert_msg(fa[0] > 0.5 * kn * 1e-4, "A must be pushed to +x (away from B's image), "
                  "F = %g", fa[0]);
    for (int k = 0; k < 3; ++k) {
        ck_assert_msg(fabs(fa[k] - fc[k]) <= 1e-9 * sc_norm(fc), "F_A[%d] %.15g vs inside "
                      "%.15g (1e-9 relative: rounding of a 1e-4 m overlap)", k, fa[k], fc[k]);
        ck_assert_msg(fabs(fb[k] - fd[k]) <= 1e-9 * sc_norm(fd), "F_B[%d] %.15g vs inside "
                      "%.15g", k, fb[k], fd[k]);
    }
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &n));
    ck_assert_uint_eq(n, 2);
    /* the contacts evolve identically: after 300 steps (several contact times of the
     * damped spring) the separations of A-B and C-D agree; Verlet is deterministic and the
     * two pairs see bit-comparable inputs, so only the O(1e-16 m) rounding of the shifted
     * coordinates differs (1e-9 relative to the 1 cm separation is generous) */
    adem_integrator *it = sc_integrator(w, 2e-6, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 300, NULL, NULL));
    double dx[12];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_DISPLACEMENT, 0, 4, dx, 12));
    for (int k = 0; k < 3; ++k) {
        double sab = dx[k] - dx[3 + k], scd = dx[6 + k] - dx[9 + k];
        ck_assert_msg(fabs(sab - scd) <= 1e-9 * r, "relative displacement[%d] across %.15g "
                      "vs inside %.15g", k, sab, scd);
    }
    double vv[12];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_VELOCITY, 0, 4, vv, 12));
    ck_assert_msg(vv[0] > 0.0 && vv[3] < 0.0, "the periodic pair bounced apart (vA %g, vB %g)",
                  vv[0], vv[3]);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_contact_across_corner)
{
    /* periodic in x and y: B's nearest image is across the corner (both axes wrap) */
    adem_world *w = periodic_world(1, 1, 1);
    int32_t m = sc_material(w, 2650.0);
    const double kn = 2e5, r = 0.01;
    sc_assign(w, m, m, sc_linear(kn, 0.0, 0.0, 0.0));
    const double a[3] = {0.003, 0.004, 0.999}, off[3] = {-0.012, -0.01, 0.005};
    const double p[6] = {a[0], a[1], a[2], a[0] + off[0] + 1.0, a[1] + off[1] + 1.0,
                         a[2] + off[2] - 1.0};
    const double rr[2] = {r, r};
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, p, rr, NULL));
    setup_forces(w);
    double fa[3], fb[3];
    sc_get3(w, ADEM_STATE_FORCE, 0, fa), sc_get3(w, ADEM_STATE_FORCE, 1, fb);
    double dist = sc_norm(off), ov = 2 * r - dist;
    for (int k = 0; k < 3; ++k) {
        double want = -kn * ov * off[k] / dist; /* A is pushed away from B's image */
        ck_assert_msg(fabs(fa[k] - want) <= 1e-9 * kn * ov, "F_A[%d] = %.15g, want %.15g "
                      "(1e-9 relative: rounding)", k, fa[k], want);
        ck_assert_msg(fabs(fb[k] + want) <= 1e-9 * kn * ov, "F_B[%d] = %.15g, want %.15g", k,
                      fb[k], -want);
    }
    adem_contact_info ci;
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, &ci, 1, &n));
    ck_assert_uint_eq(n, 1);
    ADEM_ASSERT_REL(ci.overlap, ov, 1e-9, "overlap of the corner image, rounding");
    for (int k = 0; k < 3; ++k)
        ck_assert_msg(ci.point[k] >= 0.0 && ci.point[k] < 1.0, "contact point[%d] = %g is "
                      "reported wrapped into [lo, hi)", k, ci.point[k]);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_period_shorter_than_cutoff_rejected)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.periodic[0] = 1;
    wd.hi[0] = 0.03; /* < 2 r + skin = 0.044 m */
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 0.0, 0.0, 0.0));
    const double p[3] = {0.01, 0.5, 0.5};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p, 0.02, NULL));
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    /* a sphere would meet its own image: refused with a status, not a wrong answer */
    ADEM_ASSERT_FAILS(adem_integrator_run_steps(it, 1, NULL, NULL), ADEM_ERR_INVALID,
                      "periodic length 0.03");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

Suite *periodic_suite(void)
{
    Suite *s = suite_create("periodic");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"ball_crosses_and_wraps", test_ball_crosses_and_wraps},
        {"contact_across_x_equals_inside", test_contact_across_x_equals_inside},
        {"contact_across_corner", test_contact_across_corner},
        {"period_shorter_than_cutoff", test_period_shorter_than_cutoff_rejected},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
