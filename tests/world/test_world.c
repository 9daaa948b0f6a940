/* lib/world: every public function of world.h with bad input (a status and a message naming
 * the bad value, never a crash), and the plain state access that the other suites rely on. */
#include "testutil.h"

#include <string.h>

#include "core/scene.h"

Suite *world_suite(void);

static const double G0[3] = {0, 0, 0}, LO[3] = {0, 0, 0}, HI[3] = {1, 1, 1};

/* A world with one material and two balls (ids 0 and 1) and a clump (id 2). */
static adem_world *small_world(void)
{
    adem_world *w = sc_world(G0, LO, HI);
    int32_t m = sc_material(w, 2650.0);
    const double p0[3] = {0.2, 0.5, 0.5}, p1[3] = {0.4, 0.5, 0.5};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p0, 0.01, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p1, 0.02, NULL));
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    const double pp[6] = {0.7, 0.5, 0.5, 0.72, 0.5, 0.5}, pr[2] = {0.01, 0.01};
    cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL));
    return w;
}

START_TEST(test_create_bad_def)
{
    adem_world_def wd;
    adem_world *w = (adem_world *)&wd;
    ADEM_ASSERT_FAILS(adem_world_create(NULL, &wd), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_world_create(&w, NULL), ADEM_ERR_NULL, "def");
    ck_assert_ptr_null(w); /* *out = NULL on failure */
    /* never initialised: garbage version field */
    memset(&wd, 0x5A, sizeof wd);
    w = (adem_world *)&wd;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_UNINIT, "0x5a5a5a5a");
    ck_assert_ptr_null(w);
    adem_world_def_init(&wd);
    wd.gravity[1] = NAN;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "gravity[1] = nan");
    adem_world_def_init(&wd);
    wd.lo[2] = INFINITY;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "lo[2] = inf");
    adem_world_def_init(&wd);
    wd.hi[1] = 0.0; /* hi == lo */
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "hi[1] = 0");
    adem_world_def_init(&wd);
    wd.hi[0] = -2.5;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "-2.5");
    adem_world_def_init(&wd);
    wd.periodic[2] = 2;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "periodic[2] = 2");
    adem_world_def_init(&wd);
    wd.threads = -3;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "threads = -3");
    adem_world_def_init(&wd);
    wd.skin = -1e-3;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "skin = -0.001");
    adem_world_def_init(&wd);
    wd.skin = NAN;
    ADEM_ASSERT_FAILS(adem_world_create(&w, &wd), ADEM_ERR_INVALID, "skin = nan");
    ck_assert_ptr_null(w);
}
END_TEST

START_TEST(test_settings_bad)
{
    adem_world *w = small_world();
    ADEM_ASSERT_FAILS(adem_world_set_threads(NULL, 1), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_set_threads(w, -1), ADEM_ERR_INVALID, "threads = -1");
    const double g[3] = {0, NAN, 0};
    ADEM_ASSERT_FAILS(adem_world_set_gravity(NULL, G0), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_set_gravity(w, NULL), ADEM_ERR_NULL, "g");
    ADEM_ASSERT_FAILS(adem_world_set_gravity(w, g), ADEM_ERR_INVALID, "g[1] = nan");
    ADEM_OK_OR_FAIL(adem_world_set_threads(w, 0));
    ADEM_OK_OR_FAIL(adem_world_set_gravity(w, G0));
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_material_bad)
{
    adem_world *w = sc_world(G0, LO, HI);
    adem_material_def md;
    int32_t id = -7;
    adem_material_def_init(&md);
    ADEM_ASSERT_FAILS(adem_world_add_material(NULL, &md, &id), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_add_material(w, NULL, &id), ADEM_ERR_NULL, "def");
    memset(&md, 0xFF, sizeof md);
    ADEM_ASSERT_FAILS(adem_world_add_material(w, &md, &id), ADEM_ERR_UNINIT, "0xffffffff");
    const double bad[] = {0.0, -2650.0, NAN, INFINITY};
    const char *needle[] = {"density = 0", "density = -2650", "density = nan", "density = inf"};
    for (int k = 0; k < 4; ++k) {
        adem_material_def_init(&md);
        md.density = bad[k];
        ADEM_ASSERT_FAILS(adem_world_add_material(w, &md, &id), ADEM_ERR_INVALID, needle[k]);
    }
    ck_assert_int_eq(id, -7); /* untouched on failure */
    ck_assert_int_eq(adem_world_material_count(w), 0);
    adem_material_def_init(&md);
    md.name = "a name longer than the sixty-three characters that the library keeps, by far";
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, NULL)); /* out_id may be NULL */
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &id));
    ck_assert_int_eq(id, 1);
    ck_assert_int_eq(adem_world_material_count(w), 2);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_ball_bad)
{
    adem_world *w = small_world();
    const double p[3] = {0.5, 0.5, 0.5}, pnan[3] = {0.5, NAN, 0.5};
    int64_t id = -9;
    ADEM_ASSERT_FAILS(adem_world_add_ball(NULL, 0, p, 0.01, &id), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, NULL, 0.01, &id), ADEM_ERR_NULL, "pos");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 5, p, 0.01, &id), ADEM_ERR_RANGE, "material 5");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, -1, p, 0.01, &id), ADEM_ERR_RANGE, "material -1");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, 0.0, &id), ADEM_ERR_INVALID, "radius = 0");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, -0.001, &id), ADEM_ERR_INVALID, "-0.001");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, NAN, &id), ADEM_ERR_INVALID, "nan");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, p, INFINITY, &id), ADEM_ERR_INVALID, "inf");
    ADEM_ASSERT_FAILS(adem_world_add_ball(w, 0, pnan, 0.01, &id), ADEM_ERR_INVALID, "adem_world_add_ball: pos[1]");
    ck_assert_int_eq(id, -9);
    ck_assert_int_eq(adem_world_body_count(w), 3); /* nothing was added */
    /* add_balls: all or nothing, message names the first bad index */
    const double ps[9] = {0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.3, 0.3, 0.3};
    const double rs[3] = {0.01, 0.01, -0.02}, rok[3] = {0.01, 0.01, 0.01};
    ADEM_ASSERT_FAILS(adem_world_add_balls(NULL, 0, 3, ps, rok, &id), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_add_balls(w, 0, 0, ps, rok, &id), ADEM_ERR_INVALID, "n = 0");
    ADEM_ASSERT_FAILS(adem_world_add_balls(w, 0, 3, NULL, rok, &id), ADEM_ERR_NULL, "pos");
    ADEM_ASSERT_FAILS(adem_world_add_balls(w, 0, 3, ps, NULL, &id), ADEM_ERR_NULL, "radius");
    ADEM_ASSERT_FAILS(adem_world_add_balls(w, 3, 3, ps, rok, &id), ADEM_ERR_RANGE, "material 3");
    ADEM_ASSERT_FAILS(adem_world_add_balls(w, 0, 3, ps, rs, &id), ADEM_ERR_INVALID,
                      "radius[2] = -0.02");
    ck_assert_int_eq(adem_world_body_count(w), 3);
    ck_assert_int_eq(adem_world_sphere_count(w), 4);
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, 0, 3, ps, rok, &id));
    ck_assert_int_eq(id, 3); /* consecutive ids after the existing three bodies */
    ck_assert_int_eq(adem_world_body_count(w), 6);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_clump_bad)
{
    adem_world *w = small_world();
    adem_clump_def cd;
    const double pp[6] = {0.5, 0.5, 0.5, 0.51, 0.5, 0.5}, pr[2] = {0.01, 0.01};
    const double prbad[2] = {0.01, -0.005}, ppnan[6] = {0.5, 0.5, 0.5, 0.51, 0.5, NAN};
    int64_t id = -9;
#define FRESH()                                                                        \
    do {                                                                               \
        adem_clump_def_init(&cd);                                                      \
        cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;                   \
    } while (0)
    FRESH();
    ADEM_ASSERT_FAILS(adem_world_add_clump(NULL, &cd, &id), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, NULL, &id), ADEM_ERR_NULL, "def");
    memset(&cd, 0x11, sizeof cd);
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_UNINIT, "0x11111111");
    FRESH();
    cd.material = 4;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_RANGE, "material 4");
    FRESH();
    cd.n_pebbles = 0;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_INVALID, "n_pebbles = 0");
    FRESH();
    cd.pebble_pos = NULL;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_NULL, "pebble_pos");
    FRESH();
    cd.pebble_radius = NULL;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_NULL, "pebble_radius");
    FRESH();
    cd.resolution = 4;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_INVALID, "resolution = 4");
    FRESH();
    cd.resolution = 100000;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_INVALID, "100000");
    FRESH();
    cd.pebble_radius = prbad;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_INVALID,
                      "pebble_radius[1] = -0.005");
    FRESH();
    cd.pebble_pos = ppnan;
    ADEM_ASSERT_FAILS(adem_world_add_clump(w, &cd, &id), ADEM_ERR_INVALID, "pebble_pos[1][2]");
#undef FRESH
    ck_assert_int_eq(id, -9);
    ck_assert_int_eq(adem_world_body_count(w), 3);
    adem_world_destroy(w);
}
END_TEST

/* adem_world_add_clumps: the bodies of n adem_world_add_clump calls to the bit (mass
 * properties from the threads), all-or-nothing on a bad def. */
START_TEST(test_add_clumps)
{
    enum { N = 60, P = 5 };
    double pp[N][3 * P], pr[N][P];
    adem_clump_def cd[N];
    uint64_t seed = 99;
    for (int k = 0; k < N; ++k) {
        adem_clump_def_init(&cd[k]);
        int np = 1 + k % P;
        for (int q = 0; q < np; ++q) {
            for (int d = 0; d < 3; ++d)
                pp[k][3 * q + d] = 0.1 + 0.012 * (k % 7) * (d == 0) + 0.012 * (k / 7) * (d == 1) +
                                   0.004 * sc_rand(&seed);
            pr[k][q] = 0.002 + 0.002 * sc_rand(&seed);
        }
        cd[k].n_pebbles = (size_t)np, cd[k].pebble_pos = pp[k], cd[k].pebble_radius = pr[k];
        cd[k].resolution = 24 + k % 3 * 8;
    }
    adem_world *a = sc_world(G0, LO, HI), *b = sc_world(G0, LO, HI);
    ADEM_OK_OR_FAIL(adem_world_set_threads(b, 2));
    int32_t ma = sc_material(a, 2650.0), mb = sc_material(b, 2650.0);
    ck_assert_int_eq(ma, mb);
    ADEM_OK_OR_FAIL(adem_world_add_ball(a, ma, pp[0], 0.001, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(b, mb, pp[0], 0.001, NULL));
    for (int k = 0; k < N; ++k) ADEM_OK_OR_FAIL(adem_world_add_clump(a, &cd[k], NULL));
    int64_t first = -1;
    ADEM_OK_OR_FAIL(adem_world_add_clumps(&first, b, cd, N));
    ck_assert_int_eq(first, 1);
    ck_assert_int_eq(adem_world_body_count(b), N + 1);
    ck_assert_int_eq(adem_world_sphere_count(a), adem_world_sphere_count(b));
    for (int k = 1; k <= N; ++k) {
        adem_mass_props x, y;
        ADEM_OK_OR_FAIL(adem_world_body_mass_props(a, k, &x));
        ADEM_OK_OR_FAIL(adem_world_body_mass_props(b, k, &y));
        ck_assert_msg(memcmp(&x, &y, sizeof x) == 0, "clump %d: mass %.17g != %.17g", k, x.mass,
                      y.mass);
    }
    ck_assert_uint_eq(adem_world_state_hash(a), adem_world_state_hash(b));
    /* a bad def: nothing added, the message names it */
    const double bad_r[P] = {0.002, -0.001, 0.002, 0.002, 0.002};
    cd[3].pebble_radius = bad_r;
    ADEM_ASSERT_FAILS(adem_world_add_clumps(&first, b, cd, N), ADEM_ERR_INVALID,
                      "defs[3]->pebble_radius[1] = -0.001");
    cd[3].pebble_radius = pr[3];
    cd[5].version = 0;
    ADEM_ASSERT_FAILS(adem_world_add_clumps(NULL, b, cd, N), ADEM_ERR_UNINIT, "'defs[5]'");
    ADEM_ASSERT_FAILS(adem_world_add_clumps(NULL, b, NULL, N), ADEM_ERR_NULL, "defs");
    ADEM_ASSERT_FAILS(adem_world_add_clumps(NULL, NULL, cd, N), ADEM_ERR_NULL, "w");
    ck_assert_int_eq(adem_world_body_count(b), N + 1);
    ADEM_OK_OR_FAIL(adem_world_add_clumps(&first, b, NULL, 0));
    ck_assert_int_eq(first, N + 1);
    adem_world_destroy(a);
    adem_world_destroy(b);
}
END_TEST

START_TEST(test_body_queries_bad)
{
    adem_world *w = small_world();
    adem_mass_props mp;
    adem_body_kind kind;
    ADEM_ASSERT_FAILS(adem_world_body_mass_props(NULL, 0, &mp), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_body_mass_props(w, -1, &mp), ADEM_ERR_RANGE, "body id -1");
    ADEM_ASSERT_FAILS(adem_world_body_mass_props(w, 3, &mp), ADEM_ERR_RANGE, "body id 3");
    ADEM_ASSERT_FAILS(adem_world_body_mass_props(w, 0, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_world_body_info(NULL, 0, &kind, NULL, NULL), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_body_info(w, 99, &kind, NULL, NULL), ADEM_ERR_RANGE, "99");
    ADEM_ASSERT_FAILS(adem_world_body_info(w, INT64_MIN, &kind, NULL, NULL), ADEM_ERR_RANGE,
                      "out of range");
    /* all outputs may be NULL */
    ADEM_OK_OR_FAIL(adem_world_body_info(w, 2, NULL, NULL, NULL));
    int32_t mat = -1, nsph = -1;
    ADEM_OK_OR_FAIL(adem_world_body_info(w, 2, &kind, &mat, &nsph));
    ck_assert(kind == ADEM_BODY_CLUMP && mat == 0 && nsph == 2);
    ADEM_OK_OR_FAIL(adem_world_body_info(w, 1, &kind, &mat, &nsph));
    ck_assert(kind == ADEM_BODY_BALL && mat == 0 && nsph == 1);
    ck_assert_int_eq(adem_world_body_count(w), 3);
    ck_assert_int_eq(adem_world_sphere_count(w), 4);
    /* a ball's mass properties are those of its sphere: m = rho 4/3 pi r^3, I = 2/5 m r^2
     * (rounding only: 1e-14) */
    ADEM_OK_OR_FAIL(adem_world_body_mass_props(w, 1, &mp));
    double m = 2650.0 * 4.0 / 3.0 * SC_PI * 0.02 * 0.02 * 0.02;
    ADEM_ASSERT_REL(mp.mass, m, 1e-14, "ball mass rho V, rounding only");
    ADEM_ASSERT_REL(mp.inertia[0], 0.4 * m * 0.02 * 0.02, 1e-14, "solid sphere 2/5 m r^2");
    ck_assert(mp.orientation[0] == 1.0 && mp.centre[0] == 0.4);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_state_bad)
{
    adem_world *w = small_world();
    double buf[16];
    ck_assert_int_eq(adem_state_width((adem_state_field)99), 0);
    ck_assert_int_eq(adem_state_width(ADEM_STATE_ORIENTATION), 4);
    ck_assert_int_eq(adem_state_width(ADEM_STATE_MASS), 1);
    ck_assert_int_eq(adem_state_width(ADEM_STATE_POSITION), 3);
    ADEM_ASSERT_FAILS(adem_world_get_state(NULL, ADEM_STATE_POSITION, 0, 1, buf, 16),
                      ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, (adem_state_field)99, 0, 1, buf, 16),
                      ADEM_ERR_INVALID, "field 99");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, -1, 1, buf, 16),
                      ADEM_ERR_RANGE, "first = -1");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, 2, 2, buf, 16),
                      ADEM_ERR_RANGE, "first = 2, count = 2");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, 0, -1, buf, 16),
                      ADEM_ERR_RANGE, "out of range");
    /* huge values must not overflow first + count (UBSan watches) */
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, INT64_MAX, 1, buf, 16),
                      ADEM_ERR_RANGE, "out of range");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, 1, INT64_MAX, buf, 16),
                      ADEM_ERR_RANGE, "out of range");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, 0, 3, buf, 8),
                      ADEM_ERR_CAPACITY, "cap = 8");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_ORIENTATION, 0, 3, buf, 11),
                      ADEM_ERR_CAPACITY, "cap = 11");
    ADEM_ASSERT_FAILS(adem_world_get_state(w, ADEM_STATE_POSITION, 0, 1, NULL, 3),
                      ADEM_ERR_NULL, "out");
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_POSITION, 3, 0, NULL, 0)); /* empty */
    const double v[6] = {1, 2, 3, 4, NAN, 6}, q0[4] = {0, 0, 0, 0};
    ADEM_ASSERT_FAILS(adem_world_set_state(NULL, ADEM_STATE_VELOCITY, 0, 1, v), ADEM_ERR_NULL,
                      "world");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 1, NULL), ADEM_ERR_NULL,
                      "in");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, ADEM_STATE_FORCE, 0, 1, v), ADEM_ERR_INVALID,
                      "read-only");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, ADEM_STATE_MASS, 0, 1, v), ADEM_ERR_INVALID,
                      "read-only");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 2, v), ADEM_ERR_INVALID,
                      "in[4] = nan");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, ADEM_STATE_VELOCITY, 2, 5, v), ADEM_ERR_RANGE,
                      "first = 2, count = 5");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, ADEM_STATE_ORIENTATION, 2, 1, q0),
                      ADEM_ERR_INVALID, "quaternion of body 2 has length 0");
    ADEM_ASSERT_FAILS(adem_world_set_state(w, (adem_state_field)-4, 0, 1, v), ADEM_ERR_INVALID,
                      "field -4");
    /* the rejected NaN left the velocities untouched (validated before any write) */
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_VELOCITY, 0, 2, buf, 16));
    for (int k = 0; k < 6; ++k) ck_assert(buf[k] == 0.0);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_state_roundtrip)
{
    adem_world *w = small_world();
    const double v[9] = {0.1, -0.2, 0.3, 1, 2, 3, -4, 5, -6};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 0, 3, v));
    double out[12];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_VELOCITY, 0, 3, out, 9));
    for (int k = 0; k < 9; ++k) ck_assert(out[k] == v[k]); /* copies: bit-exact */
    /* a clump's angular velocity goes through L = R I R^T w and back: rounding (1e-14) */
    const double wv[3] = {0.3, -1.1, 2.5};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_ANGVEL, 2, 1, wv));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_ANGVEL, 2, 1, out, 3));
    for (int k = 0; k < 3; ++k)
        ck_assert_msg(fabs(out[k] - wv[k]) <= 1e-14 * 2.5, "angvel[%d] %.17g vs %.17g "
                      "(rounding of a rotation and its inverse, 1e-14)", k, out[k], wv[k]);
    /* orientation: set a non-normalised quaternion, read back the unit one (1e-15) */
    const double q[4] = {2, 0, 0, 2};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_ORIENTATION, 2, 1, q));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_ORIENTATION, 0, 3, out, 12));
    ck_assert(out[0] == 1.0 && out[1] == 0.0 && out[4] == 1.0); /* balls: identity */
    ck_assert(fabs(out[8] - sqrt(0.5)) < 1e-15 && fabs(out[11] - sqrt(0.5)) < 1e-15);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_external_fixed_bad)
{
    adem_world *w = small_world();
    const double f[3] = {1, 2, 3}, fnan[3] = {1, NAN, 3}, tinf[3] = {0, 0, -INFINITY};
    ADEM_ASSERT_FAILS(adem_world_set_external_force(NULL, 0, f, NULL), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_set_external_force(w, 3, f, NULL), ADEM_ERR_RANGE, "body id 3");
    ADEM_ASSERT_FAILS(adem_world_set_external_force(w, -2, f, NULL), ADEM_ERR_RANGE, "-2");
    ADEM_ASSERT_FAILS(adem_world_set_external_force(w, 0, NULL, NULL), ADEM_ERR_NULL, "force");
    ADEM_ASSERT_FAILS(adem_world_set_external_force(w, 0, fnan, NULL), ADEM_ERR_INVALID,
                      "force[1] = nan");
    ADEM_ASSERT_FAILS(adem_world_set_external_force(w, 0, f, tinf), ADEM_ERR_INVALID,
                      "torque[2] = -inf");
    ADEM_OK_OR_FAIL(adem_world_set_external_force(w, 2, f, f));
    ADEM_ASSERT_FAILS(adem_world_set_fixed(NULL, 0, 1), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_set_fixed(w, 7, 1), ADEM_ERR_RANGE, "body id 7");
    ADEM_ASSERT_FAILS(adem_world_set_fixed(w, 0, 2), ADEM_ERR_INVALID, "fixed = 2");
    /* fixing and freeing a ball keeps its mass (it is recomputed, not lost) */
    double m0 = sc_mass(w, 0);
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, 0, 1));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, 0, 0));
    ADEM_ASSERT_REL(sc_mass(w, 0), m0, 1e-15, "fix/free round trip, rounding only");
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_stats_contacts_bad)
{
    adem_world *w = small_world();
    adem_world_stats st;
    size_t n = 99;
    ADEM_ASSERT_FAILS(adem_world_get_stats(NULL, &st), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_get_stats(w, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_world_get_contacts(NULL, NULL, 0, &n), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_get_contacts(w, NULL, 0, NULL), ADEM_ERR_NULL, "count");
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &n));
    ck_assert_uint_eq(n, 0); /* nothing touches, and no step was taken */
    /* NULL world hashes to the FNV offset basis rather than crashing; two different states
     * hash differently */
    ck_assert(adem_world_state_hash(NULL) == 0xCBF29CE484222325ull);
    uint64_t h0 = adem_world_state_hash(w);
    const double v[3] = {0, 0, 1e-300};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, 1, 1, v));
    ck_assert(adem_world_state_hash(w) != h0);
    ADEM_OK_OR_FAIL(adem_world_get_stats(w, &st));
    ck_assert_int_eq(st.bodies, 3);
    ck_assert_int_eq(st.spheres, 4);
    ck_assert_int_eq(st.steps, 0);
    adem_world_destroy(w);
}
END_TEST


/* The timing breakdown (world.h): zero before any step; after steps with pair and wall
 * contacts every part is >= 0, the parts that ran (integration, pair forces, walls) are > 0,
 * and the parts add up to at most the total (the bookkeeping between them is the rest: here
 * under half of it); a reset zeroes it; NULL arguments fail. */
START_TEST(test_timings)
{
    const double g[3] = {0, 0, -9.81}, lo[3] = {0, 0, 0}, hi[3] = {0.1, 0.1, 0.1};
    adem_world *w = sc_world(g, lo, hi);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.3));
    adem_fixture *box = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, lo, hi, m));
    double p[3 * 27], r[27];
    for (int k = 0; k < 27; ++k) {
        p[3 * k] = 0.02 + 0.03 * (k % 3), p[3 * k + 1] = 0.02 + 0.03 * (k / 3 % 3);
        p[3 * k + 2] = 0.01 + 0.02 * (k / 9) - 1e-7; /* stacks resting on the floor */
        r[k] = 0.01;
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 27, p, r, NULL));
    adem_world_timings tm;
    ADEM_ASSERT_FAILS(adem_world_get_timings(NULL, &tm), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_world_get_timings(w, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_world_reset_timings(NULL), ADEM_ERR_NULL, "world");
    ADEM_OK_OR_FAIL(adem_world_get_timings(w, &tm));
    ck_assert(tm.steps == 0 && tm.total == 0.0 && tm.pair == 0.0);
    adem_integrator *it = sc_integrator(w, 1e-5, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 2000, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_world_get_timings(w, &tm));
    adem_world_stats st = sc_stats(w);
    ck_assert_msg(st.contacts > 0 && st.wall_contacts > 0, "contacts %lld, wall %lld",
                  (long long)st.contacts, (long long)st.wall_contacts);
    ck_assert_int_eq(tm.steps, 2000);
    double parts = tm.integrate + tm.neighbour + tm.pair + tm.wall + tm.fixture;
    ck_assert(tm.integrate > 0 && tm.pair > 0 && tm.wall > 0);
    ck_assert(tm.neighbour >= 0 && tm.fixture >= 0);
    ck_assert_msg(parts <= tm.total * (1 + 1e-12) && parts >= 0.5 * tm.total,
                  "parts %.3e s, total %.3e s", parts, tm.total);
    /* one thread: its busy time is the mean and the largest, within the steps' time */
    ck_assert_msg(tm.busy > 0 && tm.busy == tm.busy_max && tm.busy <= tm.total,
                  "busy %.3e, busiest %.3e, total %.3e s", tm.busy, tm.busy_max, tm.total);
    sc_note("timings: %.2f us/step: integrate %.2f, neighbour %.2f, pair %.2f, wall %.2f, "
            "fixture %.2f", 1e6 * tm.total / tm.steps, 1e6 * tm.integrate / tm.steps,
            1e6 * tm.neighbour / tm.steps, 1e6 * tm.pair / tm.steps, 1e6 * tm.wall / tm.steps,
            1e6 * tm.fixture / tm.steps);
    ADEM_OK_OR_FAIL(adem_world_reset_timings(w));
    ADEM_OK_OR_FAIL(adem_world_get_timings(w, &tm));
    ck_assert(tm.steps == 0 && tm.total == 0.0 && tm.integrate == 0.0 && tm.busy == 0.0);
    /* two threads: the busiest works at least the mean */
    ADEM_OK_OR_FAIL(adem_world_set_threads(w, 2));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 500, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_world_get_timings(w, &tm));
    ck_assert_msg(tm.busy > 0 && tm.busy_max >= tm.busy && tm.busy_max <= tm.total,
                  "busy %.3e, busiest %.3e, total %.3e s", tm.busy, tm.busy_max, tm.total);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* Two balls pressed together: get_contacts reports one contact with ERR_CAPACITY for cap 0
 * and the geometry of contact.h (normal from side 0 to side 1, point at r1 - d/2). */
START_TEST(test_contacts_capacity_and_geometry)
{
    adem_world *w = sc_world(G0, LO, HI);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 0.0, 0.0, 0.0));
    const double p[6] = {0.5, 0.5, 0.5, 0.5, 0.5, 0.5195}, r[2] = {0.01, 0.01};
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 2, p, r, NULL));
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    adem_contact_info ci[2];
    size_t n = 0;
    ADEM_ASSERT_FAILS(adem_world_get_contacts(w, ci, 0, &n), ADEM_ERR_CAPACITY, "cap = 0");
    ck_assert_uint_eq(n, 1);
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, ci, 2, &n));
    ck_assert_uint_eq(n, 1);
    int64_t lo = ci[0].body[0] < ci[0].body[1] ? 0 : 1;
    double sgn = ci[0].body[lo] == 0 ? 1.0 : -1.0; /* +z when side 0 is ball 0 (below) */
    /* one step of 1e-6 s moves the balls by ~1e-10 m: geometry to 1e-6 of the overlap */
    ADEM_ASSERT_REL(ci[0].overlap, 5e-4, 1e-3, "overlap 0.02 - 0.0195 after a 1e-6 s step");
    ADEM_ASSERT_REL(ci[0].normal[2], sgn, 1e-12, "unit normal along z");
    ADEM_ASSERT_REL(ci[0].point[2], 0.5 + 0.5 * 0.0195, 1e-9, "point midway between centres");
    /* force on side 1 repels it: along +n, size k_n d */
    ADEM_ASSERT_REL(sgn * ci[0].force[2], 1e5 * ci[0].overlap, 1e-9, "F_n = k_n d, repulsive");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

Suite *world_suite(void)
{
    Suite *s = suite_create("world");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"create_bad_def", test_create_bad_def},
        {"settings_bad", test_settings_bad},
        {"material_bad", test_material_bad},
        {"ball_bad", test_ball_bad},
        {"clump_bad", test_clump_bad},
        {"add_clumps", test_add_clumps},
        {"body_queries_bad", test_body_queries_bad},
        {"state_bad", test_state_bad},
        {"state_roundtrip", test_state_roundtrip},
        {"external_fixed_bad", test_external_fixed_bad},
        {"stats_contacts_bad", test_stats_contacts_bad},
        {"timings", test_timings},
        {"contacts_capacity_geometry", test_contacts_capacity_and_geometry},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
