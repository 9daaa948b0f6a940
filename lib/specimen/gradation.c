#include "specimen/specimen_impl.h"

#include <stdlib.h>
#include <string.h>

#include "specimen/rng.h"

#define FIELD_RANGE(x, lo, hi, unit, why)                                                          \
    do {                                                                                           \
        if (!isfinite(x) || !((x) >= (lo) && (x) <= (hi)))                                         \
            return adem_fail(ADEM_ERR_INVALID, "%s: %s = %g %s must be in [%g, %g]%s", fn, #x,     \
                             (double)(x), unit, (double)(lo), (double)(hi), why);                  \
    } while (0)

#define FIELD_POS(x, unit)                                                                         \
    do {                                                                                           \
        if (!adem_pos(x))                                                                          \
            return adem_fail(ADEM_ERR_INVALID, "%s: %s = %g %s must be finite and > 0", fn, #x,    \
                             (double)(x), unit);                                                   \
    } while (0)

static adem_status check_fraction_open(const char *fn, const char *name, double x)
{
    if (!isfinite(x) || x < 0.0 || x >= 1.0)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->%s = %g must be in [0, 1)", fn, name, x);
    return ADEM_OK;
}

adem_status adem_spc_validate(const adem_specimen_def *def, adem_spc_design *ds)
{
    const char *fn = "adem_specimen_generate";
    memset(ds, 0, sizeof *ds);
    int n = def->n_sieves;
    if (n < 2 || n > ADEM_SPECIMEN_MAX_SIEVES)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->n_sieves = %d must be in [2, %d]", fn, n,
                         ADEM_SPECIMEN_MAX_SIEVES);
    for (int i = 0; i < n; ++i) {
        double d = def->sieve_size[i], p = def->passing_pct[i];
        if (!adem_pos(d))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: def->sieve_size[%d] = %g m must be finite "
                             "and > 0",
                             fn, i, d);
        if (!isfinite(p) || p < 0.0 || p > 100.0)
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: def->passing_pct[%d] = %g %% (sieve %g "
                             "mm) is outside [0, 100]",
                             fn, i, p, d * 1e3);
        if (i > 0 && !(d < def->sieve_size[i - 1]))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: def->sieve_size[%d] = %g m is not smaller "
                             "than def->sieve_size[%d] = %g m (sieves must be strictly "
                             "decreasing)",
                             fn, i, d, i - 1, def->sieve_size[i - 1]);
        if (i > 0 && p > def->passing_pct[i - 1])
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: non-monotonic gradation: "
                             "def->passing_pct[%d] = %g %% at %g mm exceeds "
                             "def->passing_pct[%d] = %g %% at the larger sieve %g mm",
                             fn, i, p, d * 1e3, i - 1, def->passing_pct[i - 1],
                             def->sieve_size[i - 1] * 1e3);
    }
    if (def->passing_pct[0] != 100.0)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->passing_pct[0] = %g %% must be 100 (the "
                         "largest sieve bounds the largest aggregate)",
                         fn, def->passing_pct[0]);
    FIELD_POS(def->coarse_limit, "m");
    ds->coarse_index = -1;
    for (int i = 0; i < n; ++i)
        if (fabs(def->sieve_size[i] - def->coarse_limit) <= 1e-9 * def->coarse_limit)
            ds->coarse_index = i;
    if (ds->coarse_index < 1)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->coarse_limit = %g m must be one of the "
                         "sieve sizes other than the largest",
                         fn, def->coarse_limit);
    const int c = ds->coarse_index;
    double pc = def->passing_pct[c];
    if (pc >= 100.0)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->passing_pct[%d] = %g %% at the coarse "
                         "limit leaves no coarse aggregate",
                         fn, c, pc);
    if ((int)def->size_distribution < 0 || (int)def->size_distribution > 2)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->size_distribution = %d is not an "
                         "adem_size_dist",
                         fn, (int)def->size_distribution);

    FIELD_RANGE(def->asphalt_content_pct, 0.0, 99.999, "%", "");
    FIELD_POS(def->aggregate_density, "kg/m^3");
    FIELD_POS(def->binder_density, "kg/m^3");
    if (!adem_nonneg(def->mastic_density))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->mastic_density = %g kg/m^3 must be "
                         "finite and >= 0 (0 = from the mix design)",
                         fn, def->mastic_density);
    if (!isfinite(def->air_voids_pct) || def->air_voids_pct < 0 || def->air_voids_pct >= 100)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->air_voids_pct = %g %% must be in "
                         "[0, 100)",
                         fn, def->air_voids_pct);
    if (!adem_nonneg(def->coarse_fraction))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->coarse_fraction = %g must be finite and "
                         ">= 0 (0 = from the mix design)",
                         fn, def->coarse_fraction);

    /* Mix design by mass of the mix: binder Pb, aggregate 1 - Pb, of which the fines pass
     * the coarse limit. Volumes per unit mass, then scaled to the solid (void-free) part. */
    double Pb = def->asphalt_content_pct / 100.0, va = def->air_voids_pct / 100.0;
    double vol_agg = (1 - Pb) / def->aggregate_density, vol_bin = Pb / def->binder_density;
    double f_agg = (1 - va) * vol_agg / (vol_agg + vol_bin);
    double f_bin = (1 - va) * vol_bin / (vol_agg + vol_bin);
    double f_fine = f_agg * pc / 100.0;
    double m_fine = (1 - Pb) * pc / 100.0;
    ds->fines_mass_ratio = (m_fine + Pb) > 0 ? m_fine / (m_fine + Pb) : 0.0;
    ds->air_fraction = va;
    if (def->coarse_fraction > 0) {
        ds->coarse_fraction = def->coarse_fraction;
        if (ds->coarse_fraction > 0.74)
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: impossible packing fraction: "
                             "def->coarse_fraction = %g exceeds 0.74 (densest packing of "
                             "equal spheres; random aggregate packings stay below)",
                             fn, ds->coarse_fraction);
        if (ds->coarse_fraction + va > 1.0)
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: impossible packing fraction: "
                             "def->coarse_fraction = %g plus air voids %g exceeds 1",
                             fn, ds->coarse_fraction, va);
    } else {
        ds->coarse_fraction = f_agg * (100.0 - pc) / 100.0;
        if (ds->coarse_fraction > 0.74)
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: impossible packing fraction: the mix "
                             "design (asphalt %g %%, air voids %g %%, passing %g %% at %g mm) "
                             "gives a coarse-aggregate volume fraction %g above 0.74",
                             fn, def->asphalt_content_pct, def->air_voids_pct, pc,
                             def->coarse_limit * 1e3, ds->coarse_fraction);
    }
    ds->mastic_fraction = 1.0 - ds->coarse_fraction - va;
    if (def->mastic_density > 0)
        ds->mastic_density = def->mastic_density;
    else if (f_fine + f_bin > 0)
        ds->mastic_density =
            (def->aggregate_density * f_fine + def->binder_density * f_bin) / (f_fine + f_bin);
    else
        ds->mastic_density = def->binder_density;

    /* Sieve classes of the coarse part, largest first. */
    for (int i = 0; i < c; ++i) {
        double frac = (def->passing_pct[i] - def->passing_pct[i + 1]) / (100.0 - pc);
        if (frac <= 0) continue;
        if (ds->n_class == 0) ds->d_max = def->sieve_size[i];
        ds->class_lo[ds->n_class] = def->sieve_size[i + 1];
        ds->class_hi[ds->n_class] = def->sieve_size[i];
        ds->class_frac[ds->n_class] = frac;
        ++ds->n_class;
    }

    /* Mould. */
    if ((int)def->mould < 0 || (int)def->mould > 3)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->mould = %d is not an adem_mould_type", fn,
                         (int)def->mould);
    static const double standard[4][3] = {
        {0.300, 0.300, 0.050}, {0.100, 0.100, 0.150}, {0.250, 0.030, 0.035}, {0, 0, 0}};
    const double *ms = def->mould_size;
    for (int k = 0; k < 3; ++k)
        if (!adem_nonneg(ms[k]))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: def->mould_size[%d] = %g m must be finite "
                             "and >= 0",
                             fn, k, ms[k]);
    ds->cylinder = def->mould == ADEM_MOULD_CYLINDER;
    int all_zero = ms[0] == 0 && ms[1] == 0 && ms[2] == 0;
    if (all_zero && def->mould == ADEM_MOULD_BOX)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: ADEM_MOULD_BOX needs def->mould_size "
                         "(all three are 0)",
                         fn);
    for (int k = 0; k < 3; ++k)
        ds->mould_size[k] = all_zero ? standard[def->mould][k] : ms[k];
    if (ds->cylinder) ds->mould_size[1] = ds->mould_size[0];
    for (int k = 0; k < 3; ++k)
        if (!(ds->mould_size[k] > 0))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: def->mould_size[%d] = %g m must be > 0 "
                             "when any size is given",
                             fn, k, ds->mould_size[k]);
    ds->mould_volume = ds->cylinder ? 0.25 * 3.14159265358979323846 * ds->mould_size[0] *
                                          ds->mould_size[0] * ds->mould_size[2]
                                    : ds->mould_size[0] * ds->mould_size[1] * ds->mould_size[2];
    int kmin = 0;
    for (int k = 1; k < 3; ++k)
        if (ds->mould_size[k] < ds->mould_size[kmin]) kmin = k;
    if (ds->mould_size[kmin] < ds->d_max)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: mould too small: its %s %g m is smaller than "
                         "the largest aggregate (sieve size %g m)",
                         fn,
                         ds->cylinder ? (kmin == 2 ? "height" : "diameter")
                                      : (kmin == 0   ? "x extent"
                                         : kmin == 1 ? "y extent"
                                                     : "z extent"),
                         ds->mould_size[kmin], ds->d_max);

    /* Shape and cover. */
    if (def->shape_points < 8 || def->shape_points > 256)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->shape_points = %d must be in [8, 256]", fn,
                         def->shape_points);
    FIELD_RANGE(def->elongation_min, 1e-3, 1.0, "", "");
    FIELD_RANGE(def->elongation_mean, def->elongation_min, 1.0, "", " (elongation_min .. 1)");
    FIELD_RANGE(def->elongation_sd, 0.0, 10.0, "", "");
    FIELD_RANGE(def->flatness_min, 1e-3, 1.0, "", "");
    FIELD_RANGE(def->flatness_mean, def->flatness_min, 1.0, "", " (flatness_min .. 1)");
    FIELD_RANGE(def->flatness_sd, 0.0, 10.0, "", "");
    if (def->pebble_grid < 6 || def->pebble_grid > 64)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->pebble_grid = %d must be in [6, 64]", fn,
                         def->pebble_grid);
    if (def->pebble_max < 1 || def->pebble_max > 1000)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->pebble_max = %d must be in [1, 1000]", fn,
                         def->pebble_max);
    if (!isfinite(def->pebble_min_ratio) || def->pebble_min_ratio <= 0 || def->pebble_min_ratio > 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->pebble_min_ratio = %g must be in (0, 1]", fn,
                         def->pebble_min_ratio);
    if (!isfinite(def->pebble_volume_tol) || def->pebble_volume_tol <= 0 ||
        def->pebble_volume_tol >= 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->pebble_volume_tol = %g must be in (0, 1)", fn,
                         def->pebble_volume_tol);

    if ((int)def->pebble_fit < 0 || (int)def->pebble_fit > 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->pebble_fit = %d is not an adem_pebble_fit", fn,
                         (int)def->pebble_fit);

    /* Placement. */
    if ((int)def->packing < 0 || (int)def->packing > 2)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->packing = %d is not an adem_packing_mode", fn,
                         (int)def->packing);
    if (def->placement_attempts < 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->placement_attempts = %d must be >= 1", fn,
                         def->placement_attempts);
    if (!adem_nonneg(def->aggregate_gap))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->aggregate_gap = %g m must be finite and "
                         ">= 0",
                         fn, def->aggregate_gap);
    if (!isfinite(def->loose_height_factor) || def->loose_height_factor < 1.0 ||
        def->loose_height_factor > 100.0)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->loose_height_factor = %g must be in "
                         "[1, 100]",
                         fn, def->loose_height_factor);

    /* Mastic. */
    if (def->fill_mastic != 0 && def->fill_mastic != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->fill_mastic = %d must be 0 or 1", fn,
                         def->fill_mastic);
    FIELD_POS(def->mastic_radius, "m");
    if (2.0 * def->mastic_radius > def->coarse_limit)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: mastic ball larger than the smallest aggregate: "
                         "diameter 2 x def->mastic_radius = %g m exceeds def->coarse_limit = "
                         "%g m",
                         fn, 2.0 * def->mastic_radius, def->coarse_limit);
    if (!isfinite(def->mastic_fill_spacing) ||
        (def->mastic_fill_spacing != 0 &&
         !(def->mastic_fill_spacing >= 1 && def->mastic_fill_spacing <= 2)))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->mastic_fill_spacing = %g must be 0 (no gap fill) or in [1, 2]",
                         fn, def->mastic_fill_spacing);
    if (def->mastic_relocate != 0 && def->mastic_relocate != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->mastic_relocate = %d must be 0 or 1", fn,
                         def->mastic_relocate);
    if ((int)def->lattice < 0 || (int)def->lattice > 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->lattice = %d is not an adem_lattice", fn,
                         (int)def->lattice);
    adem_status st = check_fraction_open(fn, "mastic_overlap_ratio", def->mastic_overlap_ratio);
    if (st) return st;
    st = check_fraction_open(fn, "bond_gap_ratio", def->bond_gap_ratio);
    if (st) return st;
    if (def->threads < 0 || def->threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->threads = %d must be in 0..%d", fn,
                         def->threads, ADEM_WORLD_MAX_THREADS);
    if (def->clump_resolution < 1 || def->clump_resolution > 4096)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->clump_resolution = %d must be in "
                         "[1, 4096]",
                         fn, def->clump_resolution);
    double r = def->mastic_radius;
    double sites = ds->mould_volume * def->loose_height_factor / (4.0 * sqrt(2.0) * r * r * r);
    if (def->fill_mastic && sites > 1e9)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: the mould (%g m^3) would need about %.3g mastic "
                         "balls of radius %g m (limit 1e9)",
                         fn, ds->mould_volume, sites, r);
    double v_small = 0.1 * pow(def->coarse_limit, 3.0) * def->elongation_min;
    if (ds->coarse_fraction * ds->mould_volume / v_small > 2e8)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: the mould (%g m^3) would need more than 2e8 "
                         "aggregates",
                         fn, ds->mould_volume);
    return ADEM_OK;
}

static double draw_size(adem_spc_rng *rng, adem_size_dist dist, double lo, double hi)
{
    double u = adem_spc_uniform(rng);
    switch (dist) {
    case ADEM_SIZE_UNIFORM:
        return lo + u * (hi - lo);
    case ADEM_SIZE_LOG_UNIFORM:
        return lo * pow(hi / lo, u);
    default: {
        double a = 1.0 / (lo * lo * lo), b = 1.0 / (hi * hi * hi);
        return pow(a - u * (a - b), -1.0 / 3.0);
    }
    }
}

/* Shapes are made (unit scale, with their apertures) in parallel batches ahead of the draws
 * that use them; draw k always gets shape k, so the result does not depend on the threads. */
#define SHAPE_BATCH 512

adem_status adem_spc_sample(const adem_specimen_def *def, const adem_spc_design *ds,
                            adem_spc_agg **out, int64_t *n_out)
{
    *out = NULL;
    *n_out = 0;
    adem_spc_rng rng;
    adem_spc_rng_seed(&rng, def->seed, ADEM_SPC_STREAM_SIZES);
    size_t cap = 0, n = 0;
    adem_spc_agg *aggs = NULL, *batch = calloc(SHAPE_BATCH, sizeof *batch);
    int nb = 0, bi = 0, failed = 0;
    uint64_t base = 0;
    adem_status st = ADEM_OK;
    if (!batch) goto nomem;
    const int nt = ADEM_SPC_THREADS(def);
    double v_coarse = ds->coarse_fraction * ds->mould_volume;
    for (int k = 0; k < ds->n_class; ++k) {
        double target = v_coarse * ds->class_frac[k], acc = 0;
        for (;;) {
            if (bi == nb) {
#pragma omp parallel for schedule(dynamic, 8) num_threads(nt)
                for (int j = 0; j < SHAPE_BATCH; ++j)
                    if (adem_spc_shape_make(&batch[j], def, base + (uint64_t)j)) {
#pragma omp atomic write
                        failed = 1;
                    }
                nb = SHAPE_BATCH, bi = 0, base += SHAPE_BATCH;
                if (failed) {
                    st =
                        adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (shapes)");
                    goto fail;
                }
            }
            adem_spc_agg a = batch[bi];
            memset(&batch[bi++], 0, sizeof a);
            double size = draw_size(&rng, def->size_distribution, ds->class_lo[k], ds->class_hi[k]);
            adem_spc_shape_scale(&a, size);
            /* Keep the particle if that brings the class closer to its target. */
            int keep = acc + a.volume <= target || (acc + a.volume - target) < (target - acc);
            if (!keep) {
                adem_spc_agg_free(&a);
                break;
            }
            if (adem_grow((void **)&aggs, &cap, n + 1, sizeof *aggs)) {
                adem_spc_agg_free(&a);
                goto nomem;
            }
            aggs[n++] = a;
            acc += a.volume;
            if (acc >= target) break;
        }
    }
    for (int j = 0; j < SHAPE_BATCH; ++j)
        adem_spc_agg_free(&batch[j]);
    free(batch);
    *out = aggs;
    *n_out = (int64_t)n;
    return ADEM_OK;
nomem:
    st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory with %zu aggregates", n);
fail:
    if (batch)
        for (int j = 0; j < SHAPE_BATCH; ++j)
            adem_spc_agg_free(&batch[j]);
    free(batch);
    for (size_t i = 0; i < n; ++i)
        adem_spc_agg_free(&aggs[i]);
    free(aggs);
    return st;
}
