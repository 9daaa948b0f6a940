/* Private helpers shared by all modules: error reporting, allocation, validation. */
#ifndef ADEM_CORE_H
#define ADEM_CORE_H

#include <asphaltdem/base.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>

/* pi (M_PI is not C11) */
#define ADEM_PI 3.14159265358979323846

#if defined(__GNUC__) || defined(__clang__)
#define ADEM_PRINTF(a, b) __attribute__((format(printf, a, b)))
/* a static inline function that is always inlined (hot kernels built from small parts) */
#define ADEM_INLINE static inline __attribute__((always_inline))
/* Padding of one cache line in a struct, between fields that one thread writes at every
 * step and fields that the other threads of a team read at every step (a write to a line
 * costs every reader a transfer between the cores: ~0.25 us each on some hosts,
 * tests/bench/host-probe). */
#define ADEM_LINE_PAD(name) char name[64]

/* Stores v into lvalue x unless x already holds it (a line that is not written stays in the
 * other cores' caches). */
#define ADEM_SET(x, v)                \
    do {                              \
        if ((x) != (v)) (x) = (v);    \
    } while (0)

/* a hint to fetch the cache line of p for reading */
#define ADEM_PREFETCH(p) __builtin_prefetch(p)
#else
#define ADEM_PRINTF(a, b)
#define ADEM_INLINE static inline
#define ADEM_PREFETCH(p) ((void)(p))
#endif

/* ADEM_SIMD(clauses): `#pragma omp simd clauses` on a loop of the lanes of a kernel (a request
 * to vectorize it). Clang builds with UBSan (its pointer-overflow check branches on every
 * indexed access) or with the coverage instrumentation of a fuzz build (tests/fuzz) cannot
 * vectorize such a loop and say so (-Wpass-failed); they leave the request out, and the loop
 * runs lane by lane as it would anyway. Every other build (gcc's included) keeps it. */
#define ADEM_PRAGMA_(x) _Pragma(#x)
#if defined(__clang__) && defined(__has_feature)
#if __has_feature(undefined_behavior_sanitizer) || __has_feature(coverage_sanitizer)
#define ADEM_SIMD_INSTRUMENTED 1
#endif
#endif
#ifdef ADEM_SIMD_INSTRUMENTED
#define ADEM_SIMD(...)
#else
#define ADEM_SIMD(...) ADEM_PRAGMA_(omp simd __VA_ARGS__)
#endif

/* Hot kernels are compiled three times on x86-64 (baseline, x86-64-v3: AVX2, x86-64-v4:
 * AVX-512) and the best one for the machine is picked when the library loads (GCC only:
 * clang 14's target_clones wants the attribute on every declaration, and with that it still
 * gave wrong forces here, so clang builds the baseline kernels). Floating-point contraction
 * is off (-ffp-contract=off, meson.build), so all versions round identically and results
 * are the same on every x86-64 machine. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__) && \
    !defined(ADEM_NO_CLONES)
#define ADEM_HOT_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define ADEM_HOT_CLONES
#endif

/* Records the message for adem_last_error() and returns status, so that callers can write
 * `return adem_fail(ADEM_ERR_INVALID, "%s: radius %g m must be > 0", __func__, r);` */
adem_status adem_fail(adem_status status, const char *fmt, ...) ADEM_PRINTF(2, 3);

/* Allocation that reports ADEM_ERR_NOMEM through adem_fail; returns NULL on failure. */
void *adem_calloc(size_t n, size_t size);
void *adem_realloc(void *p, size_t n, size_t size);

/* Grows *p (element size `size`) to hold at least `need` elements; capacity in *cap. */
adem_status adem_grow(void **p, size_t *cap, size_t need, size_t size);

/* Sizes that come from the caller (counts, widths, element sizes) are multiplied here and
 * nowhere by hand: *out = a * b, or ADEM_ERR_INVALID with the message "fn: what = a x b
 * overflows size_t" (what names the quantity, e.g. "def->n_output x sizeof(double)") and
 * *out = 0 when the product does not fit. */
adem_status adem_size_mul(size_t *out, size_t a, size_t b, const char *fn, const char *what);

/* malloc of n elements of `size` bytes (at least one byte), the product checked as by
 * adem_size_mul; NULL with the message set (ADEM_ERR_INVALID on overflow, ADEM_ERR_NOMEM
 * naming fn and what when malloc fails; *st gets the status when st is not NULL). */
void *adem_alloc_array(size_t n, size_t size, const char *fn, const char *what, adem_status *st);

/* A point (m): finite and within +-ADEM_MAX_LENGTH. */
#define ADEM_CHECK_COORD3(v)                                                               \
    do {                                                                                   \
        for (int k_ = 0; k_ < 3; ++k_)                                                     \
            if (!(isfinite((v)[k_]) && fabs((v)[k_]) <= ADEM_MAX_LENGTH))                  \
                return adem_fail(ADEM_ERR_INVALID,                                         \
                                 "%s: %s[%d] = %g m must be finite and within +-%g m "     \
                                 "(ADEM_MAX_LENGTH)",                                      \
                                 __func__, #v, k_, (double)(v)[k_], ADEM_MAX_LENGTH);      \
    } while (0)

/* A length (m): finite, > 0 (or >= 0 with ADEM_CHECK_EXTENT) and <= ADEM_MAX_LENGTH. */
#define ADEM_CHECK_LENGTH(x)                                                               \
    do {                                                                                   \
        if (!(adem_pos(x) && (x) <= ADEM_MAX_LENGTH))                                      \
            return adem_fail(ADEM_ERR_INVALID,                                             \
                             "%s: %s = %g m must be finite, > 0 and <= %g m (ADEM_MAX_LENGTH)", \
                             __func__, #x, (double)(x), ADEM_MAX_LENGTH);                  \
    } while (0)
#define ADEM_CHECK_EXTENT(x)                                                               \
    do {                                                                                   \
        if (!(adem_nonneg(x) && (x) <= ADEM_MAX_LENGTH))                                   \
            return adem_fail(ADEM_ERR_INVALID,                                             \
                             "%s: %s = %g m must be finite, >= 0 and <= %g m (ADEM_MAX_LENGTH)", \
                             __func__, #x, (double)(x), ADEM_MAX_LENGTH);                  \
    } while (0)

/* A direction (normalised by the callee): finite with a length that neither overflows nor
 * underflows when squared. */
#define ADEM_CHECK_DIR3(v)                                                                 \
    do {                                                                                   \
        double n_ = sqrt((v)[0] * (v)[0] + (v)[1] * (v)[1] + (v)[2] * (v)[2]);             \
        if (!(isfinite(n_) && n_ > 1e-150))                                                \
            return adem_fail(ADEM_ERR_INVALID,                                             \
                             "%s: %s = (%g, %g, %g) must be a direction of finite, nonzero " \
                             "length (|%s| = %g)",                                         \
                             __func__, #v, (double)(v)[0], (double)(v)[1], (double)(v)[2], \
                             #v, n_);                                                      \
    } while (0)

/* For the functions that return a value instead of a status: a NULL `ptr` records the message
 * "fn: argument 'ptr' is NULL" for adem_last_error() and returns `value`. */
#define ADEM_NULL_RETURN(ptr, value)                                                       \
    do {                                                                                   \
        if (!(ptr)) {                                                                      \
            adem_fail(ADEM_ERR_NULL, "%s: argument '%s' is NULL", __func__, #ptr);         \
            return value;                                                                  \
        }                                                                                  \
    } while (0)

/* An array argument of n elements of `width` values of `elem` bytes each (n given by the
 * caller): ADEM_ERR_INVALID when n x width x elem overflows size_t, checked before the array
 * is read or written (no such array can exist, and a loop to n would run past it). */
#define ADEM_CHECK_ARRAY(n, width, elem)                                                   \
    do {                                                                                   \
        size_t b_;                                                                         \
        adem_status s_ = adem_size_mul(&b_, (size_t)(n), (size_t)(width) * (elem),         \
                                       __func__, #n " x " #width " x " #elem);             \
        if (s_) return s_;                                                                 \
    } while (0)

/* A public function that passes on the failure `st` of a call it made (a public function of
 * another module, a file reader): makes the message start with "fn: " unless it already does, so that the caller reads the function it called; returns st. */
adem_status adem_fail_in(adem_status st, const char *fn);

/* Common validation, each failing with a message that names the function and the value. */
#define ADEM_CHECK_NULL(ptr)                                                          \
    do {                                                                              \
        if (!(ptr)) return adem_fail(ADEM_ERR_NULL, "%s: argument '%s' is NULL",      \
                                     __func__, #ptr);                                 \
    } while (0)

#define ADEM_CHECK_DEF(def)                                                           \
    do {                                                                              \
        if ((def)->version != ADEM_DEF_VERSION)                                       \
            return adem_fail(ADEM_ERR_UNINIT,                                         \
                             "%s: '%s' was not initialised by its _def_init "        \
                             "(version field 0x%x)", __func__, #def,                  \
                             (unsigned)(def)->version);                               \
    } while (0)

/* Finite and > 0. */
static inline bool adem_pos(double x) { return isfinite(x) && x > 0.0; }
/* Finite and >= 0. */
static inline bool adem_nonneg(double x) { return isfinite(x) && x >= 0.0; }

#define ADEM_CHECK_POS(x, unit)                                                       \
    do {                                                                              \
        if (!adem_pos(x)) return adem_fail(ADEM_ERR_INVALID,                          \
                                "%s: %s = %g %s must be finite and > 0", __func__,    \
                                #x, (double)(x), unit);                               \
    } while (0)

#define ADEM_CHECK_NONNEG(x, unit)                                                    \
    do {                                                                              \
        if (!adem_nonneg(x)) return adem_fail(ADEM_ERR_INVALID,                       \
                                "%s: %s = %g %s must be finite and >= 0", __func__,   \
                                #x, (double)(x), unit);                               \
    } while (0)

#define ADEM_CHECK_FINITE3(v, unit)                                                   \
    do {                                                                              \
        for (int k_ = 0; k_ < 3; ++k_)                                                \
            if (!isfinite((v)[k_])) return adem_fail(ADEM_ERR_INVALID,                \
                                "%s: %s[%d] = %g %s must be finite", __func__, #v,    \
                                k_, (double)(v)[k_], unit);                           \
    } while (0)

#endif
