/* Run time against error of the virtual wheel tracking test on the default central section:
 * for each setting (acceleration = lambda sqrt(density scale), time-step safety, aggregate
 * stiffness ratio, threads) the cost of a pass (seconds, steps, sphere-steps per second) and
 * the rut after N passes and the mean rut rate over the second half of them, with their errors
 * against the first (least accelerated) setting, on the same specimen.
 *
 *   adem-bench-wheel [--passes N] [--threads T] [--seed S] [--quick]
 *                    [--run A,F,SAFETY,RATIO,THREADS[,MODE[,RAISE]]]...
 *     --run adds a setting (A: acceleration, F: density scale; lambda = A / sqrt F; MODE:
 *     plane (the 2-D section in plane mode, default) or sliceT (a 3-D slice of T mm between
 *     frictionless side walls, ADEM_WHEEL_TRACKING_SLICE); RAISE: 1 (default) raises the
 *     bodies lighter than the mastic ball's step to it, 0 keeps the true masses and takes the
 *     step of the lightest body); without
 *     any, the default table: A = 25, 50, 100, 200 at F = 1, A = 100 with F = 4, safety 0.6
 *     and aggregate ratio 30 at A = 100, and A = 100 on 1 thread.
 *     --quick: only A = 100 on 1 and 2 threads (the cost of a pass).
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#endif
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct setting {
    double accel, fscale, safety, ratio;
    int threads;
    double slice_mm; /* 0: plane mode */
    int raise;
} setting;

typedef struct outcome {
    double s_per_pass, steps_per_pass, msph_steps, d_n, rate, settle, ke, load_err, mass_added;
    int64_t spheres;
} outcome;

static double wall(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int run_one(const adem_specimen *src, const setting *s, int64_t passes, outcome *o)
{
    adem_wheel_tracking_def d;
    adem_wheel_tracking_def_init(&d);
    d.source = src;
    d.density_scale = s->fscale;
    d.lambda = s->accel / sqrt(s->fscale);
    d.safety = s->safety;
    d.aggregate_stiffness_ratio = s->ratio;
    d.threads = s->threads;
    d.passes = passes;
    d.raise_light_bodies = s->raise;
    if (s->slice_mm > 0) {
        d.specimen = ADEM_WHEEL_TRACKING_SLICE;
        d.slice_thickness = 1e-3 * s->slice_mm;
    }
    adem_wheel_tracking *wt;
    adem_status st = adem_wheel_tracking_create(&wt, &d);
    if (st) {
        fprintf(stderr, "create: %s (%s)\n", adem_status_name(st), adem_last_error());
        return 1;
    }
    double t0 = wall();
    st = adem_wheel_tracking_run(wt, passes, NULL, NULL);
    double t1 = wall();
    if (st) {
        fprintf(stderr, "run: %s (%s)\n", adem_status_name(st), adem_last_error());
        adem_wheel_tracking_destroy(wt);
        return 1;
    }
    adem_wheel_tracking_info I;
    adem_wheel_tracking_info_get(&I, wt);
    adem_wheel_tracking_pass *P = malloc((size_t)passes * sizeof *P);
    size_t n = 0;
    adem_wheel_tracking_passes_get(P, (size_t)passes, &n, wt);
    o->s_per_pass = (t1 - t0) / (double)n;
    o->steps_per_pass = (double)I.steps_per_pass;
    o->spheres = I.spheres;
    o->msph_steps = (double)I.spheres * (double)I.steps_per_pass / o->s_per_pass / 1e6;
    o->d_n = P[n - 1].rut;
    o->settle = P[n - 1].settlement;
    /* least-squares slope of the rut over the second half of the passes, m per pass */
    size_t a = n / 2;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, m = (double)(n - a);
    for (size_t k = a; k < n; ++k) {
        double x = (double)P[k].pass, y = P[k].rut;
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    o->rate = m > 1 ? (m * sxy - sx * sy) / (m * sxx - sx * sx) : NAN;
    double ke = 0, le = 0;
    for (size_t k = 0; k < n; ++k) {
        if (P[k].ke_ratio > ke) ke = P[k].ke_ratio;
        if (fabs(P[k].load_error_crossing) > le) le = fabs(P[k].load_error_crossing);
    }
    o->ke = ke, o->load_err = le;
    o->mass_added = I.mass_added_fraction;
    free(P);
    adem_wheel_tracking_destroy(wt);
    return 0;
}

int main(int argc, char **argv)
{
    int64_t passes = 8;
    int threads = 2, quick = 0;
    uint64_t seed = 1;
    setting list[32];
    int ns = 0;
    static const char *prog = "adem-bench-wheel";
    static const char *usage =
        "Usage: adem-bench-wheel [--passes N] [--threads T] [--seed S] [--quick] "
        "[--run A,F,SAFETY,RATIO,THREADS[,MODE[,RAISE]]]...\nWheel tracking on the default "
        "section (MODE plane, or sliceT: a T mm 3-D slice\nbetween frictionless walls): cost of a "
        "pass, run time against\nerror (tests/bench/README.md).\n";
    static const struct option opts[] = {{"passes", required_argument, 0, 'p'},
                                         {"threads", required_argument, 0, 't'},
                                         {"seed", required_argument, 0, 's'},
                                         {"quick", no_argument, 0, 'q'},
                                         {"run", required_argument, 0, 'r'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int opt, bad = 0;
    long long ll = 0;
    while (!bad && (opt = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (opt == 'p') {
            bad = ex_parse_int(prog, "passes", optarg, 0, 1000000, &ll);
            passes = ll;
        } else if (opt == 't')
            bad = ex_parse_int32(prog, "threads", optarg, 0, 4096, &threads);
        else if (opt == 's') {
            bad = ex_parse_int(prog, "seed", optarg, 0, 9000000000000000000LL, &ll);
            seed = (uint64_t)ll;
        } else if (opt == 'q')
            quick = 1;
        else if (opt == 'r') {
            if (ns >= 32) {
                fprintf(stderr, "%s: --run: 32 settings at most\n", prog);
                return 2;
            }
            setting *s = &list[ns];
            char mode[32] = "plane", tail;
            int raise = 1, got = sscanf(optarg, "%lf,%lf,%lf,%lf,%d,%31[^,],%d%c", &s->accel,
                                        &s->fscale, &s->safety, &s->ratio, &s->threads, mode,
                                        &raise, &tail);
            s->slice_mm = 0.0, s->raise = raise;
            int ok = got >= 5 && got <= 7 && (raise == 0 || raise == 1);
            if (ok && strcmp(mode, "plane") != 0)
                ok = sscanf(mode, "slice%lf%c", &s->slice_mm, &tail) == 1 && s->slice_mm > 0;
            if (!ok) {
                fprintf(stderr,
                        "%s: --run '%s': A,F,SAFETY,RATIO,THREADS[,plane|sliceT[,0|1]] (32 at "
                        "most)\n",
                        prog, optarg);
                return 2;
            }
            ns++;
        } else
            bad = opt != 'h';
        if (opt == 'h' || bad) return ex_usage(usage, bad);
    }
    if (optind < argc) return ex_usage(usage, 1);
    if (passes < 2) passes = 2;
    if (!ns) {
        setting def[] = {{25, 1, 0.3, 100, threads, 0, 1},  {50, 1, 0.3, 100, threads, 0, 1},
                         {100, 1, 0.3, 100, threads, 0, 1}, {200, 1, 0.3, 100, threads, 0, 1},
                         {100, 4, 0.3, 100, threads, 0, 1}, {100, 1, 0.6, 100, threads, 0, 1},
                         {100, 1, 0.3, 30, threads, 0, 1},  {100, 1, 0.3, 100, 1, 0, 1}};
        setting qk[] = {{100, 1, 0.3, 100, 1, 0, 1}, {100, 1, 0.3, 100, 2, 0, 1}};
        const setting *src = quick ? qk : def;
        ns = quick ? 2 : (int)(sizeof def / sizeof def[0]);
        memcpy(list, src, (size_t)ns * sizeof *list);
    }
    adem_specimen_def sd;
    adem_specimen_def_init(&sd);
    sd.mould = ADEM_MOULD_BOX;
    sd.mould_size[0] = 0.3, sd.mould_size[1] = 0.06, sd.mould_size[2] = 0.05;
    sd.fill_mastic = 0;
    sd.seed = seed;
    adem_specimen *spec;
    double tg = wall();
    if (adem_specimen_generate(&spec, &sd)) {
        fprintf(stderr, "generate: %s\n", adem_last_error());
        return 1;
    }
    printf("# wheel tracking on the central section (box 300 x 60 x 50 mm, seed %llu, generated "
           "in %.1f s), %lld passes each; errors against the first row\n",
           (unsigned long long)seed, wall() - tg, (long long)passes);
    printf("# %5s %5s %6s %5s %3s %8s %5s | %8s %7s %8s %7s | %9s %12s %9s | %7s %7s %7s | %8s "
           "%8s %7s\n",
           "A", "f", "safety", "ratio", "thr", "mode", "raise", "s/pass", "steps", "Msph-st/s",
           "spheres", "d_N mm", "rate um/pass", "settle mm", "err d_N", "err rate", "err set",
           "KE/E max", "load err", "m added");
    outcome ref = {0};
    for (int k = 0; k < ns; ++k) {
        outcome o;
        if (run_one(spec, &list[k], passes, &o)) return 1;
        if (k == 0) ref = o;
        char mode[32] = "plane";
        if (list[k].slice_mm > 0) snprintf(mode, sizeof mode, "slice%g", list[k].slice_mm);
        printf("  %5.0f %5.2g %6.2f %5.0f %3d %8s %5d | %8.2f %7.0f %8.2f %7lld | %9.5f %12.4f "
               "%9.5f | %+6.1f%% %+6.1f%% %+6.1f%% | %8.1e %8.1e %7.1e\n",
               list[k].accel, list[k].fscale, list[k].safety, list[k].ratio, list[k].threads, mode,
               list[k].raise, o.s_per_pass, o.steps_per_pass, o.msph_steps, (long long)o.spheres,
               1e3 * o.d_n, 1e6 * o.rate, 1e3 * o.settle, 100.0 * (o.d_n / ref.d_n - 1.0),
               100.0 * (o.rate / ref.rate - 1.0), 100.0 * (o.settle / ref.settle - 1.0), o.ke,
               o.load_err, o.mass_added);
        fflush(stdout);
    }
    adem_specimen_destroy(spec);
    return 0;
}
