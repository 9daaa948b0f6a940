/* Benchmark of specimen generation: the study's full AC13 wheel-tracking slab (300 x 300 x
 * 50 mm) and the creep cylinder (100 x 150 mm), default definitions. One line per specimen:
 * generation time, counts, fractions, air voids, worst coarse-sieve error, pebble errors.
 *
 *   bench-specimen [--threads T] [--seed S]      threads 0 = OpenMP's default
 *   bench-specimen [T] [S]                       (the same, positional) */
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int run(const char *name, adem_mould_type mould, int threads, uint64_t seed)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    d.mould = mould;
    d.threads = threads;
    d.seed = seed;
    adem_specimen *s = NULL;
    double t0 = now();
    adem_status st = adem_specimen_generate(&s, &d);
    double t1 = now();
    if (st) {
        fprintf(stderr, "%s: %s: %s\n", name, adem_status_name(st), adem_last_error());
        return 1;
    }
    adem_specimen_stats o;
    st = adem_specimen_stats_get(s, &o);
    double t2 = now();
    if (st) {
        fprintf(stderr, "%s: stats: %s\n", name, adem_last_error());
        adem_specimen_destroy(s);
        return 1;
    }
    double worst = 0;
    for (int i = 0; i < o.n_sieves; ++i)
        if (o.sieve_size[i] >= d.coarse_limit * (1 - 1e-12))
            worst = fmax(worst, fabs(o.coarse_passing_pct[i] - o.coarse_passing_target_pct[i]));
    printf("%-8s generate %7.2f s  stats %5.2f s  aggregates %7lld (unplaced %lld)  pebbles "
           "%8lld (%.1f/agg)  mastic %8lld  bonds %8lld (mm %lld, ma %lld)  coarse frac %.4f "
           "(target %.4f)  pebble frac %.4f  true air voids %.3f %% (+- %.3f, unreached %.3f; "
           "count %.3f)  ball density %.3f x mastic  polyhedra %.3f mm deep  mastic fill %.3f  "
           "worst coarse sieve %.2f pts  vol err %.4f/%.4f  shape err %.3f\n",
           name, t1 - t0, t2 - t1, (long long)o.aggregates, (long long)o.aggregates_unplaced,
           (long long)o.pebbles, o.pebbles_per_aggregate_mean, (long long)o.mastic_balls,
           (long long)o.bonds, (long long)o.bonds_mastic_mastic,
           (long long)o.bonds_mastic_aggregate, o.aggregate_fraction, o.aggregate_fraction_target,
           o.pebble_fraction, o.air_voids_true_pct, o.air_voids_true_se_pct,
           o.air_voids_unreached_pct, o.air_voids_pct, o.mastic_ball_density / o.mastic_density,
           o.max_polyhedron_penetration * 1e3, o.mastic_fill_ratio, worst, o.volume_error_mean,
           o.volume_error_max, o.shape_error_mean);
    fflush(stdout);
    adem_specimen_destroy(s);
    return 0;
}

int main(int argc, char **argv)
{
    static const char *prog = "bench-specimen";
    static const char *usage =
        "Usage: bench-specimen [--threads T] [--seed S]   (or: bench-specimen [T] [S])\n"
        "Generation of the AC13 slab and the creep cylinder: times and counts.\n";
    static const struct option opts[] = {{"threads", required_argument, 0, 't'},
                                         {"seed", required_argument, 0, 's'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int threads = 0, o, bad = 0;
    long long seed_ll = 1;
    const char *thr = NULL, *sd = NULL;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 't')
            thr = optarg;
        else if (o == 's')
            sd = optarg;
        else if (o == 'h')
            return ex_usage(usage, 0);
        else
            bad = 1;
    }
    if (!bad && optind < argc) thr = argv[optind++];
    if (!bad && optind < argc) sd = argv[optind++];
    if (!bad && thr) bad = ex_parse_int32(prog, "threads", thr, 0, 4096, &threads);
    if (!bad && sd) bad = ex_parse_int(prog, "seed", sd, 0, 9000000000000000000LL, &seed_ll);
    if (!bad && optind < argc) {
        fprintf(stderr, "%s: unexpected argument '%s'\n", prog, argv[optind]);
        bad = 1;
    }
    if (bad) return ex_usage(usage, 1);
    uint64_t seed = (uint64_t)seed_ll;
    bad = run("slab", ADEM_MOULD_SLAB, threads, seed);
    bad |= run("cylinder", ADEM_MOULD_CYLINDER, threads, seed);
    return bad;
}
