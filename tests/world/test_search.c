/* The two pair searches of the neighbour list (broadphase.h) give the same list to the bit:
 * the grid's own (each sphere against the 27 cells of a grid sized by the largest sphere)
 * and the fine one (a grid sized by the median sphere, each pair from its larger sphere),
 * which the rebuild takes where the sizes differ much (aggregate pebbles among mastic
 * balls). Scenes of small balls among large balls and clumps, three materials with one pair
 * of them left without a model, in a box, in a box with every centre in one plane (a plane
 * section: the spheres' extent along z is 0) and periodic on every axis (one axis one grid
 * cell long, one two cells: the same cell is met with several image shifts); each list after
 * every rebuild of 300 colliding steps is hashed (the pairs, their images and their order),
 * and the final state. Exact equality is the requirement: the fine search only changes how
 * the pairs are found. */
#include "testutil.h"

#include "core/scene.h"
#include "world/world_link.h"
#include "world/world_priv.h"

Suite *search_suite(void);

typedef struct run_figures {
    uint64_t lists, state; /* hash of the lists after every rebuild; of the final state */
    int64_t rebuilds, contacts, pairs;
    bp_search_mode used;
} run_figures;

static int on_step(adem_world *w, int64_t step, double time, void *user)
{
    (void)step, (void)time;
    run_figures *f = user;
    adem_world_stats st;
    if (adem_world_get_stats(w, &st)) return 1;
    f->contacts += st.contacts;
    if (st.rebuilds != f->rebuilds) {
        f->rebuilds = st.rebuilds;
        f->lists = (f->lists ^ bp_list_hash(w->bp, &w->s)) * 0x100000001B3ull;
        f->pairs += (int64_t)bp_pairs(w->bp);
        f->used = bp_search_used(w->bp);
    }
    return 0;
}

/* Large balls (r 3-4 mm), 3-pebble clumps (pebbles 1-3 mm) and small balls (r 0.75-0.9 mm)
 * on a 1.75 mm lattice where the large ones leave room, random velocities. periodic 2: a
 * box, every centre at z = 12 mm, no gravity and velocities in the plane (so it stays flat). */
static adem_world *build(int periodic, int threads)
{
    const int flat = periodic == 2;
    periodic = periodic == 1;
    adem_world_def wd;
    adem_world_def_init(&wd);
    const double L = 0.00175;
    /* periodic: the grid's cells are >= 2 r_max + skin = 8.2 mm: z 9 mm is one cell, y 17 mm
     * two, x 40 mm four */
    const double len[3] = {0.040, periodic ? 0.017 : 0.030, periodic ? 0.009 : 0.024};
    for (int d = 0; d < 3; ++d) wd.lo[d] = 0.0, wd.hi[d] = len[d], wd.periodic[d] = periodic;
    wd.threads = threads;
    wd.skin = 2e-4;
    if (flat) wd.gravity[2] = 0.0;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    w->rebuild_min = 0;
    int32_t m0 = sc_material(w, 2650.0), m1 = sc_material(w, 2300.0), m2 = sc_material(w, 2000.0);
    sc_assign(w, m0, m0, sc_linear(2e4, 8e3, 0.5, 0.1));
    sc_assign(w, m0, m1, sc_linear(1.5e4, 5e3, 0.4, 0.15));
    sc_assign(w, m1, m1, sc_linear(1e4, 4e3, 0.3, 0.2));
    sc_assign(w, m0, m2, sc_linear(1e4, 4e3, 0.3, 0.2)); /* (m1, m2) and (m2, m2): none */
    if (!periodic) {
        adem_fixture *box = NULL;
        ADEM_OK_OR_FAIL(adem_fixture_box_create(&box, w, wd.lo, wd.hi, m0));
    }
    uint64_t seed = 777;
    double big[64][4];
    int nbig = 0;
    for (int t = 0; t < 400 && nbig < 12; ++t) {
        double c[3], r = 0.003 + 0.001 * sc_rand(&seed);
        for (int k = 0; k < 3; ++k) c[k] = len[k] * sc_rand(&seed);
        if (flat) c[2] = 0.5 * len[2];
        if (!periodic) {
            int inside = 1;
            for (int k = 0; k < 3; ++k) inside &= c[k] > r && c[k] < len[k] - r;
            if (!inside) continue;
        }
        int free_site = 1;
        for (int q = 0; q < nbig && free_site; ++q) {
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += (c[k] - big[q][k]) * (c[k] - big[q][k]);
            free_site = d2 > (r + big[q][3] + 0.001) * (r + big[q][3] + 0.001);
        }
        if (!free_site) continue;
        for (int k = 0; k < 3; ++k) big[nbig][k] = c[k];
        big[nbig][3] = r;
        int64_t id;
        if (nbig % 3 == 2) {
            /* a clump: pebbles 3, 2 and 1 mm along a line inside the free sphere */
            double pp[9], pr[3] = {0.6 * r, 0.4 * r, 0.25 * r};
            const double dx[3] = {-0.3 * r, 0.45 * r, 0.75 * r};
            for (int p = 0; p < 3; ++p)
                pp[3 * p] = c[0] + dx[p], pp[3 * p + 1] = c[1], pp[3 * p + 2] = c[2];
            adem_clump_def cd;
            adem_clump_def_init(&cd);
            cd.material = m0, cd.n_pebbles = 3, cd.pebble_pos = pp, cd.pebble_radius = pr;
            cd.resolution = 16;
            ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, &id));
        } else {
            ADEM_OK_OR_FAIL(adem_world_add_ball(w, nbig % 2 ? m1 : m0, c, r, &id));
        }
        double v[3];
        for (int k = 0; k < 3; ++k) v[k] = 0.5 * (sc_rand(&seed) - 0.5);
        if (flat) v[2] = 0.0;
        sc_set3(w, ADEM_STATE_VELOCITY, id, v);
        ++nbig;
    }
    int n[3];
    for (int k = 0; k < 3; ++k) n[k] = (int)(len[k] / L);
    if (flat) n[2] = 1;
    for (int iz = 0; iz < n[2]; ++iz)
        for (int iy = 0; iy < n[1]; ++iy)
            for (int ix = 0; ix < n[0]; ++ix) {
                double c[3] = {(ix + 0.5) * L, (iy + 0.5) * L, flat ? 0.5 * len[2] : (iz + 0.5) * L};
                double r = 0.00075 + 0.00015 * sc_rand(&seed);
                int free_site = 1;
                for (int q = 0; q < nbig && free_site; ++q) {
                    double d2 = 0;
                    for (int k = 0; k < 3; ++k) {
                        double d = c[k] - big[q][k];
                        if (periodic) d -= len[k] * nearbyint(d / len[k]);
                        d2 += d * d;
                    }
                    free_site = d2 > (r + big[q][3]) * (r + big[q][3]);
                }
                if (!free_site) continue;
                int64_t id;
                int32_t m = (ix + 2 * iy + iz) % 3 == 0 ? m2 : (ix + iy) % 2 ? m1 : m0;
                ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, c, r, &id));
                double v[3];
                for (int k = 0; k < 3; ++k) v[k] = 1.0 * (sc_rand(&seed) - 0.5);
                if (flat) v[2] = 0.0;
                sc_set3(w, ADEM_STATE_VELOCITY, id, v);
            }
    return w;
}

static run_figures run(int periodic, int threads, bp_search_mode mode)
{
    adem_world *w = build(periodic, threads);
    bp_set_search(w->bp, mode);
    adem_integrator *it = sc_integrator(w, 2e-6, 0.1);
    run_figures f = {0xCBF29CE484222325ull, 0, 0, 0, 0, BP_SEARCH_AUTO};
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 300, on_step, &f));
    f.state = adem_world_state_hash(w);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return f;
}

static void same(const run_figures *a, const run_figures *b, const char *what)
{
    ck_assert_msg(a->lists == b->lists, "%s: list hashes %016llx != %016llx", what,
                  (unsigned long long)a->lists, (unsigned long long)b->lists);
    ck_assert_msg(a->state == b->state, "%s: state hashes %016llx != %016llx", what,
                  (unsigned long long)a->state, (unsigned long long)b->state);
    ck_assert_int_eq(a->rebuilds, b->rebuilds);
    ck_assert_int_eq(a->contacts, b->contacts);
}

/* periodic: 0 a box, 1 periodic, 2 a box with every centre in one plane */
static void compare(int periodic, const char *what)
{
    run_figures g = run(periodic, 1, BP_SEARCH_GRID);
    run_figures f1 = run(periodic, 1, BP_SEARCH_FINE);
    run_figures f2 = run(periodic, 2, BP_SEARCH_FINE);
    run_figures a = run(periodic, 1, BP_SEARCH_AUTO);
    sc_note("search, %s: %lld rebuilds, %lld pairs listed, %lld contact-steps; lists %016llx",
            what, (long long)g.rebuilds, (long long)g.pairs, (long long)g.contacts,
            (unsigned long long)g.lists);
    /* the scene collides and rebuilds (or equal hashes would prove little) */
    ck_assert_msg(g.rebuilds >= 3, "%s: only %lld rebuilds", what, (long long)g.rebuilds);
    /* (the flat scene is one layer of ~400 spheres) */
    ck_assert_msg(g.contacts > (periodic == 2 ? 1000 : 10000), "%s: only %lld contact-steps",
                  what, (long long)g.contacts);
    ck_assert_int_eq(g.used, BP_SEARCH_GRID);
    ck_assert_int_eq(f1.used, BP_SEARCH_FINE);
    /* r_max 4 mm against a median of 0.8 mm: AUTO takes the fine search */
    ck_assert_int_eq(a.used, BP_SEARCH_FINE);
    same(&g, &f1, "fine, 1 thread");
    same(&g, &f2, "fine, 2 threads");
    same(&g, &a, "auto");
}

START_TEST(test_fine_search_same_list_box) { compare(0, "box"); }
END_TEST

START_TEST(test_fine_search_same_list_periodic) { compare(1, "periodic"); }
END_TEST

START_TEST(test_fine_search_same_list_flat) { compare(2, "flat"); }
END_TEST

/* Found by tests/fuzz (a specimen file with a pebble of 1e12 m, added to a world): the fine
 * search's cell counts were cast from double to int (undefined: UBSan float-cast-overflow)
 * for spheres 2.5e14 fine cells apart (the grid's extent) and for a sphere 1e14 fine cells
 * across (its reach). 64 balls of 1 mm on a 1.9 mm cubic lattice (its 144 face neighbours in
 * contact) and one ball of 1e11 m, far from them at 5e11 m (144 contacts) or around them (64
 * more): the lists of the set-up (no step) of both searches must be the same, with those
 * contacts. */
START_TEST(test_fine_search_extreme_sizes)
{
    for (int around = 0; around < 2; ++around) {
        uint64_t lists[2];
        for (int m = 0; m < 2; ++m) {
            const double zero[3] = {0, 0, 0}, one[3] = {1, 1, 1};
            adem_world *w = sc_world(zero, zero, one);
            int32_t mat = sc_material(w, 2650.0);
            sc_assign(w, mat, mat, sc_linear(1e4, 4e3, 0.3, 0.1));
            double pos[3 * 65], rad[65];
            for (int k = 0; k < 64; ++k) {
                pos[3 * k] = 0.0019 * (k % 4), pos[3 * k + 1] = 0.0019 * ((k / 4) % 4);
                pos[3 * k + 2] = 0.0019 * (k / 16), rad[k] = 0.001;
            }
            pos[3 * 64] = around ? 0.003 : 5e11, pos[3 * 64 + 1] = pos[3 * 64 + 2] = 0.003;
            rad[64] = 1e11;
            ADEM_OK_OR_FAIL(adem_world_add_balls(w, mat, 65, pos, rad, NULL));
            bp_set_search(w->bp, m ? BP_SEARCH_FINE : BP_SEARCH_GRID);
            ADEM_OK_OR_FAIL(world_setup_forces(w));
            ck_assert_int_eq(bp_search_used(w->bp), m ? BP_SEARCH_FINE : BP_SEARCH_GRID);
            lists[m] = bp_list_hash(w->bp, &w->s);
            ck_assert_int_eq(sc_stats(w).contacts, around ? 144 + 64 : 144);
            adem_world_destroy(w);
        }
        ck_assert_msg(lists[0] == lists[1], "%s: list hashes %016llx != %016llx",
                      around ? "around" : "far", (unsigned long long)lists[0],
                      (unsigned long long)lists[1]);
    }
}
END_TEST

Suite *search_suite(void)
{
    Suite *s = suite_create("search");
    TCase *tc = tcase_create("same list");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_fine_search_same_list_box);
    tcase_add_test(tc, test_fine_search_same_list_periodic);
    tcase_add_test(tc, test_fine_search_same_list_flat);
    tcase_add_test(tc, test_fine_search_extreme_sizes);
    suite_add_tcase(s, tc);
    return s;
}
