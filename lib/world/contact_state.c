/* The contact histories through the API (contact.h, "contact history"): read from the
 * neighbour list's buckets and written back into them by pair key. */
#include <stdlib.h>
#include <string.h>

#include "contact/law.h"
#include "world/world_priv.h"

static int any_nonzero(const double *v, size_t n)
{
    for (size_t q = 0; q < n; ++q)
        if (v[q] != 0.0) return 1;
    return 0;
}

static int cmp_state(const void *pa, const void *pb)
{
    const adem_contact_state *a = pa, *b = pb;
    if (a->sphere[0] != b->sphere[0]) return a->sphere[0] < b->sphere[0] ? -1 : 1;
    if (a->sphere[1] != b->sphere[1]) return a->sphere[1] < b->sphere[1] ? -1 : 1;
    for (int k = 0; k < 3; ++k)
        if (a->image[k] != b->image[k]) return a->image[k] < b->image[k] ? -1 : 1;
    return 0;
}

adem_status adem_world_contact_states_get(adem_contact_state *out, size_t cap, size_t *count,
                                          const adem_world *world)
{
    ADEM_CHECK_NULL(count);
    *count = 0;
    ADEM_CHECK_NULL(world);
    const adem_world *w = world;
    const size_t np = bp_pairs(w->bp);
    size_t n = 0;
    for (size_t c = 0; c < np; ++c) {
        pair_key key;
        const law_ops *ops;
        const double *st = bp_pair_state(w->bp, &w->s, c, &key, &ops);
        n += st && any_nonzero(st, ops->state_size);
    }
    *count = n;
    if (!out) return ADEM_OK;
    if (cap < n)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu records < %zu contacts with history",
                         __func__, cap, n);
    size_t k = 0;
    for (size_t c = 0; c < np; ++c) {
        pair_key key;
        const law_ops *ops;
        const double *st = bp_pair_state(w->bp, &w->s, c, &key, &ops);
        if (!st || !any_nonzero(st, ops->state_size)) continue;
        adem_contact_state *r = &out[k++];
        memset(r, 0, sizeof *r);
        r->sphere[0] = key.a, r->sphere[1] = key.b;
        int T[3];
        bp_tag_unpack(key.tag, T);
        r->image[0] = T[0], r->image[1] = T[1], r->image[2] = T[2];
        r->law = ops->law;
        r->width = (int32_t)ops->state_size;
        memcpy(r->state, st, ops->state_size * sizeof(double));
    }
    qsort(out, n, sizeof *out, cmp_state);
    return ADEM_OK;
}

/* Checks record q against the world and the listed pair *c (SIZE_MAX: not listed). */
static adem_status check_record(const adem_world *w, const adem_contact_state *r, size_t q,
                                const pairmap *map, size_t *c)
{
    const int64_t ns = (int64_t)w->s.ns;
    *c = SIZE_MAX;
    for (int e = 0; e < 2; ++e)
        if (r->sphere[e] < 0 || r->sphere[e] >= ns)
            return adem_fail(ADEM_ERR_RANGE, "adem_world_contact_states_set: in[%zu].sphere[%d] "
                             "= %lld is not a sphere id (the world has %lld spheres)", q, e,
                             (long long)r->sphere[e], (long long)ns);
    if (r->sphere[0] >= r->sphere[1])
        return adem_fail(ADEM_ERR_RANGE, "adem_world_contact_states_set: in[%zu].sphere = "
                         "(%lld, %lld): the lower id comes first", q, (long long)r->sphere[0],
                         (long long)r->sphere[1]);
    if (r->width < 0 || r->width > ADEM_CONTACT_STATE_MAX)
        return adem_fail(ADEM_ERR_INVALID, "adem_world_contact_states_set: in[%zu].width = %d "
                         "is outside [0, %d]", q, (int)r->width, ADEM_CONTACT_STATE_MAX);
    for (int k = 0; k < ADEM_CONTACT_STATE_MAX; ++k) {
        if (!isfinite(r->state[k]))
            return adem_fail(ADEM_ERR_INVALID, "adem_world_contact_states_set: in[%zu].state[%d] "
                             "= %g is not finite", q, k, r->state[k]);
        if (k >= r->width && r->state[k] != 0.0)
            return adem_fail(ADEM_ERR_INVALID, "adem_world_contact_states_set: in[%zu].state[%d] "
                             "= %g lies beyond its width %d (must be 0)", q, k, r->state[k],
                             (int)r->width);
    }
    int T[3];
    for (int k = 0; k < 3; ++k) {
        if (r->image[k] < -BP_TAG_MAX - 1 || r->image[k] > BP_TAG_MAX)
            return adem_fail(ADEM_ERR_RANGE, "adem_world_contact_states_set: in[%zu].image[%d] "
                             "= %d is outside [%d, %d]", q, k, (int)r->image[k], -BP_TAG_MAX - 1,
                             BP_TAG_MAX);
        T[k] = r->image[k];
    }
    pair_key key = {r->sphere[0], r->sphere[1], bp_tag_pack(T)};
    size_t at = pairmap_get(map, key);
    if (at == SIZE_MAX) return ADEM_OK;
    pair_key k2;
    const law_ops *ops;
    bp_pair_state(w->bp, &w->s, at, &k2, &ops);
    if (r->law != ops->law || (size_t)r->width != ops->state_size)
        return adem_fail(ADEM_ERR_INVALID, "adem_world_contact_states_set: in[%zu] (spheres %lld, "
                         "%lld) has law %d and width %d; the pair's model is the %s law, %zu "
                         "doubles", q, (long long)r->sphere[0], (long long)r->sphere[1],
                         (int)r->law, (int)r->width, ops->name, ops->state_size);
    if (ops->state_valid && !ops->state_valid(r->state))
        return adem_fail(ADEM_ERR_INVALID, "adem_world_contact_states_set: in[%zu] (spheres %lld, "
                         "%lld) holds a %s state the law cannot have (state[0] = %g)", q,
                         (long long)r->sphere[0], (long long)r->sphere[1], ops->name,
                         r->state[0]);
    *c = at;
    return ADEM_OK;
}

adem_status adem_world_contact_states_set(size_t *out_matched, adem_world *world,
                                          const adem_contact_state *in, size_t n)
{
    if (out_matched) *out_matched = 0;
    ADEM_CHECK_NULL(world);
    adem_world *w = world;
    if (n == 0) return ADEM_OK;
    ADEM_CHECK_NULL(in);
    if (n > SIZE_MAX / sizeof *in)
        return adem_fail(ADEM_ERR_RANGE, "adem_world_contact_states_set: n = %zu records is "
                         "more than memory can hold", n);
    const size_t np = bp_pairs(w->bp);
    pairmap map = {0};
    size_t *at = malloc(n * sizeof *at);
    size_t *seen = malloc((np + 1) * sizeof *seen); /* 1 + the record that names pair c */
    adem_status st = pairmap_reset(&map, np);
    if (st || !at || !seen) {
        st = adem_fail(ADEM_ERR_NOMEM, "adem_world_contact_states_set: out of memory for %zu "
                       "records", n);
        goto done;
    }
    for (size_t c = 0; c < np; ++c) {
        pair_key key;
        const law_ops *ops;
        bp_pair_state(w->bp, &w->s, c, &key, &ops);
        pairmap_put(&map, key, c);
        seen[c] = 0;
    }
    /* every record checked before any is written */
    for (size_t q = 0; q < n; ++q) {
        if ((st = check_record(w, &in[q], q, &map, &at[q]))) goto done;
        if (at[q] == SIZE_MAX) continue;
        if (seen[at[q]]) {
            st = adem_fail(ADEM_ERR_INVALID, "adem_world_contact_states_set: in[%zu] and in[%zu] "
                           "both give the pair of spheres (%lld, %lld)", seen[at[q]] - 1, q,
                           (long long)in[q].sphere[0], (long long)in[q].sphere[1]);
            goto done;
        }
        seen[at[q]] = q + 1;
    }
    size_t matched = 0, changed = 0;
    for (size_t q = 0; q < n; ++q) {
        if (at[q] == SIZE_MAX) continue;
        pair_key key;
        const law_ops *ops;
        double *dst = bp_pair_state(w->bp, &w->s, at[q], &key, &ops);
        ++matched;
        if (!dst || !memcmp(dst, in[q].state, ops->state_size * sizeof(double))) continue;
        memcpy(dst, in[q].state, ops->state_size * sizeof(double));
        bp_pair_state_changed(w->bp, at[q]);
        ++changed;
    }
    if (changed) w->forces_valid = 0;
    if (out_matched) *out_matched = matched;
done:
    pairmap_free(&map);
    free(at), free(seen);
    return st;
}
