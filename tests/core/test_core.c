/* lib/core: status codes and their messages, the per-thread last error, the version, and the
 * NULL conventions (_destroy(NULL) and _def_init(NULL) are no-ops). */
#include "testutil.h"

#include "core/omp.h"
#include "core/scene.h"
#include "core/spinbar.h"
#include "core/split.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

Suite *core_suite(void);

/* Every code of the X-macro list, with the name and message the list gives it. */
typedef struct code_rec {
    adem_status code;
    const char *name, *msg;
} code_rec;

static const code_rec CODES[] = {
#define X_REC(name, value, msg) {value, #name, msg},
    ADEM_STATUS_LIST(X_REC)
#undef X_REC
};
static const size_t NCODES = sizeof CODES / sizeof CODES[0];

START_TEST(test_status_name_and_str_for_every_code)
{
    for (size_t k = 0; k < NCODES; ++k) {
        /* exact string equality: both functions are generated from the same list */
        ck_assert_str_eq(adem_status_name(CODES[k].code), CODES[k].name);
        ck_assert_str_eq(adem_status_str(CODES[k].code), CODES[k].msg);
        ck_assert_msg(strlen(CODES[k].msg) > 0, "code %d has an empty message", CODES[k].code);
    }
    ck_assert_int_eq(ADEM_OK, 0);
}
END_TEST

START_TEST(test_status_values_contiguous_and_unique)
{
    /* values are 0, -1, -2, ... in list order, never renumbered; LAST_ is the next free */
    for (size_t k = 0; k < NCODES; ++k) ck_assert_int_eq(CODES[k].code, -(int)k);
    ck_assert_int_eq(ADEM_STATUS_LAST_, -(int)NCODES);
    for (size_t a = 0; a < NCODES; ++a)
        for (size_t b = a + 1; b < NCODES; ++b) {
            ck_assert_str_ne(CODES[a].name, CODES[b].name);
            ck_assert_str_ne(CODES[a].msg, CODES[b].msg);
        }
}
END_TEST

START_TEST(test_status_unknown_codes)
{
    const adem_status bad[] = {1, 42, ADEM_STATUS_LAST_, -1000, -2147483647};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; ++k) {
        ck_assert_str_eq(adem_status_name(bad[k]), "ADEM_UNKNOWN");
        ck_assert_str_eq(adem_status_str(bad[k]), "unknown status");
    }
}
END_TEST

START_TEST(test_last_error_set_and_cleared)
{
    adem_clear_error();
    ck_assert_str_eq(adem_last_error(), "");
    adem_world *w = (adem_world *)1; /* must be overwritten with NULL on failure */
    ck_assert_int_eq(adem_world_create(&w, NULL), ADEM_ERR_NULL);
    ck_assert_ptr_null(w);
    ck_assert_msg(adem_test_contains(adem_last_error(), "def"),
                  "message '%s' should name the NULL argument 'def'", adem_last_error());
    adem_clear_error();
    ck_assert_str_eq(adem_last_error(), "");
    /* a successful call does not clear it, a later failure replaces it */
    ck_assert_int_eq(adem_world_set_threads(NULL, 1), ADEM_ERR_NULL);
    ck_assert_msg(adem_test_contains(adem_last_error(), "world"), "'%s'", adem_last_error());
}
END_TEST

START_TEST(test_version)
{
    char want[64];
    snprintf(want, sizeof want, "%d.%d.%d", ADEM_VERSION_MAJOR, ADEM_VERSION_MINOR,
             ADEM_VERSION_PATCH);
    /* the run-time version is the one of these headers (same build) */
    ck_assert_str_eq(adem_version(), want);
    ck_assert_str_eq(adem_version(), ADEM_VERSION_STRING);
    ck_assert_int_eq(adem_version_number(), ADEM_VERSION_NUMBER);
    ck_assert_int_eq(ADEM_VERSION_NUMBER,
                     ADEM_VERSION_MAJOR * 10000 + ADEM_VERSION_MINOR * 100 + ADEM_VERSION_PATCH);
}
END_TEST

START_TEST(test_null_noops)
{
    /* each of these must return without touching memory; a crash fails the test */
    adem_world_destroy(NULL);
    adem_contact_model_destroy(NULL);
    adem_fixture_destroy(NULL);
    adem_integrator_destroy(NULL);
    adem_world_def_init(NULL);
    adem_material_def_init(NULL);
    adem_clump_def_init(NULL);
    adem_linear_def_init(NULL);
    adem_plane_def_init(NULL);
    adem_integrator_def_init(NULL);
    /* NULL handles of the plain getters give neutral values, not a crash */
    ck_assert_int_eq(adem_world_body_count(NULL), 0);
    ck_assert_int_eq(adem_world_sphere_count(NULL), 0);
    ck_assert_int_eq(adem_world_material_count(NULL), 0);
    ck_assert(adem_integrator_dt(NULL) == 0.0);
}
END_TEST

START_TEST(test_def_init_sets_version)
{
    adem_world_def wd;
    adem_material_def md;
    adem_clump_def cd;
    adem_linear_def ld;
    adem_plane_def pd;
    adem_integrator_def id;
    memset(&wd, 0xAB, sizeof wd), memset(&md, 0xAB, sizeof md), memset(&cd, 0xAB, sizeof cd);
    memset(&ld, 0xAB, sizeof ld), memset(&pd, 0xAB, sizeof pd), memset(&id, 0xAB, sizeof id);
    adem_world_def_init(&wd), adem_material_def_init(&md), adem_clump_def_init(&cd);
    adem_linear_def_init(&ld), adem_plane_def_init(&pd), adem_integrator_def_init(&id);
    ck_assert_uint_eq(wd.version, ADEM_DEF_VERSION);
    ck_assert_uint_eq(md.version, ADEM_DEF_VERSION);
    ck_assert_uint_eq(cd.version, ADEM_DEF_VERSION);
    ck_assert_uint_eq(ld.version, ADEM_DEF_VERSION);
    ck_assert_uint_eq(pd.version, ADEM_DEF_VERSION);
    ck_assert_uint_eq(id.version, ADEM_DEF_VERSION);
    /* the documented defaults (exact: they are constants in one place) */
    ck_assert(wd.gravity[0] == 0.0 && wd.gravity[1] == 0.0 && wd.gravity[2] == -9.81);
    ck_assert(wd.hi[0] == 1.0 && wd.lo[0] == 0.0 && wd.periodic[0] == 0 && wd.threads == 0);
    ck_assert(wd.skin == 0.0);
    ck_assert(md.density == 2650.0 && md.name == NULL);
    ck_assert(cd.resolution == 128 && cd.n_pebbles == 0 && cd.material == 0);
    ck_assert(ld.kn == 1e5 && ld.ks == 1e5 * 2.0 / 7.0 && ld.friction == 0.5);
    ck_assert(ld.emod == 55.5e9 && ld.kratio == 2.5 && ld.damping == 0.0);
    ck_assert(ld.stiffness_mode == ADEM_STIFFNESS_CONTACT);
    ck_assert(ld.damping_mode == ADEM_DAMPING_RATIO && ld.clip_attraction == 0);
    ck_assert(pd.normal[2] == 1.0 && pd.point[0] == 0.0 && pd.half_extent[0] == 0.0);
    ck_assert(pd.material == 0 && pd.velocity[2] == 0.0);
    ck_assert(id.dt == 0.0 && id.safety == 0.2 && id.local_damping == 0.0);
    ck_assert(id.density_scaling == 0 && id.max_speed == 1e3 && id.auto_dt_interval == 0);
}
END_TEST


/* Work shares between threads (core/split.h): ranges tile [0, n) in thread order, equal
 * before any timing, and move toward the measured speeds (a thread twice as fast ends with
 * twice the share: 2/3, to 1e-3 after 400 updates of smoothing 0.05); a share never drops
 * below a quarter of an equal one; a cut is rewritten only where the range it gives changes
 * (the other threads keep its cache line). */
START_TEST(test_split_shares)
{
    adem_split s = {0};
    ADEM_OK_OR_FAIL(adem_split_reset(&s, 3));
    for (size_t n = 0; n < 50; n += 7) {
        size_t end = 0;
        for (int t = 0; t < 3; ++t) {
            size_t a, b;
            adem_split_range(&s, n, t, 3, &a, &b);
            ck_assert_uint_eq(a, end);
            ck_assert(b >= a);
            end = b;
        }
        ck_assert_uint_eq(end, n);
    }
    size_t a, b;
    adem_split_range(&s, 300, 1, 3, &a, &b);
    ck_assert(a == 100 && b == 200);
    /* a team of another size gets equal shares */
    adem_split_range(&s, 100, 1, 2, &a, &b);
    ck_assert(a == 50 && b == 100);
    ADEM_OK_OR_FAIL(adem_split_reset(&s, 2));
    for (int k = 0; k < 400; ++k) {
        /* thread 0 does 1 item per microsecond, thread 1 two */
        s.work = 100000;
        double n0 = s.cut[1] * s.work, n1 = (1.0 - s.cut[1]) * s.work;
        adem_split_add(&s, 0, 2, n0 * 1e-6), adem_split_add(&s, 1, 2, n1 * 0.5e-6);
        adem_split_update(&s);
    }
    ck_assert_msg(fabs(s.cut[1] - 1.0 / 3.0) < 1e-3, "share of the slow thread %.6f", s.cut[1]);
    /* a thread that seems (nearly) stopped keeps a quarter of an equal share */
    for (int k = 0; k < 400; ++k) {
        s.work = 100000;
        adem_split_add(&s, 0, 2, s.cut[1] * s.work * 1e-3);
        adem_split_add(&s, 1, 2, (1.0 - s.cut[1]) * s.work * 1e-6);
        adem_split_update(&s);
    }
    adem_split_range(&s, s.work, 0, 2, &a, &b);
    ck_assert_msg(a == 0 && b == 12500, "floor share %zu of %zu", b, s.work);
    /* a cut that would give the same range is not rewritten (the floor is 0.125: 12500) */
    s.cut[1] = 0.125 + 4e-6; /* 12500.4 */
    double c1 = s.cut[1];
    s.work = 100000;
    adem_split_add(&s, 0, 2, 12500 * 1e-3), adem_split_add(&s, 1, 2, 87500 * 1e-6);
    adem_split_update(&s);
    ck_assert(s.cut[1] == c1);
    /* too little work to time: no change */
    double c = s.cut[1];
    s.work = 10;
    adem_split_add(&s, 0, 2, 1.0), adem_split_add(&s, 1, 2, 1e-9);
    adem_split_update(&s);
    ck_assert(s.cut[1] == c);
    adem_split_free(&s);
}
END_TEST

/* The chained steps' barrier (core/spinbar.h): 3 threads, 20000 rounds; in each round every
 * thread writes its own value, and after the barrier every thread sees every value of that
 * round (a second barrier before the next writes). Without OpenMP the team is one thread. */
START_TEST(test_flagbar_rounds)
{
    enum { NT = 3, ROUNDS = 20000 };
    adem_flagbar_slot *slots = NULL;
    int nslots = 0;
    ck_assert_int_eq(adem_flagbar_reserve(&slots, &nslots, NT), 0);
    adem_flagbar b;
    long val[NT] = {0};
    int bad = 0, team = 1;
#pragma omp parallel num_threads(NT) reduction(| : bad)
    {
        const int me = adem_omp_thread(), n = adem_omp_nthreads();
#pragma omp single
        {
            adem_flagbar_init(&b, slots, n);
            team = n;
        }
        unsigned round = 0;
        for (long r = 1; r <= ROUNDS; ++r) {
            __atomic_store_n(&val[me], r, __ATOMIC_RELAXED);
            adem_flagbar_wait(&b, me, &round);
            for (int u = 0; u < n; ++u) bad |= __atomic_load_n(&val[u], __ATOMIC_RELAXED) != r;
            adem_flagbar_wait(&b, me, &round);
        }
    }
    sc_note("flag barrier: %d threads, %d rounds", team, ROUNDS);
    ck_assert_msg(!bad, "a thread saw another's value of an earlier round after the barrier");
    free(slots);
}
END_TEST

Suite *core_suite(void)
{
    Suite *s = suite_create("core");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"status_name_and_str", test_status_name_and_str_for_every_code},
        {"status_values", test_status_values_contiguous_and_unique},
        {"status_unknown", test_status_unknown_codes},
        {"last_error", test_last_error_set_and_cleared},
        {"version", test_version},
        {"null_noops", test_null_noops},
        {"def_init", test_def_init_sets_version},
        {"split_shares", test_split_shares},
        {"flagbar_rounds", test_flagbar_rounds},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
