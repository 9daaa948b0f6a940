/* Out-of-sample error of the corrected contact parameters (the creep calibration's): the
 * virtual creep test is calibrated (adem_creep_test_calibrate, fit-and-rescale) on the
 * creep example's scaled-down cylinder, 12 x 18 mm, and the corrected micro parameters are
 * then run unchanged (adem_creep_test_run with def.micro) on cylinders of `scale` times its
 * volume (the same FCC lattice of 1 mm balls, every length times scale^(1/3)). Printed for
 * each: balls, and the DEM strain's largest and RMS relative error against the macro
 * Burger's curve over t >= 5 s, with the signed error at the end of the test. The settings
 * are those of the example (lambda 4000, safety 0.8, 0.07 MPa after a 0.5 s ramp, 1800 s,
 * 40 outputs) with the macro parameters of the example's data (E1 50 MPa, eta1 5 GPa s, E2
 * 12 MPa, eta2 180 MPa s).
 *
 *   bench-creep-transfer [--scale S]... [--threads N]     default: --scale 2
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L /* clock_gettime */
#endif
#include <asphaltdem/asphaltdem.h>
#include <asphaltdem/experiment.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double cpu_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#define CK(call)                                                                                   \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "%s: %s: %s\n", #call, adem_status_name(st_), adem_last_error());     \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

static void row(const char *what, double scale, const adem_creep_test_def *d,
                const adem_creep_result *r, double cpu)
{
    size_t k = r->n - 1;
    printf("| %s | %.3g | %.1f x %.1f | %lld | %+.2f | %.2f | %.2f | %.0f |\n", what, scale,
           1e3 * d->diameter, 1e3 * d->height, (long long)r->balls,
           100.0 * (r->strain[k] / r->strain_macro[k] - 1.0), 100.0 * r->max_rel_error,
           100.0 * r->rms_rel_error, cpu);
    fflush(stdout);
}

int main(int argc, char **argv)
{
    double scales[8];
    int ns = 0, threads = 1;
    for (int a = 1; a < argc; ++a) {
        if (!strcmp(argv[a], "--scale") && a + 1 < argc && ns < 8)
            scales[ns++] = atof(argv[++a]);
        else if (!strcmp(argv[a], "--threads") && a + 1 < argc)
            threads = atoi(argv[++a]);
        else {
            fprintf(stderr, "usage: %s [--scale S]... [--threads N]\n", argv[0]);
            return 2;
        }
    }
    if (ns == 0) scales[ns++] = 2.0;
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.012, d.height = 0.018;
    d.lambda = 4000.0, d.safety = 0.8, d.threads = threads;
    d.n_output = 40, d.error_from = 5.0;
    printf("| run | volume / calibration's | D x H (mm) | balls | error at 1800 s (%%) | max "
           "error t >= 5 s (%%) | RMS (%%) | CPU s |\n|---|---|---|---|---|---|---|---|\n");
    double c0 = cpu_seconds();
    adem_creep_calibration cal;
    CK(adem_creep_test_calibrate(&cal, &d, NULL, NULL));
    double c1 = cpu_seconds();
    row("calibration specimen, Liu/Dai/You parameters", 1.0, &d, &cal.before, 0.0);
    row("calibration specimen, corrected (in sample)", 1.0, &d, &cal.after, c1 - c0);
    for (int i = 0; i < ns; ++i) {
        adem_creep_test_def e = d;
        double f = cbrt(scales[i]);
        e.diameter = f * d.diameter, e.height = f * d.height;
        e.micro = cal.micro_corrected;
        adem_creep_result r;
        double c2 = cpu_seconds();
        CK(adem_creep_test_run(&r, &e, NULL, NULL));
        row("corrected parameters, other size (out of sample)", scales[i], &e, &r,
            cpu_seconds() - c2);
        adem_creep_result_free(&r);
    }
    adem_creep_calibration_free(&cal);
    return 0;
}
