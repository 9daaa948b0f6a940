#include "specimen/specimen_impl.h"

#include <stdlib.h>
#include <string.h>

#include "specimen/aperture.h"
#include "specimen/geom.h"
#include "specimen/heap.h"
#include "specimen/rng.h"

void adem_spc_agg_free(adem_spc_agg *a)
{
    if (!a) return;
    free(a->v);
    free(a->f);
    free(a->pp);
    free(a->pr);
    a->v = a->pp = a->pr = NULL;
    a->f = NULL;
}

/* Normal deviate truncated to [lo, hi] by rejection; the mean lies in [lo, hi], so at least
 * a sixth of the draws are accepted for any sd; the clamp after many tries only guards
 * against a pathological sd. */
static double truncated_normal(adem_spc_rng *rng, double mean, double sd, double lo, double hi)
{
    if (sd <= 0) return mean;
    for (int i = 0; i < 1000; ++i) {
        double x = mean + sd * adem_spc_normal(rng);
        if (x >= lo && x <= hi) return x;
    }
    return mean;
}

adem_status adem_spc_shape_mesh(adem_spc_agg *a, const double *pts, int n, const int32_t *faces,
                               int nf, const char *fn)
{
    int map[256], nv = 0;
    for (int i = 0; i < n; ++i)
        map[i] = -1;
    for (int k = 0; k < 3 * nf; ++k)
        if (map[faces[k]] < 0) map[faces[k]] = nv++;
    a->v = malloc((size_t)nv * 3 * sizeof *a->v);
    a->f = malloc((size_t)nf * 3 * sizeof *a->f);
    if (!a->v || !a->f) {
        adem_spc_agg_free(a);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory (shape)", fn);
    }
    for (int i = 0; i < n; ++i)
        if (map[i] >= 0) memcpy(a->v + 3 * map[i], pts + 3 * i, 3 * sizeof *pts);
    for (int k = 0; k < 3 * nf; ++k)
        a->f[k] = map[faces[k]];
    a->nv = nv;
    a->nf = nf;
    return ADEM_OK;
}

void adem_spc_shape_measure(adem_spc_agg *a, double centroid[3])
{
    const int nv = a->nv, nf = a->nf;
    double vol, c[3], S[9];
    adem_spc_mesh_mass(a->v, a->f, nf, &vol, c, S);
    for (int i = 0; i < nv; ++i)
        for (int k = 0; k < 3; ++k)
            a->v[3 * i + k] -= c[k];
    if (centroid) memcpy(centroid, c, sizeof c);
    double w[3], V[9];
    adem_spc_sym3_eigen(S, w, V);
    double ext[3];
    for (int j = 0; j < 3; ++j) {
        double lo = 1e300, hi = -1e300;
        for (int i = 0; i < nv; ++i) {
            double p = a->v[3 * i] * V[j] + a->v[3 * i + 1] * V[3 + j] + a->v[3 * i + 2] * V[6 + j];
            lo = p < lo ? p : lo;
            hi = p > hi ? p : hi;
        }
        ext[j] = hi - lo;
    }
    /* Largest second moment = longest axis; sort descending. */
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (ext[j] > ext[i]) {
                double t = ext[i];
                ext[i] = ext[j];
                ext[j] = t;
            }
    memcpy(a->extent, ext, sizeof ext);
    double area = adem_spc_mesh_area(a->v, a->f, nf);
    double k3 = vol / (ADEM_SPC_PI / 6.0 * ext[0] * ext[1] * ext[2]);
    double k = cbrt(k3);
    a->angularity =
        area / adem_spc_ellipsoid_area(0.5 * k * ext[0], 0.5 * k * ext[1], 0.5 * k * ext[2]);
    a->volume = vol;
    double work[10 * 256 + 8];
    a->size = adem_spc_aperture(a->v, nv, work, NULL);
}

adem_status adem_spc_shape_make(adem_spc_agg *a, const adem_specimen_def *def, uint64_t index)
{
    const double size = 1.0; /* the unit shape; adem_spc_shape_scale gives it its size */
    memset(a, 0, sizeof *a);
    adem_spc_rng rng;
    adem_spc_rng_seed(&rng, def->seed, ADEM_SPC_STREAM_SHAPE + index);
    double e =
        truncated_normal(&rng, def->elongation_mean, def->elongation_sd, def->elongation_min, 1.0);
    double fl =
        truncated_normal(&rng, def->flatness_mean, def->flatness_sd, def->flatness_min, 1.0);
    int n = def->shape_points;
    double pts[3 * 256];
    int32_t faces[3 * 2 * 256];
    int nf = -1;
    for (int attempt = 0; attempt < 16 && nf < 4; ++attempt) {
        for (int i = 0; i < n; ++i) {
            double u[3];
            adem_spc_unit_vector(&rng, u);
            pts[3 * i] = 0.5 / e * u[0];
            pts[3 * i + 1] = 0.5 * u[1];
            pts[3 * i + 2] = 0.5 * fl * u[2];
        }
        nf = adem_spc_hull(pts, n, faces, 1e-9);
    }
    if (nf < 4)
        return adem_fail(ADEM_ERR_INVALID,
                         "adem_specimen_generate: no convex hull for "
                         "aggregate %llu",
                         (unsigned long long)index);
    adem_status st = adem_spc_shape_mesh(a, pts, n, faces, nf, "adem_specimen_generate");
    if (st) return st;
    const int nv = a->nv;
    /* Scale each generating axis so that the extents are exactly (d/e, d, d f). */
    double target[3] = {size / e, size, size * fl};
    for (int k = 0; k < 3; ++k) {
        double lo = a->v[k], hi = a->v[k];
        for (int i = 1; i < nv; ++i) {
            double x = a->v[3 * i + k];
            lo = x < lo ? x : lo;
            hi = x > hi ? x : hi;
        }
        double s = target[k] / (hi - lo), mid = 0.5 * (lo + hi);
        for (int i = 0; i < nv; ++i)
            a->v[3 * i + k] = (a->v[3 * i + k] - mid) * s;
    }
    adem_spc_shape_measure(a, NULL);
    a->index = index;
    return ADEM_OK;
}

void adem_spc_shape_scale(adem_spc_agg *a, double size)
{
    const double f = size / a->size;
    for (int i = 0; i < 3 * a->nv; ++i)
        a->v[i] *= f;
    for (int k = 0; k < 3; ++k)
        a->extent[k] *= f;
    a->volume *= f * f * f;
    a->size = size;
}

/* k-th smallest of x[0..n) (0-based), reordering x: quickselect with a median-of-three pivot
 * (deterministic). */
static double select_kth(double *x, size_t n, size_t k)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        double a = x[lo], b = x[mid], c = x[hi];
        double p = a < b ? (b < c ? b : (a < c ? c : a)) : (a < c ? a : (b < c ? c : b));
        size_t i = lo, j = hi;
        while (i <= j) {
            while (x[i] < p)
                ++i;
            while (x[j] > p)
                --j;
            if (i <= j) {
                double t = x[i];
                x[i] = x[j];
                x[j] = t;
                ++i;
                if (j == 0) break;
                --j;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            return x[k];
    }
    return x[k];
}

typedef struct cover_grid {
    int n[3];
    double o[3], h;
    double *rin;
    unsigned char *covered;
} cover_grid;

/* Counts (mark = 0) or marks (mark = 1) the uncovered inside grid points within r of point c. */
static int sphere_pass(cover_grid *g, int c, double r, int mark)
{
    int ci[3] = {c % g->n[0], (c / g->n[0]) % g->n[1], c / (g->n[0] * g->n[1])};
    int span = (int)floor(r / g->h + 1e-9);
    double r2 = r * r * (1 + 1e-12);
    int count = 0;
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
        lo[k] = ci[k] - span < 0 ? 0 : ci[k] - span;
        hi[k] = ci[k] + span >= g->n[k] ? g->n[k] - 1 : ci[k] + span;
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
        double dz = (z - ci[2]) * g->h;
        for (int y = lo[1]; y <= hi[1]; ++y) {
            double dy = (y - ci[1]) * g->h;
            double dyz = dy * dy + dz * dz;
            if (dyz > r2) continue;
            int row = (z * g->n[1] + y) * g->n[0];
            for (int x = lo[0]; x <= hi[0]; ++x) {
                int i = row + x;
                if (g->covered[i] || g->rin[i] <= 0) continue;
                double dx = (x - ci[0]) * g->h;
                if (dx * dx + dyz > r2) continue;
                ++count;
                if (mark) g->covered[i] = 1;
            }
        }
    }
    return count;
}

adem_status adem_spc_shape_cover(adem_spc_agg *a, const adem_specimen_def *def)
{
    double *planes = malloc((size_t)a->nf * 4 * sizeof *planes);
    if (!planes) return ADEM_ERR_NOMEM;
    adem_spc_mesh_planes(a->v, a->f, a->nf, planes);
    double bmin[3], bmax[3], ext[3];
    for (int k = 0; k < 3; ++k)
        bmin[k] = bmax[k] = a->v[k];
    for (int i = 1; i < a->nv; ++i)
        for (int k = 0; k < 3; ++k) {
            double x = a->v[3 * i + k];
            bmin[k] = x < bmin[k] ? x : bmin[k];
            bmax[k] = x > bmax[k] ? x : bmax[k];
        }
    double lmax = 0, lmin = 1e300;
    for (int k = 0; k < 3; ++k) {
        ext[k] = bmax[k] - bmin[k];
        lmax = ext[k] > lmax ? ext[k] : lmax;
        lmin = ext[k] < lmin ? ext[k] : lmin;
    }
    cover_grid g;
    g.h = fmin(lmax / def->pebble_grid, lmin / 6.0);
    int npts = 1;
    for (int k = 0; k < 3; ++k) {
        g.n[k] = (int)ceil(ext[k] / g.h - 1e-9);
        if (g.n[k] < 1) g.n[k] = 1;
        g.o[k] = bmin[k] + 0.5 * (ext[k] - (g.n[k] - 1) * g.h);
        npts *= g.n[k];
    }
    g.rin = malloc((size_t)npts * sizeof *g.rin);
    g.covered = calloc((size_t)npts, 1);
    heap_item *heap = malloc((size_t)npts * sizeof *heap);
    int cap_p = def->pebble_max;
    a->pp = malloc((size_t)cap_p * 3 * sizeof *a->pp);
    a->pr = malloc((size_t)cap_p * sizeof *a->pr);
    adem_status st = ADEM_OK;
    if (!g.rin || !g.covered || !heap || !a->pp || !a->pr) {
        st = ADEM_ERR_NOMEM;
        goto done;
    }
    int n_inside = 0;
    double rmax = 0;
    for (int i = 0; i < npts; ++i) {
        double x[3] = {g.o[0] + (i % g.n[0]) * g.h, g.o[1] + ((i / g.n[0]) % g.n[1]) * g.h,
                       g.o[2] + (i / (g.n[0] * g.n[1])) * g.h};
        double r = 1e300;
        for (int f = 0; f < a->nf; ++f) {
            const double *p = planes + 4 * f;
            double d = p[3] - (p[0] * x[0] + p[1] * x[1] + p[2] * x[2]);
            r = d < r ? d : r;
            if (r <= 0) break; /* outside: only the sign matters */
        }
        g.rin[i] = r;
        if (r > 0) {
            ++n_inside;
            rmax = r > rmax ? r : rmax;
        }
    }
    double rmin = def->pebble_min_ratio * rmax;
    int nh = 0;
    const double cell_upper = 4.0 / 3.0 * ADEM_SPC_PI / (g.h * g.h * g.h);
    for (int i = 0; i < npts; ++i) {
        if (g.rin[i] <= 0 || g.rin[i] < rmin) continue;
        double re = g.rin[i] + 0.8660254037844386 * g.h;
        double ub = cell_upper * re * re * re;
        heap_push(heap, &nh, (heap_item){ub < n_inside ? ub : n_inside, i});
    }
    int uncovered = n_inside, np = 0;
    double stop = def->pebble_volume_tol * n_inside;
    while (np < cap_p && uncovered > stop && nh > 0) {
        heap_item it = heap_pop(heap, &nh);
        int gain = sphere_pass(&g, it.idx, g.rin[it.idx], 0);
        if (gain == 0) continue;
        if (nh > 0 && gain < heap[0].key) {
            heap_push(heap, &nh, (heap_item){(double)gain, it.idx});
            continue;
        }
        uncovered -= sphere_pass(&g, it.idx, g.rin[it.idx], 1);
        int i = it.idx;
        a->pp[3 * np] = g.o[0] + (i % g.n[0]) * g.h;
        a->pp[3 * np + 1] = g.o[1] + ((i / g.n[0]) % g.n[1]) * g.h;
        a->pp[3 * np + 2] = g.o[2] + (i / (g.n[0] * g.n[1])) * g.h;
        a->pr[np] = g.rin[i];
        ++np;
    }
    if (np == 0) { /* degenerate cover grid: one sphere at the deepest point */
        int best = 0;
        for (int i = 1; i < npts; ++i)
            if (g.rin[i] > g.rin[best]) best = i;
        a->pp[0] = g.o[0] + (best % g.n[0]) * g.h;
        a->pp[1] = g.o[1] + ((best / g.n[0]) % g.n[1]) * g.h;
        a->pp[2] = g.o[2] + (best / (g.n[0] * g.n[1])) * g.h;
        a->pr[0] = g.rin[best] > 0 ? g.rin[best] : 0.25 * lmin;
        np = 1;
    }
    a->np = np;
    /* Volume and shape errors on a stratified random sample, one point in each cell of the
     * grid offset by half a spacing (the cover grid itself is biased towards "covered", the
     * offset grid's points towards "uncovered"), widened by the largest inflation allowed.
     * s = signed distance to the union of the pebbles: a point is covered by the pebbles
     * inflated by delta iff s <= delta. */
    adem_spc_rng jit;
    adem_spc_rng_seed(&jit, def->seed ^ 0x5851f42d4c957f2dull, ADEM_SPC_STREAM_SHAPE + a->index);
    const int fit = def->pebble_fit == ADEM_PEBBLE_VOLUME_MATCHED;
    const double margin = fit ? 0.3 * rmax : 0.0;
    const int mc = (int)ceil(margin / g.h);
    int en[3];
    size_t ne = 1;
    for (int k = 0; k < 3; ++k) {
        en[k] = g.n[k] + 1 + 2 * mc;
        ne *= (size_t)en[k];
    }
    double *sd = malloc(ne * sizeof *sd);
    unsigned char *ins = malloc(ne);
    if (!sd || !ins) {
        free(sd);
        free(ins);
        st = ADEM_ERR_NOMEM;
        goto done;
    }
    size_t n_in = 0;
    for (size_t i = 0; i < ne; ++i) {
        int x = (int)(i % (size_t)en[0]) - 1 - mc,
            y = (int)((i / (size_t)en[0]) % (size_t)en[1]) - 1 - mc,
            z = (int)(i / ((size_t)en[0] * en[1])) - 1 - mc;
        double p[3] = {g.o[0] + (x + adem_spc_uniform(&jit)) * g.h,
                       g.o[1] + (y + adem_spc_uniform(&jit)) * g.h,
                       g.o[2] + (z + adem_spc_uniform(&jit)) * g.h};
        int in = 1;
        for (int f = 0; f < a->nf && in; ++f) {
            const double *q = planes + 4 * f;
            in = q[0] * p[0] + q[1] * p[1] + q[2] * p[2] < q[3];
        }
        ins[i] = (unsigned char)in;
        n_in += (size_t)in;
        double best = 1e300;
        for (int k = 0; k < np; ++k) {
            double dx = p[0] - a->pp[3 * k], dy = p[1] - a->pp[3 * k + 1],
                   dz = p[2] - a->pp[3 * k + 2];
            double dd = dx * dx + dy * dy + dz * dz, lim = a->pr[k] + margin;
            if (dd >= lim * lim && best < 1e300) continue;
            double t = sqrt(dd) - a->pr[k];
            best = t < best ? t : best;
        }
        sd[i] = best;
    }
    double delta = 0;
    if (fit && n_in > 0) {
        /* The n_in-th smallest distance: inflating by it covers as many grid points as the
         * polyhedron holds, i.e. matches the volumes. */
        double *near = malloc(ne * sizeof *near);
        if (!near) {
            free(sd);
            free(ins);
            st = ADEM_ERR_NOMEM;
            goto done;
        }
        size_t nn = 0;
        for (size_t i = 0; i < ne; ++i)
            if (sd[i] <= margin) near[nn++] = sd[i];
        delta = nn >= n_in ? select_kth(near, nn, n_in - 1) : margin;
        free(near);
        delta = delta < 0 ? 0 : delta > margin ? margin : delta;
        for (int k = 0; k < np; ++k)
            a->pr[k] += delta;
    }
    size_t n_u = 0, n_x = 0;
    for (size_t i = 0; i < ne; ++i) {
        int cov = sd[i] <= delta;
        n_u += (size_t)cov;
        n_x += (size_t)(cov != ins[i]);
    }
    free(sd);
    free(ins);
    a->err = n_in > 0 ? 1.0 - (double)n_u / (double)n_in : 0.0;
    a->shape_err = n_in > 0 ? (double)n_x / (double)n_in : 0.0;
    /* Largest pebble first (placement puts it where it fits, and tests it first). */
    for (int k = 1; k < np; ++k) {
        double r = a->pr[k], p[3] = {a->pp[3 * k], a->pp[3 * k + 1], a->pp[3 * k + 2]};
        int j = k;
        while (j > 0 && a->pr[j - 1] < r) {
            a->pr[j] = a->pr[j - 1];
            memcpy(a->pp + 3 * j, a->pp + 3 * (j - 1), 3 * sizeof *p);
            --j;
        }
        a->pr[j] = r;
        memcpy(a->pp + 3 * j, p, sizeof p);
    }
done:
    free(planes);
    free(g.rin);
    free(g.covered);
    free(heap);
    return st;
}
