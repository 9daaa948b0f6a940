/* Open-addressing hash map from a contact key (two stable ids and an image/wall tag) to an
 * index, used to carry contact history across neighbour-list rebuilds. */
#ifndef ADEM_PAIRMAP_H
#define ADEM_PAIRMAP_H

#include "core/core.h"

typedef struct pair_key {
    int64_t a, b; /* stable ids, a < b for sphere pairs; (sphere id, wall uid) for walls */
    int64_t tag;  /* periodic image code, 0 without periodicity */
} pair_key;

typedef struct pairmap {
    size_t cap;     /* power of two */
    size_t n;
    pair_key *keys;
    size_t *vals;   /* SIZE_MAX = empty */
} pairmap;

/* Clears the map and makes room for n entries. */
adem_status pairmap_reset(pairmap *m, size_t n);
void pairmap_free(pairmap *m);
/* Inserts (no check for duplicates: keys are unique by construction). */
void pairmap_put(pairmap *m, pair_key k, size_t val);
/* Value of k or SIZE_MAX. */
size_t pairmap_get(const pairmap *m, pair_key k);

#endif
