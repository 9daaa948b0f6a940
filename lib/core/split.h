/* Contiguous shares of per-sphere work between the threads, sized by each thread's measured
 * speed.
 *
 * Every per-sphere pass of a step (kicks, drift, force gather) gives thread t the same range
 * of spheres, and the pair forces of the pairs those spheres own, so a thread keeps working
 * on the data in its own cache; the ranges follow the speed each thread shows (its busy time
 * over the step): on a machine whose cores are not equally fast (a shared cloud
 * host, performance and efficiency cores) an equal split would leave the fast ones waiting.
 * No result depends on the split: the per-sphere passes are independent per sphere, and the
 * pair sums have a fixed order of their own.
 */
#ifndef ADEM_SPLIT_H
#define ADEM_SPLIT_H

#include <stddef.h>

#include <asphaltdem/base.h>

#include "core/core.h"
#include "core/tslot.h"

typedef struct adem_split {
    int nt;        /* threads the shares are for (0: not set up) */
    double *cut;   /* nt + 1 cumulative fractions: thread t gets [cut[t], cut[t + 1]); an
                      entry is rewritten only where the index it gives changes (cache lines
                      of their own) */
    double *speed; /* nt: smoothed work per second of each thread (0: not measured yet) */
    double *last;  /* nt: each thread's busy time at the last update (the updating thread's) */
    adem_tslots secs; /* nt slots: busy time of each thread in the timed passes (the sphere
                         passes and the pair forces, which all use the same ranges), summed
                         by that thread (adem_split_add) and never reset: an update uses the
                         increase since `last`, so no thread writes another's slot */
    size_t work;   /* spheres of the step */
    int frozen;    /* 1: the shares stay as set (tests) */
    /* written at every step by the updating thread: a line of their own */
    ADEM_LINE_PAD(pad_);
    double busy, busy_max; /* sums over the steps of the mean and the largest busy time */
    ADEM_LINE_PAD(pad1_);
} adem_split;

/* Sets up equal shares for nt threads (keeps the learned speeds if nt is unchanged). */
adem_status adem_split_reset(adem_split *s, int nt);
void adem_split_free(adem_split *s);

/* Range [*i0, *i1) of n items for thread t of a team of nt; equal shares if the split is
 * not set up for nt threads. */
static inline void adem_split_range(const adem_split *s, size_t n, int t, int nt, size_t *i0,
                                    size_t *i1)
{
    if (!s || s->nt != nt) {
        *i0 = n * (size_t)t / (size_t)nt;
        *i1 = n * (size_t)(t + 1) / (size_t)nt;
        return;
    }
    *i0 = t == 0 ? 0 : (size_t)(s->cut[t] * (double)n);
    *i1 = t == nt - 1 ? n : (size_t)(s->cut[t + 1] * (double)n);
    if (*i1 > n) *i1 = n;
    if (*i0 > *i1) *i0 = *i1;
}

/* Adds secs to thread t's busy time of this step (if the split is set up for nt threads). */
static inline void adem_split_add(adem_split *s, int t, int nt, double secs)
{
    if (s && s->nt == nt) *adem_tslot(&s->secs, t) += secs;
}

/* Moves the shares toward the measured speeds (the busy times for s->work items this step) so
 * that the threads' busy times come out equal; the times are used once. */
void adem_split_update(adem_split *s);

#endif
