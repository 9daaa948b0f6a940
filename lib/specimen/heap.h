/* A binary max-heap of (key, index) items for the greedy disk and pebble covers (plane.c,
 * shape.c): the largest key first, ties to the smaller index, so the order is deterministic. */
#ifndef ADEM_SPECIMEN_HEAP_H
#define ADEM_SPECIMEN_HEAP_H

#include <stdint.h>

typedef struct heap_item {
    double key;
    int32_t idx;
} heap_item;

static inline int heap_before(const heap_item *a, const heap_item *b)
{
    return a->key > b->key || (a->key == b->key && a->idx < b->idx);
}

static inline void heap_push(heap_item *h, int *n, heap_item it)
{
    int i = (*n)++;
    h[i] = it;
    while (i > 0) {
        int p = (i - 1) / 2;
        if (!heap_before(&h[i], &h[p])) break;
        heap_item t = h[i];
        h[i] = h[p];
        h[p] = t;
        i = p;
    }
}

static inline heap_item heap_pop(heap_item *h, int *n)
{
    heap_item top = h[0];
    h[0] = h[--(*n)];
    int i = 0;
    for (;;) {
        int l = 2 * i + 1, r = l + 1, m = i;
        if (l < *n && heap_before(&h[l], &h[m])) m = l;
        if (r < *n && heap_before(&h[r], &h[m])) m = r;
        if (m == i) break;
        heap_item t = h[i];
        h[i] = h[m];
        h[m] = t;
        i = m;
    }
    return top;
}

#endif
