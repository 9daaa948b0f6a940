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
