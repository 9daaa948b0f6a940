#include "core/core.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define ADEM_ERRMSG_LEN 1024
static _Thread_local char errmsg[ADEM_ERRMSG_LEN];

const char *adem_status_str(adem_status status)
{
    switch (status) {
#define ADEM_X_STR(name, value, msg) \
    case value: return msg;
        ADEM_STATUS_LIST(ADEM_X_STR)
#undef ADEM_X_STR
    default: return "unknown status";
    }
}

const char *adem_status_name(adem_status status)
{
    switch (status) {
#define ADEM_X_NAME(name, value, msg) \
    case value: return #name;
        ADEM_STATUS_LIST(ADEM_X_NAME)
#undef ADEM_X_NAME
    default: return "ADEM_UNKNOWN";
    }
}

const char *adem_last_error(void) { return errmsg; }

void adem_clear_error(void) { errmsg[0] = '\0'; }

const char *adem_version(void) { return ADEM_VERSION_STRING; }

int adem_version_number(void) { return ADEM_VERSION_NUMBER; }

adem_status adem_fail(adem_status status, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(errmsg, sizeof errmsg, fmt, ap);
    va_end(ap);
    return status;
}

void *adem_calloc(size_t n, size_t size)
{
    if (n == 0 || size == 0) n = size = 1;
    void *p = calloc(n, size);
    if (!p) adem_fail(ADEM_ERR_NOMEM, "out of memory allocating %zu x %zu bytes", n, size);
    return p;
}

void *adem_realloc(void *p, size_t n, size_t size)
{
    if (n == 0 || size == 0) n = size = 1;
    if (n > SIZE_MAX / size) {
        adem_fail(ADEM_ERR_NOMEM, "allocation of %zu x %zu bytes overflows", n, size);
        return NULL;
    }
    void *q = realloc(p, n * size);
    if (!q) adem_fail(ADEM_ERR_NOMEM, "out of memory reallocating %zu x %zu bytes", n, size);
    return q;
}

adem_status adem_grow(void **p, size_t *cap, size_t need, size_t size)
{
    if (need <= *cap) return ADEM_OK;
    size_t c = *cap ? *cap : 16;
    while (c < need) c += c / 2 + 16;
    void *q = adem_realloc(*p, c, size);
    if (!q) return ADEM_ERR_NOMEM;
    memset((char *)q + *cap * size, 0, (c - *cap) * size);
    *p = q;
    *cap = c;
    return ADEM_OK;
}

adem_status adem_size_mul(size_t *out, size_t a, size_t b, const char *fn, const char *what)
{
    if (b != 0 && a > SIZE_MAX / b) {
        *out = 0;
        return adem_fail(ADEM_ERR_INVALID, "%s: %s = %zu x %zu overflows size_t", fn, what, a, b);
    }
    *out = a * b;
    return ADEM_OK;
}

void *adem_alloc_array(size_t n, size_t size, const char *fn, const char *what, adem_status *st)
{
    size_t bytes;
    adem_status s = adem_size_mul(&bytes, n, size, fn, what);
    void *p = NULL;
    if (!s) {
        p = malloc(bytes ? bytes : 1);
        if (!p)
            s = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %s (%zu x %zu bytes)", fn, what,
                          n, size);
    }
    if (st) *st = s;
    return p;
}

adem_status adem_fail_in(adem_status st, const char *fn)
{
    size_t n = strlen(fn);
    if (st == ADEM_OK || (strncmp(errmsg, fn, n) == 0 && errmsg[n] == ':')) return st;
    char tmp[ADEM_ERRMSG_LEN];
    memcpy(tmp, errmsg, sizeof tmp);
    const char *old = tmp[0] ? tmp : adem_status_str(st);
    size_t m = n + 2 < sizeof errmsg ? n + 2 : sizeof errmsg - 1;
    snprintf(errmsg, m + 1, "%s: ", fn);
    size_t k = strlen(errmsg);
    size_t rest = strlen(old);
    if (rest > sizeof errmsg - 1 - k) rest = sizeof errmsg - 1 - k;
    memcpy(errmsg + k, old, rest);
    errmsg[k + rest] = '\0';
    return st;
}
