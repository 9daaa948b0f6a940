#include "specimen/specimen_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "specimen/geom.h"

void adem_specimen_def_init(adem_specimen_def *def)
{
    if (!def) return;
    static const double sieve_mm[10] = {16, 13.2, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075};
    static const double passing[10] = {100, 96.8, 80.5, 60.6, 40.5, 22.7, 16.8, 10.3, 7.4, 5.5};
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->n_sieves = 10;
    for (int i = 0; i < 10; ++i) {
        def->sieve_size[i] = sieve_mm[i] * 1e-3;
        def->passing_pct[i] = passing[i];
    }
    def->coarse_limit = 2.36e-3;
    def->size_distribution = ADEM_SIZE_MASS_LOG_UNIFORM;
    def->asphalt_content_pct = 4.8;
    def->aggregate_density = 2700;
    def->binder_density = 1030;
    def->mastic_density = 0;
    def->air_voids_pct = 4.0;
    def->coarse_fraction = 0;
    def->mould = ADEM_MOULD_SLAB;
    def->shape_points = 20;
    def->elongation_mean = 0.72;
    def->elongation_sd = 0.10;
    def->elongation_min = 0.4;
    def->flatness_mean = 0.70;
    def->flatness_sd = 0.10;
    def->flatness_min = 0.4;
    def->pebble_grid = 14;
    def->pebble_max = 24;
    def->pebble_min_ratio = 0.3;
    def->pebble_volume_tol = 0.12;
    def->pebble_fit = ADEM_PEBBLE_VOLUME_MATCHED;
    def->packing = ADEM_PACKING_ACCEPT_LOWER;
    def->placement_attempts = 400;
    def->aggregate_gap = 0;
    def->loose_height_factor = 1.6;
    def->fill_mastic = 1;
    def->mastic_radius = 1e-3;
    def->lattice = ADEM_LATTICE_FCC;
    def->mastic_overlap_ratio = 0.8;
    def->mastic_relocate = 1;
    def->bond_gap_ratio = 0.25;
    def->seed = 1;
    def->threads = 0;
    def->clump_resolution = 32;
    def->mastic_fill_spacing = 1.5;
}

adem_specimen *adem_spc_alloc(void)
{
    adem_specimen *s = adem_calloc(1, sizeof *s);
    if (s) s->cut_axis = -1;
    return s;
}

static void free_aggregates(adem_specimen *s)
{
    free(s->agg_size);
    free(s->agg_volume);
    free(s->agg_err);
    free(s->agg_shape_err);
    free(s->agg_centroid);
    free(s->agg_extent);
    free(s->agg_angularity);
    free(s->peb_off);
    free(s->vert_off);
    free(s->face_off);
    free(s->peb_pos);
    free(s->peb_rad);
    free(s->vert);
    free(s->face);
    s->agg_size = s->agg_volume = s->agg_err = s->agg_shape_err = s->agg_centroid = s->agg_extent =
        NULL;
    s->agg_angularity = s->peb_pos = s->peb_rad = s->vert = NULL;
    s->peb_off = s->vert_off = s->face_off = NULL;
    s->face = NULL;
    s->n_agg = s->n_peb = s->n_vert = s->n_face = 0;
}

adem_status adem_spc_alloc_aggregates(adem_specimen *s, int64_t na, int64_t np, int64_t nv,
                                      int64_t nf)
{
    free_aggregates(s);
    size_t a = (size_t)na + 1, p = (size_t)np + 1, v = (size_t)nv + 1, f = (size_t)nf + 1;
    s->agg_size = malloc(a * sizeof(double));
    s->agg_volume = malloc(a * sizeof(double));
    s->agg_err = malloc(a * sizeof(double));
    s->agg_shape_err = malloc(a * sizeof(double));
    s->agg_centroid = malloc(3 * a * sizeof(double));
    s->agg_extent = malloc(3 * a * sizeof(double));
    s->agg_angularity = malloc(a * sizeof(double));
    s->peb_off = calloc(a, sizeof(int64_t));
    s->vert_off = calloc(a, sizeof(int64_t));
    s->face_off = calloc(a, sizeof(int64_t));
    s->peb_pos = malloc(3 * p * sizeof(double));
    s->peb_rad = malloc(p * sizeof(double));
    s->vert = malloc(3 * v * sizeof(double));
    s->face = malloc(3 * f * sizeof(int32_t));
    if (!s->agg_size || !s->agg_volume || !s->agg_err || !s->agg_shape_err || !s->agg_centroid ||
        !s->agg_extent || !s->agg_angularity || !s->peb_off || !s->vert_off || !s->face_off ||
        !s->peb_pos || !s->peb_rad || !s->vert || !s->face) {
        free_aggregates(s);
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %lld aggregates", (long long)na);
    }
    s->n_agg = na;
    s->n_peb = np;
    s->n_vert = nv;
    s->n_face = nf;
    return ADEM_OK;
}

void adem_specimen_destroy(adem_specimen *spec)
{
    if (!spec) return;
    free_aggregates(spec);
    adem_spc_free_mastic(spec);
    adem_spc_plane_free(&spec->plane);
    free(spec);
}

typedef struct vol_index {
    double volume;
    int64_t index;
} vol_index;

static int cmp_vol_desc(const void *pa, const void *pb)
{
    const vol_index *a = pa, *b = pb;
    if (a->volume != b->volume) return a->volume > b->volume ? -1 : 1;
    return a->index < b->index ? -1 : a->index > b->index;
}

adem_status adem_specimen_generate(adem_specimen **out, const adem_specimen_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    adem_spc_design ds;
    adem_status st = adem_spc_validate(def, &ds);
    if (st) return st;
    adem_spc_agg *aggs = NULL, *sorted = NULL;
    int64_t n = 0, placed = 0;
    vol_index *order = NULL;
    adem_specimen *s = NULL;
    st = adem_spc_sample(def, &ds, &aggs, &n);
    if (st) return st;

    int failed = 0;
    const int nt = ADEM_SPC_THREADS(def);
#pragma omp parallel for schedule(dynamic, 16) num_threads(nt)
    for (int64_t i = 0; i < n; ++i)
        if (adem_spc_shape_cover(&aggs[i], def) != ADEM_OK) {
#pragma omp atomic write
            failed = 1;
        }
    if (failed) {
        st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (pebble covers)");
        goto done;
    }
    order = malloc(((size_t)n + 1) * sizeof *order);
    sorted = malloc(((size_t)n + 1) * sizeof *sorted);
    if (!order || !sorted) {
        st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory");
        goto done;
    }
    for (int64_t i = 0; i < n; ++i)
        order[i] = (vol_index){aggs[i].volume, i};
    qsort(order, (size_t)n, sizeof *order, cmp_vol_desc);
    for (int64_t i = 0; i < n; ++i)
        sorted[i] = aggs[order[i].index];
    free(aggs);
    aggs = sorted;
    sorted = NULL;

    double lo[3] = {0, 0, 0}, hi[3];
    memcpy(hi, ds.mould_size, sizeof hi);
    const int loose = def->packing == ADEM_PACKING_LOOSE;
    if (loose) hi[2] *= def->loose_height_factor;
    st = adem_spc_place(aggs, n, def, &ds, lo, hi, &placed);
    if (st) goto done;
    double v_placed = 0, v_all = 0;
    size_t np = 0, nv = 0, nf = 0;
    for (int64_t i = 0; i < n; ++i) {
        v_all += aggs[i].volume;
        if (!aggs[i].placed) continue;
        v_placed += aggs[i].volume;
        np += (size_t)aggs[i].np;
        nv += (size_t)aggs[i].nv;
        nf += (size_t)aggs[i].nf;
    }
    if (placed < n && def->packing != ADEM_PACKING_ACCEPT_LOWER) {
        st = adem_fail(ADEM_ERR_NOT_CONVERGED,
                       "adem_specimen_generate: random placement fitted %lld of %lld "
                       "aggregates: coarse-aggregate fraction %.4f of the target %.4f%s",
                       (long long)placed, (long long)n, v_placed / ds.mould_volume,
                       v_all / ds.mould_volume,
                       loose ? " (raise def->loose_height_factor)"
                             : " (use ADEM_PACKING_ACCEPT_LOWER, or ADEM_PACKING_LOOSE and "
                               "adem_specimen_compact)");
        goto done;
    }
    s = adem_spc_alloc();
    if (!s) {
        st = ADEM_ERR_NOMEM;
        goto done;
    }
    s->def = *def;
    memcpy(s->def.mould_size, ds.mould_size, sizeof ds.mould_size);
    s->design = ds;
    memcpy(s->lo, lo, sizeof lo);
    memcpy(s->hi, hi, sizeof hi);
    s->loose = loose;
    s->unplaced = n - placed;
    st = adem_spc_alloc_aggregates(s, placed, (int64_t)np, (int64_t)nv, (int64_t)nf);
    if (st) goto done;
    {
        int64_t a = 0, p = 0, v = 0, f = 0;
        for (int64_t i = 0; i < n; ++i) {
            const adem_spc_agg *g = &aggs[i];
            if (!g->placed) continue;
            s->agg_size[a] = g->size;
            s->agg_volume[a] = g->volume;
            s->agg_err[a] = g->err;
            s->agg_shape_err[a] = g->shape_err;
            memcpy(s->agg_centroid + 3 * a, g->t, 3 * sizeof(double));
            memcpy(s->agg_extent + 3 * a, g->extent, 3 * sizeof(double));
            s->agg_angularity[a] = g->angularity;
            s->peb_off[a] = p;
            s->vert_off[a] = v;
            s->face_off[a] = f;
            for (int k = 0; k < g->np; ++k, ++p) {
                const double *x = g->pp + 3 * k;
                for (int j = 0; j < 3; ++j)
                    s->peb_pos[3 * p + j] = g->t[j] + g->R[3 * j] * x[0] + g->R[3 * j + 1] * x[1] +
                                            g->R[3 * j + 2] * x[2];
                s->peb_rad[p] = g->pr[k];
            }
            for (int k = 0; k < g->nv; ++k, ++v) {
                const double *x = g->v + 3 * k;
                for (int j = 0; j < 3; ++j)
                    s->vert[3 * v + j] = g->t[j] + g->R[3 * j] * x[0] + g->R[3 * j + 1] * x[1] +
                                         g->R[3 * j + 2] * x[2];
            }
            memcpy(s->face + 3 * f, g->f, (size_t)g->nf * 3 * sizeof(int32_t));
            f += g->nf;
            ++a;
        }
        s->peb_off[a] = p;
        s->vert_off[a] = v;
        s->face_off[a] = f;
    }
    if (!loose && def->fill_mastic) {
        st = adem_spc_fill_mastic(s);
        if (st) goto done;
    }
done:
    if (aggs)
        for (int64_t i = 0; i < n; ++i)
            adem_spc_agg_free(&aggs[i]);
    free(aggs);
    free(sorted);
    free(order);
    if (st) {
        adem_specimen_destroy(s);
        return st;
    }
    *out = s;
    return ADEM_OK;
}

adem_status adem_specimen_get_def(const adem_specimen *spec, adem_specimen_def *out)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(out);
    *out = spec->def;
    return ADEM_OK;
}

int adem_specimen_is_loose(const adem_specimen *spec)
{
    ADEM_NULL_RETURN(spec, 0);
    return spec->loose;
}

static void section_offsets(const adem_specimen *s, double *c, double *half)
{
    *c = s->sec_normal[0] * s->sec_point[0] + s->sec_normal[1] * s->sec_point[1] +
         s->sec_normal[2] * s->sec_point[2];
    *half = 0.5 * s->sec_thickness;
}

adem_status adem_specimen_bounds(const adem_specimen *spec, double lo[3], double hi[3])
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(lo);
    ADEM_CHECK_NULL(hi);
    memcpy(lo, spec->lo, 3 * sizeof *lo);
    memcpy(hi, spec->hi, 3 * sizeof *hi);
    if (spec->is_section && spec->cut_axis >= 0) {
        int k = spec->cut_axis;
        double m = spec->sec_point[k], h = 0.5 * spec->sec_thickness;
        lo[k] = fmax(lo[k], m - h);
        hi[k] = fmin(hi[k], m + h);
    }
    return ADEM_OK;
}

adem_status adem_spc_mould_mesh(const adem_specimen *s, int nside, double **vout, int32_t **fout,
                                int *nfout)
{
    *vout = NULL;
    *fout = NULL;
    *nfout = 0;
    const double *lo = s->lo, *hi = s->hi;
    if (!s->design.cylinder) {
        static const int32_t F[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                         {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                         {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
        double *v = malloc(24 * sizeof *v);
        int32_t *f = malloc(36 * sizeof *f);
        if (!v || !f) {
            free(v);
            free(f);
            return ADEM_ERR_NOMEM;
        }
        for (int i = 0; i < 8; ++i) {
            v[3 * i] = i & 1 ? hi[0] : lo[0];
            v[3 * i + 1] = i & 2 ? hi[1] : lo[1];
            v[3 * i + 2] = i & 4 ? hi[2] : lo[2];
        }
        memcpy(f, F, sizeof F);
        *vout = v;
        *fout = f;
        *nfout = 12;
        return ADEM_OK;
    }
    /* Prism whose polygon has the circle's area, so axial cuts are exact. */
    double R = 0.5 * (hi[0] - lo[0]), cx = lo[0] + R, cy = lo[1] + 0.5 * (hi[1] - lo[1]);
    double ang = 2 * ADEM_SPC_PI / nside;
    double Rp = R * sqrt(ang / sin(ang));
    double *v = malloc((size_t)(2 * nside + 2) * 3 * sizeof *v);
    int32_t *f = malloc((size_t)(4 * nside) * 3 * sizeof *f);
    if (!v || !f) {
        free(v);
        free(f);
        return ADEM_ERR_NOMEM;
    }
    for (int i = 0; i < nside; ++i) {
        double x = cx + Rp * cos(i * ang), y = cy + Rp * sin(i * ang);
        v[6 * i] = x, v[6 * i + 1] = y, v[6 * i + 2] = lo[2];
        v[6 * i + 3] = x, v[6 * i + 4] = y, v[6 * i + 5] = hi[2];
    }
    int cb = 2 * nside, ct = cb + 1;
    v[3 * cb] = cx, v[3 * cb + 1] = cy, v[3 * cb + 2] = lo[2];
    v[3 * ct] = cx, v[3 * ct + 1] = cy, v[3 * ct + 2] = hi[2];
    int k = 0;
    for (int i = 0; i < nside; ++i) {
        int j = (i + 1) % nside;
        int b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
        int32_t tri[4][3] = {{b0, b1, t1}, {b0, t1, t0}, {cb, b1, b0}, {ct, t0, t1}};
        memcpy(f + 3 * k, tri, sizeof tri);
        k += 4;
    }
    *vout = v;
    *fout = f;
    *nfout = k;
    return ADEM_OK;
}

static double slab_volume(const double *v, const int32_t *f, int nf, const double n[3], double c,
                          double half)
{
    return adem_spc_mesh_clip_volume(v, f, nf, n, c + half) -
           adem_spc_mesh_clip_volume(v, f, nf, n, c - half);
}

adem_status adem_specimen_stats_get(const adem_specimen *s, adem_specimen_stats *o)
{
    ADEM_CHECK_NULL(s);
    ADEM_CHECK_NULL(o);
    return adem_spc_stats(s, 1000000, o);
}

adem_status adem_spc_stats(const adem_specimen *s, int64_t n_samples, adem_specimen_stats *o)
{
    memset(o, 0, sizeof *o);
    const adem_specimen_def *d = &s->def;
    const adem_spc_design *ds = &s->design;
    const int c = ds->coarse_index, ns = d->n_sieves;
    o->n_sieves = ns;
    for (int i = 0; i < ns; ++i) {
        o->sieve_size[i] = d->sieve_size[i];
        o->passing_target_pct[i] = d->passing_pct[i];
        if (i <= c)
            o->coarse_passing_target_pct[i] =
                100.0 * (d->passing_pct[i] - d->passing_pct[c]) / (100.0 - d->passing_pct[c]);
    }
    double V = ds->mould_volume, cs = 0, half = 0;
    if (s->plane.on) {
        /* a plane section: the section area times the nominal thickness */
        V = (s->plane.rect_hi[0] - s->plane.rect_lo[0]) *
            (s->plane.rect_hi[1] - s->plane.rect_lo[1]) * s->sec_thickness;
    } else if (s->is_section) {
        double *mv;
        int32_t *mf;
        int mnf;
        if (adem_spc_mould_mesh(s, 720, &mv, &mf, &mnf))
            return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_stats_get: out of memory");
        section_offsets(s, &cs, &half);
        V = slab_volume(mv, mf, mnf, s->sec_normal, cs, half);
        free(mv);
        free(mf);
    }
    o->mould_volume = V;
    /* Aggregate volumes (a section: clipped to the slab). */
    double vc = 0, vpeb = 0, pass_vol[ADEM_SPECIMEN_MAX_SIEVES] = {0};
    double err_sum = 0, serr_sum = 0, el = 0, fl = 0, an = 0;
    int32_t pmin = 0, pmax = 0;
    double *agg_v = malloc(((size_t)s->n_agg + 1) * sizeof *agg_v);
    if (!agg_v) return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_stats_get: out of memory");
    for (int64_t a = 0; a < s->n_agg; ++a) {
        double va = s->agg_volume[a];
        if (s->is_section && !s->plane.on) {
            const double *vv = s->vert + 3 * s->vert_off[a];
            const int32_t *ff = s->face + 3 * s->face_off[a];
            va = slab_volume(vv, ff, (int)(s->face_off[a + 1] - s->face_off[a]), s->sec_normal, cs,
                             half);
        }
        agg_v[a] = va;
        vc += va;
        vpeb += va * (1.0 - s->agg_err[a]);
        for (int i = 0; i <= c; ++i)
            if (s->agg_size[a] < d->sieve_size[i]) pass_vol[i] += va;
        err_sum += s->agg_err[a];
        serr_sum += s->agg_shape_err[a];
        o->volume_error_max = a == 0 ? s->agg_err[a] : fmax(o->volume_error_max, s->agg_err[a]);
        o->shape_error_max = fmax(o->shape_error_max, s->agg_shape_err[a]);
        const double *e = s->agg_extent + 3 * a;
        el += e[1] / e[0];
        fl += e[2] / e[1];
        an += s->agg_angularity[a];
        int32_t np = (int32_t)(s->peb_off[a + 1] - s->peb_off[a]);
        if (a == 0 || np < pmin) pmin = np;
        if (a == 0 || np > pmax) pmax = np;
    }
    const double na = s->n_agg > 0 ? (double)s->n_agg : 1.0;
    o->aggregates = s->n_agg;
    o->aggregates_unplaced = s->unplaced;
    o->pebbles = s->n_peb;
    o->pebbles_per_aggregate_mean = s->n_agg > 0 ? (double)s->n_peb / na : 0;
    o->pebbles_per_aggregate_min = pmin;
    o->pebbles_per_aggregate_max = pmax;
    o->volume_error_mean = err_sum / na;
    o->shape_error_mean = serr_sum / na;
    o->elongation_mean = el / na;
    o->flatness_mean = fl / na;
    o->angularity_mean = an / na;
    o->aggregate_fraction_target = ds->coarse_fraction;
    o->aggregate_fraction = vc / V;
    o->pebble_fraction = vpeb / V;
    o->mastic_fraction_target = ds->mastic_fraction;
    o->air_voids_target_pct = 100.0 * ds->air_fraction;
    o->mastic_density = ds->mastic_density;
    o->mastic_balls = s->n_mastic;
    o->mastic_sites = s->mastic_sites;
    o->mastic_deleted = s->mastic_deleted;
    o->compaction_steps = s->compaction_steps;
    const double r = d->mastic_radius, vball = 4.0 / 3.0 * ADEM_SPC_PI * r * r * r;
    const int filled = s->share_volume > 0;
    o->mastic_fraction = (double)s->n_mastic * s->share_volume / V;
    if (filled)
        o->air_voids_pct = s->is_section
                               ? 100.0 * (1.0 - o->aggregate_fraction - o->mastic_fraction)
                               : 100.0 * (double)s->mastic_deleted * s->share_volume / V;
    o->mastic_solid_fraction = (double)s->n_mastic * vball / V;
    if (vc < V)
        o->mastic_fill_ratio = (double)s->mastic_sites * 4.0 * sqrt(2.0) * r * r * r / (V - vc);
    /* True volumetrics; the balls' density from the cells they account for. */
    adem_spc_voids tv = {0};
    o->air_voids_true_pct = o->air_voids_true_se_pct = o->air_voids_unreached_pct = NAN;
    o->mastic_true_fraction = NAN;
    adem_plane_section_stats ps;
    memset(&ps, 0, sizeof ps);
    if (s->plane.on) {
        /* a plane section: the true area measure (a fraction of the area is one of the
         * volume of the sample of thickness t) */
        adem_status st = adem_specimen_plane_section_stats_get(&ps, s);
        if (st) {
            free(agg_v);
            return st;
        }
        o->air_voids_true_pct = ps.air_voids_true_pct;
        o->air_voids_true_se_pct = ps.air_voids_true_raster_error_pct;
        o->air_voids_unreached_pct = ps.air_voids_unreached_pct;
        o->mastic_true_fraction = ps.mastic_true_area_fraction;
    } else {
        adem_status st = adem_spc_true_voids(s, n_samples, &tv);
        if (st) {
            free(agg_v);
            return st;
        }
        o->air_voids_true_pct = 100.0 * tv.void_frac;
        o->air_voids_true_se_pct = 100.0 * tv.se;
        o->air_voids_unreached_pct = 100.0 * tv.unreached_frac;
        o->mastic_true_fraction = tv.mastic_frac;
        o->volume_samples = tv.samples;
    }
    const double cell = isfinite(o->mastic_true_fraction) && s->n_mastic > 0
                            ? o->mastic_true_fraction * V / (double)s->n_mastic
                            : 4.0 * sqrt(2.0) * r * r * r;
    o->mastic_ball_density = filled ? ds->mastic_density * cell / vball : 0;
    o->aggregate_clump_density = vpeb > 0 ? d->aggregate_density * vc / vpeb : 0;
    /* Gradation: coarse by sieve size (square aperture), by mass; fines from the mastic (its
     * true volume where known), or from the mix design if none. */
    double m_coarse = d->aggregate_density * vc;
    double v_mastic = isfinite(o->mastic_true_fraction) ? o->mastic_true_fraction * V
                                                        : (double)s->n_mastic * s->share_volume;
    double m_fine = filled ? v_mastic * ds->mastic_density * ds->fines_mass_ratio
                           : m_coarse * d->passing_pct[c] / (100.0 - d->passing_pct[c]);
    for (int i = 0; i <= c; ++i) {
        o->coarse_passing_pct[i] = vc > 0 ? 100.0 * pass_vol[i] / vc : 0;
        double s2 = 0, pt = o->coarse_passing_target_pct[i] / 100.0;
        for (int64_t a = 0; a < s->n_agg; ++a)
            s2 += agg_v[a] * agg_v[a];
        o->coarse_passing_se_pct[i] = vc > 0 ? 100.0 * sqrt(pt * (1 - pt) * s2) / vc : 0;
        o->passing_pct[i] =
            m_coarse + m_fine > 0
                ? 100.0 * (m_fine + d->aggregate_density * pass_vol[i]) / (m_coarse + m_fine)
                : 0;
    }
    free(agg_v);
    for (int i = c + 1; i < ns; ++i)
        o->passing_pct[i] =
            d->passing_pct[c] > 0 ? o->passing_pct[c] * d->passing_pct[i] / d->passing_pct[c] : 0;
    o->bonds = s->n_bond;
    for (int64_t b = 0; b < s->n_bond; ++b) {
        if (s->bond_type[b] == ADEM_BOND_MASTIC_MASTIC)
            ++o->bonds_mastic_mastic;
        else
            ++o->bonds_mastic_aggregate;
    }
    /* Mould excess of every sphere (sections: against the source mould). */
    double ex = 0;
    const int cyl = ds->cylinder;
    const double cx = 0.5 * (s->lo[0] + s->hi[0]), cy = 0.5 * (s->lo[1] + s->hi[1]),
                 R = 0.5 * (s->hi[0] - s->lo[0]);
    for (int64_t i = 0; i < s->n_peb + s->n_mastic; ++i) {
        const double *x = i < s->n_peb ? s->peb_pos + 3 * i : s->mastic_pos + 3 * (i - s->n_peb);
        double rr = i < s->n_peb ? s->peb_rad[i] : r;
        for (int k = cyl ? 2 : 0; k < 3; ++k) {
            ex = fmax(ex, s->lo[k] + rr - x[k]);
            ex = fmax(ex, x[k] + rr - s->hi[k]);
        }
        if (cyl) {
            double dx = x[0] - cx, dy = x[1] - cy;
            ex = fmax(ex, sqrt(dx * dx + dy * dy) + rr - R);
        }
    }
    o->max_mould_excess = ex;
    if (s->plane.on) {
        /* a plane section: air voids by the area measures, densities as the plane
         * statistics give them */
        o->air_voids_target_pct = ps.air_voids_target_pct;
        o->air_voids_pct = ps.air_voids_pct;
        o->mastic_fraction = ps.mastic_area_fraction;
        o->mastic_ball_density = ps.mastic_ball_density;
        o->aggregate_clump_density = ps.aggregate_clump_density;
        o->mastic_solid_fraction = (double)s->n_mastic * ADEM_SPC_PI * r * r / ps.section_area;
        o->mastic_fill_ratio =
            vc < V ? (double)s->mastic_sites * 2.0 * sqrt(3.0) * r * r * s->sec_thickness / (V - vc)
                   : 0;
    }
    adem_status st = adem_spc_max_penetration(s, &o->max_polyhedron_penetration);
    if (st) return st;
    return adem_spc_max_overlap(s, &o->max_aggregate_overlap);
}

/* ---------------------------------------------------------------- accessors */

int64_t adem_specimen_aggregate_count(const adem_specimen *spec)
{
    ADEM_NULL_RETURN(spec, 0);
    return spec->n_agg;
}

int64_t adem_specimen_pebble_count(const adem_specimen *spec)
{
    ADEM_NULL_RETURN(spec, 0);
    return spec->n_peb;
}

int64_t adem_specimen_mastic_count(const adem_specimen *spec)
{
    ADEM_NULL_RETURN(spec, 0);
    return spec->n_mastic;
}

int64_t adem_specimen_bond_count(const adem_specimen *spec)
{
    ADEM_NULL_RETURN(spec, 0);
    return spec->n_bond;
}

double adem_specimen_mastic_radius(const adem_specimen *spec)
{
    ADEM_NULL_RETURN(spec, 0.0);
    return spec->def.mastic_radius;
}

adem_status adem_specimen_get_aggregate(const adem_specimen *spec, int64_t index,
                                        adem_aggregate_info *out)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(out);
    if (index < 0 || index >= spec->n_agg)
        return adem_fail(ADEM_ERR_RANGE, "%s: aggregate index %lld outside [0, %lld)", __func__,
                         (long long)index, (long long)spec->n_agg);
    const int64_t a = index;
    out->sieve_size = spec->agg_size[a];
    out->volume = spec->agg_volume[a];
    out->volume_error = spec->agg_err[a];
    out->shape_error = spec->agg_shape_err[a];
    memcpy(out->centroid, spec->agg_centroid + 3 * a, 3 * sizeof(double));
    memcpy(out->extent, spec->agg_extent + 3 * a, 3 * sizeof(double));
    out->angularity = spec->agg_angularity[a];
    out->first_pebble = spec->peb_off[a];
    out->n_pebbles = (int32_t)(spec->peb_off[a + 1] - spec->peb_off[a]);
    out->n_vertices = (int32_t)(spec->vert_off[a + 1] - spec->vert_off[a]);
    out->n_faces = (int32_t)(spec->face_off[a + 1] - spec->face_off[a]);
    return ADEM_OK;
}

adem_status adem_specimen_get_aggregate_shape(const adem_specimen *spec, int64_t index,
                                              double *vertices, size_t vertex_cap, int32_t *faces,
                                              size_t face_cap)
{
    ADEM_CHECK_NULL(spec);
    if (index < 0 || index >= spec->n_agg)
        return adem_fail(ADEM_ERR_RANGE, "%s: aggregate index %lld outside [0, %lld)", __func__,
                         (long long)index, (long long)spec->n_agg);
    size_t nv = (size_t)(spec->vert_off[index + 1] - spec->vert_off[index]);
    size_t nf = (size_t)(spec->face_off[index + 1] - spec->face_off[index]);
    if (vertices && vertex_cap < 3 * nv)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: vertex_cap %zu < %zu doubles", __func__,
                         vertex_cap, 3 * nv);
    if (faces && face_cap < 3 * nf)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: face_cap %zu < %zu ints", __func__, face_cap,
                         3 * nf);
    if (vertices) memcpy(vertices, spec->vert + 3 * spec->vert_off[index], 3 * nv * sizeof(double));
    if (faces) memcpy(faces, spec->face + 3 * spec->face_off[index], 3 * nf * sizeof(int32_t));
    return ADEM_OK;
}

adem_status adem_specimen_get_pebbles(const adem_specimen *spec, double *pos, double *radius,
                                      int64_t *aggregate, size_t cap, size_t *count)
{
    ADEM_CHECK_NULL(spec);
    size_t n = (size_t)spec->n_peb;
    if (count) *count = n;
    if (!pos && !radius && !aggregate) return ADEM_OK;
    if (cap < n) return adem_fail(ADEM_ERR_CAPACITY, "%s: cap %zu < %zu pebbles", __func__, cap, n);
    if (n == 0) return ADEM_OK;
    if (pos) memcpy(pos, spec->peb_pos, 3 * n * sizeof *pos);
    if (radius) memcpy(radius, spec->peb_rad, n * sizeof *radius);
    if (aggregate)
        for (int64_t a = 0; a < spec->n_agg; ++a)
            for (int64_t p = spec->peb_off[a]; p < spec->peb_off[a + 1]; ++p)
                aggregate[p] = a;
    return ADEM_OK;
}

adem_status adem_specimen_get_pebble_offsets(const adem_specimen *spec, int64_t *offsets,
                                             size_t cap)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(offsets);
    size_t n = (size_t)spec->n_agg + 1;
    if (cap < n) return adem_fail(ADEM_ERR_CAPACITY, "%s: cap %zu < %zu offsets", __func__, cap, n);
    memcpy(offsets, spec->peb_off, n * sizeof *offsets);
    return ADEM_OK;
}

adem_status adem_specimen_get_mastic(const adem_specimen *spec, double *pos, size_t cap,
                                     size_t *count)
{
    ADEM_CHECK_NULL(spec);
    size_t n = (size_t)spec->n_mastic;
    if (count) *count = n;
    if (!pos) return ADEM_OK;
    if (cap < n) return adem_fail(ADEM_ERR_CAPACITY, "%s: cap %zu < %zu balls", __func__, cap, n);
    if (n == 0) return ADEM_OK;
    memcpy(pos, spec->mastic_pos, 3 * n * sizeof *pos);
    return ADEM_OK;
}

adem_status adem_specimen_get_bonds(const adem_specimen *spec, int64_t *body, int32_t *pebble,
                                    int32_t *type, size_t cap, size_t *count)
{
    ADEM_CHECK_NULL(spec);
    size_t n = (size_t)spec->n_bond;
    if (count) *count = n;
    if (!body && !pebble && !type) return ADEM_OK;
    if (cap < n) return adem_fail(ADEM_ERR_CAPACITY, "%s: cap %zu < %zu bonds", __func__, cap, n);
    if (n == 0) return ADEM_OK;
    if (body) memcpy(body, spec->bond_body, 2 * n * sizeof *body);
    if (pebble) memcpy(pebble, spec->bond_peb, 2 * n * sizeof *pebble);
    if (type) memcpy(type, spec->bond_type, n * sizeof *type);
    return ADEM_OK;
}

/* ---------------------------------------------------------------- world */

adem_status adem_specimen_add_to_world(adem_specimen *spec, adem_world *world,
                                       int32_t aggregate_material, int32_t mastic_material,
                                       int64_t *out_first_id)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(world);
    int32_t nmat = adem_world_material_count(world);
    if (spec->n_agg > 0 && (aggregate_material < 0 || aggregate_material >= nmat))
        return adem_fail(ADEM_ERR_RANGE,
                         "%s: aggregate_material %d is not a material of the "
                         "world (it has %d)",
                         __func__, aggregate_material, nmat);
    if (spec->n_mastic > 0 && (mastic_material < 0 || mastic_material >= nmat))
        return adem_fail(ADEM_ERR_RANGE,
                         "%s: mastic_material %d is not a material of the "
                         "world (it has %d)",
                         __func__, mastic_material, nmat);
    adem_status bst = adem_spc_check_bond_models(spec, world, aggregate_material, mastic_material);
    if (bst) return bst;
    int64_t first = adem_world_body_count(world), expect = first;
    const int64_t first_sphere = adem_world_sphere_count(world);
    if (spec->n_agg > 0) {
        adem_clump_def *cd = malloc((size_t)spec->n_agg * sizeof *cd);
        if (!cd) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
        for (int64_t a = 0; a < spec->n_agg; ++a) {
            adem_clump_def_init(&cd[a]);
            cd[a].material = aggregate_material;
            cd[a].n_pebbles = (size_t)(spec->peb_off[a + 1] - spec->peb_off[a]);
            cd[a].pebble_pos = spec->peb_pos + 3 * spec->peb_off[a];
            cd[a].pebble_radius = spec->peb_rad + spec->peb_off[a];
            cd[a].resolution = spec->def.clump_resolution;
        }
        int64_t id = -1;
        adem_status st = adem_world_add_clumps(&id, world, cd, (size_t)spec->n_agg);
        free(cd);
        if (st) {
            char msg[512];
            snprintf(msg, sizeof msg, "%s", adem_last_error());
            return adem_fail(st, "%s: adding the aggregates failed (nothing was added): %s",
                             __func__, msg);
        }
        if (id != expect)
            return adem_fail(ADEM_ERR_STATE,
                             "%s: the world gave id %lld to aggregate 0, expected %lld (ids not "
                             "consecutive)",
                             __func__, (long long)id, (long long)expect);
        expect += spec->n_agg;
    }
    if (spec->n_mastic > 0) {
        double *rad = malloc((size_t)spec->n_mastic * sizeof *rad);
        if (!rad)
            return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory after %lld clumps were added",
                             __func__, (long long)spec->n_agg);
        for (int64_t i = 0; i < spec->n_mastic; ++i)
            rad[i] = spec->def.mastic_radius;
        int64_t id = -1;
        adem_status st = adem_world_add_balls(world, mastic_material, (size_t)spec->n_mastic,
                                              spec->mastic_pos, rad, &id);
        free(rad);
        if (st) {
            char msg[512];
            snprintf(msg, sizeof msg, "%s", adem_last_error());
            return adem_fail(st,
                             "%s: adding the mastic balls failed after %lld clumps were "
                             "added: %s",
                             __func__, (long long)spec->n_agg, msg);
        }
        if (id != expect)
            return adem_fail(ADEM_ERR_STATE,
                             "%s: the world gave id %lld to the first mastic "
                             "ball, expected %lld",
                             __func__, (long long)id, (long long)expect);
    }
    spec->in_world = 1;
    spec->world_first = first;
    if (out_first_id) *out_first_id = first;
    int64_t nb = 0;
    return adem_spc_bond_world(spec, world, first_sphere, &nb);
}

adem_status adem_specimen_get_world_ids(const adem_specimen *spec, int64_t first, int64_t count,
                                        int64_t *out, size_t cap)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(out);
    if (!spec->in_world)
        return adem_fail(ADEM_ERR_STATE, "%s: the specimen was never added to a world", __func__);
    int64_t nb = spec->n_agg + spec->n_mastic;
    if (first < 0 || count < 0 || first > nb || count > nb - first)
        return adem_fail(ADEM_ERR_RANGE,
                         "%s: first = %lld, count = %lld: bodies outside [0, %lld)", __func__,
                         (long long)first, (long long)count, (long long)nb);
    if (cap < (size_t)count)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap %zu < count %lld", __func__, cap,
                         (long long)count);
    for (int64_t i = 0; i < count; ++i)
        out[i] = spec->world_first + first + i;
    return ADEM_OK;
}

/* ---------------------------------------------------------------- sections */

adem_status adem_specimen_section_info(const adem_specimen *spec, adem_section_info *out)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    if (!spec->is_section) {
        out->cut_axis = -1;
        return ADEM_OK;
    }
    out->is_section = 1;
    out->cut_axis = spec->cut_axis;
    memcpy(out->point, spec->sec_point, sizeof out->point);
    memcpy(out->normal, spec->sec_normal, sizeof out->normal);
    out->thickness = spec->sec_thickness;
    out->max_protrusion = spec->sec_protrusion;
    return ADEM_OK;
}

adem_status adem_specimen_section(adem_specimen **out, const adem_specimen *src,
                                  const double point[3], const double normal[3], double thickness)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(src);
    ADEM_CHECK_NULL(point);
    ADEM_CHECK_NULL(normal);
    ADEM_CHECK_COORD3(point);
    ADEM_CHECK_FINITE3(normal, "");
    ADEM_CHECK_DIR3(normal);
    ADEM_CHECK_EXTENT(thickness);
    {
        /* the slab must cut the mould's box */
        double nl0 = sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
        double c0 = 0, lo = 0, hi = 0, h0 = 0.5 * (thickness > 0 ? thickness
                                                                 : 2.0 * src->def.mastic_radius);
        for (int k = 0; k < 3; ++k) {
            double nk = normal[k] / nl0, a = nk * src->lo[k], b = nk * src->hi[k];
            c0 += nk * point[k], lo += fmin(a, b), hi += fmax(a, b);
        }
        if (c0 + h0 < lo || c0 - h0 > hi)
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: the slab at %g m +- %g m along the normal misses the mould, "
                             "which spans [%g, %g] m along it",
                             __func__, c0, h0, lo, hi);
    }
    if (src->loose)
        return adem_fail(ADEM_ERR_STATE, "%s: the specimen is loose; compact it first", __func__);
    if (src->is_section)
        return adem_fail(ADEM_ERR_STATE, "%s: the specimen is already a section", __func__);
    double nl = sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    if (!(nl > 0))
        return adem_fail(ADEM_ERR_INVALID, "%s: normal (%g, %g, %g) has zero length", __func__,
                         normal[0], normal[1], normal[2]);
    double n[3] = {normal[0] / nl, normal[1] / nl, normal[2] / nl};
    if (thickness == 0) thickness = 2.0 * src->def.mastic_radius;
    double c = n[0] * point[0] + n[1] * point[1] + n[2] * point[2], half = 0.5 * thickness;
    int64_t *amap = malloc(((size_t)src->n_agg + 1) * sizeof *amap);
    int32_t *pmap = malloc(((size_t)src->n_peb + 1) * sizeof *pmap);
    int64_t *mmap = malloc(((size_t)src->n_mastic + 1) * sizeof *mmap);
    adem_specimen *s = adem_spc_alloc();
    adem_status st = ADEM_OK;
    if (!amap || !pmap || !mmap || !s) goto nomem;
    int64_t na = 0, np = 0, nv = 0, nf = 0, nm = 0;
    double protr = 0;
    for (int64_t a = 0; a < src->n_agg; ++a) {
        int32_t k = 0;
        for (int64_t p = src->peb_off[a]; p < src->peb_off[a + 1]; ++p) {
            const double *x = src->peb_pos + 3 * p;
            double dist = fabs(n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - c);
            if (dist < half + src->peb_rad[p]) {
                pmap[p] = k++;
                protr = fmax(protr, dist + src->peb_rad[p] - half);
            } else
                pmap[p] = -1;
        }
        if (k == 0) {
            amap[a] = -1;
            continue;
        }
        amap[a] = na++;
        np += k;
        nv += src->vert_off[a + 1] - src->vert_off[a];
        nf += src->face_off[a + 1] - src->face_off[a];
    }
    for (int64_t i = 0; i < src->n_mastic; ++i) {
        const double *x = src->mastic_pos + 3 * i;
        mmap[i] = fabs(n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - c) <= half ? nm++ : -1;
    }
    s->def = src->def;
    s->design = src->design;
    memcpy(s->lo, src->lo, sizeof s->lo);
    memcpy(s->hi, src->hi, sizeof s->hi);
    s->compaction_steps = src->compaction_steps;
    s->share_volume = src->share_volume;
    s->mastic_sites = nm;
    if ((st = adem_spc_alloc_aggregates(s, na, np, nv, nf))) goto done;
    {
        int64_t ia = 0, ip = 0, iv = 0, iff = 0;
        for (int64_t a = 0; a < src->n_agg; ++a) {
            if (amap[a] < 0) continue;
            s->agg_size[ia] = src->agg_size[a];
            s->agg_volume[ia] = src->agg_volume[a];
            s->agg_err[ia] = src->agg_err[a];
            s->agg_shape_err[ia] = src->agg_shape_err[a];
            memcpy(s->agg_centroid + 3 * ia, src->agg_centroid + 3 * a, 3 * sizeof(double));
            memcpy(s->agg_extent + 3 * ia, src->agg_extent + 3 * a, 3 * sizeof(double));
            s->agg_angularity[ia] = src->agg_angularity[a];
            s->peb_off[ia] = ip;
            s->vert_off[ia] = iv;
            s->face_off[ia] = iff;
            for (int64_t p = src->peb_off[a]; p < src->peb_off[a + 1]; ++p) {
                if (pmap[p] < 0) continue;
                memcpy(s->peb_pos + 3 * ip, src->peb_pos + 3 * p, 3 * sizeof(double));
                s->peb_rad[ip] = src->peb_rad[p];
                ++ip;
            }
            int64_t v0 = src->vert_off[a], v1 = src->vert_off[a + 1];
            memcpy(s->vert + 3 * iv, src->vert + 3 * v0, (size_t)(v1 - v0) * 3 * sizeof(double));
            iv += v1 - v0;
            int64_t f0 = src->face_off[a], f1 = src->face_off[a + 1];
            memcpy(s->face + 3 * iff, src->face + 3 * f0, (size_t)(f1 - f0) * 3 * sizeof(int32_t));
            iff += f1 - f0;
            ++ia;
        }
        s->peb_off[ia] = ip;
        s->vert_off[ia] = iv;
        s->face_off[ia] = iff;
    }
    s->n_mastic = nm;
    s->mastic_pos = malloc(((size_t)nm + 1) * 3 * sizeof(double));
    s->void_pos = malloc(((size_t)src->n_void_sites + 1) * 3 * sizeof(double));
    if (!s->mastic_pos || !s->void_pos) goto nomem;
    for (int64_t i = 0; i < src->n_mastic; ++i)
        if (mmap[i] >= 0)
            memcpy(s->mastic_pos + 3 * mmap[i], src->mastic_pos + 3 * i, 3 * sizeof(double));
    /* the deleted sites in the slab, for the true air voids (unknown if the source's are) */
    for (int64_t i = 0; i < src->n_void_sites; ++i) {
        const double *x = src->void_pos + 3 * i;
        if (fabs(n[0] * x[0] + n[1] * x[1] + n[2] * x[2] - c) <= half)
            memcpy(s->void_pos + 3 * s->n_void_sites++, x, 3 * sizeof(double));
    }
    s->mastic_deleted =
        src->n_void_sites == src->mastic_deleted ? s->n_void_sites : src->mastic_deleted;
    /* Bonds whose two spheres survive; body indices renumbered, order kept. */
    {
        int64_t nb = 0;
        s->bond_body = malloc(((size_t)src->n_bond + 1) * 2 * sizeof(int64_t));
        s->bond_peb = malloc(((size_t)src->n_bond + 1) * 2 * sizeof(int32_t));
        s->bond_type = malloc(((size_t)src->n_bond + 1) * sizeof(int32_t));
        if (!s->bond_body || !s->bond_peb || !s->bond_type) goto nomem;
        for (int64_t b = 0; b < src->n_bond; ++b) {
            int64_t nbody[2];
            int32_t npeb[2];
            int ok = 1;
            for (int k = 0; k < 2 && ok; ++k) {
                int64_t body = src->bond_body[2 * b + k];
                if (body < src->n_agg) {
                    int64_t p = src->peb_off[body] + src->bond_peb[2 * b + k];
                    ok = amap[body] >= 0 && pmap[p] >= 0;
                    nbody[k] = ok ? amap[body] : -1;
                    npeb[k] = ok ? pmap[p] : -1;
                } else {
                    int64_t m = mmap[body - src->n_agg];
                    ok = m >= 0;
                    nbody[k] = na + m;
                    npeb[k] = -1;
                }
            }
            if (!ok) continue;
            s->bond_body[2 * nb] = nbody[0];
            s->bond_body[2 * nb + 1] = nbody[1];
            s->bond_peb[2 * nb] = npeb[0];
            s->bond_peb[2 * nb + 1] = npeb[1];
            s->bond_type[nb] = src->bond_type[b];
            ++nb;
        }
        s->n_bond = nb;
    }
    s->is_section = 1;
    s->cut_axis = -1;
    for (int k = 0; k < 3; ++k)
        if (fabs(fabs(n[k]) - 1.0) <= 1e-12) s->cut_axis = k;
    memcpy(s->sec_point, point, sizeof s->sec_point);
    memcpy(s->sec_normal, n, sizeof s->sec_normal);
    s->sec_thickness = thickness;
    s->sec_protrusion = protr;
    goto done;
nomem:
    st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_section: out of memory");
done:
    free(amap);
    free(pmap);
    free(mmap);
    if (st) {
        adem_specimen_destroy(s);
        return st;
    }
    *out = s;
    return ADEM_OK;
}
