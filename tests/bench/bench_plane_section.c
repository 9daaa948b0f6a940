/* Benchmark of plane sections: the x-z section at mid-y of the default AC13 slab (300 x 300 x
 * 50 mm) and of a thin box around the same cut (300 x 30 x 50 mm, whose aggregates near y =
 * 15 mm are placed like the slab's interior). Prints the generation times and the sections'
 * figures for the default plane def, for 0.5 mm mastic balls and for a 1 mm^2 chip limit.
 *
 *   bench-plane-section [--threads T] [--which slab|box|both]    threads 0 = OpenMP's default
 *   bench-plane-section [T] [slab|box|both]                       (the same, positional) */
#include <asphaltdem/asphaltdem.h>

#include "example_util.h"

#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int section(const char *name, const adem_specimen *src, const char *variant, double radius,
                   double chip)
{
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.mastic_radius = radius;
    pd.min_chip_area = chip;
    adem_specimen *p = NULL;
    double t0 = now();
    adem_status st = adem_specimen_plane_section_create(&p, src, &pd);
    double t1 = now();
    if (st) {
        fprintf(stderr, "%s %s: %s\n", name, variant, adem_last_error());
        return 1;
    }
    adem_plane_section_stats o;
    adem_specimen_stats g;
    st = adem_specimen_plane_section_stats_get(&o, p);
    double t2 = now();
    if (!st) st = adem_specimen_stats_get(p, &g);
    if (st) {
        fprintf(stderr, "%s %s: stats: %s\n", name, variant, adem_last_error());
        adem_specimen_destroy(p);
        return 1;
    }
    double worst = 0, worst_se = 0;
    for (int i = 0; i < o.n_sieves; ++i)
        if (o.coarse_passing_target_pct[i] > 0 || i == 0) {
            double dev = fabs(o.coarse_passing_pct[i] - o.coarse_passing_target_pct[i]);
            worst = fmax(worst, dev);
            if (o.coarse_passing_se_pct[i] > 0)
                worst_se = fmax(worst_se, dev / o.coarse_passing_se_pct[i]);
        }
    printf("  %-10s plane %6.2f s  stats %5.2f s  spheres %lld: disks %lld (%lld aggregates, "
           "max %d/agg), balls %lld (lattice %lld, relocated %lld, gap fill %lld, relaxed %lld, "
           "deleted %lld, "
           "stray %lld, attach +%lld/moved %lld, dropped %lld aggs)  bonds %lld (mm %lld, ma "
           "%lld)  cluster %.4f of balls, %lld/%lld aggs, isolated %lld  rows %d x %.4f  top "
           "gap %.2g m bottom gap %.2g m\n",
           variant, t1 - t0, t2 - t1, (long long)(o.disks + o.mastic_balls), (long long)o.disks,
           (long long)o.aggregates, o.disks_per_aggregate_max, (long long)o.mastic_balls,
           (long long)o.lattice_sites, (long long)o.relocated, (long long)o.gap_filled,
           (long long)o.relaxed, (long long)o.deleted, (long long)o.stray_deleted,
           (long long)o.attach_added, (long long)o.attach_moved, (long long)o.aggregates_dropped,
           (long long)o.bonds, (long long)o.bonds_mastic_mastic,
           (long long)o.bonds_mastic_aggregate, o.cluster_mastic_fraction,
           (long long)o.cluster_aggregates, (long long)o.aggregates, (long long)o.isolated_balls,
           o.rows, o.row_spacing_ratio, o.top_gap, o.bottom_gap);
    printf("             areas: aggregate %.4f (before chips %.4f, %lld chips, %.4f dropped), "
           "disks %.4f (area error %.4f, max %.3f, shape %.3f), mastic %.4f, true air voids "
           "%.3f %% (target %.2f, unreached %.3f, raster error %.3f; by the former rule %.3f)  "
           "worst coarse sieve by aperture and area %.2f pts, %.2f sampling SE\n",
           o.aggregate_area_fraction, o.aggregate_area_fraction_before, (long long)o.chips_removed,
           o.chip_area_fraction, o.disk_fraction, o.disk_area_error, o.disk_area_error_max,
           o.disk_shape_error, o.mastic_true_area_fraction, o.air_voids_true_pct,
           o.air_voids_target_pct, o.air_voids_unreached_pct, o.air_voids_true_raster_error_pct,
           o.air_voids_pct, worst, worst_se);
    printf("             masses: t %.3g m, mastic ball density %.1f kg/m^3 (mastic %.1f), clump "
           "density %.1f kg/m^3 (factor %.3f .. %.3f), lightest aggregate %.3g kg (%.3g mm^2), "
           "ball %.3g kg\n",
           o.thickness, o.mastic_ball_density, o.mastic_density, o.aggregate_clump_density,
           o.clump_factor_min, o.clump_factor_max, o.lightest_aggregate_mass,
           o.lightest_aggregate_area * 1e6, o.mastic_ball_mass);
    fflush(stdout);
    adem_specimen_destroy(p);
    return 0;
}

static int run(const char *name, const double *box, int threads)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    if (box) {
        d.mould = ADEM_MOULD_BOX;
        memcpy(d.mould_size, box, sizeof d.mould_size);
    }
    d.threads = threads;
    adem_specimen *s = NULL;
    double t0 = now();
    adem_status st = adem_specimen_generate(&s, &d);
    double t1 = now();
    if (st) {
        fprintf(stderr, "%s: %s\n", name, adem_last_error());
        return 1;
    }
    adem_specimen_stats g;
    if (adem_specimen_stats_get(s, &g)) {
        adem_specimen_destroy(s);
        return 1;
    }
    printf("%s: generate %.2f s, %lld aggregates, %lld pebbles, %lld mastic balls, coarse "
           "fraction %.4f (target %.4f), true air voids %.3f %% (+- %.3f)\n",
           name, t1 - t0, (long long)g.aggregates, (long long)g.pebbles, (long long)g.mastic_balls,
           g.aggregate_fraction, g.aggregate_fraction_target, g.air_voids_true_pct,
           g.air_voids_true_se_pct);
    fflush(stdout);
    int bad = section(name, s, "default", 0, 0) || section(name, s, "r 0.5 mm", 0.5e-3, 0) ||
              section(name, s, "chip 1mm2", 0, 1e-6);
    adem_specimen_destroy(s);
    return bad;
}

int main(int argc, char **argv)
{
    static const char *prog = "bench-plane-section";
    static const char *usage =
        "Usage: bench-plane-section [--threads T] [--which slab|box|both]   (or: [T] [WHICH])\n"
        "Plane sections of the default slab and of a thin box around the same cut.\n";
    static const struct option opts[] = {{"threads", required_argument, 0, 't'},
                                         {"which", required_argument, 0, 'w'},
                                         {"help", no_argument, 0, 'h'},
                                         {0, 0, 0, 0}};
    int threads = 0, o, bad = 0;
    const char *which = "both", *thr = NULL;
    while (!bad && (o = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        if (o == 't')
            thr = optarg;
        else if (o == 'w')
            which = optarg;
        else if (o == 'h')
            return ex_usage(usage, 0);
        else
            bad = 1;
    }
    if (!bad && optind < argc) thr = argv[optind++];
    if (!bad && optind < argc) which = argv[optind++];
    if (!bad && thr) bad = ex_parse_int32(prog, "threads", thr, 0, 4096, &threads);
    if (!bad && (optind < argc ||
                 (strcmp(which, "slab") && strcmp(which, "box") && strcmp(which, "both")))) {
        fprintf(stderr, "%s: unexpected argument or --which not slab, box or both\n", prog);
        bad = 1;
    }
    if (bad) return ex_usage(usage, 1);
    static const double thin[3] = {0.3, 0.03, 0.05};
    bad = 0;
    if (strcmp(which, "slab") != 0) bad |= run("box 300x30x50", thin, threads);
    if (strcmp(which, "box") != 0) bad |= run("slab 300x300x50", NULL, threads);
    return bad;
}
