/* Which spheres of a thread's range a per-sphere pass takes.
 *
 * The step's team runs each per-sphere pass (wall forces, force completion and kicks) in two
 * parts: first over the thread's spheres whose pair sums it made itself (all of their pairs
 * are owned by its range), while the other threads may still run pairs; then, once the
 * other threads' pairs are done and after the gather, over the few spheres near the ends of
 * its range whose sums needed those pairs. A part is the whole range, the range but a list, or
 * only a list (ascending sphere indices inside the range).
 */
#ifndef ADEM_PART_H
#define ADEM_PART_H

#include <stddef.h>
#include <stdint.h>

typedef enum adem_part_mode {
    ADEM_PART_ALL = 0, /* the whole range */
    ADEM_PART_EXCEPT,  /* the range but the listed spheres */
    ADEM_PART_ONLY     /* only the listed spheres */
} adem_part_mode;

typedef struct adem_part {
    adem_part_mode mode;
    const uint32_t *list; /* ascending, inside the range */
    size_t n;
} adem_part;

/* Cursor over the runs [*a, *b) of consecutive spheres that part pt (NULL: all) takes of
 * the range [s0, s1): set it up with adem_part_begin, then call adem_part_next until it
 * returns 0. The runs come in ascending order (consecutive listed spheres of an ONLY part
 * in one run). */
typedef struct adem_part_cursor {
    size_t at, end, q;
} adem_part_cursor;

static inline adem_part_cursor adem_part_begin(size_t s0, size_t s1)
{
    adem_part_cursor c = {s0, s1, 0};
    return c;
}

static inline int adem_part_next(const adem_part *pt, adem_part_cursor *c, size_t *a, size_t *b)
{
    if (pt && pt->mode == ADEM_PART_ONLY) {
        if (c->q >= pt->n) return 0;
        size_t e = pt->list[c->q++] + 1;
        *a = e - 1;
        while (c->q < pt->n && pt->list[c->q] == e) ++e, ++c->q;
        *b = e;
        return 1;
    }
    while (c->at < c->end) {
        size_t stop = c->end;
        if (pt && pt->mode == ADEM_PART_EXCEPT && c->q < pt->n && pt->list[c->q] < c->end)
            stop = pt->list[c->q];
        if (stop > c->at) {
            *a = c->at, *b = stop;
            c->at = stop;
            return 1;
        }
        c->at = stop + 1; /* a listed sphere: skipped */
        c->q++;
    }
    return 0;
}

#endif
