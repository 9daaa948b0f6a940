/* The bad inputs of issue 15, each a call that crashed, hung or passed silently before and
 * now fails at once with a status and a message naming the public function, the argument and
 * the value; and the checked size product of lib/core that the fixes use. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/core.h"
#include "testutil.h"

static double wall(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The message starts with the public function's own name followed by ':' (not a longer name
 * such as the plural of it). */
static void assert_names(const char *fn)
{
    const char *m = adem_last_error();
    size_t n = strlen(fn);
    ck_assert_msg(strncmp(m, fn, n) == 0 && m[n] == ':', "message '%s' does not start with '%s:'",
                  m, fn);
}

/* ---------------------------------------------------------------- the size product */

START_TEST(test_size_mul)
{
    size_t out = 7;
    ck_assert_int_eq(adem_size_mul(&out, 3, 5, "f", "x"), ADEM_OK);
    ck_assert_uint_eq(out, 15);
    ck_assert_int_eq(adem_size_mul(&out, SIZE_MAX, 1, "f", "x"), ADEM_OK);
    ck_assert_uint_eq(out, SIZE_MAX);
    ck_assert_int_eq(adem_size_mul(&out, 0, SIZE_MAX, "f", "x"), ADEM_OK);
    ck_assert_uint_eq(out, 0);
    /* (2^61 + 1) x 8 wraps to 8 in size_t arithmetic */
    size_t big = ((size_t)1 << 61) + 1;
    ck_assert_int_eq(adem_size_mul(&out, big, sizeof(double), "adem_x", "n x sizeof(double)"),
                     ADEM_ERR_INVALID);
    ck_assert_uint_eq(out, 0);
    ck_assert_str_eq(adem_last_error(),
                     "adem_x: n x sizeof(double) = 2305843009213693953 x 8 overflows size_t");
    adem_status st = ADEM_OK;
    ck_assert(adem_alloc_array(big, 8, "adem_x", "n", &st) == NULL);
    ck_assert_int_eq(st, ADEM_ERR_INVALID);
    void *p = adem_alloc_array(4, 8, "adem_x", "n", &st);
    ck_assert(p != NULL && st == ADEM_OK);
    free(p);
}
END_TEST

START_TEST(test_fail_in_prefixes_once)
{
    adem_fail(ADEM_ERR_INVALID, "adem_inner: radius = -1 m");
    ck_assert_int_eq(adem_fail_in(ADEM_ERR_INVALID, "adem_outer"), ADEM_ERR_INVALID);
    ck_assert_str_eq(adem_last_error(), "adem_outer: adem_inner: radius = -1 m");
    ck_assert_int_eq(adem_fail_in(ADEM_ERR_INVALID, "adem_outer"), ADEM_ERR_INVALID);
    ck_assert_str_eq(adem_last_error(), "adem_outer: adem_inner: radius = -1 m");
    /* a longer name that starts with the same letters is another function */
    adem_fail(ADEM_ERR_INVALID, "adem_world_add_balls: x");
    adem_fail_in(ADEM_ERR_INVALID, "adem_world_add_ball");
    ck_assert_str_eq(adem_last_error(), "adem_world_add_ball: adem_world_add_balls: x");
    adem_clear_error();
    adem_fail_in(ADEM_ERR_NOMEM, "adem_outer");
    ck_assert_str_eq(adem_last_error(), "adem_outer: out of memory");
    ck_assert_int_eq(adem_fail_in(ADEM_OK, "adem_outer"), ADEM_OK);
}
END_TEST

/* ---------------------------------------------------------------- creep test */

/* n_output = 2^61 + 1: 8 n wrapped to 8 bytes and the output times were written past them;
 * n_output = 1e9 allocated 8 GB x 4 before anything ran. Both are refused by the limit before
 * anything is allocated (and before output_times is read). */
START_TEST(test_creep_n_output)
{
    const size_t bad[2] = {((size_t)1 << 61) + 1, 1000000000u};
    for (int k = 0; k < 2; ++k)
        for (int given = 0; given < 2; ++given) {
            adem_creep_test_def d;
            adem_creep_test_def_init(&d);
            double one = 1.0;
            d.n_output = bad[k];
            if (given) d.output_times = &one; /* the limit comes before the array is read */
            adem_creep_result r;
            ADEM_ASSERT_FAILS(adem_creep_test_run(&r, &d, NULL, NULL), ADEM_ERR_INVALID,
                              "ADEM_CREEP_TEST_MAX_OUTPUT");
            assert_names("adem_creep_test_run");
            ck_assert(adem_test_contains(adem_last_error(), "def->n_output"));
            ck_assert(r.t == NULL && r.n == 0);
            adem_creep_calibration c;
            ADEM_ASSERT_FAILS(adem_creep_test_calibrate(&c, &d, NULL, NULL), ADEM_ERR_INVALID,
                              "ADEM_CREEP_TEST_MAX_OUTPUT");
            assert_names("adem_creep_test_calibrate");
        }
}
END_TEST

/* A cylinder 1e6 m high ran 163 s before NOMEM, balls of 1e-6 m did not return: the ball
 * count is estimated before the lattice is built. Bound: well under a second on any machine
 * (the check is a few flops; before, the lattice loop alone took minutes). */
START_TEST(test_creep_ball_count_limit)
{
    for (int k = 0; k < 3; ++k) {
        adem_creep_test_def d;
        adem_creep_test_def_init(&d);
        if (k == 0) d.height = 1e6;
        if (k == 1) d.ball_radius = 1e-6;
        if (k == 2) d.diameter = 1e3, d.height = 1e3, d.ball_radius = 1e-3 * 250;
        adem_creep_result r;
        double t0 = wall();
        adem_clear_error();
        adem_status st = adem_creep_test_run(&r, &d, NULL, NULL);
        double dt = wall() - t0;
        ck_assert_msg(dt < 1.0, "case %d took %g s", k, dt);
        ck_assert_msg(st == ADEM_ERR_INVALID, "case %d: %s (%s)", k, adem_status_name(st),
                      adem_last_error());
        ck_assert(adem_test_contains(adem_last_error(), "ADEM_CREEP_TEST_MAX_BALLS"));
        assert_names("adem_creep_test_run");
    }
}
END_TEST

/* ---------------------------------------------------------------- world */

static adem_world *world_with_material(void)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, NULL));
    return w;
}

/* n = SIZE_MAX read the pos and radius arrays past their end (ASan: heap overflow): the count
 * is refused before they are read. */
START_TEST(test_add_balls_huge_n)
{
    adem_world *w = world_with_material();
    double *pos = malloc(3 * sizeof *pos), *rad = malloc(sizeof *rad);
    pos[0] = pos[1] = pos[2] = 0.5, rad[0] = 1e-3;
    const size_t bad[3] = {SIZE_MAX, SIZE_MAX / 3 + 1, (size_t)ADEM_WORLD_MAX_SPHERES + 1};
    for (int k = 0; k < 3; ++k) {
        ADEM_ASSERT_FAILS(adem_world_add_balls(w, 0, bad[k], pos, rad, NULL), ADEM_ERR_INVALID,
                          "ADEM_WORLD_MAX_SPHERES");
        assert_names("adem_world_add_balls");
    }
    ck_assert_int_eq(adem_world_body_count(w), 0);
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, 0, 1, pos, rad, NULL));
    ck_assert_int_eq(adem_world_body_count(w), 1);
    /* a clump that would pass the limit is refused before its arrays are read */
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.n_pebbles = SIZE_MAX;
    cd.pebble_pos = pos, cd.pebble_radius = rad;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, NULL), ADEM_ERR_INVALID,
                      "ADEM_WORLD_MAX_SPHERES");
    assert_names("adem_world_add_clump");
    free(pos), free(rad);
    adem_world_destroy(w);
}
END_TEST

/* radius 1e300 gave mass inf, 1e-300 mass 0 (inverse mass inf), both with status OK; the
 * singular function's messages named the plural. */
START_TEST(test_add_ball_mass_range)
{
    adem_world *w = world_with_material();
    const double p[3] = {0.5, 0.5, 0.5};
    const double bad[4] = {1e300, 1e-300, 1e110, 1e-70};
    for (int k = 0; k < 4; ++k) {
        ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, bad[k], NULL), ADEM_ERR_INVALID,
                          "radius = ");
        /* too large a radius passes ADEM_MAX_LENGTH first, too small a one gives no mass */
        ck_assert(adem_test_contains(adem_last_error(),
                                     bad[k] > 1 ? "ADEM_MAX_LENGTH" : "gives a mass"));
        assert_names("adem_world_add_ball");
        ADEM_ASSERT_FAILS(adem_world_add_balls(w, 0, 1, p, &bad[k], NULL), ADEM_ERR_INVALID,
                          "radius[0]");
        assert_names("adem_world_add_balls");
    }
    const double q[3] = {0.5, NAN, 0.5};
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, q, 1e-3, NULL), ADEM_ERR_INVALID, "pos[1] = nan");
    assert_names("adem_world_add_ball");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, -1.0, NULL), ADEM_ERR_INVALID, "radius = -1");
    assert_names("adem_world_add_ball");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 3, p, 1e-3, NULL), ADEM_ERR_RANGE, "material 3");
    assert_names("adem_world_add_ball");
    ck_assert_int_eq(adem_world_body_count(w), 0);
    /* the extremes of a normal mass still go in */
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, 0, p, 1e-60, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, 0, p, 1e11, NULL));
    /* a radius or position beyond ADEM_MAX_LENGTH (1e12 m) is refused */
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, 2e12, NULL), ADEM_ERR_INVALID,
                      "ADEM_MAX_LENGTH");
    const double far[3] = {0.5, -2e12, 0.5};
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, far, 1e-3, NULL), ADEM_ERR_INVALID,
                      "pos[1] = -2e+12 m must be finite and within");
    adem_world_destroy(w);
}
END_TEST

/* A clump of radius 1e200 said "zero volume" (and a single pebble passed with a NaN centre);
 * a pebble whose mass underflows is refused like a ball's. */
START_TEST(test_add_clump_huge_radius)
{
    adem_world *w = world_with_material();
    const double pos[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.6};
    const double rad[2] = {1e200, 1e200};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.pebble_pos = pos, cd.pebble_radius = rad;
    for (size_t n = 1; n <= 2; ++n) {
        cd.n_pebbles = n;
        ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, NULL), ADEM_ERR_INVALID,
                          "def->pebble_radius[0] = 1e+200 m is more than");
        assert_names("adem_world_add_clump");
        ck_assert(!adem_test_contains(adem_last_error(), "zero volume"));
    }
    const double tiny[2] = {1e-120, 1e-120};
    cd.pebble_radius = tiny, cd.n_pebbles = 1;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, NULL), ADEM_ERR_INVALID,
                      "def->pebble_radius[0] = 1e-120 m gives a mass");
    cd.pebble_radius = rad;
    /* pebbles so far apart that the union's moments would overflow lie beyond the coordinate
     * limit */
    const double far[6] = {-1e200, 0, 0, 1e200, 0, 0}, r2[2] = {1, 1};
    cd.pebble_pos = far, cd.pebble_radius = r2, cd.n_pebbles = 2;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, NULL), ADEM_ERR_INVALID, "ADEM_MAX_LENGTH");
    assert_names("adem_world_add_clump");
    ck_assert_int_eq(adem_world_body_count(w), 0);
    adem_world_destroy(w);
}
END_TEST

/* ---------------------------------------------------------------- servo */

/* A bad half extent or material of the servo's wall was reported by adem_fixture_plane_create. */
START_TEST(test_servo_messages)
{
    adem_world *w = world_with_material();
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.area = 1e-2, sd.contact_stiffness = 1e5;
    adem_fixture *f = NULL;
    sd.half_extent[1] = -1.0;
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(&f, w, &sd), ADEM_ERR_INVALID,
                      "def->half_extent[1] = -1");
    assert_names("adem_fixture_servo_create");
    sd.half_extent[1] = 0.0, sd.material = 4;
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(&f, w, &sd), ADEM_ERR_RANGE, "material 4");
    assert_names("adem_fixture_servo_create");
    ck_assert(!adem_test_contains(adem_last_error(), "plane_create"));
    ck_assert(f == NULL);
    adem_world_destroy(w);
}
END_TEST

/* ---------------------------------------------------------------- creep CSV */

static void write_tmp(char path[64], const char *content, size_t n)
{
    snprintf(path, 64, "/tmp/adem_harden_XXXXXX");
    int fd = mkstemp(path);
    ck_assert_msg(fd >= 0, "mkstemp failed");
    ck_assert(write(fd, content, n) == (ssize_t)n);
    close(fd);
}

/* A file saved with a byte order mark was rejected as bad data: it is skipped. */
START_TEST(test_csv_bom)
{
    static const char text[] = "\xEF\xBB\xBFtime,strain\n0,0\n1,2e-3\n";
    char p[64];
    write_tmp(p, text, sizeof text - 1);
    adem_creep_data d;
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, NULL));
    ck_assert_uint_eq(d.n, 2);
    ck_assert(d.t[1] == 1.0 && d.strain[1] == 2e-3); /* exact decimal parse */
    adem_creep_data_free(&d);
    /* a BOM before a data line (no header) too */
    static const char text2[] = "\xEF\xBB\xBF" "0,0\n1,2e-3\n";
    char p2[64];
    write_tmp(p2, text2, sizeof text2 - 1);
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p2, NULL));
    ck_assert_uint_eq(d.n, 2);
    adem_creep_data_free(&d);
    unlink(p), unlink(p2);
}
END_TEST

/* A NUL byte cut the line short and the rest was read as if it were not there. */
START_TEST(test_csv_nul)
{
    static const char text[] = "0,0\n1,2e-3\0,5\n2,3e-3\n";
    char p[64];
    write_tmp(p, text, sizeof text - 1);
    adem_creep_data d;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, p, NULL), ADEM_ERR_FORMAT, ":2: a NUL byte");
    assert_names("adem_creep_data_read");
    ck_assert(d.t == NULL && d.n == 0);
    unlink(p);
}
END_TEST

/* A stress in MPa of 1e305 became inf Pa with status OK; a deformation likewise. */
START_TEST(test_csv_unit_overflow)
{
    static const char text[] = "0,0,0\n1,1e-3,0.07\n2,2e-3,1e305\n";
    char p[64];
    write_tmp(p, text, sizeof text - 1);
    adem_creep_csv_def cd;
    adem_creep_csv_def_init(&cd);
    cd.stress_column = 2, cd.stress_unit = ADEM_STRESS_MPA;
    adem_creep_data d;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, p, &cd), ADEM_ERR_FORMAT, ":3: the stress 1e+305");
    assert_names("adem_creep_data_read");
    double t[3], e[3], s[3];
    size_t n = 0;
    ADEM_ASSERT_FAILS(adem_creep_data_read_into(&n, t, e, s, 3, p, &cd), ADEM_ERR_FORMAT, ":3:");
    assert_names("adem_creep_data_read_into");
    unlink(p);
    static const char text2[] = "0,0\n1,1e300\n";
    write_tmp(p, text2, sizeof text2 - 1);
    adem_creep_csv_def_init(&cd);
    cd.strain_kind = ADEM_CREEP_DEFORMATION_MM, cd.height = 1e-300;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, p, &cd), ADEM_ERR_FORMAT, ":2: the deformation");
    unlink(p);
}
END_TEST

/* An uninitialised def was reported by the internal check_csv_def. */
START_TEST(test_csv_def_message)
{
    adem_creep_csv_def cd;
    memset(&cd, 0, sizeof cd);
    adem_creep_data d;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "x.csv", &cd), ADEM_ERR_UNINIT,
                      "adem_creep_csv_def_init");
    assert_names("adem_creep_data_read");
    double t[1], e[1];
    size_t n;
    ADEM_ASSERT_FAILS(adem_creep_data_read_into(&n, t, e, NULL, 1, "x.csv", &cd), ADEM_ERR_UNINIT,
                      "adem_creep_csv_def_init");
    assert_names("adem_creep_data_read_into");
}
END_TEST

Suite *harden_suite(void);
Suite *harden_suite(void)
{
    Suite *s = suite_create("harden");
    TCase *tc = tcase_create("issue 15");
    tcase_add_test(tc, test_size_mul);
    tcase_add_test(tc, test_fail_in_prefixes_once);
    tcase_add_test(tc, test_creep_n_output);
    tcase_add_test(tc, test_creep_ball_count_limit);
    tcase_add_test(tc, test_add_balls_huge_n);
    tcase_add_test(tc, test_add_ball_mass_range);
    tcase_add_test(tc, test_add_clump_huge_radius);
    tcase_add_test(tc, test_servo_messages);
    tcase_add_test(tc, test_csv_bom);
    tcase_add_test(tc, test_csv_nul);
    tcase_add_test(tc, test_csv_unit_overflow);
    tcase_add_test(tc, test_csv_def_message);
    suite_add_tcase(s, tc);
    return s;
}
