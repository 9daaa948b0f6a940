/* A barrier for the threads of one team that spin instead of sleeping.
 *
 * A team that runs many short steps in one parallel region (world_step_chained) meets at a
 * barrier twice a step. libgomp's barrier costs about 1.4 us on a virtual machine whose cores
 * are ~0.4 us apart (tests/bench/host-probe), its fork and join of a team 3-4 us; this one
 * costs about one cache-line transfer per thread: one shared counter and one shared sense,
 * each on its own line (sense reversal: the counter is reset by the last thread to arrive,
 * before it flips the sense that the others wait on). A thread that has spun ~20 us (more
 * threads than free cores) yields its core at every round.
 */
#ifndef ADEM_SPINBAR_H
#define ADEM_SPINBAR_H

#include <stdatomic.h>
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
 * first call). Everything a thread wrote before it is visible to all after it. */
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

#endif
