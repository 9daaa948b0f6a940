/* Run time against error of the virtual creep test (adem_creep_test_run) for several time
 * steps and time-scaling factors lambda. The reference is the finest step at lambda = 1 (no
 * time scaling), so that both accelerations are measured against the unaccelerated DEM; the
 * error of every run is the largest (and the RMS) relative difference of its strain from the
 * reference's at the output times after the loading ramp. The macro curve is shown too.
 *
 * lambda = 1 costs duration / dt steps, hence the short default window of the real mastic
 * (2 s: the 0.5 s loading ramp and the start of the delayed elasticity, where time scaling
 * errs most; later the creep is slower and any lambda errs less).
 *
 *   adem-bench-creep [--duration S] [--diameter M] [--height M] [--threads N] [--quick]
 *     --quick: lambda 1 only at the reference step (a few minutes less)
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#endif
#include <asphaltdem/asphaltdem.h>
#include <asphaltdem/experiment.h>

#include "example_util.h"

#include <getopt.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

typedef struct run {
    double lambda, safety, cpu;
    adem_creep_result r;
} run;

static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void setup(adem_creep_test_def *d, double diameter, double height, double duration,
                  int threads, const double *t, size_t n)
{
    adem_creep_test_def_init(d);
    d->diameter = diameter, d->height = height, d->duration = duration;
    d->threads = threads;
    d->output_times = t, d->n_output = n;
    d->error_from = 0.5; /* after the ramp */
}

int main(int argc, char **argv)
{
    double duration = 2.0, diameter = 0.010, height = 0.015;
    int threads = 1, quick = 0;
    static const char *prog = "adem-bench-creep";
    static const char *usage =
        "Usage: adem-bench-creep [--duration S] [--diameter M] [--height M] [--threads N] "
        "[--quick]\nVirtual creep test: run time against error for dt and lambda.\n";
    static const struct option opts[] = {{"duration", required_argument, 0, 'd'},
                                         {"diameter", required_argument, 0, 'D'},
                                         {"height", required_argument, 0, 'H'},
                                         {"threads", required_argument, 0, 't'},
                                         {"quick", no_argument, 0, 'q'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o, bad = 0;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 'd')
            bad = ex_parse_double(prog, "duration", optarg, 0.0, 1e6, &duration);
        else if (o == 'D')
            bad = ex_parse_double(prog, "diameter", optarg, 1e-4, 10.0, &diameter);
        else if (o == 'H')
            bad = ex_parse_double(prog, "height", optarg, 1e-4, 10.0, &height);
        else if (o == 't')
            bad = ex_parse_int32(prog, "threads", optarg, 0, 4096, &threads);
        else if (o == 'q')
            quick = 1;
        else
            bad = o != 'h';
        if (o == 'h' || bad) return ex_usage(usage, bad);
    }
    if (optind < argc) return ex_usage(usage, 1);
    if (!(duration > 0.5)) {
        fprintf(stderr, "--duration must exceed the 0.5 s loading ramp\n");
        return 2;
    }
    enum { NT = 20 };
    double t[NT];
    for (int i = 0; i < NT; ++i)
        t[i] = 0.1 * pow(duration / 0.1, (double)i / (NT - 1));
    t[NT - 1] = duration;

    const double ref_safety = 0.25;
    const double lambdas[] = {1.0, 10.0, 100.0, 1000.0};
    const double safeties[] = {0.25, 0.5, 1.0};
    run runs[16];
    int nr = 0;
    for (size_t i = 0; i < sizeof lambdas / sizeof lambdas[0]; ++i)
        for (size_t j = 0; j < sizeof safeties / sizeof safeties[0]; ++j) {
            if (quick && lambdas[i] == 1.0 && safeties[j] != ref_safety) continue;
            runs[nr].lambda = lambdas[i], runs[nr].safety = safeties[j];
            ++nr;
        }
    printf("virtual creep test: %g x %g mm specimen, SBS mastic (E1 50 MPa, eta1 5e9 Pa s, E2 12 "
           "MPa, eta2 1.8e8 Pa s), 0.07 MPa, %g s, %d thread(s)\n",
           1e3 * diameter, 1e3 * height, duration, threads);
    printf("reference: lambda = 1, dt = %g x the critical step (the finest); errors over the %d "
           "output times in [0.5, %g] s\n\n",
           ref_safety, NT, duration);
    for (int k = 0; k < nr; ++k) {
        adem_creep_test_def d;
        setup(&d, diameter, height, duration, threads, t, NT);
        d.lambda = runs[k].lambda, d.safety = runs[k].safety;
        double c0 = cpu_seconds();
        adem_status st = adem_creep_test_run(&runs[k].r, &d, NULL, NULL);
        runs[k].cpu = cpu_seconds() - c0;
        if (st) {
            fprintf(stderr, "lambda %g safety %g: %s (%s)\n", d.lambda, d.safety,
                    adem_status_name(st), adem_last_error());
            return 1;
        }
        fprintf(stderr, "  lambda %6g  safety %4g: %9lld steps, %7.2f s (CPU %.2f s)\n", d.lambda,
                d.safety, (long long)runs[k].r.steps, runs[k].r.wall_seconds, runs[k].cpu);
    }
    const adem_creep_result *ref = &runs[0].r;
    printf("%8s %7s %10s %10s %9s %9s %12s %12s %12s\n", "lambda", "safety", "dt (s)", "steps",
           "wall (s)", "CPU (s)", "max err ref", "rms err ref", "max err mac");
    for (int k = 0; k < nr; ++k) {
        const adem_creep_result *r = &runs[k].r;
        double mx = 0.0, ss = 0.0;
        int m = 0;
        for (size_t i = 0; i < r->n; ++i) {
            if (r->t[i] < 0.5) continue;
            double e = fabs(r->strain[i] / ref->strain[i] - 1.0);
            if (e > mx) mx = e;
            ss += e * e, ++m;
        }
        printf("%8g %7g %10.3e %10lld %9.2f %9.2f %12.3e %12.3e %12.3e%s\n", runs[k].lambda,
               runs[k].safety, r->dt, (long long)r->steps, r->wall_seconds, runs[k].cpu, mx,
               sqrt(ss / (m ? m : 1)), r->max_rel_error, k == 0 ? "  (reference)" : "");
    }
    printf("\n(max err mac: against the macro Burger's curve with the uncorrected Liu/Dai/You "
           "parameters, i.e. mostly the lattice's modulus; %lld balls, axial wave period "
           "%.3g s)\n",
           (long long)ref->balls, ref->wave_period);
    for (int k = 0; k < nr; ++k)
        adem_creep_result_free(&runs[k].r);
    return 0;
}
