/* A specimen's bonds in a world and the mastic's connectivity through them (specimen.h):
 * adem_specimen_add_to_world makes exactly the specimen's bonds (adem_specimen_get_bonds) as
 * Burger's bonds, with the world's automatic skin too (smaller than the bond reach), and
 * refuses a world without the models they need before adding anything;
 * adem_specimen_connectivity_get agrees with a breadth-first search over the bond list and,
 * on a plane section, with the section statistics' own cluster count. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

Suite *specimen_bonds_suite(void);

static adem_specimen *g_box; /* 30 x 30 x 25 mm AC13 with mastic */

static void setup(void)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    d.mould = ADEM_MOULD_BOX;
    d.mould_size[0] = 0.03, d.mould_size[1] = 0.03, d.mould_size[2] = 0.025;
    d.pebble_max = 8;
    d.threads = 1; /* (an unchecked fixture runs in the parent before Check forks: an OpenMP
                    * thread pool made there would hang libgomp in the children) */
    adem_specimen_generate(&g_box, &d);
}

static void teardown(void)
{
    adem_specimen_destroy(g_box);
    g_box = NULL;
}

typedef struct body_pair {
    int64_t a, b;
} body_pair;

static int cmp_pair(const void *x, const void *y)
{
    const body_pair *p = x, *q = y;
    if (p->a != q->a) return p->a < q->a ? -1 : 1;
    return (p->b > q->b) - (p->b < q->b);
}

/* A world around the specimen with aggregate and mastic materials; `models`: 0 none, 1 the
 * mastic-mastic Burger's model only, 2 a linear mastic-aggregate model beside it, 3 both
 * Burger's models (and a linear aggregate-aggregate one). */
static adem_world *world_for(const adem_specimen *s, int models, int32_t *ma, int32_t *mm)
{
    double lo[3], hi[3];
    ADEM_OK_OR_FAIL(adem_specimen_bounds(s, lo, hi));
    adem_world_def wd;
    adem_world_def_init(&wd); /* automatic skin: 0.1 x the smallest diameter */
    for (int k = 0; k < 3; ++k) wd.lo[k] = lo[k] - 0.005, wd.hi[k] = hi[k] + 0.005;
    wd.gravity[2] = 0.0;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, ma));
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, mm));
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_contact_model *bm = NULL, *lm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&bm, &bd));
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lm, &ld));
    if (models >= 1) ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, *mm, *mm, bm));
    if (models == 2) ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, *mm, *ma, lm));
    if (models == 3) {
        ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, *mm, *ma, bm));
        ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, *ma, *ma, lm));
    }
    adem_contact_model_destroy(bm);
    adem_contact_model_destroy(lm);
    return w;
}

START_TEST(test_add_to_world_bonds)
{
    adem_specimen *s = g_box;
    ck_assert_ptr_nonnull(s);
    size_t nb = 0;
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, NULL, NULL, NULL, 0, &nb));
    adem_specimen_stats st;
    ADEM_OK_OR_FAIL(adem_specimen_stats_get(s, &st));
    ck_assert_msg(st.bonds_mastic_mastic > 100 && st.bonds_mastic_aggregate > 100,
                  "a specimen with few bonds (%lld, %lld) proves little",
                  (long long)st.bonds_mastic_mastic, (long long)st.bonds_mastic_aggregate);
    /* without the models the bonds need: refused before anything is added */
    int32_t ma, mm;
    for (int models = 0; models <= 2; ++models) {
        adem_world *w = world_for(s, models, &ma, &mm);
        ADEM_ASSERT_FAILS(adem_specimen_add_to_world(s, w, ma, mm, NULL), ADEM_ERR_STATE,
                          models ? "mastic-aggregate bonds need a Burger's model for materials "
                                   "(1, 0)"
                                 : "mastic-mastic bonds need a Burger's model for materials "
                                   "(1, 1)");
        ck_assert_int_eq(adem_world_body_count(w), 0);
        adem_world_destroy(w);
    }
    /* with them: exactly the specimen's bonds, whatever the skin */
    adem_world *w = world_for(s, 3, &ma, &mm);
    int64_t first = -1;
    ADEM_OK_OR_FAIL(adem_specimen_add_to_world(s, w, ma, mm, &first));
    ck_assert_int_eq(first, 0);
    int64_t intact = -1, broken = -1;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &intact, &broken));
    ck_assert_int_eq(intact, (int64_t)nb);
    ck_assert_int_eq(broken, 0);
    /* the bonded contacts, by body pair (an aggregate may hold a ball by several pebbles),
     * against the specimen's list; read after one step of 1e-12 s (nothing moves) */
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-12;
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
    size_t nc = 0;
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, NULL, 0, &nc));
    adem_contact_info *ci = malloc((nc + 1) * sizeof *ci);
    ADEM_OK_OR_FAIL(adem_world_get_contacts(w, ci, nc, &nc));
    body_pair *got = malloc((nc + 1) * sizeof *got), *want = malloc((nb + 1) * sizeof *want);
    size_t ng = 0;
    for (size_t k = 0; k < nc; ++k) {
        if (ci[k].bond != 1) continue;
        int64_t a = ci[k].body[0] - first, b = ci[k].body[1] - first;
        got[ng].a = a < b ? a : b, got[ng].b = a < b ? b : a;
        ++ng;
    }
    int64_t *bb = malloc((2 * nb + 1) * sizeof *bb);
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, bb, NULL, NULL, nb, NULL));
    for (size_t k = 0; k < nb; ++k) want[k].a = bb[2 * k], want[k].b = bb[2 * k + 1];
    qsort(got, ng, sizeof *got, cmp_pair);
    qsort(want, nb, sizeof *want, cmp_pair);
    ck_assert_int_eq(ng, nb);
    for (size_t k = 0; k < nb; ++k)
        ck_assert_msg(got[k].a == want[k].a && got[k].b == want[k].b,
                      "bond %zu: the world bonds bodies (%lld, %lld), the specimen (%lld, %lld)",
                      k, (long long)got[k].a, (long long)got[k].b, (long long)want[k].a,
                      (long long)want[k].b);
    /* the same pairs again: all bonded already */
    int64_t *ids = malloc((2 * nb + 1) * sizeof *ids), again = -1;
    size_t np = 0;
    ADEM_OK_OR_FAIL(adem_specimen_get_pebbles(s, NULL, NULL, NULL, 0, &np));
    int32_t *peb = malloc((2 * nb + 1) * sizeof *peb);
    int64_t na = adem_specimen_aggregate_count(s);
    int64_t *off = malloc(((size_t)na + 1) * sizeof *off);
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, NULL, peb, NULL, nb, NULL));
    ADEM_OK_OR_FAIL(adem_specimen_get_pebble_offsets(s, off, (size_t)na + 1));
    for (size_t k = 0; k < 2 * nb; ++k)
        ids[k] = bb[k] < na ? off[bb[k]] + peb[k] : (int64_t)np + bb[k] - na;
    ADEM_OK_OR_FAIL(adem_world_bonds_add(&again, w, ids, nb));
    ck_assert_int_eq(again, 0);
    free(ids), free(peb), free(off), free(bb), free(got), free(want), free(ci);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* Independent figures: breadth-first search over the bond list. */
typedef struct graph {
    int64_t n;
    int64_t *start, *adj;
} graph;

/* mm_only: mastic-mastic bonds only; else every bond (bodies: aggregates, then balls) */
static graph graph_of(const adem_specimen *s, int mm_only)
{
    size_t nb = 0;
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, NULL, NULL, NULL, 0, &nb));
    int64_t *bb = malloc((2 * nb + 1) * sizeof *bb);
    int32_t *bt = malloc((nb + 1) * sizeof *bt);
    ADEM_OK_OR_FAIL(adem_specimen_get_bonds(s, bb, NULL, bt, nb, NULL));
    graph g;
    g.n = adem_specimen_aggregate_count(s) + adem_specimen_mastic_count(s);
    g.start = calloc((size_t)g.n + 1, sizeof *g.start);
    g.adj = malloc((2 * nb + 1) * sizeof *g.adj);
    for (size_t k = 0; k < nb; ++k)
        if (!mm_only || bt[k] == ADEM_BOND_MASTIC_MASTIC) ++g.start[bb[2 * k] + 1], ++g.start[bb[2 * k + 1] + 1];
    for (int64_t i = 0; i < g.n; ++i) g.start[i + 1] += g.start[i];
    int64_t *fill = malloc(((size_t)g.n + 1) * sizeof *fill);
    memcpy(fill, g.start, (size_t)g.n * sizeof *fill);
    for (size_t k = 0; k < nb; ++k)
        if (!mm_only || bt[k] == ADEM_BOND_MASTIC_MASTIC) {
            g.adj[fill[bb[2 * k]]++] = bb[2 * k + 1];
            g.adj[fill[bb[2 * k + 1]]++] = bb[2 * k];
        }
    free(fill), free(bb), free(bt);
    return g;
}

/* Labels the components (label[i] = component number); returns their count. */
static int64_t components(const graph *g, int64_t *label)
{
    int64_t *queue = malloc(((size_t)g->n + 1) * sizeof *queue), nl = 0;
    for (int64_t i = 0; i < g->n; ++i) label[i] = -1;
    for (int64_t i = 0; i < g->n; ++i) {
        if (label[i] >= 0) continue;
        int64_t h = 0, t = 0;
        queue[t++] = i, label[i] = nl;
        while (h < t) {
            int64_t u = queue[h++];
            for (int64_t e = g->start[u]; e < g->start[u + 1]; ++e)
                if (label[g->adj[e]] < 0) label[g->adj[e]] = nl, queue[t++] = g->adj[e];
        }
        ++nl;
    }
    free(queue);
    return nl;
}

/* The figures, with ADEM_TEST_VERBOSE set. */
static void note(const char *what, const adem_specimen_connectivity *c)
{
    if (!getenv("ADEM_TEST_VERBOSE")) return;
    printf("connectivity, %s: %lld balls, %lld clusters, largest %lld (%.1f %%), %lld isolated; "
           "%lld of %lld aggregates joined to it, %lld unbonded; whole bond graph %.1f %% of "
           "the balls and %lld aggregates\n",
           what, (long long)c->mastic_balls, (long long)c->clusters, (long long)c->largest_cluster,
           100 * c->largest_cluster_fraction, (long long)c->isolated_balls,
           (long long)c->aggregates_joined, (long long)c->aggregates,
           (long long)c->aggregates_unbonded, 100 * c->joint_cluster_fraction,
           (long long)c->joint_cluster_aggregates);
}

static void check_connectivity(const adem_specimen *s, const char *what)
{
    adem_specimen_connectivity c;
    ADEM_OK_OR_FAIL(adem_specimen_connectivity_get(&c, s));
    const int64_t na = adem_specimen_aggregate_count(s), nm = adem_specimen_mastic_count(s);
    ck_assert_int_eq(c.aggregates, na);
    ck_assert_int_eq(c.mastic_balls, nm);
    int64_t *label = malloc(((size_t)(na + nm) + 1) * sizeof *label);
    int64_t *size = calloc((size_t)(na + nm) + 1, sizeof *size);
    /* mastic-mastic clusters: the aggregates are components of their own here */
    graph g = graph_of(s, 1);
    int64_t ncomp = components(&g, label), isolated = 0;
    for (int64_t i = na; i < na + nm; ++i) {
        ++size[label[i]];
        isolated += g.start[i + 1] == g.start[i];
    }
    int64_t best = -1;
    for (int64_t q = 0; q < ncomp; ++q)
        if (size[q] > 0 && (best < 0 || size[q] > size[best])) best = q;
    ck_assert_int_eq(c.clusters, ncomp - na);
    ck_assert_int_eq(c.isolated_balls, isolated);
    ck_assert_int_eq(c.largest_cluster, size[best]);
    ck_assert(c.largest_cluster_fraction == (double)size[best] / (double)nm);
    /* aggregates bonded to that cluster, and to none */
    graph all = graph_of(s, 0);
    int64_t joined = 0, unbonded = 0;
    for (int64_t a = 0; a < na; ++a) {
        int any = 0, in = 0;
        for (int64_t e = all.start[a]; e < all.start[a + 1]; ++e)
            any = 1, in |= label[all.adj[e]] == best;
        joined += in, unbonded += !any;
    }
    ck_assert_int_eq(c.aggregates_joined, joined);
    ck_assert_int_eq(c.aggregates_unbonded, unbonded);
    /* the whole bond graph */
    int64_t nall = components(&all, label);
    memset(size, 0, (size_t)(na + nm) * sizeof *size);
    for (int64_t i = na; i < na + nm; ++i) ++size[label[i]];
    best = -1;
    for (int64_t q = 0; q < nall; ++q)
        if (size[q] > 0 && (best < 0 || size[q] > size[best])) best = q;
    int64_t in_agg = 0;
    for (int64_t a = 0; a < na; ++a) in_agg += label[a] == best;
    ck_assert(c.joint_cluster_fraction == (double)size[best] / (double)nm);
    ck_assert_int_eq(c.joint_cluster_aggregates, in_agg);
    note(what, &c);
    free(g.start), free(g.adj), free(all.start), free(all.adj), free(label), free(size);
}

START_TEST(test_connectivity)
{
    ck_assert_ptr_nonnull(g_box);
    check_connectivity(g_box, "box 30 x 30 x 25 mm");
    /* a plane section of it: the section statistics count the same cluster their own way */
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.normal_axis = 1;
    adem_specimen *p = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_create(&p, g_box, &pd));
    check_connectivity(p, "its plane section");
    adem_specimen_connectivity c;
    ADEM_OK_OR_FAIL(adem_specimen_connectivity_get(&c, p));
    adem_plane_section_stats ps;
    ADEM_OK_OR_FAIL(adem_specimen_plane_section_stats_get(&ps, p));
    ADEM_ASSERT_REL(c.joint_cluster_fraction, ps.cluster_mastic_fraction, 1e-12,
                    "joint cluster = the section's bonded cluster");
    ck_assert_int_eq(c.joint_cluster_aggregates, ps.cluster_aggregates);
    adem_specimen_destroy(p);
    ADEM_ASSERT_FAILS(adem_specimen_connectivity_get(&c, NULL), ADEM_ERR_NULL, "spec");
    ADEM_ASSERT_FAILS(adem_specimen_connectivity_get(NULL, g_box), ADEM_ERR_NULL, "out");
}
END_TEST

Suite *specimen_bonds_suite(void)
{
    Suite *s = suite_create("specimen_bonds");
    TCase *tc = tcase_create("bonds");
    tcase_add_unchecked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_add_to_world_bonds);
    tcase_add_test(tc, test_connectivity);
    suite_add_tcase(s, tc);
    return s;
}
