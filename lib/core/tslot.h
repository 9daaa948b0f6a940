/* Per-thread result slots, one cache line each.
 *
 * The threads of a team write their partial results (a count, a largest value, a busy time)
 * into their own slot, and one thread combines the slots after the team, in thread order.
 * An atomic update or a critical section per thread and step, or neighbouring doubles of one
 * array, would move a cache line between the cores at every write: about 0.2-0.5 us each on
 * a host whose cores are far apart (tests/bench/host-probe), several times a step.
 */
#ifndef ADEM_TSLOT_H
#define ADEM_TSLOT_H

#include <stdlib.h>

#include "core/core.h"

#define ADEM_TSLOT_W 8 /* doubles per slot: 64 bytes */

typedef struct adem_tslots {
    double *v; /* n slots of ADEM_TSLOT_W doubles, 64-byte aligned */
    int n;
} adem_tslots;

/* Makes room for nt slots (contents undefined); returns nonzero when out of memory. */
static inline int adem_tslots_reserve(adem_tslots *ts, int nt)
{
    if (nt < 1) nt = 1;
    if (nt <= ts->n) return 0;
    double *v = aligned_alloc(64, (size_t)nt * ADEM_TSLOT_W * sizeof(double));
    if (!v) return 1;
    free(ts->v);
    ts->v = v, ts->n = nt;
    return 0;
}

static inline void adem_tslots_free(adem_tslots *ts)
{
    free(ts->v);
    ts->v = NULL, ts->n = 0;
}

static inline double *adem_tslot(const adem_tslots *ts, int t) { return ts->v + ADEM_TSLOT_W * t; }

/* Asks for the slots of threads 1 .. nt - 1 at once, before a thread combines them: the
 * transfers of their lines from the other cores overlap instead of following each other. */
static inline void adem_tslots_prefetch(const adem_tslots *ts, int nt)
{
    for (int t = 1; t < nt && t < ts->n; ++t) ADEM_PREFETCH(adem_tslot(ts, t));
}

#endif
