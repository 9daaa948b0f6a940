/* The specimen's bonds in a world (adem_specimen_add_to_world) and the connectivity of the
 * mastic through them (adem_specimen_connectivity_get). */
#include "specimen/specimen_impl.h"

#include <asphaltdem/contact.h>
#include <stdlib.h>
#include <string.h>

/* Bonds of each type: [0] mastic-mastic, [1] mastic-aggregate. */
static void count_types(const adem_specimen *s, int64_t n[2])
{
    n[0] = n[1] = 0;
    for (int64_t b = 0; b < s->n_bond; ++b) ++n[s->bond_type[b] == ADEM_BOND_MASTIC_AGGREGATE];
}

adem_status adem_spc_check_bond_models(const adem_specimen *s, const adem_world *w,
                                       int32_t aggregate_material, int32_t mastic_material)
{
    int64_t n[2];
    count_types(s, n);
    for (int t = 0; t < 2; ++t) {
        if (!n[t]) continue;
        int32_t other = t ? aggregate_material : mastic_material;
        adem_contact_law law;
        adem_status st = adem_world_contact_law_get(&law, w, mastic_material, other);
        if (st == ADEM_OK && law == ADEM_LAW_BURGERS) continue;
        return adem_fail(ADEM_ERR_STATE,
                         "adem_specimen_add_to_world: the specimen's %lld mastic-%s bonds need a "
                         "Burger's model for materials (%d, %d) (adem_world_set_contact_model "
                         "before adding the specimen); they have %s",
                         (long long)n[t], t ? "aggregate" : "mastic", (int)mastic_material,
                         (int)other, st ? "none" : "the linear law");
    }
    return ADEM_OK;
}

adem_status adem_spc_bond_world(const adem_specimen *s, adem_world *w, int64_t first_sphere,
                                int64_t *out_count)
{
    *out_count = 0;
    if (!s->n_bond) return ADEM_OK;
    int64_t *ids = malloc(2 * (size_t)s->n_bond * sizeof *ids);
    if (!ids)
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_add_to_world: out of memory for %lld "
                         "bonds", (long long)s->n_bond);
    /* the specimen's spheres in the world: the pebbles aggregate by aggregate (each clump's
     * in the order of its def), then the mastic balls */
    for (int64_t b = 0; b < s->n_bond; ++b)
        for (int k = 0; k < 2; ++k) {
            int64_t body = s->bond_body[2 * b + k];
            ids[2 * b + k] = first_sphere + (body < s->n_agg
                                                 ? s->peb_off[body] + s->bond_peb[2 * b + k]
                                                 : s->n_peb + (body - s->n_agg));
        }
    adem_status st = adem_world_bonds_add(out_count, w, ids, (size_t)s->n_bond);
    free(ids);
    return st;
}

/* Union-find with path halving; the root of a set is its lowest element. */
static int64_t find(int64_t *p, int64_t i)
{
    while (p[i] != i) i = p[i] = p[p[i]];
    return i;
}

static void join(int64_t *p, int64_t a, int64_t b)
{
    a = find(p, a), b = find(p, b);
    if (a < b) p[b] = a;
    else if (b < a) p[a] = b;
}

/* The largest set among nodes [lo, hi) (ties: the one with the lowest root), by size of its
 * nodes in [lo, hi); *size gets that size. Returns its root, -1 if there are no nodes. */
static int64_t largest(int64_t *p, int64_t *size, int64_t n, int64_t lo, int64_t hi,
                       int64_t *out)
{
    memset(size, 0, (size_t)n * sizeof *size);
    for (int64_t i = lo; i < hi; ++i) ++size[find(p, i)];
    int64_t best = -1;
    for (int64_t i = 0; i < n; ++i)
        if (size[i] > 0 && (best < 0 || size[i] > size[best])) best = i;
    *out = best < 0 ? 0 : size[best];
    return best;
}

adem_status adem_specimen_connectivity_get(adem_specimen_connectivity *out,
                                           const adem_specimen *spec)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(spec);
    const int64_t na = spec->n_agg, nm = spec->n_mastic, n = na + nm;
    out->mastic_balls = nm, out->aggregates = na;
    int64_t *p = malloc(((size_t)n + 1) * sizeof *p), *size = malloc(((size_t)n + 1) * sizeof *size);
    uint8_t *mark = calloc((size_t)n + 1, 1);
    if (!p || !size || !mark) {
        free(p), free(size), free(mark);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %lld bodies", __func__,
                         (long long)n);
    }
    /* nodes: the specimen's bodies (aggregates 0 .. na - 1, then the balls) */
    for (int64_t i = 0; i < n; ++i) p[i] = i;
    for (int64_t b = 0; b < spec->n_bond; ++b)
        if (spec->bond_type[b] == ADEM_BOND_MASTIC_MASTIC) {
            join(p, spec->bond_body[2 * b], spec->bond_body[2 * b + 1]);
            mark[spec->bond_body[2 * b]] = mark[spec->bond_body[2 * b + 1]] = 1;
        }
    for (int64_t i = na; i < n; ++i) {
        out->isolated_balls += !mark[i];
        out->clusters += find(p, i) == i;
    }
    int64_t root = largest(p, size, n, na, n, &out->largest_cluster);
    out->largest_cluster_fraction = nm ? (double)out->largest_cluster / (double)nm : 0.0;
    /* the aggregates bonded to a ball of that cluster, and those bonded to none */
    memset(mark, 0, (size_t)n);
    for (int64_t b = 0; b < spec->n_bond; ++b)
        if (spec->bond_type[b] == ADEM_BOND_MASTIC_AGGREGATE) {
            int64_t a = spec->bond_body[2 * b], ball = spec->bond_body[2 * b + 1];
            mark[a] |= 1;
            if (root >= 0 && find(p, ball) == root) mark[a] |= 2;
        }
    for (int64_t a = 0; a < na; ++a) {
        out->aggregates_joined += (mark[a] & 2) != 0;
        out->aggregates_unbonded += !mark[a];
    }
    /* the whole bond graph: the mastic-aggregate bonds join through the aggregates too */
    for (int64_t b = 0; b < spec->n_bond; ++b)
        if (spec->bond_type[b] == ADEM_BOND_MASTIC_AGGREGATE)
            join(p, spec->bond_body[2 * b], spec->bond_body[2 * b + 1]);
    int64_t balls = 0;
    root = largest(p, size, n, na, n, &balls);
    out->joint_cluster_fraction = nm ? (double)balls / (double)nm : 0.0;
    for (int64_t a = 0; a < na; ++a) out->joint_cluster_aggregates += root >= 0 && find(p, a) == root;
    free(p), free(size), free(mark);
    return ADEM_OK;
}
