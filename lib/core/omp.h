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
static inline double adem_omp_time(void) { return 0.0; }
#endif
#endif
