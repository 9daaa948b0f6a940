#include "core/pairmap.h"

#include <string.h>

static inline uint64_t key_hash(pair_key k)
{
    uint64_t h = (uint64_t)k.a * 0x9E3779B97F4A7C15ull;
    h ^= (uint64_t)k.b + 0xBF58476D1CE4E5B9ull + (h << 6) + (h >> 2);
    h ^= (uint64_t)k.tag * 0x94D049BB133111EBull;
    h ^= h >> 31;
    h *= 0xD6E8FEB86659FD93ull;
    return h ^ (h >> 32);
}

adem_status pairmap_reset(pairmap *m, size_t n)
{
    size_t want = 16;
    while (want < 2 * n + 16) want <<= 1;
    if (want > m->cap) {
        pair_key *k = adem_realloc(m->keys, want, sizeof *k);
        if (!k) return ADEM_ERR_NOMEM;
        m->keys = k;
        size_t *v = adem_realloc(m->vals, want, sizeof *v);
        if (!v) return ADEM_ERR_NOMEM;
        m->vals = v;
        m->cap = want;
    }
    memset(m->vals, 0xff, m->cap * sizeof *m->vals);
    m->n = 0;
    return ADEM_OK;
}

void pairmap_free(pairmap *m)
{
    free(m->keys);
    free(m->vals);
    memset(m, 0, sizeof *m);
}

void pairmap_put(pairmap *m, pair_key k, size_t val)
{
    size_t mask = m->cap - 1, h = (size_t)key_hash(k) & mask;
    while (m->vals[h] != SIZE_MAX) h = (h + 1) & mask;
    m->keys[h] = k;
    m->vals[h] = val;
    m->n++;
}

size_t pairmap_get(const pairmap *m, pair_key k)
{
    if (!m->cap) return SIZE_MAX;
    size_t mask = m->cap - 1, h = (size_t)key_hash(k) & mask;
    while (m->vals[h] != SIZE_MAX) {
        const pair_key *q = &m->keys[h];
        if (q->a == k.a && q->b == k.b && q->tag == k.tag) return m->vals[h];
        h = (h + 1) & mask;
    }
    return SIZE_MAX;
}
