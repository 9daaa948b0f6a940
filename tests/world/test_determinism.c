/* Results are bit-identical for any thread count (world.h, DESIGN.md section 4): a colliding
 * pack of ~2000 balls and a few clumps in a box, 1000 steps, hashed with 1 and 2 threads,
 * with the count changed from 1 to 3 and from 2 to 1 in the middle of a run (one thread sums
 * the pair forces another way than several), and with 2 threads whose work
 * shares are fixed far from equal (the shares follow measured thread speeds otherwise); and
 * the same with two materials and three contact models (three pair buckets), with and
 * without a user fixture (which makes the step run its forces and their completion apart). */
#include "testutil.h"

#include "core/scene.h"
#include "world/world_priv.h"

Suite *determinism_suite(void);

#define NX 16
#define NY 16
#define NZ 8

typedef struct scene_figures {
    uint64_t hash;
    int64_t contacts, wall_contacts, rebuilds; /* summed over the steps (rebuilds: total) */
} scene_figures;

/* Sums the contact counts of every step, to show that the scene collides. */
static int count_contacts(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    scene_figures *f = user;
    adem_world_stats st;
    if (adem_world_get_stats(w, &st)) return 1;
    f->contacts += st.contacts;
    f->wall_contacts += st.wall_contacts;
    return 0;
}

/* 1: two materials (alternate lattice sites) with three linear models, so that the pairs
 * run in three buckets, one after the other (aggregate-aggregate, aggregate-mastic and
 * mastic-mastic in a specimen) */
static int two_models;

/* 1: a user fixture that only counts its calls, so that the step runs its forces and their
 * completion apart (user fixtures run between them, outside any team of threads) */
static int with_user;

static int count_calls(adem_fixture *fx, adem_world *w, double time, double dt, void *user)
{
    (void)fx, (void)w, (void)time, (void)dt;
    ++*(int64_t *)user;
    return 0;
}

/* 1: periodic on every axis, no box: pairs across the periodic boundaries join the first
 * spheres of the cell order to the last ones */
static int periodic;

static adem_world *build(int threads)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    const double L = 0.0082; /* lattice spacing; radii <= 0.0040 m leave a gap */
    for (int d = 0; d < 3; ++d) wd.lo[d] = 0.0, wd.periodic[d] = periodic;
    wd.hi[0] = NX * L, wd.hi[1] = NY * L, wd.hi[2] = (periodic ? 1 : 2) * NZ * L;
    wd.threads = threads;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    w->rebuild_min = 0; /* the rebuilds' shared parts run on the threads too (2048 spheres) */
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(2e4, 8e3, 0.5, 0.1));
    int32_t m2 = m;
    if (two_models) {
        m2 = sc_material(w, 2300.0);
        sc_assign(w, m, m2, sc_linear(1.5e4, 5e3, 0.4, 0.15));
        sc_assign(w, m2, m2, sc_linear(1e4, 4e3, 0.3, 0.2));
    }
    adem_fixture *box = NULL;
    if (!periodic) ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, wd.lo, wd.hi, m));
    uint64_t seed = 12345;
    for (int iz = 0; iz < NZ; ++iz)
        for (int iy = 0; iy < NY; ++iy)
            for (int ix = 0; ix < NX; ++ix) {
                double c[3] = {(ix + 0.5) * L, (iy + 0.5) * L, (iz + 0.5) * L};
                if ((ix * 7 + iy * 3 + iz * 5) % 97 == 0) {
                    /* a 3-pebble clump in the cell: pebbles 0.0025 m, spread 0.0015 m */
                    double pp[9], pr[3] = {0.0025, 0.0022, 0.002};
                    const double off[9] = {-0.0015, 0, 0, 0.0015, 0.0005, 0, 0, -0.001, 0.0015};
                    for (int k = 0; k < 9; ++k) pp[k] = c[k % 3] + off[k];
                    adem_clump_def cd;
                    adem_clump_def_init(&cd);
                    cd.material = m, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
                    cd.resolution = 32;
                    int64_t id;
                    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, &id));
                    const double wv[3] = {30.0, -20.0, 10.0};
                    sc_set3(w, ADEM_STATE_ANGVEL, id, wv);
                    continue;
                }
                double r = 0.0034 + 0.0006 * sc_rand(&seed);
                int64_t id;
                ADEM_OK_OR_FAIL(adem_world_add_ball(w, (ix + iy + iz) % 2 ? m2 : m, c, r, &id));
                double v[3];
                for (int k = 0; k < 3; ++k) v[k] = 2.0 * (sc_rand(&seed) - 0.5);
                sc_set3(w, ADEM_STATE_VELOCITY, id, v);
            }
    return w;
}

/* skew > 0: 2 threads with fixed shares, thread 0 taking the fraction `skew` of every
 * sphere pass and of the pair chunks (the shares otherwise follow measured speeds) */
static scene_figures run_scene(int threads, int switch_to, double skew)
{
    adem_world *w = build(threads);
    if (skew > 0.0) {
        ck_assert_int_eq(threads, 2);
        ADEM_OK_OR_FAIL(adem_split_reset(&w->split, 2));
        w->split.cut[1] = skew;
        w->split.frozen = 1;
    }
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-5;
    id.local_damping = 0.1; /* exercises the damping branch as well */
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    scene_figures f = {0, 0, 0, 0};
    int64_t calls = 0;
    if (with_user) {
        adem_fixture *fx = NULL;
        ADEM_OK_OR_FAIL(adem_fixture_user_create(&fx, w, count_calls, &calls));
    }
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 500, count_contacts, &f));
    if (switch_to >= 0) ADEM_OK_OR_FAIL(adem_world_set_threads(w, switch_to));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 500, count_contacts, &f));
    f.hash = adem_world_state_hash(w);
    f.rebuilds = sc_stats(w).rebuilds;
    if (with_user) ck_assert_msg(calls >= 1000, "the user fixture ran %lld times", (long long)calls);
    /* the threads' busy times are parts of the steps, with fixed shares too (each step's
     * times are used once; frozen shares once let them pile up) */
    adem_world_timings tm;
    ADEM_OK_OR_FAIL(adem_world_get_timings(w, &tm));
    ck_assert_msg(tm.busy > 0.0 && tm.busy <= tm.busy_max && tm.busy_max <= tm.total,
                  "busy %g, busiest %g, total %g s", tm.busy, tm.busy_max, tm.total);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return f;
}

/* The run's state hash equals the one-thread run's: exact equality is the requirement. */
static void same_hash(const scene_figures *one, const scene_figures *f, const char *what)
{
    ck_assert_msg(one->hash == f->hash, "1 thread %016llx != %s %016llx",
                  (unsigned long long)one->hash, what, (unsigned long long)f->hash);
}

/* The one-thread run collided and rebuilt its lists (or equal hashes would prove little). */
static void exercised(const scene_figures *f1, const char *what)
{
    sc_note("determinism, %s: %lld contact-steps, %lld rebuilds; hash %016llx", what,
            (long long)f1->contacts, (long long)f1->rebuilds, (unsigned long long)f1->hash);
    ck_assert_msg(f1->contacts > 100000, "%s: only %lld contact-steps", what,
                  (long long)f1->contacts);
    ck_assert_msg(f1->rebuilds > 3, "%s: only %lld neighbour-list rebuilds", what,
                  (long long)f1->rebuilds);
}

START_TEST(test_hash_identical_for_thread_counts)
{
    scene_figures f1 = run_scene(1, -1, 0.0);
    scene_figures f2 = run_scene(2, -1, 0.0);
    scene_figures fm = run_scene(1, 3, 0.0);
    scene_figures fs = run_scene(2, -1, 0.85);
    scene_figures fd = run_scene(2, 1, 0.0);
    sc_note("determinism: %lld contact-steps, %lld wall contact-steps, %lld rebuilds; hash "
            "%016llx",
            (long long)f1.contacts, (long long)f1.wall_contacts, (long long)f1.rebuilds,
            (unsigned long long)f1.hash);
    /* the scene must actually exercise contacts, walls and list rebuilds (with reordering),
     * or equal hashes would prove nothing */
    ck_assert_msg(f1.contacts > 100000, "only %lld contact-steps", (long long)f1.contacts);
    ck_assert_msg(f1.wall_contacts > 10000, "only %lld wall contact-steps",
                  (long long)f1.wall_contacts);
    ck_assert_msg(f1.rebuilds > 3, "only %lld neighbour-list rebuilds", (long long)f1.rebuilds);
    /* bit-identical states: exact hash equality is the requirement, no tolerance */
    same_hash(&f1, &f2, "2 threads");
    same_hash(&f1, &fm, "1 then 3 threads");
    same_hash(&f1, &fs, "2 threads split 85/15");
    same_hash(&f1, &fd, "2 then 1 thread");
    ck_assert_int_eq(f1.contacts, f2.contacts);
    ck_assert_int_eq(f1.contacts, fm.contacts);
    ck_assert_int_eq(f1.rebuilds, f2.rebuilds);
}
END_TEST

/* Runs the scene on 1, 2 (also with fixed shares, thread 0 taking `skew`) and 3 threads:
 * the same state each time. Returns the one-thread run's figures. */
static scene_figures same_on_1_2_3(double skew, const char *what)
{
    scene_figures f1 = run_scene(1, -1, 0.0), f2 = run_scene(2, -1, 0.0);
    scene_figures fs = run_scene(2, -1, skew), f3 = run_scene(3, -1, 0.0);
    exercised(&f1, what);
    char split[64];
    snprintf(split, sizeof split, "2 threads split %.0f/%.0f", 100 * skew, 100 - 100 * skew);
    same_hash(&f1, &f2, "2 threads");
    same_hash(&f1, &fs, split);
    same_hash(&f1, &f3, "3 threads");
    ck_assert_int_eq(f1.contacts, f3.contacts);
    return f1;
}

/* Three buckets: each thread runs its owners' pairs in every bucket without a barrier
 * between buckets; the sums must still come out in bucket order. */
START_TEST(test_hash_identical_three_models)
{
    two_models = 1;
    scene_figures f1 = same_on_1_2_3(0.3, "three models");
    with_user = 1; /* forces and completion apart: the same results */
    scene_figures u1 = run_scene(1, -1, 0.0);
    scene_figures u2 = run_scene(2, -1, 0.0);
    with_user = 0;
    two_models = 0;
    same_hash(&f1, &u1, "1 thread with a user fixture");
    same_hash(&f1, &u2, "2 threads with a user fixture");
}
END_TEST

/* Periodic on every axis: pairs across the periodic boundaries join spheres at both ends of
 * the cell order, so every thread has spheres that gather. */
START_TEST(test_hash_identical_periodic)
{
    periodic = 1;
    same_on_1_2_3(0.7, "periodic");
    periodic = 0;
}
END_TEST

/* A hash of every body's force and torque as the API reads them and of the listed contacts'
 * forces; *nonzero gets how many bodies have a nonzero force (the comparison proves nothing
 * if all are zero). */
static uint64_t force_hash(const adem_world *w, int64_t *nonzero)
{
    int64_t nb = sc_stats(w).bodies;
    double *buf = malloc((size_t)nb * 3 * sizeof *buf);
    ck_assert_ptr_nonnull(buf);
    uint64_t h = 0xCBF29CE484222325ull;
    *nonzero = 0;
    const adem_state_field fields[2] = {ADEM_STATE_FORCE, ADEM_STATE_TORQUE};
    for (int f = 0; f < 2; ++f) {
        ADEM_OK_OR_FAIL(adem_world_get_state(w, fields[f], 0, nb, buf, 3 * nb));
        const unsigned char *b = (const unsigned char *)buf;
        for (size_t k = 0; k < (size_t)nb * 3 * sizeof *buf; ++k)
            h = (h ^ b[k]) * 0x100000001B3ull;
        if (f == 0)
            for (int64_t q = 0; q < nb; ++q)
                *nonzero += buf[3 * q] != 0.0 || buf[3 * q + 1] != 0.0 || buf[3 * q + 2] != 0.0;
    }
    free(buf);
    /* and the contacts as adem_world_get_contacts lists them (their forces come from the
     * pairs' outputs) */
    size_t nc = 0;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &nc));
    adem_contact_info *ci = malloc((nc > 0 ? nc : 1) * sizeof *ci);
    ck_assert_ptr_nonnull(ci);
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, ci, nc, &nc));
    for (size_t q = 0; q < nc; ++q) {
        const unsigned char *b = (const unsigned char *)ci[q].force;
        for (size_t k = 0; k < sizeof ci[q].force; ++k) h = (h ^ b[k]) * 0x100000001B3ull;
    }
    ck_assert_msg(nc > 100, "only %zu contacts listed", nc);
    free(ci);
    return h;
}

static int noop_step(adem_world *w, int64_t step, double time, void *user)
{
    (void)w, (void)step, (void)time, (void)user;
    return 0;
}

/* Without a step callback (or user fixture) a step runs the next one's first half kick and
 * drift with its own completion (and leaves the forces zero for the next evaluation instead
 * of writing their totals); with one, the two halves run apart, and between them the
 * callback sees the state at the step's end. The same states either way, for 1 and 2 threads,
 * by steps and up to a time (in whole steps, the last at or below it), and the same
 * forces and torques read after the run. */
START_TEST(test_chained_steps_identical)
{
    uint64_t h[2][2], hf[2][2];
    int64_t nonzero = 0;
    double t_end = 0.0;
    for (int threads = 1; threads <= 2; ++threads)
        for (int cb = 0; cb <= 1; ++cb) {
            adem_world *w = build(threads);
            adem_integrator_def id;
            adem_integrator_def_init(&id);
            id.dt = 1e-5;
            id.local_damping = 0.1;
            adem_integrator *it = NULL;
            ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
            ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 600, cb ? noop_step : NULL, NULL));
            t_end = 600e-5 + 333.5e-5; /* 333 steps and a half step: 333 whole steps */
            ADEM_OK_OR_FAIL(adem_integrator_run_until(it, t_end, cb ? noop_step : NULL, NULL));
            adem_world_stats st = sc_stats(w);
            ck_assert_int_eq(st.steps, 933);
            ck_assert_msg(st.time <= t_end && st.time > t_end - 1e-5,
                          "time %.17g, want within one step below %.17g", st.time, t_end);
            h[threads - 1][cb] = adem_world_state_hash(w);
            hf[threads - 1][cb] = force_hash(w, &nonzero);
            ck_assert_msg(nonzero > 1000, "only %lld bodies with a force", (long long)nonzero);
            adem_integrator_destroy(it);
            adem_world_destroy(w);
        }
    for (int t = 0; t < 2; ++t) {
        ck_assert_msg(h[t][0] == h[t][1], "%d thread(s): chained %016llx, apart %016llx", t + 1,
                      (unsigned long long)h[t][0], (unsigned long long)h[t][1]);
        ck_assert_msg(hf[t][0] == hf[t][1], "%d thread(s): forces chained %016llx, apart %016llx",
                      t + 1, (unsigned long long)hf[t][0], (unsigned long long)hf[t][1]);
    }
    ck_assert_msg(hf[0][0] == hf[1][0], "forces: 1 thread %016llx, 2 threads %016llx",
                  (unsigned long long)hf[0][0], (unsigned long long)hf[1][0]);
    ck_assert_msg(h[0][0] == h[1][0], "chained: 1 thread %016llx, 2 threads %016llx",
                  (unsigned long long)h[0][0], (unsigned long long)h[1][0]);
}
END_TEST

START_TEST(test_hash_sensitive)
{
    /* the hash sees a one-ulp change of one velocity (else the test above proves nothing) */
    adem_world *w = build(1);
    uint64_t h0 = adem_world_state_hash(w);
    double v[3];
    sc_get3(w, ADEM_STATE_VELOCITY, 1000, v);
    v[1] = nextafter(v[1], INFINITY);
    sc_set3(w, ADEM_STATE_VELOCITY, 1000, v);
    ck_assert(adem_world_state_hash(w) != h0);
    adem_world_destroy(w);
}
END_TEST

Suite *determinism_suite(void)
{
    Suite *s = suite_create("determinism");
    TCase *tc = tcase_create("thread_counts");
    tcase_set_timeout(tc, 300); /* 3 runs of 2e6 ball-steps; ~30 s under ASan on 2 cores */
    tcase_add_test(tc, test_hash_identical_for_thread_counts);
    tcase_add_test(tc, test_hash_identical_three_models);
    tcase_add_test(tc, test_hash_identical_periodic);
    tcase_add_test(tc, test_chained_steps_identical);
    suite_add_tcase(s, tc);
    tc = tcase_create("hash_sensitive");
    tcase_add_test(tc, test_hash_sensitive);
    suite_add_tcase(s, tc);
    return s;
}
