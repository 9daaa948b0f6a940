/* io.h: checkpoints that a run continues from bit for bit, and crash-safe writes.
 *
 * Each scene runs N steps uninterrupted, and again as k steps, a checkpoint, a world built
 * anew with the same make-up, the restore and N - k steps: the state hashes and the contact
 * lists (forces included) must be equal bit for bit, on 1 thread, on 2 threads, and written
 * on 1 thread then restored on 2. Then: run_until in pieces, extras, bad input, mismatched
 * worlds, truncated and damaged files (a clean error or an identical continuation, never a
 * crash), a newer schema, and a writer killed with SIGKILL at random points. */
#include "testutil.h"

#include <errno.h>
#include <dirent.h>
#include <hdf5.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "core/scene.h"

Suite *io_suite(void);

/* ---------------------------------------------------------------- scenes */

typedef struct scene {
    adem_world *w;
    adem_integrator *it;
    adem_fixture *fx[3];
    double *user; /* a user fixture's own state (1 double, freed with its world), or NULL */
} scene;

static void scene_free(scene *s)
{
    adem_integrator_destroy(s->it);
    adem_world_destroy(s->w); /* (and its fixtures) */
    memset(s, 0, sizeof *s);
}

static adem_world *new_world(int threads, double g)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = g;
    wd.lo[0] = wd.lo[1] = wd.lo[2] = -0.05;
    wd.hi[0] = wd.hi[1] = wd.hi[2] = 0.15;
    wd.threads = threads;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    return w;
}

/* (a) a settling pack: 150 balls and 30 two-pebble clumps with random velocities in a 60 mm
 * box, linear springs with friction and damping (shear history matters), gravity. */
static scene scene_pack(int threads, double mu)
{
    scene s = {0};
    s.w = new_world(threads, -300.0); /* (settles within the run) */
    int32_t m = sc_material(s.w, 2650.0), wall = sc_material(s.w, 2650.0);
    sc_assign(s.w, m, m, sc_linear(2e4, 8e3, mu, 0.2));
    sc_assign(s.w, m, wall, sc_linear(4e4, 1.6e4, 0.3, 0.2));
    uint64_t rng = 12345;
    int64_t id = 0;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                double c[3] = {0.006 + 0.0095 * i, 0.006 + 0.0095 * j, 0.006 + 0.0095 * k};
                int cell = (k * 6 + j) * 6 + i;
                if (cell % 6 == 5) { /* a two-pebble clump along x */
                    double pp[6] = {c[0] - 0.0015, c[1], c[2], c[0] + 0.0015, c[1], c[2]};
                    double pr[2] = {0.003, 0.0028};
                    adem_clump_def cd;
                    adem_clump_def_init(&cd);
                    cd.material = m;
                    cd.n_pebbles = 2;
                    cd.pebble_pos = pp;
                    cd.pebble_radius = pr;
                    cd.resolution = 32;
                    ADEM_OK_OR_FAIL(adem_world_add_clump(s.w, &cd, &id));
                } else {
                    double r = 0.0035 + 0.0008 * sc_rand(&rng);
                    ADEM_OK_OR_FAIL(adem_world_add_ball(s.w, m, c, r, &id));
                }
                double v[3] = {0.6 * (sc_rand(&rng) - 0.5), 0.6 * (sc_rand(&rng) - 0.5),
                               0.6 * (sc_rand(&rng) - 0.5)};
                sc_set3(s.w, ADEM_STATE_VELOCITY, id, v);
                double om[3] = {20 * (sc_rand(&rng) - 0.5), 0, 20 * (sc_rand(&rng) - 0.5)};
                sc_set3(s.w, ADEM_STATE_ANGVEL, id, om);
            }
    const double lo[3] = {0, 0, 0}, hi[3] = {0.06, 0.06, 0.06};
    ADEM_OK_OR_FAIL(adem_fixture_box_create(&s.fx[0], s.w, lo, hi, wall));
    /* a steady push on one body and a fixed one: external loads and fixed flags travel */
    const double f[3] = {0.002, 0, 0}, t[3] = {0, 0, 1e-6};
    ADEM_OK_OR_FAIL(adem_world_set_external_force(s.w, 7, f, t));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(s.w, 3, 1));
    s.it = sc_integrator(s.w, 2e-5, 0.1);
    return s;
}

/* (b) a bonded Burger's lattice (6 x 6 x 4 balls of 1 mm touching) on a floor, pressed by a
 * plane moving down at 0.2 m/s, density scaling ALL; a weak shear strength breaks some
 * bonds on the way. */
static scene scene_lattice(int threads, double mu)
{
    scene s = {0};
    s.w = new_world(threads, 0.0);
    int32_t m = sc_material(s.w, 2000.0), wall = sc_material(s.w, 2000.0);
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    bd.friction = mu;
    bd.shear_strength = 0.02;
    adem_contact_model *bm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&bm, &bd));
    sc_assign(s.w, m, m, bm);
    sc_assign(s.w, m, wall, sc_linear(2e5, 8e4, 0.4, 0.1));
    const double r = 0.001;
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                double c[3] = {r + 2 * r * i + 0.0002 * (k % 2), r + 2 * r * j, r + 2 * r * k};
                ADEM_OK_OR_FAIL(adem_world_add_ball(s.w, m, c, r, NULL));
            }
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = wall;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&s.fx[0], s.w, &pd));
    pd.point[2] = 8 * r - 2e-5; /* just touching the top layer */
    pd.normal[2] = -1.0;
    pd.velocity[2] = -0.2;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&s.fx[1], s.w, &pd));
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(s.w, m, m, 1e-6, NULL));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 2e-6;
    id.local_damping = 0.3;
    id.density_scaling = ADEM_DENSITY_SCALING_ALL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&s.it, s.w, &id));
    return s;
}

/* (c) a cylinder wall (R = 15 mm, axis y) moving along x at 0.3 m/s and spinning at v / R,
 * pressing into a frictional bed of 200 balls on a floor (the wall candidates' shear
 * history matters). */
static double cyl_radius = 0.015;

static int push_ball(adem_fixture *fx, adem_world *w, double time, double dt, void *user)
{
    (void)fx;
    double *impulse = user;
    double f[3] = {0, 1e-4 * (1.0 + sin(3000.0 * time)) + 10.0 * *impulse, 0};
    *impulse += f[1] * dt;
    return adem_world_set_external_force(w, 0, f, NULL) != ADEM_OK;
}

static scene scene_cylinder(int threads, double mu)
{
    scene s = {0};
    s.w = new_world(threads, -300.0); /* (presses the bed together within the run) */
    int32_t m = sc_material(s.w, 2650.0), wall = sc_material(s.w, 1200.0);
    sc_assign(s.w, m, m, sc_linear(5e4, 2e4, 0.5, 0.3));
    sc_assign(s.w, m, wall, sc_linear(5e4, 2e4, mu, 0.3));
    const double r = 0.002;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 20; ++i) {
                double c[3] = {r + 1.98 * r * i + 0.5 * r * (k % 2), r + 1.98 * r * j,
                               0.98 * r + 1.9 * r * k};
                ADEM_OK_OR_FAIL(adem_world_add_ball(s.w, m, c, r, NULL));
            }
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = wall;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&s.fx[0], s.w, &pd));
    adem_cylinder_def cd;
    adem_cylinder_def_init(&cd);
    cd.radius = cyl_radius;
    cd.half_length = 0.015;
    cd.centre[0] = 0.02, cd.centre[1] = 5 * r, cd.centre[2] = 4 * r + 0.015 - 3e-4;
    cd.velocity[0] = 0.3;
    cd.angular_velocity[1] = 0.3 / 0.015;
    cd.material = wall;
    ADEM_OK_OR_FAIL(adem_fixture_cylinder_create(&s.fx[1], s.w, &cd));
    /* a user fixture with a state of its own (the impulse it has given), which the
     * checkpoint carries as an extra array: it pushes ball 0 along +y with a force that
     * grows with that impulse */
    s.user = calloc(1, sizeof *s.user);
    ck_assert(s.user);
    ADEM_OK_OR_FAIL(adem_fixture_user_create(&s.fx[2], s.w, push_ball, s.user));
    ADEM_OK_OR_FAIL(adem_fixture_set_user_free(s.fx[2], free));
    s.it = sc_integrator(s.w, 2e-6, 0.0);
    return s;
}

/* (d) a periodic pack: 120 balls in a cell periodic along x and y (contacts across the
 * boundaries: the pairs' image shifts) on a floor, random velocities, friction. */
static scene scene_periodic(int threads, double mu)
{
    scene s = {0};
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = -300.0;
    wd.hi[0] = wd.hi[1] = 0.04, wd.hi[2] = 0.1;
    wd.periodic[0] = wd.periodic[1] = 1;
    wd.threads = threads;
    ADEM_OK_OR_FAIL(adem_world_create(&s.w, &wd));
    int32_t m = sc_material(s.w, 2650.0);
    sc_assign(s.w, m, m, sc_linear(2e4, 8e3, mu, 0.2));
    uint64_t rng = 777;
    for (int k = 0; k < 5; ++k)
        for (int j = 0; j < 5; ++j)
            for (int i = 0; i < 5; ++i) {
                if (i + j + k == 0) continue;
                double c[3] = {0.008 * i + 0.002, 0.008 * j + 0.002, 0.004 + 0.0085 * k};
                int64_t id = 0;
                ADEM_OK_OR_FAIL(adem_world_add_ball(s.w, m, c, 0.0034 + 0.0006 * sc_rand(&rng),
                                                    &id));
                double v[3] = {sc_rand(&rng) - 0.5, sc_rand(&rng) - 0.5, 0.0};
                sc_set3(s.w, ADEM_STATE_VELOCITY, id, v);
            }
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = m;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&s.fx[0], s.w, &pd));
    s.it = sc_integrator(s.w, 2e-5, 0.0);
    return s;
}

typedef scene (*scene_fn)(int threads, double mu);

/* ---------------------------------------------------------------- comparisons */

typedef struct figures {
    uint64_t hash;
    int64_t steps;
    double time;
    size_t ncontact;
    adem_contact_info *contacts;
    int64_t bonds[2];
    double wall_force[3];
} figures;

static figures measure(const scene *s)
{
    figures f = {0};
    f.hash = adem_world_state_hash(s->w);
    adem_world_stats st = sc_stats(s->w);
    f.steps = st.steps, f.time = st.time;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(s->w, NULL, 0, &f.ncontact));
    f.contacts = calloc(f.ncontact + 1, sizeof *f.contacts);
    ck_assert(f.contacts);
    ADEM_OK_OR_FAIL(adem_world_get_contacts(s->w, f.contacts, f.ncontact, &f.ncontact));
    ADEM_OK_OR_FAIL(adem_world_bond_counts(s->w, &f.bonds[0], &f.bonds[1]));
    ADEM_OK_OR_FAIL(adem_fixture_wall_force(s->fx[1] ? s->fx[1] : s->fx[0], 0, f.wall_force));
    return f;
}

/* Bit equality of two runs' figures (no tolerance: a restart must change nothing). */
static void assert_same(const figures *a, const figures *b, const char *what)
{
    ck_assert_msg(a->hash == b->hash, "%s: state hash %016llx, uninterrupted %016llx", what,
                  (unsigned long long)b->hash, (unsigned long long)a->hash);
    ck_assert_msg(a->steps == b->steps && a->time == b->time, "%s: %lld steps at %.17g s, "
                  "uninterrupted %lld at %.17g s", what, (long long)b->steps, b->time,
                  (long long)a->steps, a->time);
    ck_assert_msg(a->ncontact == b->ncontact, "%s: %zu contacts, uninterrupted %zu", what,
                  b->ncontact, a->ncontact);
    for (size_t k = 0; k < a->ncontact; ++k)
        ck_assert_msg(!memcmp(a->contacts[k].force, b->contacts[k].force, 3 * sizeof(double)) &&
                          a->contacts[k].body[0] == b->contacts[k].body[0] &&
                          a->contacts[k].body[1] == b->contacts[k].body[1] &&
                          a->contacts[k].bond == b->contacts[k].bond,
                      "%s: contact %zu differs", what, k);
    ck_assert_msg(a->bonds[0] == b->bonds[0] && a->bonds[1] == b->bonds[1],
                  "%s: bonds %lld intact / %lld broken, uninterrupted %lld / %lld", what,
                  (long long)b->bonds[0], (long long)b->bonds[1], (long long)a->bonds[0],
                  (long long)a->bonds[1]);
    ck_assert_msg(!memcmp(a->wall_force, b->wall_force, sizeof a->wall_force),
                  "%s: wall force differs", what);
}

static void figures_free(figures *f) { free(f->contacts); }

/* A folder of its own for the test's files (removed by cleanup_dir). */
static void make_dir(char *dir, size_t cap)
{
    snprintf(dir, cap, "/tmp/adem-io-XXXXXX");
    ck_assert_msg(mkdtemp(dir) != NULL, "mkdtemp: %s", strerror(errno));
}

static void cleanup_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char p[512];
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
    closedir(d);
    rmdir(dir);
}

/* Uninterrupted N steps against k steps + checkpoint + rebuilt world + restore + N - k. */
static void continuation(scene_fn make, double mu, int64_t n, int64_t k, const char *name)
{
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/%s.h5", dir, name);
    scene ref = make(1, mu);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ref.it, n, NULL, NULL));
    figures fr = measure(&ref);
    int64_t nwall = sc_stats(ref.w).wall_contacts, nlast = 0;
    ADEM_OK_OR_FAIL(adem_fixture_contact_count(ref.fx[1] ? ref.fx[1] : ref.fx[0], 0, &nlast));
    ck_assert_msg(fr.ncontact > 10 && nwall > 2 && (!ref.fx[1] || nlast > 0),
                  "%s: only %zu contacts, %lld with walls, %lld with the moving one (the scene "
                  "must collide)", name, fr.ncontact, (long long)nwall, (long long)nlast);
    scene_free(&ref);
    static const int wt[3] = {1, 2, 1}, rt[3] = {1, 2, 2};
    for (int c = 0; c < 3; ++c) {
        scene a = make(wt[c], mu);
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, k, NULL, NULL));
        adem_io_extra ex = {"user_fixture", a.user, 1};
        ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, &ex, a.user ? 1 : 0));
        scene_free(&a);
        scene b = make(rt[c], mu);
        ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(b.w, b.it, path));
        if (b.user) {
            size_t cnt = 0;
            ADEM_OK_OR_FAIL(adem_io_checkpoint_extra_get(b.user, 1, &cnt, path, "user_fixture"));
            ck_assert(cnt == 1 && *b.user > 0.0);
        }
        ck_assert_int_eq(sc_stats(b.w).steps, k);
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, n - k, NULL, NULL));
        figures fb = measure(&b);
        char what[96];
        snprintf(what, sizeof what, "%s written on %d thread(s), restored on %d", name, wt[c],
                 rt[c]);
        assert_same(&fr, &fb, what);
        sc_note("%s: %lld steps, hash %016llx, %zu contacts, bonds %lld/%lld", what,
                (long long)fb.steps, (unsigned long long)fb.hash, fb.ncontact,
                (long long)fb.bonds[0], (long long)fb.bonds[1]);
        figures_free(&fb);
        scene_free(&b);
    }
    figures_free(&fr);
    cleanup_dir(dir);
}

START_TEST(test_continue_pack)
{
    continuation(scene_pack, 0.5, 700, 260, "pack");
}
END_TEST

START_TEST(test_continue_lattice)
{
    continuation(scene_lattice, 0.3, 500, 190, "lattice");
}
END_TEST

START_TEST(test_continue_cylinder)
{
    continuation(scene_cylinder, 0.6, 600, 230, "cylinder");
}
END_TEST

START_TEST(test_continue_periodic)
{
    continuation(scene_periodic, 0.5, 600, 310, "periodic");
}
END_TEST

/* run_until in pieces (integrator.h: whole steps): 0.3 then 0.7 (in units of 10 ms) makes
 * the same state as 0.7 at once, and ends within one step below it. */
START_TEST(test_run_until_pieces)
{
    scene a = scene_pack(1, 0.5), b = scene_pack(1, 0.5);
    const double dt = 2e-5, t1 = 0.3e-2, t2 = 0.7e-2;
    ADEM_OK_OR_FAIL(adem_integrator_run_until(a.it, t1, NULL, NULL));
    double ta = sc_stats(a.w).time;
    ck_assert_msg(ta <= t1 + 1e-9 * dt && ta > t1 - dt, "run_until(%g) ended at %.17g", t1, ta);
    ADEM_OK_OR_FAIL(adem_integrator_run_until(a.it, t2, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_until(b.it, t2, NULL, NULL));
    figures fa = measure(&a), fb = measure(&b);
    ck_assert_msg(fb.time <= t2 + 1e-9 * dt && fb.time > t2 - dt, "run_until(%g) ended at "
                  "%.17g", t2, fb.time);
    assert_same(&fb, &fa, "run_until(0.3e-2) then run_until(0.7e-2)");
    figures_free(&fa), figures_free(&fb);
    scene_free(&a), scene_free(&b);
}
END_TEST

/* A checkpoint of a world that never stepped (no lists, no forces yet), restored into the
 * same world after it ran: the run from it repeats bit for bit. */
START_TEST(test_restore_before_first_step)
{
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/s0.h5", dir);
    scene a = scene_pack(2, 0.5);
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, NULL, 0));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, 120, NULL, NULL));
    figures f1 = measure(&a);
    ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(a.w, a.it, path));
    ck_assert_int_eq(sc_stats(a.w).steps, 0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, 120, NULL, NULL));
    figures f2 = measure(&a);
    assert_same(&f1, &f2, "restored at step 0 into the same world");
    figures_free(&f1), figures_free(&f2);
    scene_free(&a);
    cleanup_dir(dir);
}
END_TEST

/* ---------------------------------------------------------------- extras and bad input */

START_TEST(test_extras_and_bad_input)
{
    char dir[64], path[128], other[160];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/x.h5", dir);
    scene a = scene_pack(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, 20, NULL, NULL));
    const double servo[3] = {1.5, -2.0, 1e300}, pass[1] = {42};
    adem_io_extra ex[3] = {{"servo", servo, 3}, {"pass", pass, 1}, {"empty", NULL, 0}};
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, ex, 3));
    double got[4] = {0};
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_io_checkpoint_extra_get(NULL, 0, &n, path, "servo"));
    ck_assert_uint_eq(n, 3);
    ADEM_OK_OR_FAIL(adem_io_checkpoint_extra_get(got, 4, &n, path, "servo"));
    ck_assert_msg(!memcmp(got, servo, sizeof servo), "extra 'servo' does not round-trip");
    ADEM_OK_OR_FAIL(adem_io_checkpoint_extra_get(got, 1, &n, path, "pass"));
    ck_assert(n == 1 && got[0] == 42.0);
    ADEM_OK_OR_FAIL(adem_io_checkpoint_extra_get(got, 0, &n, path, "empty"));
    ck_assert_uint_eq(n, 0);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_extra_get(got, 2, &n, path, "servo"), ADEM_ERR_CAPACITY,
                      "cap = 2");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_extra_get(got, 4, &n, path, "nope"), ADEM_ERR_RANGE,
                      "nope");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_extra_get(got, 4, NULL, path, "servo"), ADEM_ERR_NULL,
                      "count");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_extra_get(got, 4, &n, path, "a/b"), ADEM_ERR_INVALID,
                      "a/b");
    /* bad arguments of write */
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(NULL, a.w, a.it, NULL, 0), ADEM_ERR_NULL, "path");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, NULL, a.it, NULL, 0), ADEM_ERR_NULL,
                      "world");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, a.w, NULL, NULL, 0), ADEM_ERR_NULL, "it");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, a.w, a.it, NULL, 2), ADEM_ERR_NULL,
                      "extra");
    adem_io_extra bad[2] = {{"x/y", servo, 1}, {"servo", servo, 1}};
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, a.w, a.it, bad, 1), ADEM_ERR_INVALID,
                      "x/y");
    adem_io_extra twice[2] = {{"s", servo, 1}, {"s", servo, 1}};
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, a.w, a.it, twice, 2), ADEM_ERR_INVALID,
                      "repeats");
    adem_io_extra nodata[1] = {{"s", NULL, 2}};
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, a.w, a.it, nodata, 1), ADEM_ERR_NULL,
                      "extra[0].data");
    snprintf(other, sizeof other, "%s/no/such/folder/x.h5", dir);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(other, a.w, a.it, NULL, 0), ADEM_ERR_IO, "x.h5");
    scene b = scene_pack(1, 0.5);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_write(path, a.w, b.it, NULL, 0), ADEM_ERR_INVALID,
                      "another world");
    /* bad arguments of restore */
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(NULL, b.it, path), ADEM_ERR_NULL, "world");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, NULL, path), ADEM_ERR_NULL, "it");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, NULL), ADEM_ERR_NULL, "path");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, a.it, path), ADEM_ERR_INVALID,
                      "another world");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, other), ADEM_ERR_IO, "x.h5");
    /* a file that is not a checkpoint */
    snprintf(other, sizeof other, "%s/text.h5", dir);
    FILE *fp = fopen(other, "w");
    ck_assert(fp);
    fputs("not an HDF5 file\n", fp);
    fclose(fp);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, other), ADEM_ERR_FORMAT, "HDF5");
    /* a newer schema: refused with VERSION, the world untouched */
    uint64_t h0 = adem_world_state_hash(b.w);
    hid_t fid = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    ck_assert(fid >= 0);
    hid_t at = H5Aopen(fid, "schema_version", H5P_DEFAULT);
    int newer = ADEM_CHECKPOINT_SCHEMA_VERSION + 1;
    ck_assert(at >= 0 && H5Awrite(at, H5T_NATIVE_INT, &newer) >= 0);
    H5Aclose(at);
    H5Fclose(fid);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_VERSION,
                      "schema version 2");
    ADEM_ASSERT_FAILS(adem_io_checkpoint_extra_get(got, 4, &n, path, "servo"), ADEM_ERR_VERSION,
                      "schema");
    ck_assert(adem_world_state_hash(b.w) == h0);
    scene_free(&a), scene_free(&b);
    cleanup_dir(dir);
}
END_TEST

/* A checkpoint restored into a world of another make-up: ADEM_ERR_STATE naming what
 * differs, and the world left as it was. */
START_TEST(test_mismatched_world)
{
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/m.h5", dir);
    scene a = scene_pack(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, 30, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, NULL, 0));
    /* one ball more */
    scene b = scene_pack(1, 0.5);
    const double p[3] = {0.03, 0.03, 0.1};
    ADEM_OK_OR_FAIL(adem_world_add_ball(b.w, 0, p, 0.003, NULL));
    uint64_t h = adem_world_state_hash(b.w);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_STATE, "bodies");
    ck_assert(adem_world_state_hash(b.w) == h);
    ck_assert_int_eq(sc_stats(b.w).steps, 0);
    scene_free(&b);
    /* another friction */
    b = scene_pack(1, 0.4);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_STATE,
                      "contact model of materials (0, 0)");
    scene_free(&b);
    /* another integrator */
    b = scene_pack(1, 0.5);
    adem_integrator_destroy(b.it);
    b.it = sc_integrator(b.w, 2e-5, 0.2);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_STATE,
                      "local_damping");
    scene_free(&b);
    /* another scene altogether; and a fixture missing */
    b = scene_lattice(1, 0.5);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_STATE, "bodies");
    scene_free(&b);
    b = scene_cylinder(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, 3, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, b.w, b.it, NULL, 0));
    scene_free(&b);
    b = scene_cylinder(1, 0.5);
    ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(b.w, b.it, path)); /* (the same make-up) */
    scene_free(&b);
    /* a cylinder of another radius */
    cyl_radius = 0.016;
    b = scene_cylinder(1, 0.5);
    cyl_radius = 0.015;
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_STATE,
                      "shape of wall 1");
    scene_free(&b);
    /* the pack's checkpoint again, into a pack without its box */
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, NULL, 0));
    b = scene_pack(1, 0.5);
    adem_fixture_destroy(b.fx[0]);
    b.fx[0] = NULL;
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, path), ADEM_ERR_STATE, "fixtures");
    scene_free(&b);
    scene_free(&a);
    cleanup_dir(dir);
}
END_TEST

/* ---------------------------------------------------------------- damaged files */

static size_t file_size(const char *path)
{
    struct stat sb;
    ck_assert(stat(path, &sb) == 0);
    return (size_t)sb.st_size;
}

static unsigned char *slurp(const char *path, size_t *n)
{
    *n = file_size(path);
    unsigned char *b = malloc(*n);
    FILE *fp = fopen(path, "rb");
    ck_assert(b && fp && fread(b, 1, *n, fp) == *n);
    fclose(fp);
    return b;
}

static void spill(const char *path, const unsigned char *b, size_t n)
{
    FILE *fp = fopen(path, "wb");
    ck_assert(fp && fwrite(b, 1, n, fp) == n);
    fclose(fp);
}

/* The byte ranges of every dataset's chunks (the data region of the file). */
typedef struct extents {
    haddr_t off[4096];
    hsize_t len[4096];
    size_t n;
} extents;

static herr_t chunk_visit(hid_t g, const char *name, const H5L_info_t *info, void *user)
{
    (void)info;
    extents *e = user;
    hid_t o = H5Oopen(g, name, H5P_DEFAULT);
    if (o < 0) return -1;
    if (H5Iget_type(o) == H5I_DATASET) {
        hsize_t nch = 0;
        hid_t sp = H5Dget_space(o);
        H5Dget_num_chunks(o, sp, &nch);
        for (hsize_t c = 0; c < nch && e->n < 4096; ++c) {
            hsize_t coord[1];
            unsigned mask;
            haddr_t addr;
            hsize_t size;
            if (H5Dget_chunk_info(o, sp, c, coord, &mask, &addr, &size) >= 0 && size > 0)
                e->off[e->n] = addr, e->len[e->n] = size, e->n++;
        }
        H5Sclose(sp);
    }
    H5Oclose(o);
    return 0;
}

START_TEST(test_damaged_files)
{
    char dir[64], path[128], bad[140];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/d.h5", dir);
    snprintf(bad, sizeof bad, "%s/bad.h5", dir);
    const int64_t k = 40, n = 80;
    scene a = scene_pack(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, k, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, NULL, 0));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, n - k, NULL, NULL));
    const uint64_t want = adem_world_state_hash(a.w);
    scene_free(&a);
    size_t size;
    unsigned char *img = slurp(path, &size);
    /* the world that every damaged file is restored into: each failure must leave it as it
     * was (all or nothing) */
    scene b = scene_pack(1, 0.5);
    const uint64_t fresh = adem_world_state_hash(b.w);
    /* truncated */
    const double cuts[] = {0.0, 0.001, 0.1, 0.5, 0.9, 0.999};
    for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; ++c) {
        size_t len = (size_t)(cuts[c] * (double)size);
        spill(bad, img, len);
        adem_status st = adem_io_checkpoint_restore(b.w, b.it, bad);
        ck_assert_msg(st == ADEM_ERR_FORMAT, "truncated at %zu of %zu bytes: %s (%s)", len, size,
                      adem_status_name(st), adem_last_error());
        ck_assert(adem_world_state_hash(b.w) == fresh && sc_stats(b.w).steps == 0);
    }
    spill(bad, img, size - 1);
    ck_assert(adem_io_checkpoint_restore(b.w, b.it, bad) == ADEM_ERR_FORMAT);
    /* bytes flipped in the data region: a clean error, or (a flip the checksums cannot see)
     * a restore that continues identically */
    hid_t fid = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    ck_assert(fid >= 0);
    extents *ext = calloc(1, sizeof *ext);
    ck_assert(ext);
    H5Lvisit(fid, H5_INDEX_NAME, H5_ITER_INC, chunk_visit, ext);
    H5Fclose(fid);
    ck_assert_msg(ext->n > 50, "only %zu chunks found", ext->n);
    uint64_t rng = 2026;
    int errors = 0, identical = 0;
    for (int v = 0; v < 50; ++v) {
        unsigned char *copy = malloc(size);
        memcpy(copy, img, size);
        int flips = 1 + (int)(3 * sc_rand(&rng));
        for (int f = 0; f < flips; ++f) {
            size_t e = (size_t)(sc_rand(&rng) * (double)ext->n);
            size_t at = (size_t)ext->off[e] + (size_t)(sc_rand(&rng) * (double)ext->len[e]);
            if (at < size) copy[at] ^= (unsigned char)(1 + (int)(255 * sc_rand(&rng)));
        }
        spill(bad, copy, size);
        free(copy);
        adem_status st = adem_io_checkpoint_restore(b.w, b.it, bad);
        if (st == ADEM_OK) {
            ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, n - k, NULL, NULL));
            ck_assert_msg(adem_world_state_hash(b.w) == want,
                          "variant %d restored without error but continues differently", v);
            ++identical;
            scene_free(&b);
            b = scene_pack(1, 0.5);
        } else {
            ck_assert_msg(st == ADEM_ERR_FORMAT, "variant %d: %s (%s)", v, adem_status_name(st),
                          adem_last_error());
            ck_assert(adem_world_state_hash(b.w) == fresh && sc_stats(b.w).steps == 0);
            ++errors;
        }
    }
    sc_note("damaged files: 7 truncations refused; 50 flipped variants: %d clean errors, %d "
            "identical restores", errors, identical);
    /* the intact file still restores and continues identically */
    ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(b.w, b.it, path));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, n - k, NULL, NULL));
    ck_assert(adem_world_state_hash(b.w) == want);
    free(ext);
    free(img);
    scene_free(&b);
    cleanup_dir(dir);
}
END_TEST

/* Found by tests/fuzz (structure-aware edits): each edit must give ADEM_ERR_FORMAT and leave
 * the world as it was. A Burger's contact's flags of 2.25e307 were cast to int by the kernels
 * (UBSan); a 'format' attribute of two strings was read past its 64-byte buffer (ASan); a
 * pebble start of INT64_MIN overflowed the difference in a message (UBSan). */
static void edit_f64_all(const char *path, const char *ds, double v)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT), d = H5Dopen2(f, ds, H5P_DEFAULT);
    hid_t sp = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    ck_assert(d >= 0 && n > 0);
    double *b = malloc((size_t)n * sizeof *b);
    for (hssize_t i = 0; i < n; ++i) b[i] = v;
    ck_assert(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, b) >= 0);
    free(b);
    H5Sclose(sp), H5Dclose(d), H5Fclose(f);
}

/* b[0] = v and b[1] one more than it was */
static void edit_i64_first(const char *path, const char *ds, int64_t v)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT), d = H5Dopen2(f, ds, H5P_DEFAULT);
    hid_t sp = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    ck_assert(d >= 0 && n > 1);
    int64_t *b = malloc((size_t)n * sizeof *b);
    ck_assert(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, b) >= 0);
    b[0] = v, b[1] += 1;
    ck_assert(H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, b) >= 0);
    free(b);
    H5Sclose(sp), H5Dclose(d), H5Fclose(f);
}

static void edit_format_array(const char *path)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    H5Adelete(f, "format");
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, 60);
    hsize_t two = 2;
    hid_t sp = H5Screate_simple(1, &two, NULL), a = H5Acreate2(f, "format", t, sp, H5P_DEFAULT,
                                                               H5P_DEFAULT);
    char v[120];
    memset(v, 'x', sizeof v);
    ck_assert(a >= 0 && H5Awrite(a, t, v) >= 0);
    H5Aclose(a), H5Sclose(sp), H5Tclose(t), H5Fclose(f);
}

static void copy_path(const char *from, const char *to)
{
    size_t n;
    unsigned char *b = slurp(from, &n);
    spill(to, b, n);
    free(b);
}

START_TEST(test_fuzz_findings)
{
    char dir[64], good[128], bad[140], good2[140];
    make_dir(dir, sizeof dir);
    snprintf(good, sizeof good, "%s/g.h5", dir);
    snprintf(good2, sizeof good2, "%s/g2.h5", dir);
    snprintf(bad, sizeof bad, "%s/bad.h5", dir);
    scene a = scene_lattice(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, 20, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(good, a.w, a.it, NULL, 0));
    scene_free(&a);
    scene p = scene_pack(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(p.it, 5, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(good2, p.w, p.it, NULL, 0));
    scene_free(&p);
    scene b = scene_lattice(1, 0.5), c = scene_pack(1, 0.5);
    const uint64_t fb = adem_world_state_hash(b.w), fc = adem_world_state_hash(c.w);

    copy_path(good, bad);
    edit_f64_all(bad, "bp/state", 2.24712e307);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, bad), ADEM_ERR_FORMAT,
                      "'bp/state' holds a burgers state");
    ck_assert(adem_world_state_hash(b.w) == fb);

    copy_path(good, bad);
    edit_format_array(bad);
    ADEM_ASSERT_FAILS(adem_io_checkpoint_restore(b.w, b.it, bad), ADEM_ERR_FORMAT,
                      "not an asphaltdem checkpoint");
    ck_assert(adem_world_state_hash(b.w) == fb);

    copy_path(good2, bad);
    edit_i64_first(bad, "world/peb_start", INT64_MIN);
    adem_status st = adem_io_checkpoint_restore(c.w, c.it, bad);
    ck_assert_msg(st == ADEM_ERR_FORMAT || st == ADEM_ERR_STATE, "%s: %s", adem_status_name(st),
                  adem_last_error());
    ck_assert(adem_test_contains(adem_last_error(), "adem_io_checkpoint_restore"));
    ck_assert(adem_world_state_hash(c.w) == fc);
    /* the intact files restore */
    ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(b.w, b.it, good));
    ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(c.w, c.it, good2));
    scene_free(&b);
    scene_free(&c);
    cleanup_dir(dir);
}
END_TEST

/* ---------------------------------------------------------------- crash safety */

static double wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}


static int count_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    ck_assert(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) n += strstr(e->d_name, ".tmp.") != NULL;
    closedir(d);
    return n;
}

/* A child writes checkpoints in a loop (each with its round number as an extra) and is
 * killed with SIGKILL after a random delay, 50 times: the checkpoint at the path always
 * restores whole, its round never goes back, and the temporaries of the killed writers are
 * gone after the next write. */
START_TEST(test_killed_writer)
{
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/k.h5", dir);
    scene a = scene_pack(1, 0.5);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(a.it, 10, NULL, NULL));
    double round = 0.0;
    adem_io_extra ex = {"round", &round, 1};
    double t0 = wall_time();
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, &ex, 1));
    /* the kills fall from 0.3 to 3 writes' time after the fork (a write takes some ms here,
     * several times that under ASan): inside writes, and after some that completed */
    const double t_write = wall_time() - t0;
    const uint64_t h = adem_world_state_hash(a.w);
    scene b = scene_pack(1, 0.5);
    uint64_t rng = 99;
    double last = 0.0;
    int stale_seen = 0, mid_write = 0;
    for (int kill_no = 0; kill_no < 50; ++kill_no) {
        fflush(stdout);
        pid_t pid = fork();
        ck_assert(pid >= 0);
        if (pid == 0) {
            /* the child: no OpenMP, only writes (the world was built by the parent) */
            for (int q = 1;; ++q) {
                round = 1000.0 * (kill_no + 1) + q;
                if (adem_io_checkpoint_write(path, a.w, a.it, &ex, 1)) _exit(3);
            }
        }
        double delay = t_write * (0.3 + 2.7 * sc_rand(&rng));
        struct timespec ts = {(time_t)delay, (long)(1e9 * (delay - floor(delay)))};
        nanosleep(&ts, NULL);
        kill(pid, SIGKILL);
        int status = 0;
        ck_assert(waitpid(pid, &status, 0) == pid);
        ck_assert_msg(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL,
                      "kill %d: the writer ended otherwise (status %d)", kill_no, status);
        int tmp = count_temporaries(dir);
        stale_seen += tmp > 0;
        /* the previous good checkpoint restores, whole */
        double got = -1.0;
        size_t cnt = 0;
        ADEM_OK_OR_FAIL(adem_io_checkpoint_extra_get(&got, 1, &cnt, path, "round"));
        ck_assert_msg(got >= last, "kill %d: round %g after %g", kill_no, got, last);
        mid_write += got == last;
        last = got;
        ck_assert_msg(count_temporaries(dir) == 0, "kill %d: a stale temporary survived the "
                      "next open", kill_no);
        if (kill_no % 10 == 0) {
            ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(b.w, b.it, path));
            ck_assert(adem_world_state_hash(b.w) == h);
        }
    }
    ck_assert_msg(last > 0.0, "no writer ever completed a checkpoint");
    /* a stale temporary of a dead process is removed at the next save too */
    char stale[160];
    snprintf(stale, sizeof stale, "%s.tmp.%d", path, 999999999);
    FILE *fp = fopen(stale, "w");
    ck_assert(fp);
    fclose(fp);
    ck_assert_int_eq(count_temporaries(dir), 1);
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, a.w, a.it, &ex, 1));
    ck_assert_int_eq(count_temporaries(dir), 0);
    sc_note("killed writer (a write takes %.1f ms): 50 kills survived, %d left a temporary "
            "(removed at the next open), %d fell before the child's first complete write, last "
            "round %g", 1e3 * t_write, stale_seen, mid_write, last);
    scene_free(&a), scene_free(&b);
    cleanup_dir(dir);
}
END_TEST

/* The cost of a checkpoint of 10 000 balls in contact (the figures quoted in the review). */
START_TEST(test_size_and_time)
{
    char dir[64], path[128];
    make_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/big.h5", dir);
    adem_world *w = new_world(1, -9.81);
    int32_t m = sc_material(w, 2650.0);
    sc_assign(w, m, m, sc_linear(1e5, 4e4, 0.5, 0.2));
    double *pos = malloc(3 * 10000 * sizeof *pos), *rad = malloc(10000 * sizeof *rad);
    for (int q = 0; q < 10000; ++q) {
        int i = q % 25, j = (q / 25) % 20, k = q / 500;
        pos[3 * q] = 0.0021 * i, pos[3 * q + 1] = 0.0021 * j, pos[3 * q + 2] = 0.0021 * k;
        rad[q] = 0.00106;
    }
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, m, 10000, pos, rad, NULL));
    free(pos), free(rad);
    adem_integrator *it = sc_integrator(w, 1e-6, 0.0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 5, NULL, NULL));
    double t0 = wall_time();
    ADEM_OK_OR_FAIL(adem_io_checkpoint_write(path, w, it, NULL, 0));
    double t1 = wall_time();
    ADEM_OK_OR_FAIL(adem_io_checkpoint_restore(w, it, path));
    double t2 = wall_time();
    size_t nc = 0;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &nc));
    sc_note("10k balls, %zu contacts: checkpoint %zu bytes, write %.3f s, restore %.3f s",
            nc, file_size(path), t1 - t0, t2 - t1);
    ck_assert(nc > 10000);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    cleanup_dir(dir);
}
END_TEST

Suite *io_suite(void)
{
    Suite *s = suite_create("io");
    struct {
        const char *name;
        const TTest *fn;
    } cases[] = {
        {"continue_pack", test_continue_pack},
        {"continue_lattice", test_continue_lattice},
        {"continue_cylinder", test_continue_cylinder},
        {"continue_periodic", test_continue_periodic},
        {"run_until_pieces", test_run_until_pieces},
        {"restore_before_first_step", test_restore_before_first_step},
        {"extras_and_bad_input", test_extras_and_bad_input},
        {"mismatched_world", test_mismatched_world},
        {"damaged_files", test_damaged_files},
        {"fuzz_findings", test_fuzz_findings},
        {"killed_writer", test_killed_writer},
        {"size_and_time", test_size_and_time},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        TCase *tc = tcase_create(cases[k].name);
        tcase_set_timeout(tc, 120);
        tcase_add_test(tc, cases[k].fn);
        suite_add_tcase(s, tc);
    }
    return s;
}
