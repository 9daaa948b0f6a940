/* Helpers shared by the example programs (examples/) and the benchmark programs (tests/bench/):
 * number parsing for command-line options and the lookup of the data files installed with the
 * examples. Not part of the library's API. */
#ifndef ADEM_EXAMPLE_UTIL_H
#define ADEM_EXAMPLE_UTIL_H

#include <stddef.h>

/* Parses ARG, the value of option --OPT of program PROG, as a finite number in [lo, hi]
 * (strtod: the whole string, "1e3" is 1000). Returns 0 and sets *out, or prints
 * "PROG: --OPT: 'ARG' is not a number in [lo, hi]" on stderr and returns -1 (exit 2). */
int ex_parse_double(const char *prog, const char *opt, const char *arg, double lo, double hi,
                    double *out);

/* The same for a whole number in [lo, hi]: decimal digits (strtoll), or a number that strtod
 * reads whole and that is an exact integer ("1e3" is 1000, "2.5" is an error). */
int ex_parse_int(const char *prog, const char *opt, const char *arg, long long lo, long long hi,
                 long long *out);

/* ex_parse_int into an int (the range must fit an int). */
int ex_parse_int32(const char *prog, const char *opt, const char *arg, int lo, int hi, int *out);

/* Prints USAGE (a text ending in a newline) on stdout and returns 0 when bad is 0 (--help), or
 * on stderr and returns 2 (a bad command line): main returns what it returns. */
int ex_usage(const char *usage, int bad);

/* Finds NAME, a data file installed with the examples (the creep test's CSV, the plot scripts):
 *   1. $ASPHALTDEM_DATA_DIR/NAME when that variable is set and not empty (and only there);
 *   2. NAME beside the running executable (/proc/self/exe: the build tree, where meson copies
 *      the files next to the programs);
 *   3. ADEM_EXAMPLE_DATA_DIR/NAME, relative to the executable's folder unless absolute (set by
 *      examples/meson.build: the install's datadir/asphaltdem as seen from its bindir, as a
 *      rule ../share/asphaltdem).
 * Writes the first that exists into buf (size bytes) and returns 0; otherwise prints where it
 * looked, prefixed with PROG, on stderr and returns -1. */
int ex_data_file(char *buf, size_t size, const char *prog, const char *name);

#endif
