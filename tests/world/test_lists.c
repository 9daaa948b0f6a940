/* When the neighbour lists are rebuilt (world.h: Verlet lists with a skin): exactly when some
 * sphere has moved more than half the skin since the last build (or a wall has used up part
 * of that half). The engine bounds the displacements by summing each step's largest drift
 * and measures them from the reference positions only where the bound does not rule a
 * rebuild out; both scenes below would tell a test on the bound alone from the exact one.
 * And what a rebuild keeps: the history of a pair apart is released at the next step. */
#include "testutil.h"

#include "core/scene.h"

Suite *lists_suite(void);

static adem_world *lists_world(double skin)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int d = 0; d < 3; ++d) wd.lo[d] = 0.0, wd.hi[d] = 1.0, wd.gravity[d] = 0.0;
    wd.skin = skin;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    return w;
}

/* A ball in free flight at 0.9 m/s, dt 1e-5 s, skin 1 mm: 9e-6 m a step, so the displacement
 * first exceeds skin / 2 = 5e-4 m at the 56th step after a build (55.6 steps): the lists are
 * rebuilt every 56 steps, 10 times in 560 steps. */
START_TEST(test_rebuilt_after_half_the_skin)
{
    adem_world *w = lists_world(1e-3);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.1));
    const double p0[3] = {0.2, 0.5, 0.5}, p1[3] = {0.8, 0.5, 0.5}, v0[3] = {0.9, 0.0, 0.0};
    int64_t a;
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p0, 0.01, &a));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p1, 0.01, NULL));
    sc_set3(w, ADEM_STATE_VELOCITY, a, v0);
    adem_integrator *it = sc_integrator(w, 1e-5, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL)); /* builds the lists */
    int64_t r0 = sc_stats(w).rebuilds, steps0 = sc_stats(w).steps;
    int64_t at[12], n = 0, last = r0;
    for (int k = 0; k < 560; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
        adem_world_stats st = sc_stats(w);
        if (st.rebuilds != last) {
            ck_assert_msg(n < 12, "too many rebuilds");
            at[n++] = st.steps - steps0, last = st.rebuilds;
        }
    }
    ck_assert_msg(n == 10, "%lld rebuilds in 560 steps of 9e-6 m, want 10", (long long)n);
    /* the first build was at step 1 (steps0): the next after 56 steps of drift, and so on */
    for (int64_t q = 0; q < n; ++q)
        ck_assert_msg(at[q] == 56 * (q + 1) - 1, "rebuild %lld at step %lld after the first, "
                      "want %lld", (long long)q, (long long)at[q], (long long)(56 * (q + 1) - 1));
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* A ball bouncing between two walls 0.3 mm apart (plus its diameter) at 0.1 m/s: its path
 * grows by 1e-6 m a step without bound, 40 times half the skin over 20000 steps, while it
 * never gets further than 0.19 mm from where the lists were built: no rebuild. */
START_TEST(test_not_rebuilt_for_a_path_that_stays_near)
{
    const double skin = 1e-3, r = 0.01, gap = 1.5e-4;
    adem_world *w = lists_world(skin);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.0, 0.0));
    const double p0[3] = {0.5, 0.5, 0.5}, v0[3] = {0.1, 0.0, 0.0};
    int64_t a;
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p0, r, &a));
    sc_set3(w, ADEM_STATE_VELOCITY, a, v0);
    for (int side = -1; side <= 1; side += 2) {
        adem_plane_def pd;
        adem_plane_def_init(&pd);
        pd.point[0] = 0.5 + side * (r + gap), pd.point[1] = pd.point[2] = 0.5;
        pd.normal[0] = -side, pd.normal[1] = pd.normal[2] = 0.0;
        pd.material = m;
        adem_fixture *f = NULL;
        ADEM_OK_OR_FAIL(adem_fixture_plane_create(&f, w, &pd));
    }
    adem_integrator *it = sc_integrator(w, 1e-5, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    int64_t r0 = sc_stats(w).rebuilds;
    int turns = 0;
    double vprev = v0[0], xmax = 0.0;
    for (int k = 0; k < 200; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 100, NULL, NULL));
        double x[3], v[3];
        sc_get3(w, ADEM_STATE_POSITION, a, x), sc_get3(w, ADEM_STATE_VELOCITY, a, v);
        turns += (v[0] > 0) != (vprev > 0);
        vprev = v[0];
        xmax = fmax(xmax, fabs(x[0] - p0[0]));
    }
    sc_note("bouncing ball: %d turns seen, furthest %.3g m, %lld rebuilds\n", turns, xmax,
            (long long)(sc_stats(w).rebuilds - r0));
    /* a bounce takes ~3.3 ms (150 steps each way, ~100 in contact): seen every few samples */
    ck_assert_msg(turns >= 20, "the ball turned %d times only", turns);
    ck_assert_msg(xmax < 0.5 * skin, "the ball got %g m away", xmax);
    ck_assert_msg(sc_stats(w).rebuilds == r0, "%lld rebuilds for a ball within %g m",
                  (long long)(sc_stats(w).rebuilds - r0), xmax);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* Tangential force of the only contact (its part normal to n). */
static double shear_of(const adem_world *w, size_t *count)
{
    adem_contact_info ci[2];
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, ci, 2, count));
    if (*count == 0) return 0.0;
    double fn = sc_dot(ci[0].force, ci[0].normal), t[3];
    for (int d = 0; d < 3; ++d) t[d] = ci[0].force[d] - fn * ci[0].normal[d];
    return sc_norm(t);
}

/* The history of a contact is carried across a rebuild; if the pair is apart at the first
 * step after it, its shear spring is released as at any other step (a rebuild marks such
 * pairs, so that the kernels, which skip the pairs apart that were apart before, clear it):
 * two balls slide, are set apart (a rebuild), step once, are set back into contact at rest:
 * no shear force is left. */
START_TEST(test_history_released_after_a_rebuild)
{
    adem_world *w = lists_world(1e-3);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.0));
    const double r = 0.01, pa[3] = {0.5, 0.5, 0.5}, pb[3] = {0.5 + 2 * r - 1e-4, 0.5, 0.5};
    int64_t a, b;
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, pa, r, &a));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, pb, r, &b));
    const double slide[3] = {0.0, 0.05, 0.0}, zero[3] = {0.0, 0.0, 0.0};
    sc_set3(w, ADEM_STATE_VELOCITY, b, slide);
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 20, NULL, NULL));
    size_t n = 0;
    double s0 = shear_of(w, &n);
    ck_assert_msg(n == 1 && s0 > 1e-3, "no shear built up: %zu contacts, %g N", n, s0);
    /* apart by a tenth of the skin (a position set: the lists are rebuilt, the pair stays) */
    double p[3];
    sc_get3(w, ADEM_STATE_POSITION, b, p);
    double q[3];
    sc_get3(w, ADEM_STATE_POSITION, a, q);
    double d[3] = {p[0] - q[0], p[1] - q[1], p[2] - q[2]}, dn = sc_norm(d);
    double apart[3], back[3];
    for (int k = 0; k < 3; ++k) {
        apart[k] = q[k] + d[k] / dn * (2 * r + 1e-4);
        back[k] = p[k];
    }
    sc_set3(w, ADEM_STATE_POSITION, b, apart);
    sc_set3(w, ADEM_STATE_VELOCITY, b, zero), sc_set3(w, ADEM_STATE_VELOCITY, a, zero);
    sc_set3(w, ADEM_STATE_ANGVEL, b, zero), sc_set3(w, ADEM_STATE_ANGVEL, a, zero);
    int64_t r0 = sc_stats(w).rebuilds;
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ck_assert_msg(sc_stats(w).rebuilds == r0 + 1, "the lists were not rebuilt");
    shear_of(w, &n);
    ck_assert_msg(n == 0, "%zu contacts while apart", n);
    sc_set3(w, ADEM_STATE_POSITION, b, back);
    sc_set3(w, ADEM_STATE_VELOCITY, b, zero), sc_set3(w, ADEM_STATE_VELOCITY, a, zero);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    double s1 = shear_of(w, &n);
    /* in contact again at rest: the shear spring starts from zero (rounding only) */
    ck_assert_msg(n == 1 && s1 < 1e-9 * s0, "shear %g N after the re-contact (was %g N)", s1,
                  s0);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

Suite *lists_suite(void)
{
    Suite *s = suite_create("lists");
    TCase *tc = tcase_create("rebuild_schedule");
    tcase_add_test(tc, test_rebuilt_after_half_the_skin);
    tcase_add_test(tc, test_not_rebuilt_for_a_path_that_stays_near);
    tcase_add_test(tc, test_history_released_after_a_rebuild);
    suite_add_tcase(s, tc);
    return s;
}
