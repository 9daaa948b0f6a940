#include "io/ckset.h"

#include <stdio.h>
#include <string.h>

void ck_free(ck_set *s)
{
    for (size_t k = 0; k < s->n; ++k) free(s->a[k].owned);
    free(s->a);
    memset(s, 0, sizeof *s);
}

static adem_status push(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                        const void *data, void *owned)
{
    if (strlen(name) >= sizeof s->a[0].name || adem_grow((void **)&s->a, &s->cap, s->n + 1,
                                                         sizeof *s->a)) {
        free(owned);
        return adem_fail(ADEM_ERR_NOMEM, "checkpoint: out of memory for '%s'", name);
    }
    ck_array *a = &s->a[s->n++];
    memset(a, 0, sizeof *a);
    snprintf(a->name, sizeof a->name, "%s", name);
    a->units = units, a->type = t, a->n = n, a->data = owned ? owned : data, a->owned = owned;
    return ADEM_OK;
}

adem_status ck_put(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                   const void *data)
{
    return push(s, name, units, t, n, data, NULL);
}

adem_status ck_put_owned(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                         void *data)
{
    if (!data) return adem_fail(ADEM_ERR_NOMEM, "checkpoint: out of memory for '%s'", name);
    return push(s, name, units, t, n, NULL, data);
}

adem_status ck_put_copy(ck_set *s, const char *name, const char *units, ck_type t, size_t n,
                        const void *data)
{
    void *c = malloc(n * 8 + 8);
    if (c && n) memcpy(c, data, n * 8);
    return ck_put_owned(s, name, units, t, n, c);
}

#define CONVERT(fn, type)                                                               \
    adem_status fn(ck_set *s, const char *name, size_t n, const type *data)             \
    {                                                                                   \
        int64_t *c = malloc((n + 1) * sizeof *c);                                       \
        if (c)                                                                          \
            for (size_t k = 0; k < n; ++k) c[k] = (int64_t)data[k];                     \
        return ck_put_owned(s, name, NULL, CK_I64, n, c);                               \
    }
CONVERT(ck_put_sz, size_t)
CONVERT(ck_put_i32, int32_t)
CONVERT(ck_put_u32, uint32_t)
CONVERT(ck_put_u8, uint8_t)
#undef CONVERT

adem_status ck_put_f1(ck_set *s, const char *name, const char *units, double v)
{
    return ck_put_copy(s, name, units, CK_F64, 1, &v);
}

adem_status ck_put_i1(ck_set *s, const char *name, int64_t v)
{
    return ck_put_copy(s, name, NULL, CK_I64, 1, &v);
}

adem_status ck_get(const ck_set *s, const char *name, ck_type t, size_t n, const ck_array **out)
{
    *out = NULL;
    for (size_t k = 0; k < s->n; ++k) {
        const ck_array *a = &s->a[k];
        if (strcmp(a->name, name) != 0) continue;
        if (a->type != t)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset '%s' holds %s, want %s",
                             name, a->type == CK_F64 ? "doubles" : "integers",
                             t == CK_F64 ? "doubles" : "integers");
        if (n != CK_ANY && a->n != n)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset '%s' has %zu values, want %zu",
                             name, a->n, n);
        *out = a;
        return ADEM_OK;
    }
    return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset '%s' is missing", name);
}

const double *ck_f64(const ck_set *s, const char *name, size_t n, adem_status *st)
{
    const ck_array *a;
    if (*st) return NULL;
    *st = ck_get(s, name, CK_F64, n, &a);
    return *st ? NULL : a->data;
}

const int64_t *ck_i64(const ck_set *s, const char *name, size_t n, adem_status *st)
{
    const ck_array *a;
    if (*st) return NULL;
    *st = ck_get(s, name, CK_I64, n, &a);
    return *st ? NULL : a->data;
}

adem_status ck_finite(const ck_array *a)
{
    const double *d = a->data;
    for (size_t k = 0; k < a->n; ++k)
        if (!isfinite(d[k]))
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset '%s' value %zu is %g (not "
                             "finite)", a->name, k, d[k]);
    return ADEM_OK;
}

adem_status ck_range(const ck_array *a, int64_t lo, int64_t hi)
{
    const int64_t *d = a->data;
    for (size_t k = 0; k < a->n; ++k)
        if (d[k] < lo || d[k] > hi)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset '%s' value %zu = %lld is "
                             "outside [%lld, %lld]", a->name, k, (long long)d[k],
                             (long long)lo, (long long)hi);
    return ADEM_OK;
}
