/* A flat description of a module's state for checkpoints: named 1-D arrays of doubles or
 * 64-bit integers. Each module that keeps state across steps offers
 *   X_ckpt_save(const X *, ck_set *out)   adds its arrays (borrowed or copied),
 *   X_ckpt_check(const X *, const ck_set *in)   validates a stored set against itself
 *                                         (counts, indices, finiteness; changes nothing),
 *   X_ckpt_load(X *, const ck_set *in)      installs a checked set (reserves first, so that
 *                                         it fails, out of memory only, before any change),
 * and lib/io writes and reads the sets (checkpoint.c) without knowing any module's structs.
 * Names are "<group>/<name>"; scalars are arrays of one. */
#ifndef ADEM_IO_CKSET_H
#define ADEM_IO_CKSET_H

#include "core/core.h"

typedef enum ck_type { CK_F64 = 0, CK_I64 = 1 } ck_type;

typedef struct ck_array {
    char name[64];
    const char *units; /* static string or NULL ("1": dimensionless, NULL: an index/count) */
    ck_type type;
    size_t n;
    const void *data; /* n doubles or int64 */
    void *owned;      /* data when the set owns it */
} ck_array;

typedef struct ck_set {
    ck_array *a;
    size_t n, cap;
} ck_set;

void ck_free(ck_set *s);
/* Adds an array that the set borrows (it must outlive the set) or copies. */
adem_status ck_put(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                   const void *data);
adem_status ck_put_copy(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                        const void *data);
/* Adds an array the caller allocated with malloc (the set frees it, also on failure). */
adem_status ck_put_owned(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                         void *data);
/* Copies of other integer types, stored as int64. */
adem_status ck_put_sz(ck_set *s, const char *name, size_t n, const size_t *data);
adem_status ck_put_i32(ck_set *s, const char *name, size_t n, const int32_t *data);
adem_status ck_put_u32(ck_set *s, const char *name, size_t n, const uint32_t *data);
adem_status ck_put_u8(ck_set *s, const char *name, size_t n, const uint8_t *data);
adem_status ck_put_f1(ck_set *s, const char *name, const char *units, double v);
adem_status ck_put_i1(ck_set *s, const char *name, int64_t v);

/* The array `name` of type t; n != CK_ANY: of that length. ADEM_ERR_FORMAT naming the
 * dataset if absent or mis-shaped. */
#define CK_ANY ((size_t)-1)
adem_status ck_get(const ck_set *s, const char *name, ck_type t, size_t n, const ck_array **out);
const double *ck_f64(const ck_set *s, const char *name, size_t n, adem_status *st);
const int64_t *ck_i64(const ck_set *s, const char *name, size_t n, adem_status *st);
/* Checks that every value of a double array is finite (ADEM_ERR_FORMAT naming it). */
adem_status ck_finite(const ck_array *a);
/* Checks that every value of an integer array lies in [lo, hi]. */
adem_status ck_range(const ck_array *a, int64_t lo, int64_t hi);

#endif
