/* host-probe: what this machine's cores give the engine's threads, in figures.
 *
 *   build/tests/bench/host-probe [--threads T]   (default: all OpenMP threads, at least 2;
 *                                                 a bare T is the same)
 *
 * Prints, for the thread count asked:
 *   - the round trip of one cache line between thread 0 and thread 1 (a flag passed back and
 *     forth): what every barrier, region start and shared boundary sphere pays per transfer;
 *   - the cost of an empty OpenMP parallel region and of one barrier inside a region;
 *   - each thread's rate alone and all together on private work: multiply-adds in registers
 *     (compute) and a sum over a private 8 MB buffer (memory); ratio = together / alone.
 * A ratio near 1 with a long round trip means separate but distant cores: the engine's
 * threads scale on big scenes and pay fixed costs per step on small ones (README, "Speed").
 * Figures, not a test: nothing here fails. */
#include "example_util.h"

#include <getopt.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/spinbar.h"

#ifdef _OPENMP
#include <omp.h>
#else
int main(void)
{
    puts("host-probe: built without OpenMP, nothing to measure");
    return 0;
}
#endif

#ifdef _OPENMP
static _Alignas(64) atomic_long flag;

static double ping_pong(long n)
{
    double t0 = 0.0, t1 = 0.0;
    atomic_store(&flag, 0);
#pragma omp parallel num_threads(2)
    {
        int id = omp_get_thread_num();
#pragma omp barrier
        if (id == 0) t0 = omp_get_wtime();
        for (long i = 0; i < n; ++i) {
            long want = 2 * i + id, next = 2 * i + id + 1;
            while (atomic_load_explicit(&flag, memory_order_acquire) != want) {
            }
            atomic_store_explicit(&flag, next, memory_order_release);
        }
        if (id == 0) t1 = omp_get_wtime();
    }
    return (t1 - t0) / (double)n;
}

static volatile double sink;

/* compute: 16 independent multiply-add chains; memory: sums a private buffer */
static double work(int kind, double *buf, long nbuf, long reps)
{
    double acc[16];
    for (int k = 0; k < 16; ++k) acc[k] = 1.0 + 1e-9 * k;
    if (kind == 0) {
        for (long r = 0; r < reps; ++r)
            for (int k = 0; k < 16; ++k) acc[k] = acc[k] * 0.9999999 + 1e-7;
    } else {
        for (long r = 0; r < reps; ++r)
            for (long i = 0; i < nbuf; i += 16)
                for (int k = 0; k < 16; ++k) acc[k] += buf[i + k];
    }
    double s = 0.0;
    for (int k = 0; k < 16; ++k) s += acc[k];
    return s;
}

static double rate(int kind, int nt, double **bufs, long nbuf, long reps, int only)
{
    double t0 = omp_get_wtime();
#pragma omp parallel num_threads(nt)
    {
        int id = omp_get_thread_num();
        if (only < 0 || id == only) sink = work(kind, bufs[id], nbuf, reps);
    }
    return (double)reps / (omp_get_wtime() - t0);
}

int main(int argc, char **argv)
{
    static const char *prog = "host-probe";
    static const char *usage =
        "Usage: host-probe [--threads T]   (or: host-probe [T]; default all OpenMP threads, "
        ">= 2)\nWhat the cores give threads: cache line round trip, region and barrier\n"
        "cost, per-thread compute and memory rates alone and together.\n";
    static const struct option opts[] = {
        {"threads", required_argument, 0, 't'}, {"help", no_argument, 0, 'h'}, {0, 0, 0, 0}};
    int nt = omp_get_max_threads(), o, bad = 0;
    const char *thr = NULL;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 't')
            thr = optarg;
        else if (o == 'h')
            return ex_usage(usage, 0);
        else
            bad = 1;
    }
    if (!bad && optind < argc) thr = argv[optind++];
    if (!bad && thr) bad = ex_parse_int32(prog, "threads", thr, 1, 4096, &nt);
    if (!bad && optind < argc) {
        fprintf(stderr, "%s: unexpected argument '%s'\n", prog, argv[optind]);
        bad = 1;
    }
    if (bad) return ex_usage(usage, 1);
    if (nt < 2) nt = 2;
    printf("host-probe: %d threads (%d CPUs online to OpenMP)\n", nt, omp_get_num_procs());
    ping_pong(20000); /* warm up */
    double rt = ping_pong(200000);
    printf("cache line round trip thread 0 <-> 1: %.0f ns (one way ~%.0f ns)\n", rt * 1e9,
           rt * 5e8);
    const int nreg = 20000;
    double t0 = omp_get_wtime();
    for (int k = 0; k < nreg; ++k) {
#pragma omp parallel num_threads(nt)
        sink = omp_get_thread_num();
    }
    double treg = (omp_get_wtime() - t0) / nreg;
    t0 = omp_get_wtime();
#pragma omp parallel num_threads(nt)
    for (int k = 0; k < nreg; ++k) {
#pragma omp barrier
    }
    double tbar = (omp_get_wtime() - t0) / nreg;
    printf("empty parallel region: %.2f us; barrier: %.2f us\n", treg * 1e6, tbar * 1e6);
    /* the engine's spinning barriers (lib/core/spinbar.h), as a chained run meets them */
    adem_spinbar sb;
    adem_flagbar fb;
    adem_flagbar_slot *slots = NULL;
    int nslots = 0;
    if (adem_flagbar_reserve(&slots, &nslots, nt)) return 1;
    double tsb = 0.0, tfb = 0.0;
#pragma omp parallel num_threads(nt)
    {
        int id = omp_get_thread_num();
        unsigned sense = 0, round = 0;
        if (id == 0) adem_spinbar_init(&sb, omp_get_num_threads());
        if (id == 0) adem_flagbar_init(&fb, slots, omp_get_num_threads());
#pragma omp barrier
        double a = omp_get_wtime();
        for (int k = 0; k < nreg; ++k) adem_spinbar_wait(&sb, &sense);
        double b = omp_get_wtime();
        for (int k = 0; k < nreg; ++k) adem_flagbar_wait(&fb, id, &round);
        double c = omp_get_wtime();
        if (id == 0) tsb = (b - a) / nreg, tfb = (c - b) / nreg;
    }
    free(slots);
    printf("spinning barriers: one counter %.2f us, a line per thread %.2f us\n", tsb * 1e6,
           tfb * 1e6);
    const long nbuf = (8L << 20) / 8;
    double **bufs = malloc((size_t)nt * sizeof *bufs);
    if (!bufs) return 1;
    for (int t = 0; t < nt; ++t) {
        bufs[t] = malloc((size_t)nbuf * sizeof **bufs);
        if (!bufs[t]) return 1;
        for (long i = 0; i < nbuf; ++i) bufs[t][i] = 1e-9 * (double)i;
    }
    const char *names[2] = {"compute (G multiply-adds/s)", "memory (GB/s over 8 MB each)"};
    const long reps[2] = {20000000L, 40L};
    const double per_rep[2] = {16e-9, 8.0 * (double)nbuf * 1e-9}; /* units of one rep */
    for (int kind = 0; kind < 2; ++kind) {
        double alone_sum = 0.0, alone_max = 0.0;
        printf("%s alone:", names[kind]);
        for (int t = 0; t < nt; ++t) {
            double r = rate(kind, nt, bufs, nbuf, reps[kind], t) * per_rep[kind];
            alone_sum += r, alone_max = r > alone_max ? r : alone_max;
            printf(" t%d %.1f", t, r);
        }
        double together = rate(kind, nt, bufs, nbuf, reps[kind], -1) * per_rep[kind];
        printf("; together %.1f per thread, ratio to the fastest alone %.2f (capacity %.2f)\n",
               together, together / alone_max, alone_sum / alone_max);
    }
    for (int t = 0; t < nt; ++t) free(bufs[t]);
    free(bufs);
    return 0;
}
#endif
