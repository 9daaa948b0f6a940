/* Creep calibration of the asphalt mastic, end to end:
 *   1. read a uniaxial creep test (CSV: time s, strain, stress MPa);
 *   2. fit the macro Burger's model to it (Levenberg-Marquardt, CVODES sensitivities) under
 *      the load the data give (the ramp and hold read from the stress records, from rest at
 *      t = 0), with standard errors;
 *   3. convert to contact parameters (Liu, Dai & You 2009);
 *   4. run the virtual creep test of a DEM mastic cylinder with those parameters, correct
 *      them on the DEM specimen itself, and compare DEM and macro strain before and after;
 *   5. write CSV, HDF5 and a PNG plot (python3 + matplotlib, skipped if missing).
 *
 *   adem-creep-calibration [options] [data.csv]
 *     data.csv          default: mastic_creep_60C.csv installed with the examples (beside
 *                       the program in the build tree, ../share/asphaltdem installed;
 *                       ASPHALTDEM_DATA_DIR=DIR looks in DIR instead)
 *     --full            the laboratory specimen, 100 x 150 mm (about 2e5 balls: hours to days)
 *     --diameter M      specimen diameter, m (default 0.012, a scaled-down specimen)
 *     --height M        specimen height, m (default 0.018)
 *     --lambda L        time scaling (default 4000; --full: 500)
 *     --threads N       OpenMP threads (default 1 for the scaled-down specimen, whose few
 *                       hundred balls gain nothing from more; --full: 0 = OpenMP's default)
 *     --out PREFIX      output files PREFIX.csv, PREFIX_fit.csv, PREFIX.h5, PREFIX.png and
 *                       PREFIX_burgers.txt (the corrected contact parameters with their
 *                       lambda, for adem-wheel-tracking --burgers, and the bulk ones with
 *                       the specimen's size factor; default creep_calibration)
 *     --snapshot-every N  also PREFIX_snapshots.h5 + PREFIX_snapshots.xdmf (io.h snapshots,
 *                       for ParaView): the DEM specimen of the creep run with the corrected
 *                       parameters at every N-th of its 40 output times (N, 2N, ...),
 *                       stamped with the physical time; default 0 = none
 *     --no-plot         no PREFIX.png
 *     -h, --help        the options
 */
#include <asphaltdem/asphaltdem.h>
#include <asphaltdem/experiment.h>

#include "example_util.h"

#include <getopt.h>
#include <hdf5.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(call)                                                                                \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "%s failed: %s (%s)\n", #call, adem_status_name(st_),                  \
                    adem_last_error());                                                            \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

static const char *stage_name(adem_creep_stage s)
{
    return s == ADEM_CREEP_STAGE_ELASTIC ? "elastic run"
           : s == ADEM_CREEP_STAGE_FIT   ? "fit run"
                                         : "creep run";
}

/* Prints a line about every 10 % of each DEM run. */
static int progress(const adem_creep_progress *p, void *user)
{
    int *last = user;
    int pct = (int)(100.0 * p->time / p->duration);
    if (p->run != last[0]) last[0] = p->run, last[1] = -10;
    if (pct < last[1] + 10 && pct < 100) return 0;
    last[1] = pct;
    fprintf(stderr,
            "  [%s %d] t = %8.2f / %g s  strain %.4e  stress %.4g kPa  %lld steps  %.1f s\n",
            stage_name(p->stage), p->run, p->time, p->duration, p->strain, p->stress / 1e3,
            (long long)p->steps, p->wall_seconds);
    return 0;
}

static void print_table(const char *title, const adem_creep_result *r)
{
    printf("\n%s (%lld balls, %lld bonds, %lld steps of %.3g s, %.1f s):\n", title,
           (long long)r->balls, (long long)r->bonds, (long long)r->steps, r->dt, r->wall_seconds);
    printf("  %10s  %12s  %12s  %9s  %10s\n", "t (s)", "DEM strain", "macro strain", "error %",
           "stress kPa");
    for (int k = 0; k < 10; ++k) {
        size_t i = (size_t)((double)k * (double)(r->n - 1) / 9.0 + 0.5);
        printf("  %10.3f  %12.5e  %12.5e  %+9.2f  %10.3f\n", r->t[i], r->strain[i],
               r->strain_macro[i], 100.0 * (r->strain[i] / r->strain_macro[i] - 1.0),
               r->stress[i] / 1e3);
    }
    printf("  error over t >= error_from: max %.2f %%, RMS %.2f %%; mean stress error %.3f %%\n",
           100.0 * r->max_rel_error, 100.0 * r->rms_rel_error, 100.0 * r->mean_stress_error);
}

static void print_micro(const char *title, const adem_burgers_micro *m)
{
    printf("%s\n  normal: K_mn = %.4e N/m  C_mn = %.4e N s/m  K_kn = %.4e N/m  C_kn = %.4e N s/m\n"
           "  shear:  K_ms = %.4e N/m  C_ms = %.4e N s/m  K_ks = %.4e N/m  C_ks = %.4e N s/m\n",
           title, m->K_mn, m->C_mn, m->K_kn, m->C_kn, m->K_ms, m->C_ms, m->K_ks, m->C_ks);
}

/* Snapshots of the creep run after the correction (stage CREEP, run > 0: run 0 is the run
 * before it) at every n-th output. */
typedef struct snap_ctx {
    adem_snapshot *snap;
    size_t every;
} snap_ctx;

static int snapshot_output(const adem_world *world, double time, size_t index,
                           const adem_creep_progress *p, void *user)
{
    snap_ctx *c = user;
    if (p->stage != ADEM_CREEP_STAGE_CREEP || p->run == 0 || (index + 1) % c->every) return 0;
    adem_status st = adem_snapshot_write(c->snap, world, time);
    if (st) fprintf(stderr, "snapshot at t = %g s: %s\n", time, adem_last_error());
    return st != ADEM_OK;
}

/* ---- HDF5 (serial C API) ---------------------------------------------------------------- */

static int h5_vector(hid_t loc, const char *name, const double *v, size_t n, const char *unit)
{
    hsize_t dims[1] = {n};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t ds = H5Dcreate2(loc, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t e = ds < 0 ? -1 : H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    if (ds >= 0 && unit) {
        hid_t ts = H5Tcopy(H5T_C_S1);
        H5Tset_size(ts, strlen(unit) + 1);
        hid_t as = H5Screate(H5S_SCALAR);
        hid_t at = H5Acreate2(ds, "unit", ts, as, H5P_DEFAULT, H5P_DEFAULT);
        if (at >= 0) H5Awrite(at, ts, unit), H5Aclose(at);
        H5Sclose(as), H5Tclose(ts);
    }
    if (ds >= 0) H5Dclose(ds);
    H5Sclose(sp);
    return e < 0 ? -1 : 0;
}

static void h5_attr(hid_t loc, const char *name, double v)
{
    hid_t as = H5Screate(H5S_SCALAR);
    hid_t at = H5Acreate2(loc, name, H5T_NATIVE_DOUBLE, as, H5P_DEFAULT, H5P_DEFAULT);
    if (at >= 0) H5Awrite(at, H5T_NATIVE_DOUBLE, &v), H5Aclose(at);
    H5Sclose(as);
}

static int write_h5(const char *path, const adem_creep_data *data, const double *fit,
                    const adem_burgers_fit_result *fr, const adem_creep_calibration *cal)
{
    hid_t f = H5Fcreate(path, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) return -1;
    int bad = 0;
    hid_t g = H5Gcreate2(f, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    bad |= h5_vector(g, "t", data->t, data->n, "s");
    bad |= h5_vector(g, "strain", data->strain, data->n, "1");
    bad |= h5_vector(g, "stress", data->stress, data->n, "Pa");
    bad |= h5_vector(g, "strain_fit", fit, data->n, "1");
    h5_attr(g, "E1", fr->params.E1), h5_attr(g, "eta1", fr->params.eta1);
    h5_attr(g, "E2", fr->params.E2), h5_attr(g, "eta2", fr->params.eta2);
    h5_attr(g, "E1_se", fr->std_error.E1), h5_attr(g, "eta1_se", fr->std_error.eta1);
    h5_attr(g, "E2_se", fr->std_error.E2), h5_attr(g, "eta2_se", fr->std_error.eta2);
    H5Gclose(g);
    const adem_creep_result *rs[2] = {&cal->before, &cal->after};
    const char *names[2] = {"dem_before", "dem_after"};
    const adem_burgers_micro *ms[2] = {&cal->micro_initial, &cal->micro_corrected};
    for (int k = 0; k < 2; ++k) {
        const adem_creep_result *r = rs[k];
        g = H5Gcreate2(f, names[k], H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        bad |= h5_vector(g, "t", r->t, r->n, "s");
        bad |= h5_vector(g, "strain", r->strain, r->n, "1");
        bad |= h5_vector(g, "strain_macro", r->strain_macro, r->n, "1");
        bad |= h5_vector(g, "stress", r->stress, r->n, "Pa");
        const double mv[8] = {ms[k]->K_mn, ms[k]->C_mn, ms[k]->K_kn, ms[k]->C_kn,
                              ms[k]->K_ms, ms[k]->C_ms, ms[k]->K_ks, ms[k]->C_ks};
        bad |= h5_vector(g, "micro_K_mn_C_mn_K_kn_C_kn_K_ms_C_ms_K_ks_C_ks", mv, 8, "N/m, N s/m");
        h5_attr(g, "max_rel_error", r->max_rel_error);
        h5_attr(g, "rms_rel_error", r->rms_rel_error);
        h5_attr(g, "balls", (double)r->balls);
        h5_attr(g, "dt", r->dt);
        H5Gclose(g);
    }
    h5_attr(f, "elastic_factor", cal->elastic_factor);
    h5_attr(f, "size_factor", cal->size_factor);
    H5Fclose(f);
    return bad ? -1 : 0;
}

/* ---- main ------------------------------------------------------------------------------- */

static void usage(FILE *f)
{
    fprintf(f, "Usage: adem-creep-calibration [options] [data.csv]\n"
               "Fits the macro Burger's model to a creep test (CSV: time s, strain, stress MPa),\n"
               "converts it to contact parameters, runs the virtual creep test of a bonded mastic\n"
               "cylinder, corrects the parameters on it and writes CSV, HDF5 and a PNG plot.\n\n"
               "  data.csv             default: mastic_creep_60C.csv installed with the examples\n"
               "                       (ASPHALTDEM_DATA_DIR=DIR: look in DIR)\n"
               "  --full               the laboratory specimen, 100 x 150 mm (hours to days)\n"
               "  --diameter M         specimen diameter, m (default 0.012)\n"
               "  --height M           specimen height, m (default 0.018)\n"
               "  --lambda L           time scaling (default 4000; --full: 500)\n"
               "  --threads N          OpenMP threads (default 1; --full: 0 = OpenMP's default)\n"
               "  --out PREFIX         output prefix (default creep_calibration): PREFIX.csv,\n"
               "                       PREFIX_fit.csv, PREFIX.h5, PREFIX.png, PREFIX_burgers.txt\n"
               "  --snapshot-every N   also PREFIX_snapshots.h5 + .xdmf of the corrected run at\n"
               "                       every N-th of its 40 outputs (default 0: none)\n"
               "  --no-plot            no PREFIX.png\n"
               "  -h, --help           this text\n");
}

int main(int argc, char **argv)
{
    static const char *prog = "adem-creep-calibration";
    char csv_default[4096];
    const char *csv = NULL;
    const char *prefix = "creep_calibration";
    double diameter = 0.012, height = 0.018, lambda = 0.0;
    int threads = -1, full = 0, plot = 1;
    long long snapshot_every = 0;
    enum { O_FULL = 256, O_DIAM, O_HEIGHT, O_LAMBDA, O_THREADS, O_OUT, O_NOPLOT, O_SNAP };
    static const struct option opts[] = {{"full", no_argument, 0, O_FULL},
                                         {"diameter", required_argument, 0, O_DIAM},
                                         {"height", required_argument, 0, O_HEIGHT},
                                         {"lambda", required_argument, 0, O_LAMBDA},
                                         {"threads", required_argument, 0, O_THREADS},
                                         {"out", required_argument, 0, O_OUT},
                                         {"no-plot", no_argument, 0, O_NOPLOT},
                                         {"snapshot-every", required_argument, 0, O_SNAP},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int o, bad = 0;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (o) {
        case 'h':
            usage(stdout);
            return 0;
        case O_FULL:
            full = 1;
            break;
        case O_DIAM:
            bad = ex_parse_double(prog, "diameter", optarg, 1e-4, 10.0, &diameter);
            break;
        case O_HEIGHT:
            bad = ex_parse_double(prog, "height", optarg, 1e-4, 10.0, &height);
            break;
        case O_LAMBDA:
            bad = ex_parse_double(prog, "lambda", optarg, 1.0, 1e9, &lambda);
            break;
        case O_THREADS:
            bad = ex_parse_int32(prog, "threads", optarg, 0, 4096, &threads);
            break;
        case O_OUT:
            prefix = optarg;
            break;
        case O_NOPLOT:
            plot = 0;
            break;
        case O_SNAP:
            bad = ex_parse_int(prog, "snapshot-every", optarg, 0, 1000000, &snapshot_every);
            break;
        default:
            bad = 1;
        }
    }
    if (!bad && optind + 1 < argc) {
        fprintf(stderr, "%s: one data file only ('%s' and '%s')\n", prog, argv[optind],
                argv[optind + 1]);
        bad = 1;
    }
    if (bad) {
        usage(stderr);
        return 2;
    }
    if (optind < argc)
        csv = argv[optind];
    else if (ex_data_file(csv_default, sizeof csv_default, prog, "mastic_creep_60C.csv") == 0)
        csv = csv_default;
    else
        return 1;
    if (full) diameter = 0.1, height = 0.15;
    if (lambda == 0.0) lambda = full ? 500.0 : 4000.0;
    if (threads < 0) threads = full ? 0 : 1;

    /* 1. the creep data: time s, strain, stress MPa */
    adem_creep_csv_def cd;
    adem_creep_csv_def_init(&cd);
    cd.stress_column = 2;
    cd.stress_unit = ADEM_STRESS_MPA;
    adem_creep_data data;
    CHECK(adem_creep_data_read(&data, csv, &cd));
    printf("creep data: %s, %zu points, %g .. %g s, strain up to %.4g\n", csv, data.n, data.t[0],
           data.t[data.n - 1], data.strain[data.n - 1]);

    /* 2. the macro Burger's model under the load the data give, from rest at t = 0: the
     *    ramp read from the stress records (not the first record at the hold stress) */
    double sigma0 = 0.0, t_ramp = 0.0;
    CHECK(adem_creep_data_ramp_get(&t_ramp, &sigma0, &data));
    printf("load read from the data: %g MPa after a ramp of %.6g s from rest at t = 0\n",
           sigma0 / 1e6, t_ramp);
    adem_stress_history *hist;
    CHECK(adem_stress_history_ramp_hold(&hist, sigma0, t_ramp));
    adem_burgers_fit_result fr;
    CHECK(adem_burgers_fit(&fr, hist, data.t, data.strain, data.n, NULL));
    double *fit = malloc(data.n * sizeof *fit);
    CHECK(adem_burgers_response(fit, NULL, &fr.params, hist, data.t, data.n, NULL));
    printf("Burger's fit (%d iterations, RMS %.3g strain, %.2f %% relative, R^2 = %.6f):\n"
           "  E1   = %10.4e +- %.2e Pa\n  eta1 = %10.4e +- %.2e Pa s\n"
           "  E2   = %10.4e +- %.2e Pa\n  eta2 = %10.4e +- %.2e Pa s\n",
           fr.iterations, fr.rms, 100.0 * fr.rms_weighted, fr.r2, fr.params.E1, fr.std_error.E1,
           fr.params.eta1, fr.std_error.eta1, fr.params.E2, fr.std_error.E2, fr.params.eta2,
           fr.std_error.eta2);

    /* 3. contact parameters */
    const double r = 1e-3, nu = 0.35;
    adem_burgers_micro micro;
    CHECK(adem_burgers_micro_from_macro(&micro, &fr.params, 2.0 * r, nu));
    print_micro("contact parameters (Liu, Dai & You, ball diameter 2 mm, nu = 0.35):", &micro);

    /* 4. the virtual creep test and its correction */
    adem_creep_test_def td;
    adem_creep_test_def_init(&td);
    td.diameter = diameter, td.height = height, td.ball_radius = r;
    td.macro = fr.params, td.nu = nu;
    td.stress = sigma0, td.ramp_time = t_ramp, td.duration = data.t[data.n - 1];
    td.lambda = lambda, td.safety = 0.8, td.threads = threads;
    td.n_output = 40, td.error_from = 5.0;
    printf("\nvirtual creep test: %g x %g mm, %g MPa over %g s (ramp %g s), lambda = %g; "
           "correction: fit-and-rescale (%d iteration)\n",
           1e3 * diameter, 1e3 * height, sigma0 / 1e6, td.duration, t_ramp, lambda,
           td.fit_iterations);
    char snappath[1024];
    snprintf(snappath, sizeof snappath, "%s_snapshots.h5", prefix);
    snap_ctx sc = {NULL, (size_t)snapshot_every};
    if (snapshot_every > 0) {
        adem_snapshot_def sd;
        adem_snapshot_def_init(&sd);
        CHECK(adem_snapshot_create(&sc.snap, snappath, &sd));
        td.on_output = snapshot_output, td.output_user = &sc;
    }
    int last[2] = {-1, -10};
    adem_creep_calibration cal;
    CHECK(adem_creep_test_calibrate(&cal, &td, progress, last));
    int64_t nsnap = adem_snapshot_step_count(sc.snap);
    adem_snapshot_close(sc.snap);
    print_table("DEM with the Liu/Dai/You parameters", &cal.before);
    print_table("DEM with the corrected parameters", &cal.after);
    printf("\nelastic run: strain %.5e, factor %.4f (the lattice's Maxwell modulus is %.4f E1)\n",
           cal.elastic_strain, cal.elastic_factor, 1.0 / cal.elastic_factor);
    printf("correction factors (Maxwell spring, Maxwell dashpot, Kelvin spring, Kelvin dashpot):"
           " %.4f %.4f %.4f %.4f (%s)\n",
           cal.scale[0], cal.scale[1], cal.scale[2], cal.scale[3],
           cal.fit_used ? "from the fit of the DEM curve" : "the elastic factor");
    printf("macro model fitted to the DEM curve: before E1 %.4g eta1 %.4g E2 %.4g eta2 %.4g\n"
           "                                     after  E1 %.4g eta1 %.4g E2 %.4g eta2 %.4g\n",
           cal.fit_before.E1, cal.fit_before.eta1, cal.fit_before.E2, cal.fit_before.eta2,
           cal.fit_after.E1, cal.fit_after.eta1, cal.fit_after.E2, cal.fit_after.eta2);
    print_micro("corrected contact parameters:", &cal.micro_corrected);
    printf("size factor of this specimen (its elastic compliance over the unbounded lattice's): "
           "%.4f\n",
           cal.size_factor);
    print_micro("bulk contact parameters (corrected / size factor: the unbounded lattice; for "
                "another specimen, adem_creep_test_micro_predict):",
                &cal.micro_bulk);
    printf("\nDEM vs macro error (t >= %g s): before correction max %.2f %% RMS %.2f %%; after "
           "max %.2f %% RMS %.2f %%\n",
           td.error_from, 100.0 * cal.before.max_rel_error, 100.0 * cal.before.rms_rel_error,
           100.0 * cal.after.max_rel_error, 100.0 * cal.after.rms_rel_error);

    /* 5. output */
    char path[1024], fitpath[1024], h5path[1024], png[1024];
    snprintf(path, sizeof path, "%s.csv", prefix);
    snprintf(fitpath, sizeof fitpath, "%s_fit.csv", prefix);
    snprintf(h5path, sizeof h5path, "%s.h5", prefix);
    snprintf(png, sizeof png, "%s.png", prefix);
    FILE *fo = fopen(path, "w");
    if (!fo) {
        perror(path);
        return 1;
    }
    fprintf(fo, "# virtual creep test, %g x %g mm, lambda %g; DEM before/after correction\n",
            1e3 * diameter, 1e3 * height, lambda);
    fprintf(fo, "time_s,strain_macro,strain_dem_before,strain_dem_after,stress_before_Pa,"
                "stress_after_Pa\n");
    for (size_t i = 0; i < cal.after.n; ++i)
        fprintf(fo, "%.6g,%.8e,%.8e,%.8e,%.8g,%.8g\n", cal.after.t[i], cal.after.strain_macro[i],
                cal.before.strain[i], cal.after.strain[i], cal.before.stress[i],
                cal.after.stress[i]);
    fclose(fo);
    fo = fopen(fitpath, "w");
    if (!fo) {
        perror(fitpath);
        return 1;
    }
    fprintf(fo,
            "# creep data and the fitted Burger's model (E1 %.6g Pa, eta1 %.6g Pa s, E2 %.6g Pa,"
            " eta2 %.6g Pa s)\n"
            "# fit: name value standard_error (Pa, Pa s); RMS of model - data; ramp s; hold Pa\n"
            "#= E1 %.10g %.6g\n#= eta1 %.10g %.6g\n#= E2 %.10g %.6g\n#= eta2 %.10g %.6g\n"
            "#= rms %.6g 0\n#= r2 %.12g 0\n#= ramp_s %.10g 0\n#= hold_Pa %.10g 0\n"
            "time_s,strain_data,strain_fit\n",
            fr.params.E1, fr.params.eta1, fr.params.E2, fr.params.eta2, fr.params.E1,
            fr.std_error.E1, fr.params.eta1, fr.std_error.eta1, fr.params.E2, fr.std_error.E2,
            fr.params.eta2, fr.std_error.eta2, fr.rms, fr.r2, t_ramp, sigma0);
    for (size_t i = 0; i < data.n; ++i)
        fprintf(fo, "%.6g,%.8e,%.8e\n", data.t[i], data.strain[i], fit[i]);
    fclose(fo);
    if (write_h5(h5path, &data, fit, &fr, &cal)) fprintf(stderr, "could not write %s\n", h5path);
    /* the corrected contact parameters with the lambda they were corrected at, for
     * adem-wheel-tracking --burgers */
    char bpath[1024];
    snprintf(bpath, sizeof bpath, "%s_burgers.txt", prefix);
    fo = fopen(bpath, "w");
    if (!fo) {
        perror(bpath);
        return 1;
    }
    const adem_burgers_micro *mc = &cal.micro_corrected, *mb = &cal.micro_bulk;
    fprintf(fo,
            "# corrected Burger's contact parameters (N/m, N s/m; physical, before the time "
            "scaling) of mastic balls of radius %g m on the creep test's FCC lattice\n"
            "K_mn %.10g\nC_mn %.10g\nK_kn %.10g\nC_kn %.10g\nK_ms %.10g\nC_ms %.10g\nK_ks %.10g\n"
            "C_ks %.10g\nlambda %.10g\nball_radius %.10g\n"
            "# the same for the unbounded lattice (corrected / the specimen's size factor), and\n"
            "# the calibration specimen's size factor and height, m (adem_creep_test_micro_predict)\n"
            "bulk_K_mn %.10g\nbulk_C_mn %.10g\nbulk_K_kn %.10g\nbulk_C_kn %.10g\nbulk_K_ms %.10g\n"
            "bulk_C_ms %.10g\nbulk_K_ks %.10g\nbulk_C_ks %.10g\nsize_factor %.10g\nheight %.10g\n",
            r, mc->K_mn, mc->C_mn, mc->K_kn, mc->C_kn, mc->K_ms, mc->C_ms, mc->K_ks, mc->C_ks,
            lambda, r, mb->K_mn, mb->C_mn, mb->K_kn, mb->C_kn, mb->K_ms, mb->C_ms, mb->K_ks,
            mb->C_ks, cal.size_factor, cal.height);
    fclose(fo);
    printf("\nwrote %s, %s, %s, %s\n", path, fitpath, h5path, bpath);
    if (snapshot_every > 0)
        printf("wrote %s and %s_snapshots.xdmf: %lld snapshots of the corrected run, every %lld "
               "outputs\n",
               snappath, prefix, (long long)nsnap, snapshot_every);

    char cmd[8192], script[4096];
    snprintf(cmd, sizeof cmd, "/usr/bin/python3 -c 'import matplotlib' 2>/dev/null");
    if (!plot) {
        printf("plot skipped (--no-plot)\n");
    } else if (system(cmd) != 0) {
        printf("plot skipped: /usr/bin/python3 with matplotlib is not available\n");
    } else if (ex_data_file(script, sizeof script, prog, "plot_creep.py")) {
        printf("plot skipped: plot_creep.py not found\n");
    } else {
        snprintf(cmd, sizeof cmd, "/usr/bin/python3 '%s' '%s' '%s' '%s'", script, path, fitpath,
                 png);
        if (system(cmd) == 0)
            printf("wrote %s\n", png);
        else
            printf("plot failed (%s)\n", cmd);
    }

    adem_creep_calibration_free(&cal);
    free(fit);
    adem_stress_history_destroy(hist);
    adem_creep_data_free(&data);
    return 0;
}
