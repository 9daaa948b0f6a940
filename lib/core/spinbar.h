/* Barriers for the threads of one team that spin instead of sleeping.
 *
 * A team that runs many short steps in one parallel region (world_step_chained) meets at a
 * barrier twice a step. libgomp's barrier costs about 1.4 us on a virtual machine whose cores
 * are ~0.4 us apart (tests/bench/host-probe), its fork and join of a team 3-4 us; these cost
 * a few cache-line transfers. adem_spinbar: one shared counter and one shared sense, each on
 * its own line (sense reversal: the counter is reset by the last thread to arrive, before it
 * flips the sense that the others wait on). adem_flagbar, which the chained steps use: one
 * line per thread, no read-modify-write, one transfer on the way through (host-probe times
 * both). A thread that has spun ~20 us (more threads than free cores) yields its core at
 * every round.
 */
#ifndef ADEM_SPINBAR_H
#define ADEM_SPINBAR_H

#include <stdatomic.h>
#include <stdlib.h>
#include <threads.h>

typedef struct adem_spinbar {
    _Alignas(64) atomic_uint count; /* threads arrived in this round */
    _Alignas(64) atomic_uint sense; /* flipped when a round completes */
    unsigned n;                     /* threads of the team */
} adem_spinbar;

static inline void adem_spinbar_init(adem_spinbar *b, int n)
{
    atomic_init(&b->count, 0u);
    atomic_init(&b->sense, 0u);
    b->n = n > 0 ? (unsigned)n : 1u;
}

static inline void adem_cpu_relax(void)
{
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

/* One round of a spin-wait: a pause for the first 1024 rounds (~20 us), then a yield of the
 * core each round (the thread waited for may be waiting for a core itself). */
static inline void adem_spin_round(unsigned *rounds)
{
    if (*rounds < 1024u) {
        ++*rounds;
        adem_cpu_relax();
    } else {
        thrd_yield();
    }
}

/* Waits until every thread of the team has called it (each with its own *sense, 0 at the
 * first call). Everything a thread wrote before it is visible to all after it. The last
 * thread to arrive waits for two transfers of the counter's line (its add, after the
 * others', and its reset) and the others for the sense it flips: three one-way transfers on
 * the way through. */
static inline void adem_spinbar_wait(adem_spinbar *b, unsigned *sense)
{
    unsigned s = *sense ^ 1u;
    *sense = s;
    if (atomic_fetch_add_explicit(&b->count, 1u, memory_order_acq_rel) + 1u == b->n) {
        atomic_store_explicit(&b->count, 0u, memory_order_relaxed);
        atomic_store_explicit(&b->sense, s, memory_order_release);
        return;
    }
    unsigned rounds = 0;
    while (atomic_load_explicit(&b->sense, memory_order_acquire) != s) adem_spin_round(&rounds);
}

/* A barrier of one line per thread: each thread stores the number of the round it arrives
 * at into its own line and waits until every other line holds at least that number. A
 * thread's arrival is one transfer of its line to each waiter, which reads the lines of the
 * others at once (the loads overlap): one one-way transfer on the way through instead of
 * the counter barrier's three, for two threads or many. The rounds are counted per thread
 * (*round, 0 at the first call); the numbers wrap. Everything a thread wrote before it is
 * visible to all after it. */
typedef struct adem_flagbar_slot {
    _Alignas(64) atomic_uint round;
} adem_flagbar_slot;

typedef struct adem_flagbar {
    adem_flagbar_slot *slot; /* n lines */
    unsigned n;
} adem_flagbar;

/* Makes room for n threads' lines in *slot (holding *cap; 64-byte aligned); nonzero when out
 * of memory. */
static inline int adem_flagbar_reserve(adem_flagbar_slot **slot, int *cap, int n)
{
    if (n <= *cap) return 0;
    adem_flagbar_slot *b = aligned_alloc(64, (size_t)n * sizeof *b);
    if (!b) return 1;
    free(*slot);
    *slot = b, *cap = n;
    return 0;
}

/* slot: n lines (adem_flagbar_reserve), set to zero here. */
static inline void adem_flagbar_init(adem_flagbar *b, adem_flagbar_slot *slot, int n)
{
    b->slot = slot;
    b->n = n > 0 ? (unsigned)n : 1u;
    for (unsigned t = 0; t < b->n; ++t) atomic_init(&slot[t].round, 0u);
}

static inline void adem_flagbar_wait(adem_flagbar *b, int tid, unsigned *round)
{
    unsigned r = ++*round;
    atomic_store_explicit(&b->slot[tid].round, r, memory_order_release);
    for (unsigned u = 0; u < b->n; ++u) {
        if (u == (unsigned)tid) continue;
        unsigned rounds = 0;
        /* (the others are at this round or the next one: a signed difference) */
        while ((int)(atomic_load_explicit(&b->slot[u].round, memory_order_acquire) - r) < 0)
            adem_spin_round(&rounds);
    }
}

#endif
