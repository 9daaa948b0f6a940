/* Out-of-sample error of the creep calibration and the size effect behind it.
 *
 * Transfer (the default): the virtual creep test is calibrated (adem_creep_test_calibrate,
 * fit-and-rescale) on the creep example's scaled-down cylinder, 12 x 18 mm of 1 mm balls,
 * and its parameters then run on other specimens: cylinders of `scale` times its volume
 * (every length times scale^(1/3), the same lattice) and the same cylinder with balls of
 * another `radius`. Rows for each: the corrected parameters carried over (times the radius
 * ratio, the conversion's length) at the calibration's lambda, and the parameters predicted
 * from the calibration's bulk ones by the specimen's size factor
 * (adem_creep_test_micro_predict) at the predicted lambda (the calibration's x its height /
 * the specimen's) and, where that differs, at the calibration's lambda. Printed: balls, size
 * factor, lambda, the DEM strain's signed error against the macro Burger's curve at the end
 * of the test, its largest (and when) and RMS relative error over t >= 5 s, CPU seconds. The settings are
 * those of the example (lambda 4000, safety 0.8, 0.07 MPa after a 0.5 s ramp, 1800 s, 40
 * outputs) with the macro parameters of its data (E1 50 MPa, eta1 5 GPa s, E2 12 MPa, eta2
 * 180 MPa s).
 *
 * Size study (--study LIST): the elastic run alone (adem_creep_test_elastic_run) of
 * cylinders of D / d = each value of LIST (aspect ratio 1.5, 1 mm balls): the elastic factor
 * and its pieces (area ratio, surface, ends; see experiment.h), the ends' model with the
 * platen contacts alone (each end ball a spring K_mn carrying its share of the force), and
 * least-squares fits over the values of the smooth pieces: f_el / area_ratio = f_inf (1 + a x
 * + c x^2), free and with f_inf the closed-form bulk factor, surface = 1 + a x + c x^2, ends
 * = 1 + a x, x = d / D. --invariance: the same
 * elastic run at D / d = 6 and 12 for balls of 0.5, 0.75, 1 and 2 mm.
 *
 *   bench-creep-transfer [--scale S]... [--radius R]... [--duration S] [--no-transfer]
 *                        [--study D1,D2,...] [--invariance] [--threads N]
 *   defaults: --scale 2 --scale 4 --radius 0.75e-3 --duration 1800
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

#define PI 3.14159265358979323846
#define MAX_CASES 16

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

static void row(const char *what, const adem_creep_test_def *d, double scale, double g,
                const adem_creep_result *r, double cpu)
{
    size_t k = r->n - 1, worst = 0;
    double e = 0.0;
    for (size_t i = 0; i < r->n; ++i) {
        double x = fabs(r->strain[i] / r->strain_macro[i] - 1.0);
        if (r->t[i] >= d->error_from && x > e) e = x, worst = i;
    }
    printf("| %s | %.3g | %.1f x %.1f | %.2f | %.2f | %lld | %.4f | %.0f | %+.2f | %.2f (%.1f s) "
           "| %.2f | %.0f |\n",
           what, scale, 1e3 * d->diameter, 1e3 * d->height, 1e3 * d->ball_radius,
           d->diameter / (2.0 * d->ball_radius), (long long)r->balls, g, d->lambda,
           100.0 * (r->strain[k] / r->strain_macro[k] - 1.0), 100.0 * r->max_rel_error,
           r->t[worst], 100.0 * r->rms_rel_error, cpu);
    fflush(stdout);
}

static void transfer(const double *scales, int ns, const double *radii, int nr, double duration,
                     int threads)
{
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.012, d.height = 0.018;
    d.lambda = 4000.0, d.safety = 0.8, d.threads = threads;
    d.n_output = 40, d.error_from = 5.0, d.duration = duration;
    printf("| run | volume / calibration's | D x H (mm) | r (mm) | D/d | balls | size factor | "
           "lambda | error at the end (%%) | max error t >= 5 s (%%) (at) | RMS (%%) | CPU s |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    double c0 = cpu_seconds();
    adem_creep_calibration cal;
    CK(adem_creep_test_calibrate(&cal, &d, NULL, NULL));
    double c1 = cpu_seconds();
    row("calibration specimen, Liu/Dai/You parameters", &d, 1.0, cal.size_factor, &cal.before,
        0.0);
    row("calibration specimen, corrected (in sample)", &d, 1.0, cal.size_factor, &cal.after,
        c1 - c0);
    for (int i = 0; i < ns + nr; ++i) {
        adem_creep_test_def e = d;
        double vol = 1.0;
        if (i < ns) {
            double f = cbrt(scales[i]);
            e.diameter = f * d.diameter, e.height = f * d.height, vol = scales[i];
        } else {
            e.ball_radius = radii[i - ns];
        }
        /* carried over: the corrected parameters, times the conversion's length */
        const double L = e.ball_radius / d.ball_radius;
        e.micro = cal.micro_corrected;
        double *v = &e.micro.K_mn;
        for (int k = 0; k < 8; ++k)
            v[k] *= L;
        adem_creep_result r;
        double c2 = cpu_seconds();
        CK(adem_creep_test_run(&r, &e, NULL, NULL));
        double g = 0.0, lambda = 0.0, c3 = cpu_seconds();
        CK(adem_creep_test_micro_predict(&e.micro, &lambda, &g, &e, &cal, NULL, NULL));
        row("corrected parameters carried over (out of sample)", &e, vol, g, &r, c3 - c2);
        adem_creep_result_free(&r);
        CK(adem_creep_test_run(&r, &e, NULL, NULL));
        double c4 = cpu_seconds();
        row(lambda == e.lambda ? "predicted: size factor, lambda (out of sample)"
                               : "predicted: size factor, the calibration's lambda",
            &e, vol, g, &r, c4 - c3);
        adem_creep_result_free(&r);
        if (lambda != e.lambda) {
            e.lambda = lambda;
            CK(adem_creep_test_run(&r, &e, NULL, NULL));
            row("predicted: size factor, lambda (out of sample)", &e, vol, g, &r,
                cpu_seconds() - c4);
            adem_creep_result_free(&r);
        }
    }
    printf("\ncalibration: elastic factor %.4f, size factor %.4f, fit used %d, factors %.4f "
           "%.4f %.4f %.4f\n\n",
           cal.elastic_factor, cal.size_factor, cal.fit_used, cal.scale[0], cal.scale[1],
           cal.scale[2], cal.scale[3]);
    adem_creep_calibration_free(&cal);
}

/* Least squares y ~ sum_k p_k x^k, k < m (m <= 3), by the normal equations. */
static void polyfit(const double *x, const double *y, int n, int m, double *p)
{
    double A[3][4] = {{0}};
    for (int i = 0; i < n; ++i)
        for (int a = 0; a < m; ++a) {
            for (int b = 0; b < m; ++b)
                A[a][b] += pow(x[i], a + b);
            A[a][m] += pow(x[i], a) * y[i];
        }
    for (int c = 0; c < m; ++c) /* Gauss-Jordan; the matrix is positive definite */
        for (int a = 0; a < m; ++a) {
            if (a == c) continue;
            double f = A[a][c] / A[c][c];
            for (int b = 0; b <= m; ++b)
                A[a][b] -= f * A[c][b];
        }
    for (int a = 0; a < m; ++a)
        p[a] = A[a][m] / A[a][a];
}

static void elastic_def(adem_creep_test_def *d, double Dd, double r, int threads)
{
    adem_creep_test_def_init(d);
    d->ball_radius = r;
    d->diameter = Dd * 2.0 * r, d->height = 1.5 * d->diameter;
    d->threads = threads;
}

static void study(const double *Dd, int n, int threads)
{
    printf("| D/d | D x H (mm) | balls | layers | f_el | size factor | area ratio | surface | "
           "ends | ends, platen model | CPU s |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    double x[MAX_CASES], y[MAX_CASES], ys[MAX_CASES], ye[MAX_CASES], fb = 0.0;
    for (int i = 0; i < n; ++i) {
        adem_creep_test_def d;
        elastic_def(&d, Dd[i], 1e-3, threads);
        adem_creep_elastic_result e;
        double c0 = cpu_seconds();
        CK(adem_creep_test_elastic_run(&e, &d, NULL, NULL));
        double cpu = cpu_seconds() - c0;
        /* the ends with the platen contacts alone: the lattice between the end layers at the
         * gauge strain, plus each end ball's contact K_mn with its share of the force */
        const double r = d.ball_radius, F = d.stress * e.area, K = d.macro.E1 * 2.0 * r;
        const double lat = (double)(e.layers - 1) * sqrt(2.0) * r;
        const double walls = F / K * (1.0 / (double)e.end_balls[0] + 1.0 / (double)e.end_balls[1]);
        const double model = (e.gauge_strain * lat + walls) / (e.gauge_strain * e.height);
        printf("| %.4g | %.1f x %.1f | %lld | %lld | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f | "
               "%.1f |\n",
               Dd[i], 1e3 * d.diameter, 1e3 * d.height, (long long)e.balls, (long long)e.layers,
               e.factor, e.size_factor, e.area_ratio, e.surface_factor, e.end_factor, model, cpu);
        fflush(stdout);
        x[i] = 1.0 / Dd[i], y[i] = e.factor / e.area_ratio;
        ys[i] = e.surface_factor - 1.0, ye[i] = e.end_factor - 1.0;
        fb = e.bulk_factor;
    }
    if (n >= 3) {
        double p[3], s[3], q[3];
        polyfit(x, y, n, 3, p);
        double ys1[MAX_CASES], ye1[MAX_CASES];
        for (int i = 0; i < n; ++i) /* 1 + a x + c x^2: fit (s - 1) / x = a + c x */
            ys1[i] = ys[i] / x[i], ye1[i] = ye[i] / x[i];
        polyfit(x, ys1, n, 2, s);
        polyfit(x, ye1, n, 1, q);
        /* with f_inf the closed form: (f_el / area_ratio / fb - 1) / x = a + c x */
        double yb[MAX_CASES], b[2], worst = 0.0;
        for (int i = 0; i < n; ++i)
            yb[i] = (y[i] / fb - 1.0) / x[i];
        polyfit(x, yb, n, 2, b);
        for (int i = 0; i < n; ++i)
            worst = fmax(worst, fabs(fb * (1.0 + b[0] * x[i] + b[1] * x[i] * x[i]) / y[i] - 1.0));
        printf("\nfits over D/d = %g .. %g, x = d/D: f_el / area_ratio = %.4f (1 %+.3f x %+.3f "
               "x^2) (closed-form bulk factor %.4f: f_inf %+.2f %% off); with f_inf = the closed "
               "form: %.4f (1 %+.3f x %+.3f x^2), largest residual %.2f %%; surface = 1 %+.3f x "
               "%+.3f x^2; ends = 1 %+.3f x; area ratio ~ (1 - x)^-2 = 1 + 2 x + 3 x^2 + ...\n\n",
               Dd[0], Dd[n - 1], p[0], p[1] / p[0], p[2] / p[0], fb, 100.0 * (p[0] / fb - 1.0), fb,
               b[0], b[1], 100.0 * worst, s[0], s[1], q[0]);
    } else {
        printf("\n");
    }
}

static void invariance(int threads)
{
    static const double Dd[2] = {6.0, 12.0}, radii[4] = {0.5e-3, 0.75e-3, 1e-3, 2e-3};
    printf("| D/d | r (mm) | balls | f_el | surface | ends | steps |\n|---|---|---|---|---|---|---|\n");
    for (int i = 0; i < 2; ++i)
        for (int k = 0; k < 4; ++k) {
            adem_creep_test_def d;
            elastic_def(&d, Dd[i], radii[k], threads);
            adem_creep_elastic_result e;
            CK(adem_creep_test_elastic_run(&e, &d, NULL, NULL));
            printf("| %.0f | %.2f | %lld | %.8f | %.8f | %.8f | %lld |\n", Dd[i], 1e3 * radii[k],
                   (long long)e.balls, e.factor, e.surface_factor, e.end_factor,
                   (long long)e.steps);
            fflush(stdout);
        }
    printf("\n");
}

/* A comma-separated list of numbers in [lo, hi]. */
static int parse_list(const char *prog, const char *opt, const char *arg, double lo, double hi,
                      double *out, int *n)
{
    char buf[512];
    snprintf(buf, sizeof buf, "%s", arg);
    *n = 0;
    for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ",")) {
        if (*n == MAX_CASES) {
            fprintf(stderr, "%s: --%s takes at most %d values\n", prog, opt, MAX_CASES);
            return 1;
        }
        if (ex_parse_double(prog, opt, tok, lo, hi, &out[(*n)++])) return 1;
    }
    return *n == 0;
}

int main(int argc, char **argv)
{
    double scales[MAX_CASES], radii[MAX_CASES], Dd[MAX_CASES], duration = 1800.0;
    int ns = 0, nr = 0, nd = 0, threads = 1, do_transfer = 1, do_inv = 0;
    static const char *prog = "bench-creep-transfer";
    static const char *usage =
        "Usage: bench-creep-transfer [--scale S]... [--radius R]... [--duration S] "
        "[--no-transfer]\n"
        "                            [--study D1,D2,...] [--invariance] [--threads N]\n"
        "Calibrates the creep test on the 12 x 18 mm cylinder of 1 mm balls and runs its\n"
        "parameters on cylinders of S times its volume and on balls of radius R m (default\n"
        "--scale 2 --scale 4 --radius 0.75e-3): carried over and predicted by the size factor.\n"
        "--study: the elastic factor and its pieces at D/d = D1, D2, ... (aspect 1.5);\n"
        "--invariance: the elastic run at D/d 6 and 12 for balls of 0.5 .. 2 mm.\n";
    static const struct option opts[] = {{"scale", required_argument, 0, 's'},
                                         {"radius", required_argument, 0, 'r'},
                                         {"duration", required_argument, 0, 'd'},
                                         {"no-transfer", no_argument, 0, 'n'},
                                         {"study", required_argument, 0, 'S'},
                                         {"invariance", no_argument, 0, 'i'},
                                         {"threads", required_argument, 0, 't'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o, bad = 0;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if ((o == 's' && ns == MAX_CASES) || (o == 'r' && nr == MAX_CASES)) {
            fprintf(stderr, "%s: at most %d of --scale and of --radius\n", prog, MAX_CASES);
            return 2;
        }
        if (o == 's')
            bad = ex_parse_double(prog, "scale", optarg, 0.01, 1000.0, &scales[ns++]);
        else if (o == 'r')
            bad = ex_parse_double(prog, "radius", optarg, 1e-4, 3e-3, &radii[nr++]);
        else if (o == 'd')
            bad = ex_parse_double(prog, "duration", optarg, 10.0, 1e5, &duration);
        else if (o == 'n')
            do_transfer = 0;
        else if (o == 'S')
            bad = parse_list(prog, "study", optarg, 2.0, 100.0, Dd, &nd);
        else if (o == 'i')
            do_inv = 1;
        else if (o == 't')
            bad = ex_parse_int32(prog, "threads", optarg, 0, 4096, &threads);
        else
            bad = o != 'h';
        if (o == 'h' || bad) return ex_usage(usage, bad);
    }
    if (optind < argc) return ex_usage(usage, 1);
    if (ns == 0 && nr == 0) scales[ns++] = 2.0, scales[ns++] = 4.0, radii[nr++] = 0.75e-3;
    if (do_transfer) transfer(scales, ns, radii, nr, duration, threads);
    if (nd) study(Dd, nd, threads);
    if (do_inv) invariance(threads);
    return 0;
}
