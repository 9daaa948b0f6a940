/* The wheel's rubber on the default central section (adem_wheel_tracking_info's tuning, see
 * lib/analysis/rubber.h): the patch and pressure the fit gives on the frozen surface, what the
 * wheel makes at the crossings when every body of the specimen is held fixed (the standard's
 * rigid plate: the check of the fit by the DEM), and what it makes on the compliant section,
 * pass by pass, with the rut and the settlement.
 *
 *   adem-bench-rubber [--passes N] [--lambda L] [--threads T] [--seed S]
 */
#include <asphaltdem/asphaltdem.h>

#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void usage(FILE *f, const char *argv0)
{
    fprintf(f,
            "usage: %s [--passes N] [--lambda L] [--threads T] [--seed S]\n"
            "  the rubber's patch and pressure on the default central section: the fit on the\n"
            "  frozen surface, the DEM with the specimen held fixed (2 passes), and N passes\n"
            "  (default 8) on the compliant section at lambda L (default 50)\n",
            argv0);
}

static int num(const char *s, double lo, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !(v >= lo)) return 1;
    *out = v;
    return 0;
}

static int run(const adem_specimen *src, double lambda, int threads, int passes, int frozen)
{
    adem_wheel_tracking_def d;
    adem_wheel_tracking_def_init(&d);
    d.source = src;
    d.lambda = lambda;
    d.threads = threads;
    d.passes = passes;
    adem_wheel_tracking *wt;
    if (adem_wheel_tracking_create(&wt, &d)) {
        fprintf(stderr, "adem-bench-rubber: %s\n", adem_last_error());
        return 1;
    }
    adem_wheel_tracking_info I;
    adem_wheel_tracking_info_get(&I, wt);
    if (frozen) {
        printf("# rubber k = %.6g N/m per contact; the fit on the frozen surface: patch %.3f mm "
               "(sd %.3f mm over the path), pressure %.4f MPa, deflection %.3f mm; load %.3f N "
               "over %.1f mm\n",
               I.wheel_stiffness, 1e3 * I.rubber_patch_mean, 1e3 * I.rubber_patch_sd,
               1e-6 * I.rubber_pressure, 1e3 * I.rubber_deflection, I.wheel_load,
               1e3 * I.thickness);
        fflush(stdout);
        adem_world *w;
        adem_wheel_tracking_parts_get(&w, NULL, NULL, wt);
        for (int64_t b = 0; b < adem_world_body_count(w); ++b)
            adem_world_set_fixed(w, b, 1);
    }
    if (adem_wheel_tracking_run(wt, passes, NULL, NULL)) {
        fprintf(stderr, "adem-bench-rubber: %s\n", adem_last_error());
        adem_wheel_tracking_destroy(wt);
        return 1;
    }
    adem_wheel_tracking_pass P[256];
    size_t n = 0;
    adem_wheel_tracking_passes_get(P, 256, &n, wt);
    for (size_t k = 0; k < n; ++k)
        printf("  %-9s %4lld %+3d | %8.3f %9.4f | %9.4f %9.4f | %+9.1e\n",
               frozen ? "frozen" : "compliant", (long long)P[k].pass, P[k].pass % 2 ? 1 : -1,
               1e3 * P[k].patch, 1e-6 * P[k].pressure, 1e3 * P[k].rut, 1e3 * P[k].settlement,
               P[k].load_error_crossing);
    fflush(stdout);
    adem_wheel_tracking_destroy(wt);
    return 0;
}

int main(int argc, char **argv)
{
    double passes = 8, lambda = 50, threads = 2, seed = 1;
    static const struct option opts[] = {{"passes", required_argument, 0, 'p'},
                                         {"lambda", required_argument, 0, 'l'},
                                         {"threads", required_argument, 0, 't'},
                                         {"seed", required_argument, 0, 's'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int bad = 0;
        switch (c) {
        case 'p': bad = num(optarg, 1, &passes) || passes > 256; break;
        case 'l': bad = num(optarg, 1, &lambda); break;
        case 't': bad = num(optarg, 1, &threads); break;
        case 's': bad = num(optarg, 0, &seed); break;
        case 'h': usage(stdout, argv[0]); return 0;
        default: usage(stderr, argv[0]); return 2;
        }
        if (bad) {
            fprintf(stderr, "adem-bench-rubber: bad value '%s'\n", optarg);
            return 2;
        }
    }
    if (optind < argc) {
        usage(stderr, argv[0]);
        return 2;
    }
    adem_specimen_def sd;
    adem_specimen_def_init(&sd);
    sd.mould = ADEM_MOULD_BOX;
    sd.mould_size[0] = 0.3, sd.mould_size[1] = 0.06, sd.mould_size[2] = 0.05;
    sd.fill_mastic = 0;
    sd.seed = (uint64_t)seed;
    adem_specimen *spec;
    if (adem_specimen_generate(&spec, &sd)) {
        fprintf(stderr, "adem-bench-rubber: %s\n", adem_last_error());
        return 1;
    }
    printf("# the default central section (box 300 x 60 x 50 mm, seed %.0f), lambda %g, %d "
           "threads; the patch and pressure at each pass's centre crossing (+1: the pass runs "
           "in +x)\n",
           seed, lambda, (int)threads);
    printf("# %-9s %4s %3s | %8s %9s | %9s %9s | %9s\n", "specimen", "pass", "dir", "patch mm",
           "p MPa", "rut mm", "settle mm", "load err");
    int st = run(spec, lambda, (int)threads, 2, 1) ||
             run(spec, lambda, (int)threads, (int)passes, 0);
    adem_specimen_destroy(spec);
    return st;
}
