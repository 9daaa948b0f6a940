/* OpenMP shims so the library builds without OpenMP. */
#ifndef ADEM_OMP_H
#define ADEM_OMP_H
#ifdef _OPENMP
#include <omp.h>
static inline int adem_omp_thread(void) { return omp_get_thread_num(); }
static inline int adem_omp_nthreads(void) { return omp_get_num_threads(); }
static inline int adem_omp_max(void) { return omp_get_max_threads(); }
static inline double adem_omp_time(void) { return omp_get_wtime(); }
#else
static inline int adem_omp_thread(void) { return 0; }
static inline int adem_omp_nthreads(void) { return 1; }
static inline int adem_omp_max(void) { return 1; }
#include <time.h>
static inline double adem_omp_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
#endif

/* Runs fn(arg) on a team of n threads, or (n <= 1) directly on the calling thread without an
 * OpenMP region: a team of one still pays a futex system call at each of its barriers (about
 * a microsecond on a virtual machine, a sixth of a step of a 200-ball creep test). The
 * worksharing constructs inside fn then run as orphaned ones: alone, without barriers. */
static inline void adem_omp_run(int n, void (*fn)(void *), void *arg)
{
    if (n <= 1) {
        fn(arg);
        return;
    }
#pragma omp parallel num_threads(n)
    fn(arg);
}
#endif
