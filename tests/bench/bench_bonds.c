/* Benchmark of bonding a specimen in a world: the default AC13 slab (300 x 300 x 50 mm) and
 * its default plane section (the x-z section at mid-y). For each:
 *  - before: the bodies added, then adem_world_bond_contacts for (mastic, mastic) and
 *    (mastic, aggregate) at bond_gap_ratio x r on the neighbour list of the grid search that
 *    the library had before the fine search (the grid sized by the largest pebble; forced
 *    here through the broadphase's private switch), skin 1.2 x the gap (the automatic skin
 *    is smaller than the gap: the call refuses it);
 *  - after: adem_specimen_add_to_world, which adds the bodies and makes the specimen's own
 *    bonds (adem_world_bonds_add), on the default search and the automatic skin;
 *  - the two bond sets compared as body pairs, and the mastic's connectivity
 *    (adem_specimen_connectivity_get).
 * With --wheel instead only the connectivity of the wheel tracking test's default specimen (its plane
 * section of the generated 300 x 60 x 50 mm box, adem_wheel_tracking_create with the default
 * def, seed 1, read back with adem_wheel_tracking_specimen_get).
 * Times are wall-clock seconds on `threads` world threads, and the process's CPU seconds (on
 * a shared host the wall clock of a one-thread run includes what other processes took).
 *
 *   bench-bonds [threads] [--load slab.h5] [--no-before] [--wheel]   threads 0 = OpenMP's
 *                                                                     default */
#include <asphaltdem/asphaltdem.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "world/world_priv.h"

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* CPU time of the process (all threads), s: on a shared host the wall clock of a one-thread
 * run includes the time the other processes took the core */
static double cpu(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

#define CK(call)                                                                                   \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "%s:%d: %s: %s\n", __FILE__, __LINE__, adem_status_name(st_),          \
                    adem_last_error());                                                            \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

typedef struct body_pair {
    int64_t a, b;
} body_pair;

static int cmp_pair(const void *x, const void *y)
{
    const body_pair *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

/* A world around the specimen: aggregate and mastic materials, Burger's models for the
 * bonds, a linear one between aggregates. skin 0: automatic. */
static adem_world *world_for(const adem_specimen *s, int threads, double skin, int32_t *ma,
                             int32_t *mm)
{
    double lo[3], hi[3];
    CK(adem_specimen_bounds(s, lo, hi));
    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int k = 0; k < 3; ++k) wd.lo[k] = lo[k] - 0.01, wd.hi[k] = hi[k] + 0.01;
    wd.threads = threads;
    wd.skin = skin;
    adem_world *w = NULL;
    CK(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    CK(adem_world_add_material(w, &md, ma));
    CK(adem_world_add_material(w, &md, mm));
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_contact_model *b = NULL, *l = NULL;
    CK(adem_contact_model_burgers_create(&b, &bd));
    CK(adem_contact_model_linear_create(&l, &ld));
    CK(adem_world_set_contact_model(w, *mm, *mm, b));
    CK(adem_world_set_contact_model(w, *mm, *ma, b));
    CK(adem_world_set_contact_model(w, *ma, *ma, l));
    adem_contact_model_destroy(b);
    adem_contact_model_destroy(l);
    return w;
}

/* The bonded contacts as sorted body pairs, after one step of 1e-12 s (the contact list of
 * the world is read through the public API). */
static body_pair *bonds_of(adem_world *w, size_t *n)
{
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-12;
    adem_integrator *it = NULL;
    CK(adem_integrator_create(&it, w, &id));
    CK(adem_integrator_run_steps(it, 1, NULL, NULL));
    size_t nc = 0;
    CK(adem_world_get_contacts(w, NULL, 0, &nc));
    adem_contact_info *ci = malloc((nc + 1) * sizeof *ci);
    body_pair *p = malloc((nc + 1) * sizeof *p);
    if (!ci || !p) exit(1);
    CK(adem_world_get_contacts(w, ci, nc, &nc));
    size_t m = 0;
    for (size_t k = 0; k < nc; ++k)
        if (ci[k].bond == 1) {
            int64_t a = ci[k].body[0], b = ci[k].body[1];
            p[m].a = a < b ? a : b, p[m].b = a < b ? b : a;
            ++m;
        }
    qsort(p, m, sizeof *p, cmp_pair);
    free(ci);
    adem_integrator_destroy(it);
    *n = m;
    return p;
}

/* The specimen's bodies as add_to_world adds them: one clump def per aggregate (pointing
 * into pp, pr), the mastic balls' centres and radii. */
typedef struct bodies {
    int64_t na, nm;
    double *pp, *pr, *mp, *mr;
    int64_t *off;
    adem_clump_def *cd;
} bodies;

static bodies bodies_of(const adem_specimen *s, int32_t ma)
{
    adem_specimen_def d;
    CK(adem_specimen_get_def(s, &d));
    bodies b;
    size_t np = 0, nmb = 0;
    CK(adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np));
    b.na = adem_specimen_aggregate_count(s), b.nm = adem_specimen_mastic_count(s);
    b.pp = malloc((3 * np + 1) * sizeof *b.pp), b.pr = malloc((np + 1) * sizeof *b.pr);
    b.mp = malloc((3 * (size_t)b.nm + 1) * sizeof *b.mp);
    b.mr = malloc(((size_t)b.nm + 1) * sizeof *b.mr);
    b.off = malloc(((size_t)b.na + 1) * sizeof *b.off);
    b.cd = malloc(((size_t)b.na + 1) * sizeof *b.cd);
    if (!b.pp || !b.pr || !b.mp || !b.mr || !b.off || !b.cd) exit(1);
    CK(adem_specimen_get_pebbles(s, b.pp, b.pr, NULL, np, &np));
    CK(adem_specimen_get_pebble_offsets(s, b.off, (size_t)b.na + 1));
    CK(adem_specimen_get_mastic(s, b.mp, (size_t)b.nm, &nmb));
    for (int64_t a = 0; a < b.na; ++a) {
        adem_clump_def_init(&b.cd[a]);
        b.cd[a].material = ma, b.cd[a].n_pebbles = (size_t)(b.off[a + 1] - b.off[a]);
        b.cd[a].pebble_pos = b.pp + 3 * b.off[a], b.cd[a].pebble_radius = b.pr + b.off[a];
        b.cd[a].resolution = d.clump_resolution;
    }
    for (int64_t i = 0; i < b.nm; ++i) b.mr[i] = adem_specimen_mastic_radius(s);
    return b;
}

static void bodies_free(bodies *b)
{
    free(b->pp), free(b->pr), free(b->mp), free(b->mr), free(b->off), free(b->cd);
}

/* The mastic's connectivity through the specimen's bonds. */
static void print_connectivity(const char *name, const adem_specimen *s)
{
    adem_specimen_connectivity c;
    CK(adem_specimen_connectivity_get(&c, s));
    printf("%-8s mastic-mastic bonds: largest cluster %lld of %lld balls = %.2f %% (%lld "
           "clusters, %lld balls without one); %lld of %lld aggregates bonded to it (%lld without "
           "a mastic-aggregate bond); whole bond graph %.2f %% of the balls, %lld aggregates\n",
           name, (long long)c.largest_cluster, (long long)c.mastic_balls,
           100 * c.largest_cluster_fraction, (long long)c.clusters, (long long)c.isolated_balls,
           (long long)c.aggregates_joined, (long long)c.aggregates,
           (long long)c.aggregates_unbonded, 100 * c.joint_cluster_fraction,
           (long long)c.joint_cluster_aggregates);
    fflush(stdout);
}

static void run(const char *name, adem_specimen *s, int threads, int before)
{
    adem_specimen_def d;
    CK(adem_specimen_get_def(s, &d));
    const double r = adem_specimen_mastic_radius(s), gap = d.bond_gap_ratio * r;
    int32_t ma, mm;
    double t_old = -1.0, t_old_bodies = -1.0, c_old = -1.0;
    int64_t n_old = -1;
    body_pair *A = NULL;
    size_t nA = 0;
    if (before) {
        adem_world *w = world_for(s, threads, 1.2 * gap, &ma, &mm);
        bp_set_search(w->bp, BP_SEARCH_GRID);
        /* the bodies as add_to_world adds them, one clump at a time as before */
        bodies bb = bodies_of(s, ma);
        double t0 = now();
        for (int64_t a = 0; a < bb.na; ++a) CK(adem_world_add_clump(w, &bb.cd[a], NULL));
        CK(adem_world_add_balls(w, mm, (size_t)bb.nm, bb.mp, bb.mr, NULL));
        double t1 = now(), c1 = cpu();
        int64_t n1 = 0, n2 = 0;
        CK(adem_world_bond_contacts(w, mm, mm, gap, &n1));
        CK(adem_world_bond_contacts(w, mm, ma, gap, &n2));
        t_old = now() - t1, t_old_bodies = t1 - t0, n_old = n1 + n2, c_old = cpu() - c1;
        A = bonds_of(w, &nA);
        bodies_free(&bb);
        adem_world_destroy(w);
    }
    /* the bodies alone as add_to_world adds them (adem_world_add_clumps, add_balls): the
     * part of add_to_world that is not bonding */
    double c_bodies = 0.0;
    {
        adem_world *w = world_for(s, threads, 0.0, &ma, &mm);
        bodies bb = bodies_of(s, ma);
        double c0 = cpu();
        CK(adem_world_add_clumps(NULL, w, bb.cd, (size_t)bb.na));
        CK(adem_world_add_balls(w, mm, (size_t)bb.nm, bb.mp, bb.mr, NULL));
        c_bodies = cpu() - c0;
        bodies_free(&bb);
        adem_world_destroy(w);
    }
    adem_world *w = world_for(s, threads, 0.0, &ma, &mm);
    double t0 = now(), c0 = cpu();
    CK(adem_specimen_add_to_world(s, w, ma, mm, NULL));
    double t_new = now() - t0, c_new = cpu() - c0;
    int64_t n_new = 0;
    CK(adem_world_bond_counts(w, &n_new, NULL));
    size_t nB = 0;
    body_pair *B = bonds_of(w, &nB);
    adem_world_destroy(w);
    size_t only_old = 0, only_new = 0;
    if (before)
        for (size_t i = 0, j = 0; i < nA || j < nB;) {
            int c = i == nA ? 1 : j == nB ? -1 : cmp_pair(&A[i], &B[j]);
            if (c == 0) ++i, ++j;
            else if (c < 0) ++only_old, ++i;
            else ++only_new, ++j;
        }
    printf("%-8s spheres %8lld  before: bodies %6.2f s, bond_contacts x2 %7.2f s (cpu %7.2f s), "
           "%8lld bonds | after: add_to_world %6.2f s (cpu %6.2f s: bodies %.2f, bonds %.2f), "
           "%8lld bonds (specimen %lld) | only before %zu, only after %zu\n",
           name, (long long)(adem_specimen_pebble_count(s) + adem_specimen_mastic_count(s)),
           t_old_bodies, t_old, c_old, (long long)n_old, t_new, c_new, c_bodies,
           c_new - c_bodies, (long long)n_new,
           (long long)adem_specimen_bond_count(s), only_old, only_new);
    print_connectivity(name, s);
    free(A), free(B);
}

int main(int argc, char **argv)
{
    int threads = 0, before = 1, wheel = 0;
    const char *load = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--load") && i + 1 < argc) load = argv[++i];
        else if (!strcmp(argv[i], "--no-before")) before = 0;
        else if (!strcmp(argv[i], "--wheel")) wheel = 1;
        else threads = atoi(argv[i]);
    }
    if (wheel) {
        adem_wheel_tracking_def wd;
        adem_wheel_tracking_def_init(&wd);
        wd.threads = threads;
        adem_wheel_tracking *wt = NULL;
        const adem_specimen *ws = NULL;
        double t0 = now();
        CK(adem_wheel_tracking_create(&wt, &wd));
        CK(adem_wheel_tracking_specimen_get(&ws, wt));
        printf("wheel tracking test built in %.1f s: its section, %lld mastic balls, %lld "
               "aggregates, %lld bonds\n",
               now() - t0, (long long)adem_specimen_mastic_count(ws),
               (long long)adem_specimen_aggregate_count(ws), (long long)adem_specimen_bond_count(ws));
        print_connectivity("wheel", ws);
        adem_wheel_tracking_destroy(wt);
        return 0;
    }
    adem_specimen *slab = NULL;
    double t0 = now();
    if (load) {
        CK(adem_specimen_load(&slab, load));
    } else {
        adem_specimen_def d;
        adem_specimen_def_init(&d);
        d.threads = threads;
        CK(adem_specimen_generate(&slab, &d));
    }
    printf("slab %s in %.1f s\n", load ? "loaded" : "generated", now() - t0);
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    adem_specimen *sec = NULL;
    CK(adem_specimen_plane_section_create(&sec, slab, &pd));
    run("section", sec, threads, before);
    run("slab", slab, threads, before);
    adem_specimen_destroy(sec);
    adem_specimen_destroy(slab);
    return 0;
}
