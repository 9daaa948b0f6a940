/* Option numbers and data files of the example and benchmark programs (example_util.h). */
#define _XOPEN_SOURCE 700 /* realpath */
#include "example_util.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef ADEM_EXAMPLE_DATA_DIR
#define ADEM_EXAMPLE_DATA_DIR "../share/asphaltdem"
#endif

int ex_parse_double(const char *prog, const char *opt, const char *arg, double lo, double hi,
                    double *out)
{
    char *end = NULL;
    errno = 0;
    double v = arg ? strtod(arg, &end) : NAN;
    if (!arg || end == arg || *end || errno == ERANGE || !isfinite(v) || v < lo || v > hi) {
        fprintf(stderr, "%s: --%s: '%s' is not a number in [%g, %g]\n", prog, opt, arg ? arg : "",
                lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int ex_parse_int(const char *prog, const char *opt, const char *arg, long long lo, long long hi,
                 long long *out)
{
    char *end = NULL;
    long long v = 0;
    int ok = 0;
    if (arg && *arg) {
        errno = 0;
        v = strtoll(arg, &end, 10);
        ok = end != arg && !*end && errno != ERANGE;
        if (!ok) { /* "1e3": a whole number written as a floating-point one */
            errno = 0;
            double d = strtod(arg, &end);
            /* 9.2e18 is past LLONG_MAX: compare in double before converting */
            ok = end != arg && !*end && errno != ERANGE && isfinite(d) && d == floor(d) &&
                 d >= -9.2e18 && d <= 9.2e18;
            if (ok) v = (long long)d;
        }
    }
    if (!ok || v < lo || v > hi) {
        fprintf(stderr, "%s: --%s: '%s' is not a whole number in [%lld, %lld]\n", prog, opt,
                arg ? arg : "", lo, hi);
        return -1;
    }
    *out = v;
    return 0;
}

int ex_parse_int32(const char *prog, const char *opt, const char *arg, int lo, int hi, int *out)
{
    long long v;
    if (ex_parse_int(prog, opt, arg, lo, hi, &v)) return -1;
    *out = (int)v;
    return 0;
}

int ex_usage(const char *usage, int bad)
{
    fputs(usage, bad ? stderr : stdout);
    return bad ? 2 : 0;
}

/* dir/name into buf if it fits and the file can be read (without "..", where it fits) */
static int try_path(char *buf, size_t size, const char *dir, const char *name)
{
    int n = snprintf(buf, size, "%s/%s", dir, name);
    if (n <= 0 || (size_t)n >= size || access(buf, R_OK) != 0) return 0;
    char *real = realpath(buf, NULL);
    if (real && strlen(real) < size) strcpy(buf, real);
    free(real);
    return 1;
}

int ex_data_file(char *buf, size_t size, const char *prog, const char *name)
{
    const char *env = getenv("ASPHALTDEM_DATA_DIR");
    if (env && *env) {
        if (try_path(buf, size, env, name)) return 0;
        fprintf(stderr, "%s: %s not found in ASPHALTDEM_DATA_DIR=%s\n", prog, name, env);
        return -1;
    }
    char exe[4096], dir[4096 + 64];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash) *slash = '\0';
        if (try_path(buf, size, exe, name)) return 0;
        if (ADEM_EXAMPLE_DATA_DIR[0] == '/')
            snprintf(dir, sizeof dir, "%s", ADEM_EXAMPLE_DATA_DIR);
        else
            snprintf(dir, sizeof dir, "%s/%s", exe, ADEM_EXAMPLE_DATA_DIR);
        if (try_path(buf, size, dir, name)) return 0;
        fprintf(stderr,
                "%s: %s not found beside the program (%s) nor in %s; set "
                "ASPHALTDEM_DATA_DIR to the folder that holds it\n",
                prog, name, exe, dir);
        return -1;
    }
    if (ADEM_EXAMPLE_DATA_DIR[0] == '/' && try_path(buf, size, ADEM_EXAMPLE_DATA_DIR, name))
        return 0;
    fprintf(stderr,
            "%s: cannot read /proc/self/exe to find %s; set ASPHALTDEM_DATA_DIR to the "
            "folder that holds it\n",
            prog, name);
    return -1;
}
