/* integrator.h: bad input, run_until making whole steps up to t_end, step callbacks, the critical and the
 * automatic time step, and instability (a clear status and a state without NaN). */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"

Suite *integrate_suite(void);

static const double G[3] = {0, 0, -9.81};
static const double LO[3] = {0, 0, 0}, HI[3] = {1, 1, 1};

/* One ball of radius 0.01 m at (0.5, 0.5, 0.5), no contact model. */
static adem_world *one_ball(const double g[3])
{
    adem_world *w = sc_world(g, LO, HI);
    int32_t m = sc_material(w, 2650.0);
    const double p[3] = {0.5, 0.5, 0.5};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p, 0.01, NULL));
    return w;
}

START_TEST(test_create_bad)
{
    adem_world *w = one_ball(G);
    adem_integrator_def id;
    adem_integrator *it = (adem_integrator *)&id;
    adem_integrator_def_init(&id);
    ADEM_ASSERT_FAILS(adem_integrator_create(NULL, w, &id), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_integrator_create(&it, NULL, &id), ADEM_ERR_NULL, "world");
    ck_assert_ptr_null(it);
    ADEM_ASSERT_FAILS(adem_integrator_create(&it, w, NULL), ADEM_ERR_NULL, "def");
    memset(&id, 0xC3, sizeof id);
    it = (adem_integrator *)&id;
    ADEM_ASSERT_FAILS(adem_integrator_create(&it, w, &id), ADEM_ERR_UNINIT, "0xc3c3c3c3");
    ck_assert_ptr_null(it);
#define BAD(field, value, needle)                                                      \
    do {                                                                               \
        adem_integrator_def_init(&id);                                                 \
        id.field = value;                                                              \
        ADEM_ASSERT_FAILS(adem_integrator_create(&it, w, &id), ADEM_ERR_INVALID, needle); \
        ck_assert_ptr_null(it);                                                        \
    } while (0)
    BAD(dt, -1e-6, "dt = -1e-06");
    BAD(dt, NAN, "dt = nan");
    BAD(dt, INFINITY, "dt = inf");
    BAD(safety, 0.0, "safety = 0");
    BAD(safety, 1.5, "safety = 1.5");
    BAD(safety, NAN, "safety = nan");
    BAD(local_damping, -0.1, "local_damping = -0.1");
    BAD(local_damping, 1.0, "local_damping = 1");
    BAD(local_damping, NAN, "local_damping = nan");
    BAD(density_scaling, 3, "density_scaling = 3");
    BAD(density_scaling, -1, "density_scaling = -1");
    BAD(density_scaling, 1, "density scaling needs a given time step"); /* dt = 0 */
    BAD(density_scaling, ADEM_DENSITY_SCALING_RAISE, "density scaling needs a given time step");
    BAD(min_body_mass, -1.0, "min_body_mass = -1");
    BAD(min_body_mass, NAN, "min_body_mass = nan");
    BAD(plane_axis, 3, "plane_axis = 3");
    BAD(auto_dt_interval, -1, "auto_dt_interval = -1");
    BAD(max_speed, 0.0, "max_speed = 0");
    BAD(max_speed, NAN, "max_speed = nan");
#undef BAD
    adem_integrator_def_init(&id);
    id.dt = 1e-6, id.density_scaling = 1, id.min_body_mass = 1e-3; /* one or the other */
    ADEM_ASSERT_FAILS(adem_integrator_create(&it, w, &id), ADEM_ERR_INVALID,
                      "min_body_mass = 0.001 kg needs density scaling off");
    adem_integrator_def_init(&id);
    id.safety = 1.0, id.local_damping = 0.0; /* the edges of the ranges are accepted */
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_calls_bad)
{
    adem_world *w = one_ball(G);
    adem_integrator *it = sc_integrator(w, 1e-4, 0.0);
    double dc = 0.0;
    ADEM_ASSERT_FAILS(adem_integrator_run_steps(NULL, 1, NULL, NULL), ADEM_ERR_NULL, "it");
    ADEM_ASSERT_FAILS(adem_integrator_run_steps(it, -3, NULL, NULL), ADEM_ERR_INVALID,
                      "nsteps = -3");
    ADEM_ASSERT_FAILS(adem_integrator_run_until(NULL, 1.0, NULL, NULL), ADEM_ERR_NULL, "it");
    ADEM_ASSERT_FAILS(adem_integrator_run_until(it, NAN, NULL, NULL), ADEM_ERR_INVALID,
                      "t_end = nan");
    ADEM_ASSERT_FAILS(adem_integrator_run_until(it, INFINITY, NULL, NULL), ADEM_ERR_INVALID,
                      "t_end = inf");
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10, NULL, NULL));
    ADEM_ASSERT_FAILS(adem_integrator_run_until(it, 1e-4, NULL, NULL), ADEM_ERR_INVALID,
                      "before the world's time");
    ADEM_ASSERT_FAILS(adem_integrator_set_dt(NULL, 1e-5), ADEM_ERR_NULL, "it");
    ADEM_ASSERT_FAILS(adem_integrator_set_dt(it, -1e-5), ADEM_ERR_INVALID, "dt = -1e-05");
    ADEM_ASSERT_FAILS(adem_integrator_set_dt(it, NAN), ADEM_ERR_INVALID, "dt = nan");
    ADEM_ASSERT_FAILS(adem_integrator_critical_dt(NULL, &dc), ADEM_ERR_NULL, "it");
    ADEM_ASSERT_FAILS(adem_integrator_critical_dt(it, NULL), ADEM_ERR_NULL, "out");
    ck_assert(adem_integrator_dt(NULL) == 0.0);
    ck_assert(adem_integrator_dt(it) == 1e-4);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 0, NULL, NULL)); /* zero steps: a no-op */
    ck_assert_int_eq(sc_stats(w).steps, 10);
    adem_integrator_destroy(it);
    /* density scaling: set_dt(0) would make the step automatic, which it cannot be */
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-4, id.density_scaling = 1;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_ASSERT_FAILS(adem_integrator_set_dt(it, 0.0), ADEM_ERR_INVALID, "density scaling");
    adem_integrator_destroy(it);
    /* automatic dt with nothing to meet: a status, not an infinite step */
    it = sc_integrator(w, 0.0, 0.0);
    ADEM_ASSERT_FAILS(adem_integrator_run_steps(it, 1, NULL, NULL), ADEM_ERR_STATE,
                      "give dt explicitly");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_run_until_lands_on_t_end)
{
    adem_world *w = one_ball(G);
    adem_integrator *it = sc_integrator(w, 1e-3, 0.0);
    /* whole steps only (integrator.h): t_end not a multiple of dt stops at the last step
     * below it; 0.1 = 100 dt, where the sum of 100 steps of 1e-3 does not hit 0.1 in binary
     * (it ends 1 ulp above: within 1e-9 dt past t_end, so that step counts); and a second
     * run_until from there */
    const double ends[3] = {0.01234, 0.1, 0.25};
    const int64_t want[3] = {12, 100, 250};
    for (int k = 0; k < 3; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_until(it, ends[k], NULL, NULL));
        adem_world_stats st = sc_stats(w);
        /* within one step below t_end (or 1e-9 dt past it, the rounding allowance) */
        ck_assert_msg(st.time <= ends[k] + 1e-9 * 1e-3 && st.time > ends[k] - 1e-3,
                      "run_until(%.17g) ended at t = %.17g (off by %.3g s)", ends[k], st.time,
                      st.time - ends[k]);
        ck_assert_msg(st.steps == want[k], "run_until(%g): %lld steps, want %lld", ends[k],
                      (long long)st.steps, (long long)want[k]);
    }
    ck_assert(adem_integrator_dt(it) == 1e-3);
    /* t_end at the current time (or less than a step ahead): nothing to do */
    ADEM_OK_OR_FAIL(adem_integrator_run_until(it, 0.25, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_until(it, 0.2505, NULL, NULL));
    ck_assert_int_eq(sc_stats(w).steps, 250);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_run_until_lands_when_steps_accumulate_below)
{
    /* dt = 0.1 s: seven steps sum to 0.7 exactly, eight to 0.7999999999999999 and ten to
     * 0.9999999999999999, just short of t_end by one ulp: those steps end before t_end and
     * are made (8 and 10 steps), the next would end far past it. Run in pieces (0.35, then
     * t_end), the state is bit-identical to one call (no shortened step in between). */
    const double ends[2] = {0.8, 1.0};
    for (int k = 0; k < 2; ++k) {
        adem_world *w = one_ball(G), *w2 = one_ball(G);
        adem_integrator *it = sc_integrator(w, 0.1, 0.0), *it2 = sc_integrator(w2, 0.1, 0.0);
        ADEM_OK_OR_FAIL(adem_integrator_run_until(it, ends[k], NULL, NULL));
        ADEM_OK_OR_FAIL(adem_integrator_run_until(it2, 0.35, NULL, NULL));
        ADEM_OK_OR_FAIL(adem_integrator_run_until(it2, ends[k], NULL, NULL));
        adem_world_stats st = sc_stats(w);
        ck_assert_msg(st.time <= ends[k] && st.time > ends[k] - 0.1,
                      "run_until(%.17g) with dt = 0.1 ended at t = %.17g", ends[k], st.time);
        ck_assert_msg(st.steps == 8 + 2 * k, "run_until(%g): %lld steps", ends[k],
                      (long long)st.steps);
        ck_assert_msg(adem_world_state_hash(w) == adem_world_state_hash(w2),
                      "run_until(%g) in two pieces differs from one call", ends[k]);
        adem_integrator_destroy(it), adem_integrator_destroy(it2);
        adem_world_destroy(w), adem_world_destroy(w2);
    }
}
END_TEST

typedef struct cb_log {
    int64_t calls, last_step, stop_at, bad_order;
    double last_time;
    const adem_world *world;
} cb_log;

static int log_step(adem_world *w, int64_t step, double time, void *user)
{
    cb_log *l = user;
    adem_world_stats st;
    if (adem_world_get_stats(w, &st)) return 1;
    /* the callback sees the completed step: its number and time are the world's */
    if (w != l->world || step != l->last_step + 1 || step != st.steps || time != st.time ||
        !(time > l->last_time))
        l->bad_order++;
    l->calls++;
    l->last_step = step;
    l->last_time = time;
    return l->stop_at > 0 && step == l->stop_at;
}

START_TEST(test_callbacks_once_per_step_and_stop)
{
    adem_world *w = one_ball(G);
    adem_integrator *it = sc_integrator(w, 1e-4, 0.0);
    cb_log l = {0, 0, 0, 0, -1.0, w};
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 37, log_step, &l));
    ck_assert_int_eq(l.calls, 37);
    ck_assert_int_eq(l.bad_order, 0);
    ADEM_OK_OR_FAIL(adem_integrator_run_until(it, 0.01, log_step, &l));
    ck_assert_int_eq(l.calls, 100); /* 63 more steps up to t = 100 dt */
    ck_assert_int_eq(l.bad_order, 0);
    /* returning nonzero stops the run after that step with ADEM_ERR_CALLBACK */
    l.stop_at = 105;
    ADEM_ASSERT_FAILS(adem_integrator_run_steps(it, 50, log_step, &l), ADEM_ERR_CALLBACK,
                      "step 105");
    ck_assert_int_eq(l.calls, 105);
    ck_assert_int_eq(sc_stats(w).steps, 105);
    l.stop_at = 110;
    ADEM_ASSERT_FAILS(adem_integrator_run_until(it, 1.0, log_step, &l), ADEM_ERR_CALLBACK,
                      "step 110");
    ck_assert_int_eq(sc_stats(w).steps, 110);
    /* the world can run on after a stop */
    l.stop_at = 0;
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 5, log_step, &l));
    ck_assert_int_eq(l.calls, 115);
    ck_assert_int_eq(l.bad_order, 0);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_critical_and_automatic_dt)
{
    /* a ball on a plane, CONTACT mode: the estimate of integrator.h is the minimum of
     * sqrt(m / K) and sqrt(I / (K r^2)) with K = k_n + k_s; for a solid sphere the rotational
     * one is smaller: sqrt(0.4 m / (k_n + k_s)) (exact up to rounding, 1e-12) */
    adem_world *w = sc_world(G, LO, HI);
    int32_t m = sc_material(w, 2650.0);
    const double kn = 1e5, ks = 4e4, r = 0.01;
    sc_assign(w, m, m, sc_linear(kn, ks, 0.5, 0.0));
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = m;
    adem_fixture *f = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&f, w, &pd));
    const double p[3] = {0.5, 0.5, r - 1e-6};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p, r, NULL));
    double mass = sc_mass(w, 0), want = sqrt(0.4 * mass / (kn + ks)), dc = 0.0;
    adem_integrator_def id;
    adem_integrator_def_init(&id); /* dt = 0: automatic, safety 0.2 */
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc));
    ADEM_ASSERT_REL(dc, want, 1e-12, "critical step sqrt(0.4 m / (k_n + k_s))");
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 3, NULL, NULL));
    ADEM_ASSERT_REL(adem_integrator_dt(it), 0.2 * want, 1e-12, "automatic dt = safety x dc");
    ADEM_ASSERT_REL(sc_stats(w).dt_last, 0.2 * want, 1e-12, "the step taken");
    /* a ball in free flight still gets the floor "one contact with the stiffest model its
     * material can meet": the same estimate */
    const double up[3] = {0.5, 0.5, 0.3};
    sc_set3(w, ADEM_STATE_POSITION, 0, up);
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc));
    ADEM_ASSERT_REL(dc, want, 1e-12, "floor of one contact");
    /* a fixed step replaces the automatic one; 0 returns to automatic */
    ADEM_OK_OR_FAIL(adem_integrator_set_dt(it, 1e-6));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ck_assert(sc_stats(w).dt_last == 1e-6);
    ADEM_OK_OR_FAIL(adem_integrator_set_dt(it, 0.0));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ADEM_ASSERT_REL(sc_stats(w).dt_last, 0.2 * want, 1e-12, "automatic again after set_dt(0)");
    /* a stiffer contact model is estimated again at the next step (auto_dt_interval = 0) */
    sc_assign(w, m, m, sc_linear(100.0 * kn, 100.0 * ks, 0.5, 0.0));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    ADEM_ASSERT_REL(sc_stats(w).dt_last, 0.02 * want, 1e-12, "re-estimated for the new model");
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc));
    ADEM_ASSERT_REL(dc, 0.1 * want, 1e-12, "critical step of the new model");
    /* the estimate follows the contacts that form in a run: the ball (no longer touching the
     * floor) falls into the pocket of three fixed balls and then has three contacts: the
     * estimate of the last step (its stiffness sums come every 64 steps) is sqrt(0.4 m / (3
     * (k_n + k_s))), not the one contact's floor it had in the air */
    const double s3 = 1.02 * 2.0 * r / sqrt(3.0), zp = 0.05; /* (the three apart) */
    const double pocket[9] = {0.5 + s3, 0.5, zp, 0.5 - 0.5 * s3, 0.5 + 0.5 * sqrt(3.0) * s3, zp,
                              0.5 - 0.5 * s3, 0.5 - 0.5 * sqrt(3.0) * s3, zp};
    const double rr[3] = {r, r, r};
    int64_t first = 0;
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 3, pocket, rr, &first));
    for (int k = 0; k < 3; ++k) ADEM_OK_OR_FAIL(adem_world_set_fixed(w, first + k, 1));
    const double above[3] = {0.5, 0.5, zp + 2.0 * r}, still[3] = {0, 0, 0};
    sc_set3(w, ADEM_STATE_POSITION, 0, above);
    sc_set3(w, ADEM_STATE_VELOCITY, 0, still);
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc));
    ADEM_ASSERT_REL(dc, 0.1 * want, 1e-12, "in the air: the floor of one contact");
    ADEM_OK_OR_FAIL(adem_integrator_set_dt(it, 1e-6));
    adem_integrator_def_init(&id);
    id.dt = 1e-6, id.local_damping = 0.7;
    adem_integrator *settle = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&settle, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(settle, 100000, NULL, NULL));
    ck_assert_int_eq(sc_stats(w).contacts, 3);
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(settle, &dc));
    ADEM_ASSERT_REL(dc, 0.1 * want / sqrt(3.0), 1e-12, "three contacts");
    adem_integrator_destroy(settle);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- instability ------------------------------------------------------------------------ */

typedef struct good_log {
    uint64_t hash;
    int64_t step;
} good_log;

static int remember(adem_world *w, int64_t step, double time, void *user)
{
    (void)time;
    good_log *g = user;
    g->hash = adem_world_state_hash(w);
    g->step = step;
    return 0;
}

/* 27 stiff balls squeezed on a periodic lattice (each overlaps its six neighbours by 2 % of
 * the radius, so nothing can fly apart), with small random velocities; the integrator runs
 * at `factor` x the critical step. */
#define NPACK 27
static adem_world *stiff_pack(double *dc_out, adem_integrator **it_out, double factor)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    const double r = 0.01, a = 0.0196;
    for (int d = 0; d < 3; ++d) wd.hi[d] = 3 * a, wd.periodic[d] = 1, wd.gravity[d] = 0.0;
    wd.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e7, 4e6, 0.5, 0.0));
    double p[3 * NPACK], rr[NPACK], v[3 * NPACK];
    uint64_t seed = 7;
    for (int k = 0; k < NPACK; ++k) {
        p[3 * k] = (k % 3 + 0.5) * a, p[3 * k + 1] = (k / 3 % 3 + 0.5) * a;
        p[3 * k + 2] = (k / 9 + 0.5) * a;
        rr[k] = r;
        for (int d = 0; d < 3; ++d) v[3 * k + d] = 1e-3 * (sc_rand(&seed) - 0.5);
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, NPACK, p, rr, NULL));
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, NPACK, v));
    adem_integrator *probe = sc_integrator(w, 1e-9, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(probe, dc_out));
    adem_integrator_destroy(probe);
    *it_out = sc_integrator(w, factor * *dc_out, 0.0);
    return w;
}

START_TEST(test_instability_status_and_state)
{
    double dc;
    adem_integrator *it;
    adem_world *w = stiff_pack(&dc, &it, 50.0);
    good_log g = {adem_world_state_hash(w), 0};
    adem_clear_error();
    adem_status st = adem_integrator_run_steps(it, 100000, remember, &g);
    ck_assert_msg(st == ADEM_ERR_UNSTABLE, "50x the critical step returned %s (%s)",
                  adem_status_name(st), adem_last_error());
    /* integrator.h: the message names the step and the body */
    const char *msg = adem_last_error();
    char want_step[32];
    snprintf(want_step, sizeof want_step, "step %lld", (long long)(g.step + 1));
    ck_assert_int_eq(sc_stats(w).steps, g.step + 1); /* the failed step is counted */
    ck_assert_msg(adem_test_contains(msg, want_step), "message '%s' does not name the failing "
                  "step (%s)", msg, want_step);
    ck_assert_msg(adem_test_contains(msg, "body"), "message '%s' does not name a body", msg);
    sc_note("instability: failed at step %lld: %s", (long long)(g.step + 1), msg);
    /* no NaN or infinity in the state that the caller can read */
    const adem_state_field fields[4] = {ADEM_STATE_POSITION, ADEM_STATE_VELOCITY,
                                        ADEM_STATE_ANGVEL, ADEM_STATE_FORCE};
    double buf[3 * NPACK];
    for (int f = 0; f < 4; ++f) {
        ADEM_OK_OR_FAIL(adem_world_get_state(w, fields[f], 0, NPACK, buf, 3 * NPACK));
        for (int k = 0; k < 3 * NPACK; ++k)
            ck_assert_msg(isfinite(buf[k]), "field %d [%d] = %g after the failed run", fields[f],
                          k, buf[k]);
    }
    adem_world_stats stats = sc_stats(w);
    ck_assert(isfinite(stats.ke_trans) && isfinite(stats.pe_elastic));
    /* further runs refuse until the state is set again, and do not touch the state */
    uint64_t h = adem_world_state_hash(w);
    ADEM_ASSERT_FAILS(adem_integrator_run_steps(it, 10, NULL, NULL), ADEM_ERR_STATE, "unstable");
    ADEM_ASSERT_FAILS(adem_integrator_run_until(it, 1.0, NULL, NULL), ADEM_ERR_STATE,
                      "set its state again");
    ck_assert(adem_world_state_hash(w) == h);
    /* setting the state (here: all at rest) and a sane step make it run again */
    double zero[3 * NPACK] = {0};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, NPACK, zero));
    ADEM_OK_OR_FAIL(adem_integrator_set_dt(it, 0.1 * dc));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 10, NULL, NULL));
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_instability_keeps_failed_step_state)
{
    /* integrator.h: "The world keeps the state of that step (the step counter includes it)
     * for inspection": one step after the last good one the callback saw, a different state,
     * finite (checked in instability_status_and_state) */
    double dc;
    adem_integrator *it;
    adem_world *w = stiff_pack(&dc, &it, 50.0);
    good_log g = {adem_world_state_hash(w), 0};
    ck_assert_int_eq(adem_integrator_run_steps(it, 100000, remember, &g), ADEM_ERR_UNSTABLE);
    ck_assert_int_eq(sc_stats(w).steps, g.step + 1);
    ck_assert_msg(adem_world_state_hash(w) != g.hash, "the state after ADEM_ERR_UNSTABLE is "
                  "the last good one, not that of the failed step %lld", (long long)g.step + 1);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_instability_detected_in_a_box)
{
    /* 64 balls at rest in a box under gravity (the fastest physical speed is that of a fall
     * of 0.1 m, 1.4 m/s), run at 10x the critical step without density scaling: the pack
     * explodes and throws the balls out through the walls at hundreds of m/s. DESIGN.md
     * section 5: "detection of instability (energy or velocity blow-up, NaN) that stops with a
     * clear status rather than writing garbage". The run must not return ADEM_OK. */
    const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {0.08, 0.08, 0.2};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.2));
    adem_fixture *box = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, lo, hi, m));
    double p[192], r[64];
    for (int k = 0; k < 64; ++k) {
        p[3 * k] = 0.01 + 0.02 * (k % 4), p[3 * k + 1] = 0.01 + 0.02 * (k / 4 % 4);
        p[3 * k + 2] = 0.01 + 0.021 * (k / 16);
        r[k] = 0.009;
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 64, p, r, NULL));
    adem_integrator *it = sc_integrator(w, 1e-9, 0.0);
    double dc;
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(it, &dc));
    ADEM_OK_OR_FAIL(adem_integrator_set_dt(it, 10.0 * dc));
    adem_status st = adem_integrator_run_steps(it, 4000, NULL, NULL);
    double vmax = 0.0, v[192];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_VELOCITY, 0, 64, v, 192));
    for (int k = 0; k < 64; ++k) vmax = fmax(vmax, sc_norm(v + 3 * k));
    sc_note("box at 10x the critical step: %s after %lld steps, fastest ball %.1f m/s",
            adem_status_name(st), (long long)sc_stats(w).steps, vmax);
    ck_assert_msg(st == ADEM_ERR_UNSTABLE, "10x the critical step returned %s with balls at "
                  "up to %.1f m/s (a pack at rest)", adem_status_name(st), vmax);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_stable_below_critical)
{
    /* the same scene at 0.2x the critical step (the default safety) runs 5000 steps, and
     * stays squeezed: the kinetic energy stays of the order of the initial one (1e3 x is
     * far below a blow-up, which multiplies it by orders of magnitude per step) */
    double dc;
    adem_integrator *it;
    adem_world *w = stiff_pack(&dc, &it, 0.2);
    double e0 = sc_energy(w);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 5000, NULL, NULL));
    ck_assert_msg(fabs(sc_energy(w) - e0) < 1e-3 * e0, "energy %g J drifted from %g J at 0.2 x "
                  "the critical step (1e-3: Verlet's bounded error)", sc_energy(w), e0);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- the dt sweep: instability is never silent -------------------------------------------- */

typedef struct sweep_log {
    double e0, emax;
} sweep_log;

static int sweep_energy(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    sweep_log *l = user;
    double e = sc_energy(w);
    if (!(e <= l->emax)) l->emax = e;
    return 0;
}

/* The prestressed periodic pack of 27 stiff balls (no damping, no gravity: its energy
 * ke + pe_elastic is conserved by a stable Verlet run, with a bounded oscillation) at 0.5, 0.9,
 * 1.5, 2 and 5 times the critical estimate: OK at 0.5 and 0.9 with the energy bounded; at every
 * factor either OK with the energy bounded (within 2x its start: a blow-up multiplies it by
 * orders of magnitude) or ADEM_ERR_UNSTABLE, whose message names dt and the estimate;
 * ADEM_ERR_UNSTABLE at 5x. */
START_TEST(test_dt_sweep)
{
    const double factor[5] = {0.5, 0.9, 1.5, 2.0, 5.0};
    for (int k = 0; k < 5; ++k) {
        double dc;
        adem_integrator *it;
        adem_world *w = stiff_pack(&dc, &it, factor[k]);
        sweep_log l = {sc_energy(w), sc_energy(w)};
        adem_clear_error();
        adem_status st = adem_integrator_run_steps(it, 20000, sweep_energy, &l);
        sc_note("dt sweep: %.1f x the critical step %.3g s: %s after %lld steps, energy max %.3g "
                "x its start%s%s", factor[k], dc, adem_status_name(st),
                (long long)sc_stats(w).steps, l.emax / l.e0, st ? ": " : "",
                st ? adem_last_error() : "");
        ck_assert_msg(st == ADEM_OK || st == ADEM_ERR_UNSTABLE, "%s", adem_status_name(st));
        if (st == ADEM_OK)
            ck_assert_msg(l.emax < 2.0 * l.e0, "%.1f x: OK with the energy at %.3g x its start",
                          factor[k], l.emax / l.e0);
        else
            ck_assert_msg(adem_test_contains(adem_last_error(), "dt") &&
                              adem_test_contains(adem_last_error(), "critical"),
                          "the message names dt and the critical estimate: '%s'",
                          adem_last_error());
        if (factor[k] < 1.0) ck_assert_int_eq(st, ADEM_OK);
        if (factor[k] >= 5.0) ck_assert_int_eq(st, ADEM_ERR_UNSTABLE);
        adem_integrator_destroy(it);
        adem_world_destroy(w);
    }
}
END_TEST

/* A body resting on a floor under gravity (linear contacts k, no damping), nudged by 1e-9 of
 * its overlap: a ball (one contact: its bounce mode has omega = sqrt(k / m)) and a clump of two
 * separate pebbles side by side (two contacts: omega = sqrt(2 k / M); its rocking mode is
 * slower). At dt = 1.99 / omega (stable, at the very limit of Verlet's 2 / omega) the run is OK
 * for 1e5 steps with the energy as it started (to 1e-9: the nudge's energy is ~1e-16 of it); at
 * dt = 2.05 / omega the mode grows by 1.4x a step and, unchecked, the body bounces off the floor
 * with ever more energy (a ball reached 300 m, 1.6e5 x its energy, with status OK): the run
 * returns ADEM_ERR_UNSTABLE (the force reversed and grew at 16 steps in a row) within 40
 * steps, long before it could reach max_speed or jump half its radius. */
START_TEST(test_unstable_bounce_detected)
{
    const double theta[2] = {1.99, 2.05}, kn = 1e5, r = 0.005, rho = 2650.0;
    for (int body = 0; body < 2; ++body)
        for (int k = 0; k < 2; ++k) {
            const double g[3] = {0, 0, -9.81}, lo[3] = {-0.1, -0.1, -0.1}, hi[3] = {0.1, 0.1, 0.1};
            adem_world *w = sc_world(g, lo, hi);
            int32_t m = sc_material(w, rho);
            sc_assign(w, m, m, sc_linear(kn, 4e4, 0.5, 0.0));
            adem_plane_def pd;
            adem_plane_def_init(&pd);
            pd.normal[2] = 1.0, pd.material = m;
            adem_fixture *floor;
            ADEM_OK_OR_FAIL(adem_fixture_plane_create(&floor, w, &pd));
            const double mb = rho * 4.0 / 3.0 * 3.14159265358979 * r * r * r;
            const double M = body ? 2.0 * mb : mb, K = body ? 2.0 * kn : kn;
            const double z = r - M * 9.81 / K * (1.0 + 1e-9);
            if (body == 0) {
                double x[3] = {0, 0, z};
                ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 1, x, &r, NULL));
            } else {
                double x[6] = {-1.5 * r, 0, z, 1.5 * r, 0, z}, rr[2] = {r, r};
                adem_clump_def cd;
                adem_clump_def_init(&cd);
                cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = x, cd.pebble_radius = rr;
                ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
            }
            adem_integrator *it = sc_integrator(w, theta[k] * sqrt(M / K), 0.0);
            /* (the floor contact's energy counts from the first step, which finds it) */
            ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
            sweep_log l = {sc_energy(w), sc_energy(w)};
            adem_clear_error();
            adem_status st = adem_integrator_run_steps(it, 100000, sweep_energy, &l);
            sc_note("%s on a floor at omega dt = %.2f: %s after %lld steps, energy %.3g x its "
                    "start%s%s",
                    body ? "clump" : "ball", theta[k], adem_status_name(st),
                    (long long)sc_stats(w).steps, l.emax / l.e0, st ? ": " : "",
                    st ? adem_last_error() : "");
            if (k == 0) {
                ck_assert_int_eq(st, ADEM_OK);
                ck_assert_msg(fabs(l.emax / l.e0 - 1.0) < 1e-9, "energy %.3g x", l.emax / l.e0);
            } else {
                ck_assert_msg(st == ADEM_ERR_UNSTABLE, "omega dt = 2.05: %s, energy %.3g x",
                              adem_status_name(st), l.emax / l.e0);
                ck_assert_msg(sc_stats(w).steps < 40, "detected at step %lld",
                              (long long)sc_stats(w).steps);
                ck_assert_msg(adem_test_contains(adem_last_error(), "reversed and grown") &&
                                  adem_test_contains(adem_last_error(), "body 0"),
                              "message '%s'", adem_last_error());
            }
            adem_integrator_destroy(it);
            adem_world_destroy(w);
        }
}
END_TEST

Suite *integrate_suite(void)
{
    Suite *s = suite_create("integrate");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"create_bad", test_create_bad},
        {"calls_bad", test_calls_bad},
        {"run_until_lands_on_t_end", test_run_until_lands_on_t_end},
        {"run_until_lands_below", test_run_until_lands_when_steps_accumulate_below},
        {"callbacks_once_per_step_and_stop", test_callbacks_once_per_step_and_stop},
        {"critical_and_automatic_dt", test_critical_and_automatic_dt},
        {"instability_status_and_state", test_instability_status_and_state},
        {"instability_keeps_failed_step_state", test_instability_keeps_failed_step_state},
        {"instability_detected_in_a_box", test_instability_detected_in_a_box},
        {"stable_below_critical", test_stable_below_critical},
        {"dt_sweep", test_dt_sweep},
        {"unstable_bounce_detected", test_unstable_bounce_detected},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_set_timeout(tc, 60);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
