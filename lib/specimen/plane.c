/* Plane (2-D) sections: polygons, disk covers, a triangular mastic lattice in the plane, air
 * voids by true area, bonds and their connectivity. Everything after the per-aggregate disk
 * covers is serial, in a fixed order, so the result does not depend on the thread count. */
#include "specimen/specimen_impl.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "specimen/geom.h"
#include "specimen/heap.h"
#include "specimen/rng.h"

#define FN "adem_specimen_plane_section_create"
/* A grown disk may reach this far into another aggregate's polygon, m. */
#define REACH_LIMIT 1e-4
/* Angles tried around a disk when a ball is placed to touch it. */
#define ATTACH_ANGLES 72

void adem_plane_section_def_init(adem_plane_section_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->normal_axis = 1;
    def->position = NAN;
    def->thickness = 0;
    def->mastic_radius = 0;
    def->air_voids_pct = NAN;
    def->bond_gap_ratio = NAN;
    def->pebble_max = 16;
    def->min_chip_area = 0;
    def->seed = 0;
    def->threads = 0;
}

void adem_spc_plane_free(adem_spc_plane *p)
{
    free(p->poly_area);
    free(p->union_area);
    free(p->union_volume);
    free(p->shape_err);
    free(p->poly_off);
    free(p->poly_v);
    memset(p, 0, sizeof *p);
}

static void inplane_axes(int axis, int *iu, int *iv)
{
    *iu = axis == 0 ? 1 : 0;
    *iv = axis == 2 ? 1 : 2;
}

/* ---------------------------------------------------------------- polygons */

static int cmp_pt(const void *pa, const void *pb)
{
    const double *p = pa, *q = pb;
    if (p[0] != q[0]) return p[0] < q[0] ? -1 : 1;
    if (p[1] != q[1]) return p[1] < q[1] ? -1 : 1;
    return 0;
}

static double cross2(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

double adem_spc_polygon_area(const double *uv, int n)
{
    double a = 0;
    for (int i = 0; i < n; ++i) {
        int j = (i + 1) % n;
        a += uv[2 * i] * uv[2 * j + 1] - uv[2 * j] * uv[2 * i + 1];
    }
    return 0.5 * a;
}

int adem_spc_section_polygon(const double *v, const int32_t *f, int nf, int axis, double c,
                             double *uv, int cap)
{
    int iu, iv;
    inplane_axes(axis, &iu, &iv);
    double *pts = malloc(((size_t)3 * nf + 1) * 2 * sizeof *pts);
    double *h = malloc(((size_t)3 * nf + 2) * 2 * sizeof *h);
    if (!pts || !h) {
        free(pts);
        free(h);
        return -1;
    }
    int np = 0;
    double scale = 0;
    for (int t = 0; t < nf; ++t)
        for (int e = 0; e < 3; ++e) {
            const double *a = v + 3 * f[3 * t + e], *b = v + 3 * f[3 * t + (e + 1) % 3];
            double da = a[axis] - c, db = b[axis] - c;
            if ((da < 0) == (db < 0)) continue;
            double s = da / (da - db);
            pts[2 * np] = a[iu] + s * (b[iu] - a[iu]);
            pts[2 * np + 1] = a[iv] + s * (b[iv] - a[iv]);
            scale = fmax(scale, fmax(fabs(pts[2 * np]), fabs(pts[2 * np + 1])));
            ++np;
        }
    int k = 0;
    if (np >= 3) {
        qsort(pts, (size_t)np, 2 * sizeof *pts, cmp_pt);
        /* Andrew's monotone chain; collinear and repeated points (each crossed edge is found
         * from both of its faces) are dropped by the area threshold. */
        const double eps = 1e-13 * scale * scale;
        for (int i = 0; i < np; ++i) {
            while (k >= 2 && cross2(h + 2 * (k - 2), h + 2 * (k - 1), pts + 2 * i) <= eps)
                --k;
            h[2 * k] = pts[2 * i], h[2 * k + 1] = pts[2 * i + 1], ++k;
        }
        for (int i = np - 2, lo = k + 1; i >= 0; --i) {
            while (k >= lo && cross2(h + 2 * (k - 2), h + 2 * (k - 1), pts + 2 * i) <= eps)
                --k;
            h[2 * k] = pts[2 * i], h[2 * k + 1] = pts[2 * i + 1], ++k;
        }
        --k; /* the last point repeats the first */
        if (k < 3 || adem_spc_polygon_area(h, k) <= eps) k = 0;
    }
    if (k > cap) k = -1;
    if (k > 0) memcpy(uv, h, (size_t)k * 2 * sizeof *uv);
    free(pts);
    free(h);
    return k;
}

/* Signed distance from x to the boundary of the convex counter-clockwise polygon P: < 0
 * inside. */
static double poly_sdist(const double *P, int n, const double *x)
{
    int inside = 1;
    double dline = 1e300, dseg = 1e300;
    for (int i = 0; i < n; ++i) {
        const double *a = P + 2 * i, *b = P + 2 * ((i + 1) % n);
        double ex = b[0] - a[0], ey = b[1] - a[1], l2 = ex * ex + ey * ey;
        double px = x[0] - a[0], py = x[1] - a[1];
        double cr = (ex * py - ey * px) / sqrt(l2);
        if (cr <= 0) inside = 0;
        dline = fmin(dline, cr);
        double t = (px * ex + py * ey) / l2;
        t = t < 0 ? 0 : t > 1 ? 1 : t;
        double qx = px - t * ex, qy = py - t * ey;
        dseg = fmin(dseg, qx * qx + qy * qy);
    }
    return inside ? -dline : sqrt(dseg);
}

static int poly_inside(const double *P, int n, const double *x)
{
    for (int i = 0; i < n; ++i) {
        const double *a = P + 2 * i, *b = P + 2 * ((i + 1) % n);
        if ((b[0] - a[0]) * (x[1] - a[1]) - (b[1] - a[1]) * (x[0] - a[0]) <= 0) return 0;
    }
    return 1;
}

/* ---------------------------------------------------------------- disk covers */

typedef struct pagg {
    int64_t src; /* source aggregate */
    int nv;
    double *uv;         /* polygon, 2 per vertex */
    double area, bb[4]; /* area; box ulo, vlo, uhi, vhi */
    int nd;
    double *dc, *dr; /* disks: 2 nd centres, nd radii */
    double h, rmax, grow_max;
    double union_area, union_vol, shape_err;
    int dropped; /* no ball could bond it to the cluster */
} pagg;

/* Counts (mark 0) or marks (mark 1) the uncovered inside grid points within r of point c. */
static int disk_pass(const int n[2], double h, const double *rin, unsigned char *cov, int c,
                     double r, int mark)
{
    int cu = c % n[0], cv = c / n[0], span = (int)floor(r / h + 1e-9), count = 0;
    double r2 = r * r * (1 + 1e-12);
    for (int y = cv - span < 0 ? 0 : cv - span; y <= cv + span && y < n[1]; ++y) {
        double dy = (y - cv) * h;
        for (int x = cu - span < 0 ? 0 : cu - span; x <= cu + span && x < n[0]; ++x) {
            int i = y * n[0] + x;
            if (cov[i] || rin[i] <= 0) continue;
            double dx = (x - cu) * h;
            if (dx * dx + dy * dy > r2) continue;
            ++count;
            if (mark) cov[i] = 1;
        }
    }
    return count;
}

/* Greedy inscribed-disk cover of the polygon, as the 3-D pebble cover (shape.c) in the plane:
 * grid points ranked by the inside points their inscribed disk covers (lazy heap with an
 * upper bound), until pebble_max disks or the uncovered part is below tol. */
static int cover_inscribed(pagg *g, int pebble_max, double min_ratio, double tol)
{
    double eu = g->bb[2] - g->bb[0], ev = g->bb[3] - g->bb[1];
    double lmax = fmax(eu, ev), lmin = fmin(eu, ev);
    double h = fmin(lmax / 32, lmin / 8);
    if (lmax / h > 512) h = lmax / 512;
    g->h = h;
    int n[2] = {(int)ceil(eu / h - 1e-9), (int)ceil(ev / h - 1e-9)};
    n[0] = n[0] < 1 ? 1 : n[0];
    n[1] = n[1] < 1 ? 1 : n[1];
    double o[2] = {g->bb[0] + 0.5 * (eu - (n[0] - 1) * h), g->bb[1] + 0.5 * (ev - (n[1] - 1) * h)};
    int npts = n[0] * n[1];
    double *rin = malloc((size_t)npts * sizeof *rin);
    unsigned char *cov = calloc((size_t)npts, 1);
    heap_item *hp = malloc((size_t)npts * sizeof *hp);
    g->dc = malloc((size_t)pebble_max * 2 * sizeof *g->dc);
    g->dr = malloc((size_t)pebble_max * sizeof *g->dr);
    int ok = rin && cov && hp && g->dc && g->dr;
    if (ok) {
        int n_in = 0, best = 0;
        double rmax = 0;
        for (int i = 0; i < npts; ++i) {
            double x[2] = {o[0] + (i % n[0]) * h, o[1] + (i / n[0]) * h};
            rin[i] = -poly_sdist(g->uv, g->nv, x);
            if (rin[i] > 0) ++n_in;
            if (rin[i] > rmax) rmax = rin[i], best = i;
        }
        int nh = 0, np = 0, uncovered = n_in;
        double rmin = min_ratio * rmax, stop = tol * n_in;
        for (int i = 0; i < npts; ++i) {
            if (rin[i] <= 0 || rin[i] < rmin) continue;
            double re = rin[i] + 0.7071067811865476 * h;
            double ub = ADEM_SPC_PI * re * re / (h * h);
            heap_push(hp, &nh, (heap_item){ub < n_in ? ub : n_in, i});
        }
        while (np < pebble_max && uncovered > stop && nh > 0) {
            heap_item it = heap_pop(hp, &nh);
            int gain = disk_pass(n, h, rin, cov, it.idx, rin[it.idx], 0);
            if (gain == 0) continue;
            if (nh > 0 && gain < hp[0].key) {
                heap_push(hp, &nh, (heap_item){(double)gain, it.idx});
                continue;
            }
            uncovered -= disk_pass(n, h, rin, cov, it.idx, rin[it.idx], 1);
            g->dc[2 * np] = o[0] + (it.idx % n[0]) * h;
            g->dc[2 * np + 1] = o[1] + (it.idx / n[0]) * h;
            g->dr[np] = rin[it.idx];
            ++np;
        }
        if (np == 0) { /* a sliver the grid misses: one disk at the polygon's centroid */
            double cx = 0, cy = 0;
            for (int i = 0; i < g->nv; ++i)
                cx += g->uv[2 * i], cy += g->uv[2 * i + 1];
            double x[2] = {cx / g->nv, cy / g->nv};
            double d = -poly_sdist(g->uv, g->nv, x);
            if (rmax > d) x[0] = o[0] + (best % n[0]) * h, x[1] = o[1] + (best / n[0]) * h;
            g->dc[0] = x[0], g->dc[1] = x[1];
            g->dr[0] = fmax(fmax(d, rmax), 0.25 * lmin);
            rmax = g->dr[0];
            np = 1;
        }
        g->nd = np;
        g->rmax = rmax;
    }
    free(rin);
    free(cov);
    free(hp);
    return ok ? 0 : -1;
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return a < b ? -1 : a > b;
}

/* Most a cover may grow: 0.3 x its largest inscribed radius, as the 3-D cover; a sliver
 * whose one small disk misses most of it may grow to a disk of its area. */
static double grow_cap(const pagg *g)
{
    return fmax(0.3 * g->rmax, sqrt(g->area / ADEM_SPC_PI) - g->rmax);
}

/* Grows the disks by one common distance (at most grow_max) so that the union's area matches
 * the polygon's, measured on a stratified jittered sample (one point in each cell of a grid of
 * h / 2, offset from the cover grid); then the union's area, its shape error and its volume as
 * spheres (the union of spheres centred in the plane is 2 sqrt(max_k (R_k^2 - d_k^2)) thick
 * at a point of the plane). */
static int cover_grow(pagg *g, uint64_t seed)
{
    const double margin = fmax(0, fmin(grow_cap(g), g->grow_max));
    /* at least 8 samples across the polygon's thinner extent (slivers), at most 4e6 in all */
    const double eu = g->bb[2] - g->bb[0] + 2 * margin, ev = g->bb[3] - g->bb[1] + 2 * margin;
    double hs = fmin(0.5 * g->h, fmin(g->bb[2] - g->bb[0], g->bb[3] - g->bb[1]) / 8);
    if (eu * ev / (hs * hs) > 4e6) hs = sqrt(eu * ev / 4e6);
    const double lo[2] = {g->bb[0] - margin - hs, g->bb[1] - margin - hs};
    int n[2] = {(int)ceil((g->bb[2] - g->bb[0] + 2 * margin) / hs) + 2,
                (int)ceil((g->bb[3] - g->bb[1] + 2 * margin) / hs) + 2};
    size_t ne = (size_t)n[0] * n[1];
    double *sd = malloc(ne * sizeof *sd), *near = malloc(ne * sizeof *near);
    double *px = malloc(ne * 2 * sizeof *px);
    unsigned char *ins = malloc(ne);
    if (!sd || !near || !px || !ins) {
        free(sd);
        free(near);
        free(px);
        free(ins);
        return -1;
    }
    adem_spc_rng jit;
    adem_spc_rng_seed(&jit, seed ^ 0x2545f4914f6cdd1dull, ADEM_SPC_STREAM_SHAPE + (uint64_t)g->src);
    size_t n_in = 0, nn = 0;
    for (size_t i = 0; i < ne; ++i) {
        double p[2] = {lo[0] + ((double)(i % (size_t)n[0]) + adem_spc_uniform(&jit)) * hs,
                       lo[1] + ((double)(i / (size_t)n[0]) + adem_spc_uniform(&jit)) * hs};
        px[2 * i] = p[0], px[2 * i + 1] = p[1];
        ins[i] = (unsigned char)poly_inside(g->uv, g->nv, p);
        n_in += ins[i];
        double best = 1e300;
        for (int k = 0; k < g->nd; ++k) {
            double dx = p[0] - g->dc[2 * k], dy = p[1] - g->dc[2 * k + 1];
            best = fmin(best, sqrt(dx * dx + dy * dy) - g->dr[k]);
        }
        sd[i] = best;
        if (best <= margin) near[nn++] = best;
    }
    double delta = 0;
    if (n_in > 0 && margin > 0) {
        qsort(near, nn, sizeof *near, cmp_double);
        delta = nn >= n_in ? near[n_in - 1] : margin;
        delta = delta < 0 ? 0 : delta > margin ? margin : delta;
    }
    for (int k = 0; k < g->nd; ++k)
        g->dr[k] += delta;
    size_t n_u = 0, n_x = 0;
    double vol = 0;
    for (size_t i = 0; i < ne; ++i) {
        int cov = sd[i] <= delta;
        n_u += (size_t)cov;
        n_x += (size_t)(cov != ins[i]);
        if (!cov) continue;
        double m = 0;
        for (int k = 0; k < g->nd; ++k) {
            double dx = px[2 * i] - g->dc[2 * k], dy = px[2 * i + 1] - g->dc[2 * k + 1];
            m = fmax(m, g->dr[k] * g->dr[k] - dx * dx - dy * dy);
        }
        vol += 2.0 * sqrt(m);
    }
    /* Ratios to the sample's own inside count, so that the area error does not carry the
     * sample's area estimate error. */
    double scale = n_in > 0 ? g->area / (double)n_in : hs * hs;
    g->union_area = (double)n_u * scale;
    g->union_vol = vol * scale;
    if (n_u == 0) { /* disks below the sample's resolution: their sum bounds the union */
        g->union_area = g->union_vol = 0;
        for (int k = 0; k < g->nd; ++k) {
            g->union_area += ADEM_SPC_PI * g->dr[k] * g->dr[k];
            g->union_vol += 4.0 / 3.0 * ADEM_SPC_PI * g->dr[k] * g->dr[k] * g->dr[k];
        }
    }
    g->shape_err = n_in > 0 ? (double)n_x / (double)n_in : 0;
    free(sd);
    free(near);
    free(px);
    free(ins);
    return 0;
}

/* Removes the overlap between the disks of different aggregates. The 3-D specimen's polyhedra
 * may interpenetrate where their pebble covers do not (a corner reaching past a neighbour's
 * pebbles), so their polygons, and the disks inside them, may overlap: such an overlap would
 * start the run with the aggregate stiffness times it as a force. Every overlapping pair gives
 * up its overlap in proportion to the two radii (and a relative 1e-9 more), one pair at a time
 * in a fixed order; radii only shrink, so a pair once separated stays so. A disk shrunk below
 * 5 % of its aggregate's largest inscribed radius is removed, and an aggregate left without a
 * disk is counted as a chip. Returns the largest overlap removed, m. */
static double separate_disks(pagg *ag, int64_t na, int64_t *shrunk)
{
    double worst = 0.0;
    double *box = malloc(((size_t)na + 1) * 4 * sizeof *box);
    if (!box) return -1.0;
    for (int64_t a = 0; a < na; ++a) {
        double *b = box + 4 * a;
        b[0] = b[1] = 1e300, b[2] = b[3] = -1e300;
        for (int k = 0; k < ag[a].nd; ++k) {
            const double *x = ag[a].dc + 2 * k, r = ag[a].dr[k];
            b[0] = fmin(b[0], x[0] - r), b[1] = fmin(b[1], x[1] - r);
            b[2] = fmax(b[2], x[0] + r), b[3] = fmax(b[3], x[1] + r);
        }
    }
    for (int64_t a = 0; a < na; ++a)
        for (int64_t b = a + 1; b < na; ++b) {
            const double *p = box + 4 * a, *q = box + 4 * b;
            if (q[0] > p[2] || q[2] < p[0] || q[1] > p[3] || q[3] < p[1]) continue;
            for (int i = 0; i < ag[a].nd; ++i)
                for (int j = 0; j < ag[b].nd; ++j) {
                    double *ri = ag[a].dr + i, *rj = ag[b].dr + j;
                    double dx = ag[a].dc[2 * i] - ag[b].dc[2 * j];
                    double dy = ag[a].dc[2 * i + 1] - ag[b].dc[2 * j + 1];
                    double d = sqrt(dx * dx + dy * dy), o = *ri + *rj - d;
                    if (!(o > 0.0) || *ri + *rj <= 0.0) continue;
                    worst = fmax(worst, o);
                    o += 1e-9 * (*ri + *rj);
                    double si = o * *ri / (*ri + *rj), sj = o - si;
                    *ri = fmax(0.0, *ri - si), *rj = fmax(0.0, *rj - sj);
                    ++*shrunk;
                }
        }
    free(box);
    for (int64_t a = 0; a < na; ++a) {
        pagg *g = &ag[a];
        int m = 0;
        for (int k = 0; k < g->nd; ++k)
            if (g->dr[k] >= 0.05 * g->rmax && g->dr[k] > 0.0) {
                g->dc[2 * m] = g->dc[2 * k], g->dc[2 * m + 1] = g->dc[2 * k + 1];
                g->dr[m++] = g->dr[k];
            }
        g->nd = m;
    }
    return worst;
}

/* ---------------------------------------------------------------- 2-D grids */

typedef struct grid2 {
    double lo[2], h;
    int n[2];
    int64_t *start;
    int32_t *item;
} grid2;

static void grid2_free(grid2 *g)
{
    free(g->start);
    free(g->item);
    g->start = NULL;
    g->item = NULL;
}

static int clampi(int a, int n) { return a < 0 ? 0 : a >= n ? n - 1 : a; }

static size_t grid2_cell(const grid2 *g, const double *x)
{
    int a = clampi((int)floor((x[0] - g->lo[0]) / g->h), g->n[0]);
    int b = clampi((int)floor((x[1] - g->lo[1]) / g->h), g->n[1]);
    return (size_t)b * g->n[0] + a;
}

static void grid2_setup(grid2 *g, const double lo[2], const double hi[2], double h)
{
    g->lo[0] = lo[0], g->lo[1] = lo[1], g->h = h;
    for (int k = 0; k < 2; ++k) {
        g->n[k] = (int)ceil((hi[k] - lo[k]) / h);
        if (g->n[k] < 1) g->n[k] = 1;
    }
}

/* Enters item i in every cell its box (4 doubles: ulo, vlo, uhi, vhi) touches. */
static int grid2_build(grid2 *g, int64_t n, const double *box)
{
    size_t nc = (size_t)g->n[0] * g->n[1];
    g->start = calloc(nc + 1, sizeof *g->start);
    if (!g->start) return -1;
    for (int pass = 0; pass < 2; ++pass) {
        for (int64_t i = 0; i < n; ++i) {
            const double *b = box + 4 * i;
            int u0 = clampi((int)floor((b[0] - g->lo[0]) / g->h), g->n[0]),
                u1 = clampi((int)floor((b[2] - g->lo[0]) / g->h), g->n[0]),
                v0 = clampi((int)floor((b[1] - g->lo[1]) / g->h), g->n[1]),
                v1 = clampi((int)floor((b[3] - g->lo[1]) / g->h), g->n[1]);
            for (int y = v0; y <= v1; ++y)
                for (int x = u0; x <= u1; ++x) {
                    size_t c = (size_t)y * g->n[0] + x;
                    if (pass == 0)
                        ++g->start[c + 1];
                    else
                        g->item[g->start[c]++] = (int32_t)i;
                }
        }
        if (pass == 0) {
            for (size_t c = 0; c < nc; ++c)
                g->start[c + 1] += g->start[c];
            g->item = malloc(((size_t)g->start[nc] + 1) * sizeof *g->item);
            if (!g->item) return -1;
        } else {
            for (size_t c = nc; c > 0; --c)
                g->start[c] = g->start[c - 1];
            g->start[0] = 0;
        }
    }
    return 0;
}

/* ---------------------------------------------------------------- the section being made */

typedef struct plane_ctx {
    double r, tol, bgap, lo[2], hi[2];
    /* aggregates */
    int64_t na;
    pagg *ag;
    int64_t nd; /* all disks */
    double *dc, *dr;
    int32_t *downer;
    grid2 gd, gpoly; /* disks (entered with reach r + bgap), polygons */
    /* balls */
    int64_t nb, cap;
    double *bx;
    unsigned char *alive;
    int64_t *next, *head;
    double bh;
    int bn[2];
    int64_t *agg_cnt; /* alive balls bonded to each aggregate */
    /* raster of the area measure */
    double rh;
    int rn[2];
    unsigned char *out; /* 1 = pixel centre outside every polygon */
    unsigned char *cnt; /* kept balls within sqrt(2) r */
    int64_t n_out, n_void;
    /* union-find over balls and aggregates */
    int64_t *uf;
    size_t uf_cap;
} plane_ctx;

static int64_t bcell(const plane_ctx *c, const double *x, int *cu, int *cv)
{
    *cu = clampi((int)floor((x[0] - c->lo[0]) / c->bh), c->bn[0]);
    *cv = clampi((int)floor((x[1] - c->lo[1]) / c->bh), c->bn[1]);
    return (int64_t)*cv * c->bn[0] + *cu;
}

static int ball_add(plane_ctx *c, const double *x)
{
    if (c->nb == c->cap) {
        int64_t nc = c->cap ? 2 * c->cap : 4096;
        double *bx = realloc(c->bx, (size_t)nc * 2 * sizeof *bx);
        if (bx) c->bx = bx;
        unsigned char *al = realloc(c->alive, (size_t)nc);
        if (al) c->alive = al;
        int64_t *nx = realloc(c->next, (size_t)nc * sizeof *nx);
        if (nx) c->next = nx;
        if (!bx || !al || !nx) return -1;
        c->cap = nc;
    }
    int cu, cv;
    int64_t cell = bcell(c, x, &cu, &cv), i = c->nb++;
    c->bx[2 * i] = x[0], c->bx[2 * i + 1] = x[1];
    c->alive[i] = 1;
    c->next[i] = c->head[cell];
    c->head[cell] = i;
    return 0;
}

static void ball_unlink(plane_ctx *c, int64_t i)
{
    int cu, cv;
    int64_t cell = bcell(c, c->bx + 2 * i, &cu, &cv);
    int64_t *p = &c->head[cell];
    while (*p != i)
        p = &c->next[*p];
    *p = c->next[i];
}

/* Alive balls within d of x (other than `skip`): calls fn or, with fn NULL, returns 1 at the
 * first. */
typedef int (*ball_fn)(void *ud, int64_t j);
static int balls_near(const plane_ctx *c, const double *x, double d, int64_t skip, ball_fn fn,
                      void *ud)
{
    int cu, cv, span = (int)ceil(d / c->bh);
    bcell(c, x, &cu, &cv);
    double d2 = d * d;
    for (int y = cv - span; y <= cv + span; ++y) {
        if (y < 0 || y >= c->bn[1]) continue;
        for (int u = cu - span; u <= cu + span; ++u) {
            if (u < 0 || u >= c->bn[0]) continue;
            for (int64_t j = c->head[(int64_t)y * c->bn[0] + u]; j >= 0; j = c->next[j]) {
                if (j == skip || !c->alive[j]) continue;
                double dx = x[0] - c->bx[2 * j], dy = x[1] - c->bx[2 * j + 1];
                if (dx * dx + dy * dy >= d2) continue;
                if (!fn) return 1;
                if (fn(ud, j)) return 1;
            }
        }
    }
    return 0;
}

static int in_rect(const plane_ctx *c, const double *x)
{
    const double e = 1e-12 * c->r;
    return x[0] >= c->lo[0] + c->r - e && x[0] <= c->hi[0] - c->r + e &&
           x[1] >= c->lo[1] + c->r - e && x[1] <= c->hi[1] - c->r + e;
}

/* Gap rule: overlap with every disk at most tol. */
static int gap_ok(const plane_ctx *c, const double *x)
{
    size_t cell = grid2_cell(&c->gd, x);
    for (int64_t e = c->gd.start[cell]; e < c->gd.start[cell + 1]; ++e) {
        int32_t k = c->gd.item[e];
        if (c->ag[c->downer[k]].dropped) continue;
        double dx = x[0] - c->dc[2 * k], dy = x[1] - c->dc[2 * k + 1];
        double lim = c->r + c->dr[k] - c->tol;
        if (dx * dx + dy * dy < lim * lim) return 0;
    }
    return 1;
}

static int outside_polys(const plane_ctx *c, const double *x)
{
    size_t cell = grid2_cell(&c->gpoly, x);
    for (int64_t e = c->gpoly.start[cell]; e < c->gpoly.start[cell + 1]; ++e) {
        const pagg *g = &c->ag[c->gpoly.item[e]];
        if (g->dropped) continue;
        if (x[0] < g->bb[0] || x[0] > g->bb[2] || x[1] < g->bb[1] || x[1] > g->bb[3]) continue;
        if (poly_inside(g->uv, g->nv, x)) return 0;
    }
    return 1;
}

/* Aggregates a ball at x is bonded to (some disk within r + R + bgap), ascending, unique;
 * returns the count (at most cap). */
static int ball_aggs(const plane_ctx *c, const double *x, int32_t *out, int cap)
{
    int n = 0;
    size_t cell = grid2_cell(&c->gd, x);
    for (int64_t e = c->gd.start[cell]; e < c->gd.start[cell + 1]; ++e) {
        int32_t k = c->gd.item[e];
        int32_t a = c->downer[k];
        if (c->ag[a].dropped) continue;
        double dx = x[0] - c->dc[2 * k], dy = x[1] - c->dc[2 * k + 1];
        double lim = c->r + c->dr[k] + c->bgap;
        if (dx * dx + dy * dy > lim * lim) continue;
        int dup = 0;
        for (int i = 0; i < n && !dup; ++i)
            dup = out[i] == a;
        if (!dup && n < cap) out[n++] = a;
    }
    return n;
}

/* Raster: pixel centres lo + (i + 1/2) h. */
static void raster_cover(plane_ctx *c, const double *x, int sign)
{
    const double R = sqrt(2.0) * c->r, R2 = R * R, h = c->rh;
    int u0 = (int)floor((x[0] - R - c->lo[0]) / h), u1 = (int)ceil((x[0] + R - c->lo[0]) / h);
    int v0 = (int)floor((x[1] - R - c->lo[1]) / h), v1 = (int)ceil((x[1] + R - c->lo[1]) / h);
    u0 = u0 < 0 ? 0 : u0, v0 = v0 < 0 ? 0 : v0;
    u1 = u1 >= c->rn[0] ? c->rn[0] - 1 : u1, v1 = v1 >= c->rn[1] ? c->rn[1] - 1 : v1;
    for (int y = v0; y <= v1; ++y) {
        double dy = c->lo[1] + (y + 0.5) * h - x[1];
        for (int u = u0; u <= u1; ++u) {
            double dx = c->lo[0] + (u + 0.5) * h - x[0];
            if (dx * dx + dy * dy > R2) continue;
            size_t i = (size_t)y * c->rn[0] + u;
            if (!c->out[i]) continue;
            if (sign > 0) {
                if (c->cnt[i]++ == 0) --c->n_void;
            } else if (--c->cnt[i] == 0)
                ++c->n_void;
        }
    }
}

/* Pixels outside every polygon (of n polygons with their boxes). */
static void raster_mask(unsigned char *out, const double lo[2], double h, const int rn[2],
                        const pagg *ag, int64_t na)
{
    memset(out, 1, (size_t)rn[0] * rn[1]);
    for (int64_t a = 0; a < na; ++a) {
        const pagg *g = &ag[a];
        int u0 = (int)floor((g->bb[0] - lo[0]) / h - 0.5), u1 = (int)ceil((g->bb[2] - lo[0]) / h);
        int v0 = (int)floor((g->bb[1] - lo[1]) / h - 0.5), v1 = (int)ceil((g->bb[3] - lo[1]) / h);
        u0 = u0 < 0 ? 0 : u0, v0 = v0 < 0 ? 0 : v0;
        u1 = u1 >= rn[0] ? rn[0] - 1 : u1, v1 = v1 >= rn[1] ? rn[1] - 1 : v1;
        for (int y = v0; y <= v1; ++y)
            for (int u = u0; u <= u1; ++u) {
                double p[2] = {lo[0] + (u + 0.5) * h, lo[1] + (y + 0.5) * h};
                if (poly_inside(g->uv, g->nv, p)) out[(size_t)y * rn[0] + u] = 0;
            }
    }
}

static int64_t uf_find(int64_t *uf, int64_t i)
{
    while (uf[i] != i) {
        uf[i] = uf[uf[i]];
        i = uf[i];
    }
    return i;
}

static void uf_union(int64_t *uf, int64_t a, int64_t b)
{
    a = uf_find(uf, a), b = uf_find(uf, b);
    if (a == b) return;
    if (a < b)
        uf[b] = a;
    else
        uf[a] = b;
}

/* Components of the bond graph: nodes 0 .. na-1 aggregates, na + i balls. Returns the root of
 * the largest (most balls and aggregates; ties: lowest root), or -1 (no memory). */
static int64_t components(plane_ctx *c)
{
    size_t need = (size_t)(c->na + c->nb) + 1;
    if (need > c->uf_cap) {
        int64_t *p = realloc(c->uf, need * sizeof *p);
        if (!p) return -1;
        c->uf = p;
        c->uf_cap = need;
    }
    int64_t *uf = c->uf;
    for (size_t i = 0; i < need; ++i)
        uf[i] = (int64_t)i;
    const double reach = 2 * c->r + c->bgap + 1e-15 * c->r;
    for (int64_t i = 0; i < c->nb; ++i) {
        if (!c->alive[i]) continue;
        const int64_t node = c->na + i;
        int cu, cv;
        const double *x = c->bx + 2 * i;
        bcell(c, x, &cu, &cv);
        for (int y = cv - 1; y <= cv + 1; ++y) {
            if (y < 0 || y >= c->bn[1]) continue;
            for (int u = cu - 1; u <= cu + 1; ++u) {
                if (u < 0 || u >= c->bn[0]) continue;
                for (int64_t j = c->head[(int64_t)y * c->bn[0] + u]; j >= 0; j = c->next[j]) {
                    if (j <= i || !c->alive[j]) continue;
                    double dx = x[0] - c->bx[2 * j], dy = x[1] - c->bx[2 * j + 1];
                    if (dx * dx + dy * dy <= reach * reach) uf_union(uf, node, c->na + j);
                }
            }
        }
        int32_t as[64];
        int n = ball_aggs(c, x, as, 64);
        for (int k = 0; k < n; ++k)
            uf_union(uf, node, as[k]);
    }
    int64_t *size = calloc(need, sizeof *size);
    if (!size) return -1;
    int64_t best = -1;
    for (int64_t i = 0; i < (int64_t)need - 1; ++i) {
        if (i >= c->na ? !c->alive[i - c->na] : c->ag[i].dropped) continue;
        int64_t r = uf_find(uf, i);
        ++size[r];
    }
    for (int64_t i = 0; i < (int64_t)need - 1; ++i)
        if (size[i] > 0 && (best < 0 || size[i] > size[best])) best = i;
    free(size);
    return best;
}

typedef struct main_ud {
    const plane_ctx *c;
    int64_t main;
} main_ud;

static int ball_in_main(void *ud, int64_t j)
{
    main_ud *m = ud;
    return uf_find(m->c->uf, m->c->na + j) == m->main;
}

/* Does a ball at x (not ball `skip`) bond to the main cluster: a main ball within the bond
 * reach, or a disk of a main aggregate other than `not_agg`? */
static int bonds_to_main(const plane_ctx *c, const double *x, int64_t main, int64_t skip,
                         int64_t not_agg)
{
    main_ud ud = {c, main};
    if (balls_near(c, x, 2 * c->r + c->bgap, skip, ball_in_main, &ud)) return 1;
    int32_t as[64];
    int n = ball_aggs(c, x, as, 64);
    for (int k = 0; k < n; ++k)
        if (as[k] != not_agg && uf_find(c->uf, as[k]) == main) return 1;
    return 0;
}

static void agg_count(plane_ctx *c, const double *x, int d)
{
    int32_t as[64];
    int n = ball_aggs(c, x, as, 64);
    for (int k = 0; k < n; ++k)
        c->agg_cnt[as[k]] += d;
}

/* Bonds aggregate a (outside the main cluster) to it: a new ball touching one of its disks
 * and bonded to the cluster, at least `sep` from every ball; with move = 1 instead the
 * nearest cluster ball is moved to touch a disk. Returns 1 if done, 0 if not, -1 (memory). */
static int attach(plane_ctx *c, int64_t a, int64_t main, double sep, int move)
{
    const pagg *g = &c->ag[a];
    int64_t d0 = 0;
    for (int64_t b = 0; b < a; ++b)
        d0 += c->ag[b].nd;
    for (int k = 0; k < g->nd; ++k) {
        const double *cc = c->dc + 2 * (d0 + k);
        double R = c->dr[d0 + k] + c->r;
        if (!move) {
            for (int t = 0; t < ATTACH_ANGLES; ++t) {
                double th = 2 * ADEM_SPC_PI * t / ATTACH_ANGLES;
                double p[2] = {cc[0] + R * cos(th), cc[1] + R * sin(th)};
                if (!in_rect(c, p) || !gap_ok(c, p) || !outside_polys(c, p) ||
                    balls_near(c, p, sep, -1, NULL, NULL) || !bonds_to_main(c, p, main, -1, a))
                    continue;
                if (ball_add(c, p)) return -1;
                raster_cover(c, p, 1);
                agg_count(c, p, 1);
                return 1;
            }
            continue;
        }
        /* the nearest main-cluster ball within 3 r of this disk's surface */
        int64_t best = -1;
        double bd = 1e300;
        int cu, cv;
        bcell(c, cc, &cu, &cv);
        int span = (int)ceil((R + 3 * c->r) / c->bh);
        for (int y = cv - span; y <= cv + span; ++y) {
            if (y < 0 || y >= c->bn[1]) continue;
            for (int u = cu - span; u <= cu + span; ++u) {
                if (u < 0 || u >= c->bn[0]) continue;
                for (int64_t j = c->head[(int64_t)y * c->bn[0] + u]; j >= 0; j = c->next[j]) {
                    if (!c->alive[j] || uf_find(c->uf, c->na + j) != main) continue;
                    double dx = c->bx[2 * j] - cc[0], dy = c->bx[2 * j + 1] - cc[1];
                    double dd = sqrt(dx * dx + dy * dy) - R;
                    if (dd < 3 * c->r && dd < bd) bd = dd, best = j;
                }
            }
        }
        if (best < 0) continue;
        double dx = c->bx[2 * best] - cc[0], dy = c->bx[2 * best + 1] - cc[1];
        double l = sqrt(dx * dx + dy * dy);
        if (l <= 0) continue;
        double p[2] = {cc[0] + R * dx / l, cc[1] + R * dy / l};
        if (!in_rect(c, p) || !gap_ok(c, p) || !outside_polys(c, p) ||
            balls_near(c, p, sep, best, NULL, NULL) || !bonds_to_main(c, p, main, best, a))
            continue;
        raster_cover(c, c->bx + 2 * best, -1);
        agg_count(c, c->bx + 2 * best, -1);
        ball_unlink(c, best);
        c->bx[2 * best] = p[0], c->bx[2 * best + 1] = p[1];
        int cu2, cv2;
        int64_t cell = bcell(c, p, &cu2, &cv2);
        c->next[best] = c->head[cell];
        c->head[cell] = best;
        raster_cover(c, p, 1);
        agg_count(c, p, 1);
        return 1;
    }
    return 0;
}

/* Bonds of ball j other than with ball `skip` (1 as soon as it bonds to an aggregate). */
static int ball_degree(const plane_ctx *c, int64_t j, int64_t skip)
{
    int32_t as[64];
    int n = ball_aggs(c, c->bx + 2 * j, as, 64);
    if (n >= 1) return 1;
    const double reach = 2 * c->r + c->bgap + 1e-15 * c->r;
    int cu, cv, deg = 0;
    const double *x = c->bx + 2 * j;
    bcell(c, x, &cu, &cv);
    for (int y = cv - 1; y <= cv + 1; ++y) {
        if (y < 0 || y >= c->bn[1]) continue;
        for (int u = cu - 1; u <= cu + 1; ++u) {
            if (u < 0 || u >= c->bn[0]) continue;
            for (int64_t k = c->head[(int64_t)y * c->bn[0] + u]; k >= 0; k = c->next[k]) {
                if (k == j || k == skip || !c->alive[k]) continue;
                double dx = x[0] - c->bx[2 * k], dy = x[1] - c->bx[2 * k + 1];
                if (dx * dx + dy * dy <= reach * reach) ++deg;
            }
        }
    }
    return deg;
}

/* May ball i go as an air void: no aggregate loses its last bonded ball, no neighbour its last
 * bond. */
static int deletable(const plane_ctx *c, int64_t i)
{
    int32_t as[64];
    const double *x = c->bx + 2 * i;
    int n = ball_aggs(c, x, as, 64);
    for (int k = 0; k < n; ++k)
        if (c->agg_cnt[as[k]] < 2) return 0;
    const double reach = 2 * c->r + c->bgap + 1e-15 * c->r;
    int cu, cv;
    bcell(c, x, &cu, &cv);
    for (int y = cv - 1; y <= cv + 1; ++y) {
        if (y < 0 || y >= c->bn[1]) continue;
        for (int u = cu - 1; u <= cu + 1; ++u) {
            if (u < 0 || u >= c->bn[0]) continue;
            for (int64_t j = c->head[(int64_t)y * c->bn[0] + u]; j >= 0; j = c->next[j]) {
                if (j == i || !c->alive[j]) continue;
                double dx = x[0] - c->bx[2 * j], dy = x[1] - c->bx[2 * j + 1];
                if (dx * dx + dy * dy > reach * reach) continue;
                if (ball_degree(c, j, i) < 1) return 0;
            }
        }
    }
    return 1;
}

typedef struct local_ud {
    int64_t *ids;
    int n, cap;
} local_ud;

static int collect_one(void *ud, int64_t j)
{
    local_ud *l = ud;
    if (l->n < l->cap) l->ids[l->n++] = j;
    return 0;
}

static int64_t luf_find(int64_t *uf, int64_t i)
{
    while (uf[i] != i)
        i = uf[i] = uf[uf[i]];
    return i;
}

/* Would the bond graph stay connected around ball i without it? Its bonded neighbours (balls
 * and aggregates) must be joined to each other by bonds of the balls within 6 r of it (a
 * sufficient, local test: a deletion it allows never cuts the cluster). */
static int stays_connected(const plane_ctx *c, int64_t i)
{
    enum { CAP = 256, AGG = 64 };
    int64_t ids[CAP], uf[CAP + AGG];
    int32_t aggs[AGG];
    int na = 0;
    local_ud l = {ids, 0, CAP};
    const double *x = c->bx + 2 * i, reach = 2 * c->r + c->bgap + 1e-15 * c->r;
    balls_near(c, x, 6 * c->r, i, collect_one, &l);
    if (l.n == CAP) return 0;
    /* nodes: the balls 0 .. n-1, the aggregates they bond to n .. n + na - 1 */
    for (int k = 0; k < CAP + AGG; ++k)
        uf[k] = k;
    for (int k = 0; k < l.n; ++k) {
        const double *y = c->bx + 2 * ids[k];
        for (int m = k + 1; m < l.n; ++m) {
            const double *w = c->bx + 2 * ids[m];
            double dx = y[0] - w[0], dy = y[1] - w[1];
            if (dx * dx + dy * dy <= reach * reach) uf[luf_find(uf, m)] = luf_find(uf, k);
        }
        int32_t as[64];
        int nb = ball_aggs(c, y, as, 64);
        for (int q = 0; q < nb; ++q) {
            int slot = -1;
            for (int t = 0; t < na && slot < 0; ++t)
                if (aggs[t] == as[q]) slot = t;
            if (slot < 0) {
                if (na == AGG) return 0;
                aggs[na] = as[q], slot = na++;
            }
            uf[luf_find(uf, l.n + slot)] = luf_find(uf, k);
        }
    }
    /* i's neighbours: one root for all */
    int64_t root = -1;
    for (int k = 0; k < l.n; ++k) {
        const double *y = c->bx + 2 * ids[k];
        double dx = y[0] - x[0], dy = y[1] - x[1];
        if (dx * dx + dy * dy > reach * reach) continue;
        int64_t rk = luf_find(uf, k);
        if (root >= 0 && rk != root) return 0;
        root = rk;
    }
    int32_t as[64];
    int nb = ball_aggs(c, x, as, 64);
    for (int q = 0; q < nb; ++q) {
        int slot = -1;
        for (int t = 0; t < na && slot < 0; ++t)
            if (aggs[t] == as[q]) slot = t;
        if (slot < 0) return 0; /* an aggregate only i reaches here */
        int64_t rk = luf_find(uf, l.n + slot);
        if (root >= 0 && rk != root) return 0;
        root = rk;
    }
    return 1;
}

static void ball_kill(plane_ctx *c, int64_t i)
{
    c->alive[i] = 0;
    raster_cover(c, c->bx + 2 * i, -1);
    agg_count(c, c->bx + 2 * i, -1);
}

typedef struct count_ud {
    int n;
} count_ud;

static int count_one(void *ud, int64_t j)
{
    (void)j;
    ++((count_ud *)ud)->n;
    return 0;
}

/* Drops aggregate a: its polygon's pixels become pixels outside the polygons, counted with
 * the balls that now reach them. */
static void agg_drop(plane_ctx *c, int64_t a)
{
    pagg *g = &c->ag[a];
    g->dropped = 1;
    const double h = c->rh;
    int u0 = (int)floor((g->bb[0] - c->lo[0]) / h - 0.5), u1 = (int)ceil((g->bb[2] - c->lo[0]) / h);
    int v0 = (int)floor((g->bb[1] - c->lo[1]) / h - 0.5), v1 = (int)ceil((g->bb[3] - c->lo[1]) / h);
    u0 = u0 < 0 ? 0 : u0, v0 = v0 < 0 ? 0 : v0;
    u1 = u1 >= c->rn[0] ? c->rn[0] - 1 : u1, v1 = v1 >= c->rn[1] ? c->rn[1] - 1 : v1;
    for (int y = v0; y <= v1; ++y)
        for (int u = u0; u <= u1; ++u) {
            double p[2] = {c->lo[0] + (u + 0.5) * h, c->lo[1] + (y + 0.5) * h};
            size_t i = (size_t)y * c->rn[0] + u;
            if (c->out[i] || p[0] > c->hi[0] || p[1] > c->hi[1] || !poly_inside(g->uv, g->nv, p) ||
                !outside_polys(c, p))
                continue;
            count_ud ud = {0};
            balls_near(c, p, sqrt(2.0) * c->r * (1 + 1e-12), -1, count_one, &ud);
            c->out[i] = 1;
            c->cnt[i] = (unsigned char)(ud.n > 255 ? 255 : ud.n);
            ++c->n_out;
            if (ud.n == 0) ++c->n_void;
        }
}

static void ctx_free(plane_ctx *c)
{
    if (c->ag)
        for (int64_t a = 0; a < c->na; ++a) {
            free(c->ag[a].uv);
            free(c->ag[a].dc);
            free(c->ag[a].dr);
        }
    free(c->ag);
    free(c->dc);
    free(c->dr);
    free(c->downer);
    grid2_free(&c->gd);
    grid2_free(&c->gpoly);
    free(c->bx);
    free(c->alive);
    free(c->next);
    free(c->head);
    free(c->agg_cnt);
    free(c->out);
    free(c->cnt);
    free(c->uf);
}

/* Gap fill: candidate centres on a grid of r / 4, in order, added where they pass the gap
 * rule, lie outside the polygons and at least 1.9 r from every ball (counted: also entered
 * in the raster). Returns the balls added, -1 (memory). */
static int64_t gap_fill(plane_ctx *c, int counted)
{
    const double r = c->r, step = 0.25 * r;
    int nu = (int)floor((c->hi[0] - c->lo[0] - 2 * r) / step + 1e-9) + 1;
    int nv = (int)floor((c->hi[1] - c->lo[1] - 2 * r) / step + 1e-9) + 1;
    int64_t n = 0;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            double p[2] = {c->lo[0] + r + i * step, c->lo[1] + r + j * step};
            if (balls_near(c, p, 1.9 * r, -1, NULL, NULL) || !gap_ok(c, p) || !outside_polys(c, p))
                continue;
            if (ball_add(c, p)) return -1;
            if (counted) {
                raster_cover(c, p, 1);
                agg_count(c, p, 1);
            }
            ++n;
        }
    return n;
}

/* Does ball i keep every bond it has at x when it moves to p? */
static int keeps_bonds(const plane_ctx *c, int64_t i, const double *x, const double *p)
{
    const double reach = 2 * c->r + c->bgap, reach2 = reach * reach;
    int cu, cv;
    bcell(c, x, &cu, &cv);
    for (int y = cv - 1; y <= cv + 1; ++y) {
        if (y < 0 || y >= c->bn[1]) continue;
        for (int u = cu - 1; u <= cu + 1; ++u) {
            if (u < 0 || u >= c->bn[0]) continue;
            for (int64_t j = c->head[(int64_t)y * c->bn[0] + u]; j >= 0; j = c->next[j]) {
                if (j == i || !c->alive[j]) continue;
                const double *w = c->bx + 2 * j;
                double dx = x[0] - w[0], dy = x[1] - w[1], ex = p[0] - w[0], ey = p[1] - w[1];
                if (dx * dx + dy * dy <= reach2 && ex * ex + ey * ey > reach2) return 0;
            }
        }
    }
    size_t cell = grid2_cell(&c->gd, x);
    for (int64_t e = c->gd.start[cell]; e < c->gd.start[cell + 1]; ++e) {
        int32_t k = c->gd.item[e];
        if (c->ag[c->downer[k]].dropped) continue;
        const double *q = c->dc + 2 * k;
        double lim = c->r + c->dr[k] + c->bgap;
        double dx = x[0] - q[0], dy = x[1] - q[1], ex = p[0] - q[0], ey = p[1] - q[1];
        if (dx * dx + dy * dy <= lim * lim && ex * ex + ey * ey > lim * lim) return 0;
    }
    return 1;
}

/* One sweep of local moves: each ball in turn takes the step of 0.25 r (8 directions) that
 * uncovers the fewest and covers the most void pixels, if any gains, keeping every bond it
 * has, the gap rule, the polygons, the mould and 1.9 r from the other balls; balls of the bottom
 * and top rows move only sideways, so that the rows keep touching the faces. Returns the moves. */
static int64_t relax_sweep(plane_ctx *c)
{
    static const double dirs[8][2] = {{1, 0},
                                      {-1, 0},
                                      {0, 1},
                                      {0, -1},
                                      {0.7071, 0.7071},
                                      {-0.7071, 0.7071},
                                      {0.7071, -0.7071},
                                      {-0.7071, -0.7071}};
    const double r = c->r, top = c->hi[1] - r, bot = c->lo[1] + r, eps = 1e-12 * r;
    int64_t moved = 0;
    for (int64_t i = 0; i < c->nb; ++i) {
        if (!c->alive[i]) continue;
        double x[2] = {c->bx[2 * i], c->bx[2 * i + 1]}, best[2] = {0, 0};
        const int pinned = fabs(x[1] - top) < eps || fabs(x[1] - bot) < eps;
        int64_t gain = 0;
        for (int d = 0; d < 8; ++d) {
            if (pinned && dirs[d][1] != 0) continue;
            double p[2] = {x[0] + 0.25 * r * dirs[d][0], x[1] + 0.25 * r * dirs[d][1]};
            if (!in_rect(c, p) || !gap_ok(c, p) || !outside_polys(c, p) ||
                balls_near(c, p, 1.9 * r, i, NULL, NULL) || !keeps_bonds(c, i, x, p))
                continue;
            int64_t before = c->n_void;
            raster_cover(c, x, -1);
            raster_cover(c, p, 1);
            int64_t g = before - c->n_void;
            raster_cover(c, p, -1);
            raster_cover(c, x, 1);
            if (g > gain) gain = g, best[0] = p[0], best[1] = p[1];
        }
        if (gain <= 0) continue;
        agg_count(c, x, -1);
        raster_cover(c, x, -1);
        ball_unlink(c, i);
        c->bx[2 * i] = best[0], c->bx[2 * i + 1] = best[1];
        int cu, cv;
        int64_t cell = bcell(c, best, &cu, &cv);
        c->next[i] = c->head[cell];
        c->head[cell] = i;
        raster_cover(c, best, 1);
        agg_count(c, best, 1);
        ++moved;
    }
    return moved;
}

/* Section rectangle of the mould in (u, v); 0 if the plane misses the mould. */
static int section_rect(const adem_specimen *src, int axis, double pos, double lo[2], double hi[2])
{
    int iu, iv;
    inplane_axes(axis, &iu, &iv);
    if (!(pos > src->lo[axis] && pos < src->hi[axis])) return 0;
    lo[0] = src->lo[iu], hi[0] = src->hi[iu], lo[1] = src->lo[iv], hi[1] = src->hi[iv];
    if (src->design.cylinder) {
        /* a vertical cut of the cylinder is the rectangle of its chord */
        double R = 0.5 * (src->hi[0] - src->lo[0]), cc = 0.5 * (src->lo[axis] + src->hi[axis]);
        double w = R * R - (pos - cc) * (pos - cc);
        if (w <= 0) return 0;
        double m = 0.5 * (src->lo[iu] + src->hi[iu]);
        lo[0] = m - sqrt(w), hi[0] = m + sqrt(w);
    }
    return 1;
}

/* Room for one more bond in the bond arrays, doubled when full (nbond == cap); 0 when out of
 * memory (the arrays that could grow have grown, *cap is the new size). */
static int bonds_reserve(int64_t **bb, int32_t **bp, int32_t **bt, size_t *cap, size_t nbond)
{
    if (nbond != *cap) return 1;
    *cap *= 2;
    int64_t *b2 = realloc(*bb, *cap * 2 * sizeof *b2);
    if (b2) *bb = b2;
    int32_t *p2 = realloc(*bp, *cap * 2 * sizeof *p2);
    if (p2) *bp = p2;
    int32_t *t2 = realloc(*bt, *cap * sizeof *t2);
    if (t2) *bt = t2;
    return b2 && p2 && t2;
}

/* ---------------------------------------------------------------- create */

adem_status adem_specimen_plane_section_create(adem_specimen **out, const adem_specimen *src,
                                               const adem_plane_section_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(src);
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    if (src->loose)
        return adem_fail(ADEM_ERR_STATE, "%s: the source specimen is loose; compact it first", FN);
    if (src->is_section)
        return adem_fail(ADEM_ERR_STATE, "%s: the source specimen is already a section", FN);
    const adem_specimen_def *sd = &src->def;
    if (def->normal_axis < 0 || def->normal_axis > 2)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->normal_axis = %d must be 0, 1 or 2", FN,
                         def->normal_axis);
    const int axis = def->normal_axis;
    if (src->design.cylinder && axis == 2)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->normal_axis = 2 cuts the cylinder mould in a disk; only "
                         "vertical sections (normal_axis 0 or 1) of a cylinder are supported",
                         FN);
    double pos = def->position;
    if (isnan(pos)) pos = 0.5 * (src->lo[axis] + src->hi[axis]);
    if (!isfinite(pos))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->position = %g m is not finite", FN, pos);
    double r = def->mastic_radius == 0 ? sd->mastic_radius : def->mastic_radius;
    if (!adem_nonneg(def->mastic_radius))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->mastic_radius = %g m must be >= 0", FN,
                         def->mastic_radius);
    if (!adem_nonneg(def->thickness))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->thickness = %g m must be >= 0", FN,
                         def->thickness);
    const double t = def->thickness == 0 ? 2 * r : def->thickness;
    double av = isnan(def->air_voids_pct) ? sd->air_voids_pct : def->air_voids_pct;
    if (!(av >= 0 && av < 100))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->air_voids_pct = %g must be in [0, 100)", FN,
                         def->air_voids_pct);
    double bgr = isnan(def->bond_gap_ratio) ? sd->bond_gap_ratio : def->bond_gap_ratio;
    if (!(bgr >= 0 && bgr < 1))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->bond_gap_ratio = %g must be in [0, 1)", FN,
                         def->bond_gap_ratio);
    if (def->pebble_max < 1 || def->pebble_max > 1000)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->pebble_max = %d must be in [1, 1000]", FN,
                         def->pebble_max);
    if (!adem_nonneg(def->min_chip_area))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->min_chip_area = %g m^2 must be >= 0", FN,
                         def->min_chip_area);
    double rlo[2], rhi[2];
    if (!section_rect(src, axis, pos, rlo, rhi))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->position = %g m along axis %d misses the mould [%g, %g] m", FN,
                         pos, axis, src->lo[axis], src->hi[axis]);
    if (2 * r > sd->coarse_limit || 2 * r > rhi[1] - rlo[1] || 2 * r > rhi[0] - rlo[0])
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->mastic_radius = %g m: the diameter %g m must not exceed the "
                         "source's coarse_limit %g m nor the section (%g x %g m)",
                         FN, def->mastic_radius, 2 * r, sd->coarse_limit, rhi[0] - rlo[0],
                         rhi[1] - rlo[1]);
    double pixels = (rhi[0] - rlo[0]) * (rhi[1] - rlo[1]) / (0.05 * r * 0.05 * r);
    if (pixels > 4e8)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->mastic_radius = %g m would need %.3g raster pixels (limit "
                         "4e8)",
                         FN, r, pixels);
    if (def->threads < 0 || def->threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->threads = %d must be in 0..%d", FN,
                         def->threads, ADEM_WORLD_MAX_THREADS);
    const uint64_t seed = def->seed ? def->seed : sd->seed;
    int iu, iv;
    inplane_axes(axis, &iu, &iv);

    plane_ctx c;
    memset(&c, 0, sizeof c);
    c.r = r;
    c.tol = sd->mastic_overlap_ratio * r;
    c.bgap = bgr * r;
    memcpy(c.lo, rlo, sizeof rlo);
    memcpy(c.hi, rhi, sizeof rhi);
    adem_specimen *s = NULL;
    adem_status st = ADEM_OK;
    int64_t *perm = NULL, *stack = NULL, *amap = NULL, *dfirst = NULL;
    double *box = NULL;
    int failed = 0;

    /* 1. polygons */
    c.ag = calloc((size_t)src->n_agg + 1, sizeof *c.ag);
    if (!c.ag) goto nomem;
    double area_before = 0;
    int64_t chips = 0;
    for (int64_t a = 0; a < src->n_agg; ++a) {
        const double *V = src->vert + 3 * src->vert_off[a];
        const int32_t *F = src->face + 3 * src->face_off[a];
        int nf = (int)(src->face_off[a + 1] - src->face_off[a]);
        double zlo = 1e300, zhi = -1e300;
        for (int64_t k = 0; k < src->vert_off[a + 1] - src->vert_off[a]; ++k)
            zlo = fmin(zlo, V[3 * k + axis]), zhi = fmax(zhi, V[3 * k + axis]);
        if (!(pos > zlo && pos < zhi)) continue;
        pagg *g = &c.ag[c.na];
        g->uv = malloc(((size_t)2 * nf + 1) * 2 * sizeof *g->uv);
        if (!g->uv) goto nomem;
        int n = adem_spc_section_polygon(V, F, nf, axis, pos, g->uv, 2 * nf);
        if (n < 0) goto nomem;
        double A = n > 0 ? adem_spc_polygon_area(g->uv, n) : 0;
        if (n == 0) {
            free(g->uv);
            g->uv = NULL;
            continue;
        }
        area_before += A;
        if (A < def->min_chip_area) {
            ++chips;
            free(g->uv);
            g->uv = NULL;
            continue;
        }
        g->src = a;
        g->nv = n;
        g->area = A;
        g->bb[0] = g->bb[1] = 1e300, g->bb[2] = g->bb[3] = -1e300;
        for (int k = 0; k < n; ++k) {
            g->bb[0] = fmin(g->bb[0], g->uv[2 * k]), g->bb[2] = fmax(g->bb[2], g->uv[2 * k]);
            g->bb[1] = fmin(g->bb[1], g->uv[2 * k + 1]);
            g->bb[3] = fmax(g->bb[3], g->uv[2 * k + 1]);
        }
        ++c.na;
    }

    /* 2. inscribed covers (parallel, independent), growth limits, growth */
    adem_specimen_def tdef = *sd;
    if (def->threads > 0) tdef.threads = def->threads;
    const int nt = ADEM_SPC_THREADS(&tdef);
#pragma omp parallel for schedule(dynamic, 4) num_threads(nt)
    for (int64_t a = 0; a < c.na; ++a)
        if (cover_inscribed(&c.ag[a], def->pebble_max, sd->pebble_min_ratio,
                            sd->pebble_volume_tol)) {
#pragma omp atomic write
            failed = 1;
        }
    if (failed) goto nomem;
#pragma omp parallel for schedule(dynamic, 4) num_threads(nt)
    for (int64_t a = 0; a < c.na; ++a) {
        pagg *g = &c.ag[a];
        double lim = grow_cap(g), reach = lim + REACH_LIMIT;
        for (int64_t b = 0; b < c.na; ++b) {
            const pagg *q = &c.ag[b];
            if (b == a || q->bb[0] > g->bb[2] + reach || q->bb[2] < g->bb[0] - reach ||
                q->bb[1] > g->bb[3] + reach || q->bb[3] < g->bb[1] - reach)
                continue;
            for (int k = 0; k < g->nd; ++k)
                lim = fmin(lim, poly_sdist(q->uv, q->nv, g->dc + 2 * k) + REACH_LIMIT - g->dr[k]);
        }
        g->grow_max = lim > 0 ? lim : 0;
        if (cover_grow(g, seed)) {
#pragma omp atomic write
            failed = 1;
        }
    }
    if (failed) goto nomem;
    /* 2b. no two aggregates overlap; the unions' figures measured again where disks shrank */
    {
        int64_t shrunk = 0;
        if (separate_disks(c.ag, c.na, &shrunk) < 0.0) goto nomem;
        int64_t m = 0;
        for (int64_t a = 0; a < c.na; ++a) {
            pagg *g = &c.ag[a];
            if (g->nd == 0) {
                ++chips;
                free(g->uv), free(g->dc), free(g->dr);
                continue;
            }
            if (shrunk) {
                g->grow_max = 0.0; /* measures only */
                if (cover_grow(g, seed)) failed = 1;
            }
            c.ag[m++] = *g;
        }
        c.na = m;
        if (failed) goto nomem;
    }
    for (int64_t a = 0; a < c.na; ++a)
        c.nd += c.ag[a].nd;
    c.dc = malloc(((size_t)c.nd + 1) * 2 * sizeof *c.dc);
    c.dr = malloc(((size_t)c.nd + 1) * sizeof *c.dr);
    c.downer = malloc(((size_t)c.nd + 1) * sizeof *c.downer);
    box = calloc(((size_t)(c.nd > c.na ? c.nd : c.na) + 1) * 4, sizeof *box);
    if (!c.dc || !c.dr || !c.downer || !box) goto nomem;
    {
        int64_t k = 0;
        for (int64_t a = 0; a < c.na; ++a)
            for (int j = 0; j < c.ag[a].nd; ++j, ++k) {
                c.dc[2 * k] = c.ag[a].dc[2 * j], c.dc[2 * k + 1] = c.ag[a].dc[2 * j + 1];
                c.dr[k] = c.ag[a].dr[j];
                c.downer[k] = (int32_t)a;
                double e = c.dr[k] + r + c.bgap + 1e-9 * r;
                box[4 * k] = c.dc[2 * k] - e, box[4 * k + 1] = c.dc[2 * k + 1] - e;
                box[4 * k + 2] = c.dc[2 * k] + e, box[4 * k + 3] = c.dc[2 * k + 1] + e;
            }
    }
    grid2_setup(&c.gd, rlo, rhi, 2.5 * r);
    if (grid2_build(&c.gd, c.nd, box)) goto nomem;
    for (int64_t a = 0; a < c.na; ++a)
        memcpy(box + 4 * a, c.ag[a].bb, 4 * sizeof *box);
    grid2_setup(&c.gpoly, rlo, rhi, 2.5 * r);
    if (grid2_build(&c.gpoly, c.na, box)) goto nomem;
    free(box);
    box = NULL;

    /* 3. mastic: lattice rows from bottom to top, gap rule, relocation, gap fill */
    c.bh = 3 * r;
    c.bn[0] = (int)ceil((rhi[0] - rlo[0]) / c.bh), c.bn[1] = (int)ceil((rhi[1] - rlo[1]) / c.bh);
    c.bn[0] = c.bn[0] < 1 ? 1 : c.bn[0], c.bn[1] = c.bn[1] < 1 ? 1 : c.bn[1];
    c.head = malloc((size_t)c.bn[0] * c.bn[1] * sizeof *c.head);
    c.agg_cnt = calloc((size_t)c.na + 1, sizeof *c.agg_cnt);
    if (!c.head || !c.agg_cnt) goto nomem;
    for (int64_t i = 0; i < (int64_t)c.bn[0] * c.bn[1]; ++i)
        c.head[i] = -1;
    const double Hs = rhi[1] - rlo[1] - 2 * r;
    int rows = (int)lround(Hs / (sqrt(3.0) * r));
    if (rows < 1 && Hs > 1e-12 * r) rows = 1;
    const double dv = rows > 0 ? Hs / rows : 0;
    int64_t n_lat = 0, n_reloc = 0, n_fill = 0, n_rej = 0;
    double *rej = NULL;
    size_t rej_cap = 0;
    for (int j = 0; j <= rows; ++j) {
        double y = j == rows ? rhi[1] - r : rlo[1] + r + j * dv;
        for (int i = 0;; ++i) {
            double x = rlo[0] + r + (j & 1 ? r : 0) + 2 * r * i;
            if (x > rhi[0] - r + 1e-9 * r) break;
            double p[2] = {x, y};
            if (!outside_polys(&c, p)) continue;
            if (gap_ok(&c, p)) {
                if (ball_add(&c, p)) goto nomem_rej;
                ++n_lat;
            } else {
                if ((size_t)n_rej == rej_cap) {
                    size_t nc = rej_cap ? 2 * rej_cap : 1024;
                    double *q = realloc(rej, nc * 2 * sizeof *q);
                    if (!q) goto nomem_rej;
                    rej = q;
                    rej_cap = nc;
                }
                rej[2 * n_rej] = p[0], rej[2 * n_rej + 1] = p[1];
                ++n_rej;
            }
        }
    }
    if (sd->mastic_relocate)
        for (int64_t q = 0; q < n_rej; ++q) {
            const double *x0 = rej + 2 * q;
            double x[2] = {x0[0], x0[1]};
            int clear = 0;
            for (int it = 0; it <= 8; ++it) {
                double push[2] = {0, 0};
                int np = 0;
                size_t cell = grid2_cell(&c.gd, x);
                for (int64_t e = c.gd.start[cell]; e < c.gd.start[cell + 1]; ++e) {
                    int32_t k = c.gd.item[e];
                    double ex = x[0] - c.dc[2 * k], ey = x[1] - c.dc[2 * k + 1];
                    double dd = ex * ex + ey * ey, lim = r + c.dr[k] - c.tol;
                    if (dd >= lim * lim) continue;
                    double dist = sqrt(dd);
                    ++np;
                    if (dist > 0)
                        push[0] += (lim - dist) * ex / dist, push[1] += (lim - dist) * ey / dist;
                }
                if (np == 0) {
                    clear = 1;
                    break;
                }
                if (it == 8) break;
                for (int k = 0; k < 2; ++k)
                    x[k] = fmax(rlo[k] + r, fmin(rhi[k] - r, x[k] + 1.05 * push[k] / np));
            }
            double ex = x[0] - x0[0], ey = x[1] - x0[1];
            if (!clear || ex * ex + ey * ey > r * r || !outside_polys(&c, x) ||
                balls_near(&c, x, 1.9 * r, -1, NULL, NULL))
                continue;
            if (ball_add(&c, x)) goto nomem_rej;
            ++n_reloc;
        }
    free(rej);
    rej = NULL;
    {
        int64_t k = gap_fill(&c, 0);
        if (k < 0) goto nomem;
        n_fill += k;
    }

    /* 4. the raster of the area measure, with every ball counted */
    c.rh = 0.05 * r;
    c.rn[0] = (int)ceil((rhi[0] - rlo[0]) / c.rh), c.rn[1] = (int)ceil((rhi[1] - rlo[1]) / c.rh);
    size_t npx = (size_t)c.rn[0] * c.rn[1];
    c.out = malloc(npx);
    c.cnt = calloc(npx, 1);
    if (!c.out || !c.cnt) goto nomem;
    raster_mask(c.out, rlo, c.rh, c.rn, c.ag, c.na);
    /* The last column and row of pixels may reach past the mould: they do not count. */
    for (int y = 0; y < c.rn[1]; ++y)
        for (int u = 0; u < c.rn[0]; ++u)
            if (rlo[0] + (u + 0.5) * c.rh > rhi[0] || rlo[1] + (y + 0.5) * c.rh > rhi[1])
                c.out[(size_t)y * c.rn[0] + u] = 0;
    for (size_t i = 0; i < npx; ++i)
        c.n_out += c.out[i];
    c.n_void = c.n_out;
    for (int64_t i = 0; i < c.nb; ++i) {
        raster_cover(&c, c.bx + 2 * i, 1);
        agg_count(&c, c.bx + 2 * i, 1);
    }

    /* Then balls move where they cover more of the voids, and the room this makes is filled. */
    int64_t n_relax = 0;
    for (int sweep = 0; sweep < 6; ++sweep) {
        int64_t moved = relax_sweep(&c), added = gap_fill(&c, 1);
        if (added < 0) goto nomem;
        n_relax += moved;
        n_fill += added;
        if (moved + added == 0) break;
    }

    /* 5. connectivity first, then air voids by the true measure */
    const double px_area = c.rh * c.rh;
    const double sec_area = (rhi[0] - rlo[0]) * (rhi[1] - rlo[1]);
    const double target_px = av / 100.0 * sec_area / px_area;
    int64_t n_perm = c.nb, n_del = 0, n_stray = 0, n_add = 0, n_move = 0, n_dropped = 0;
    const double base_void = (double)c.n_void * c.rh * c.rh;
    perm = malloc(((size_t)n_perm + 1) * sizeof *perm);
    stack = calloc((size_t)n_perm + 1, sizeof *stack); /* the Voronoi cells, pixels */
    if (!perm || !stack) goto nomem;
    for (int iter = 0; iter < 20; ++iter) {
        int changed = 0;
        int64_t main = components(&c);
        if (main < 0) goto nomem;
        /* aggregates outside the cluster: add a ball, else move one, else add closer */
        for (int64_t a = 0; a < c.na; ++a) {
            if (c.ag[a].dropped || uf_find(c.uf, a) == main) continue;
            int done = attach(&c, a, main, 1.9 * r, 0);
            if (done == 1) ++n_add;
            if (done == 0 && (done = attach(&c, a, main, 1.5 * r, 1)) == 1) ++n_move;
            if (done == 0 && (done = attach(&c, a, main, 1.5 * r, 0)) == 1) ++n_add;
            if (done < 0) goto nomem;
            if (done == 0 && !c.ag[a].dropped) {
                agg_drop(&c, a);
                ++n_dropped;
                changed = 1;
            }
            if (done) {
                changed = 1;
                main = components(&c);
                if (main < 0) goto nomem;
            }
        }
        /* balls outside the cluster in groups without an aggregate */
        {
            unsigned char *has = calloc((size_t)(c.na + c.nb) + 1, 1);
            if (!has) goto nomem;
            for (int64_t a = 0; a < c.na; ++a)
                if (!c.ag[a].dropped) has[uf_find(c.uf, a)] = 1;
            for (int64_t i = 0; i < c.nb; ++i) {
                if (!c.alive[i]) continue;
                int64_t root = uf_find(c.uf, c.na + i);
                if (root == main || has[root]) continue;
                ball_kill(&c, i);
                ++n_stray;
                changed = 1;
            }
            free(has);
        }
        if (!changed) break;
    }
    {
        /* The sites are final: each pixel outside the polygons belongs to its nearest site
         * (kept or not) within sqrt(2) r, or to none (void from the start); a deleted site's
         * cell is void. Sites are deleted in random order (keeping every bond of the
         * connectivity) until the voids come as close to the target as one more allows. */
        int64_t *cellpx = stack;
        double voids = 0;
        const double R = sqrt(2.0) * r, R2 = R * R;
        for (int y = 0; y < c.rn[1]; ++y)
            for (int u = 0; u < c.rn[0]; ++u) {
                if (!c.out[(size_t)y * c.rn[0] + u]) continue;
                double q[2] = {rlo[0] + (u + 0.5) * c.rh, rlo[1] + (y + 0.5) * c.rh};
                int cu, cv;
                bcell(&c, q, &cu, &cv);
                int64_t best = -1;
                double bd = R2;
                for (int yy = cv - 1; yy <= cv + 1; ++yy) {
                    if (yy < 0 || yy >= c.bn[1]) continue;
                    for (int uu = cu - 1; uu <= cu + 1; ++uu) {
                        if (uu < 0 || uu >= c.bn[0]) continue;
                        for (int64_t j = c.head[(int64_t)yy * c.bn[0] + uu]; j >= 0;
                             j = c.next[j]) {
                            double dx = q[0] - c.bx[2 * j], dy = q[1] - c.bx[2 * j + 1];
                            double dd = dx * dx + dy * dy;
                            if (dd < bd || (dd == bd && best >= 0 && j < best)) bd = dd, best = j;
                        }
                    }
                }
                if (best < 0 || !c.alive[best])
                    voids += 1;
                else
                    ++cellpx[best];
            }
        adem_spc_rng rng;
        adem_spc_rng_seed(&rng, seed, ADEM_SPC_STREAM_VOIDS);
        for (int64_t i = 0; i < n_perm; ++i)
            perm[i] = i;
        for (int64_t i = 0; i + 1 < n_perm; ++i) {
            int64_t j = i + (int64_t)adem_spc_below(&rng, (uint64_t)(n_perm - i));
            int64_t tmp = perm[i];
            perm[i] = perm[j];
            perm[j] = tmp;
        }
        for (int64_t k = 0; k < n_perm && voids < target_px; ++k) {
            int64_t i = perm[k];
            if (!c.alive[i] || !deletable(&c, i) || !stays_connected(&c, i)) continue;
            double next = voids + (double)cellpx[i];
            if (next - target_px > target_px - voids) break; /* one more overshoots by more */
            ball_kill(&c, i);
            voids = next;
            ++n_del;
        }
    }
    {
        /* a last sweep, should the loop have run out: aggregates outside the cluster are
         * dropped, balls outside it go as voids */
        int64_t main = components(&c);
        if (main < 0) goto nomem;
        for (int64_t a = 0; a < c.na; ++a)
            if (!c.ag[a].dropped && uf_find(c.uf, a) != main) {
                agg_drop(&c, a);
                ++n_dropped;
            }
        for (int64_t i = 0; i < c.nb; ++i)
            if (c.alive[i] && uf_find(c.uf, c.na + i) != main) {
                ball_kill(&c, i);
                ++n_stray;
            }
    }

    /* 6. the specimen */
    amap = malloc(((size_t)c.na + 1) * sizeof *amap);
    dfirst = malloc(((size_t)c.na + 1) * sizeof *dfirst);
    if (!amap || !dfirst) goto nomem;
    int64_t na_out = 0, nd_out = 0;
    for (int64_t a = 0, k = 0; a < c.na; k += c.ag[a].nd, ++a) {
        dfirst[a] = k;
        amap[a] = c.ag[a].dropped ? -1 : na_out++;
        if (amap[a] >= 0) nd_out += c.ag[a].nd;
    }
    s = adem_spc_alloc();
    if (!s) goto nomem;
    s->def = *sd;
    s->def.mastic_radius = r;
    s->def.bond_gap_ratio = bgr;
    s->design = src->design;
    memcpy(s->lo, src->lo, sizeof s->lo);
    memcpy(s->hi, src->hi, sizeof s->hi);
    s->compaction_steps = src->compaction_steps;
    s->unplaced = src->unplaced;
    {
        int64_t nv = 0, nf = 0, npv = 0;
        for (int64_t a = 0; a < c.na; ++a) {
            if (amap[a] < 0) continue;
            int64_t q = c.ag[a].src;
            nv += src->vert_off[q + 1] - src->vert_off[q];
            nf += src->face_off[q + 1] - src->face_off[q];
            npv += c.ag[a].nv;
        }
        if ((st = adem_spc_alloc_aggregates(s, na_out, nd_out, nv, nf))) goto done;
        adem_spc_plane *P = &s->plane;
        P->poly_area = malloc(((size_t)na_out + 1) * sizeof(double));
        P->union_area = malloc(((size_t)na_out + 1) * sizeof(double));
        P->union_volume = malloc(((size_t)na_out + 1) * sizeof(double));
        P->shape_err = malloc(((size_t)na_out + 1) * sizeof(double));
        P->poly_off = malloc(((size_t)na_out + 1) * sizeof(int64_t));
        P->poly_v = malloc(((size_t)npv + 1) * 3 * sizeof(double));
        if (!P->poly_area || !P->union_area || !P->union_volume || !P->shape_err || !P->poly_off ||
            !P->poly_v)
            goto nomem;
        P->n_poly_v = npv;
        int64_t ip = 0, ivt = 0, iff = 0, ipv = 0;
        for (int64_t a0 = 0; a0 < c.na; ++a0) {
            const pagg *g = &c.ag[a0];
            const int64_t a = amap[a0], q = g->src;
            if (a < 0) continue;
            s->agg_size[a] = src->agg_size[q];
            s->agg_volume[a] = g->area * t;
            s->agg_err[a] = 1.0 - g->union_area / g->area;
            s->agg_shape_err[a] = g->shape_err;
            memcpy(s->agg_centroid + 3 * a, src->agg_centroid + 3 * q, 3 * sizeof(double));
            memcpy(s->agg_extent + 3 * a, src->agg_extent + 3 * q, 3 * sizeof(double));
            s->agg_angularity[a] = src->agg_angularity[q];
            s->peb_off[a] = ip;
            s->vert_off[a] = ivt;
            s->face_off[a] = iff;
            P->poly_off[a] = ipv;
            P->poly_area[a] = g->area;
            P->union_area[a] = g->union_area;
            P->union_volume[a] = g->union_vol;
            P->shape_err[a] = g->shape_err;
            for (int k = 0; k < g->nd; ++k, ++ip) {
                double *x = s->peb_pos + 3 * ip;
                x[axis] = pos, x[iu] = g->dc[2 * k], x[iv] = g->dc[2 * k + 1];
                s->peb_rad[ip] = g->dr[k];
            }
            for (int k = 0; k < g->nv; ++k, ++ipv) {
                double *x = P->poly_v + 3 * ipv;
                x[axis] = pos, x[iu] = g->uv[2 * k], x[iv] = g->uv[2 * k + 1];
            }
            int64_t v0 = src->vert_off[q], v1 = src->vert_off[q + 1];
            memcpy(s->vert + 3 * ivt, src->vert + 3 * v0, (size_t)(v1 - v0) * 3 * sizeof(double));
            ivt += v1 - v0;
            int64_t f0 = src->face_off[q], f1 = src->face_off[q + 1];
            memcpy(s->face + 3 * iff, src->face + 3 * f0, (size_t)(f1 - f0) * 3 * sizeof(int32_t));
            iff += f1 - f0;
        }
        s->peb_off[na_out] = ip;
        s->vert_off[na_out] = ivt;
        s->face_off[na_out] = iff;
        P->poly_off[na_out] = ipv;
    }
    /* balls (alive, in index order) and bonds */
    {
        int64_t *map = malloc(((size_t)c.nb + 1) * sizeof *map), nm = 0;
        if (!map) goto nomem;
        for (int64_t i = 0; i < c.nb; ++i)
            map[i] = c.alive[i] ? nm++ : -1;
        s->n_mastic = nm;
        s->mastic_pos = malloc(((size_t)nm + 1) * 3 * sizeof(double));
        if (!s->mastic_pos) {
            free(map);
            goto nomem;
        }
        s->void_pos = malloc(((size_t)(c.nb - nm) + 1) * 3 * sizeof(double));
        if (!s->void_pos) {
            free(map);
            goto nomem;
        }
        for (int64_t i = 0; i < c.nb; ++i) {
            double *x =
                map[i] >= 0 ? s->mastic_pos + 3 * map[i] : s->void_pos + 3 * s->n_void_sites++;
            x[axis] = pos, x[iu] = c.bx[2 * i], x[iv] = c.bx[2 * i + 1];
        }
        /* mastic-aggregate bonds by (aggregate, pebble, ball), then mastic-mastic by (i, j) */
        size_t cap = 1024, nbond = 0;
        int64_t *bb = malloc(cap * 2 * sizeof *bb);
        int32_t *bp = malloc(cap * 2 * sizeof *bp), *bt = malloc(cap * sizeof *bt);
        int64_t *tmp = malloc(((size_t)c.nb + 1) * sizeof *tmp);
        int ok = bb && bp && bt && tmp;
        const int64_t na = na_out;
        for (int64_t k = 0; k < c.nd && ok; ++k) {
            if (amap[c.downer[k]] < 0) continue;
            const double *cc = c.dc + 2 * k;
            double lim = r + c.dr[k] + c.bgap;
            int cu, cv, span = (int)ceil(lim / c.bh), nt2 = 0;
            bcell(&c, cc, &cu, &cv);
            for (int y = cv - span; y <= cv + span; ++y) {
                if (y < 0 || y >= c.bn[1]) continue;
                for (int u = cu - span; u <= cu + span; ++u) {
                    if (u < 0 || u >= c.bn[0]) continue;
                    for (int64_t j = c.head[(int64_t)y * c.bn[0] + u]; j >= 0; j = c.next[j]) {
                        if (!c.alive[j]) continue;
                        double dx = c.bx[2 * j] - cc[0], dy = c.bx[2 * j + 1] - cc[1];
                        if (dx * dx + dy * dy > lim * lim) continue;
                        int q = nt2++;
                        while (q > 0 && tmp[q - 1] > map[j]) {
                            tmp[q] = tmp[q - 1];
                            --q;
                        }
                        tmp[q] = map[j];
                    }
                }
            }
            const int32_t a0 = c.downer[k], a = (int32_t)amap[a0];
            for (int q = 0; q < nt2 && ok; ++q) {
                if (!(ok = bonds_reserve(&bb, &bp, &bt, &cap, nbond))) break;
                bb[2 * nbond] = a, bb[2 * nbond + 1] = na + tmp[q];
                bp[2 * nbond] = (int32_t)(k - dfirst[a0]), bp[2 * nbond + 1] = -1;
                bt[nbond] = ADEM_BOND_MASTIC_AGGREGATE;
                ++nbond;
            }
        }
        const double reach2 = (2 * r + c.bgap) * (2 * r + c.bgap);
        for (int64_t i = 0; i < c.nb && ok; ++i) {
            if (!c.alive[i]) continue;
            const double *x = c.bx + 2 * i;
            int cu, cv, nt2 = 0;
            bcell(&c, x, &cu, &cv);
            for (int y = cv - 1; y <= cv + 1; ++y) {
                if (y < 0 || y >= c.bn[1]) continue;
                for (int u = cu - 1; u <= cu + 1; ++u) {
                    if (u < 0 || u >= c.bn[0]) continue;
                    for (int64_t j = c.head[(int64_t)y * c.bn[0] + u]; j >= 0; j = c.next[j]) {
                        if (!c.alive[j] || map[j] <= map[i]) continue;
                        double dx = c.bx[2 * j] - x[0], dy = c.bx[2 * j + 1] - x[1];
                        if (dx * dx + dy * dy > reach2) continue;
                        int q = nt2++;
                        while (q > 0 && tmp[q - 1] > map[j]) {
                            tmp[q] = tmp[q - 1];
                            --q;
                        }
                        tmp[q] = map[j];
                    }
                }
            }
            for (int q = 0; q < nt2 && ok; ++q) {
                if (!(ok = bonds_reserve(&bb, &bp, &bt, &cap, nbond))) break;
                bb[2 * nbond] = na + map[i], bb[2 * nbond + 1] = na + tmp[q];
                bp[2 * nbond] = bp[2 * nbond + 1] = -1;
                bt[nbond] = ADEM_BOND_MASTIC_MASTIC;
                ++nbond;
            }
        }
        free(map);
        free(tmp);
        s->bond_body = bb;
        s->bond_peb = bp;
        s->bond_type = bt;
        s->n_bond = (int64_t)nbond;
        if (!ok) goto nomem;
    }
    {
        adem_spc_plane *P = &s->plane;
        P->on = 1;
        P->axis = axis, P->iu = iu, P->iv = iv;
        P->position = pos;
        memcpy(P->rect_lo, rlo, sizeof rlo);
        memcpy(P->rect_hi, rhi, sizeof rhi);
        P->air_target_pct = av;
        P->min_chip_area = def->min_chip_area;
        P->pebble_max = def->pebble_max;
        P->rows = rows + 1;
        P->seed = seed;
        P->row_spacing_ratio = rows > 0 ? dv / (sqrt(3.0) * r) : 0;
        P->area_before = area_before;
        P->chips_removed = chips;
        P->lattice_sites = n_lat;
        P->relocated = n_reloc;
        P->gap_filled = n_fill;
        P->relaxed = n_relax;
        P->deleted = n_del;
        P->stray_deleted = n_stray;
        P->attach_added = n_add;
        P->attach_moved = n_move;
        P->dropped = n_dropped;
        P->base_void_area = base_void;
        s->mastic_sites = c.nb;
        s->mastic_deleted = n_del + n_stray;
        double accounted = (double)(c.n_out - c.n_void) * px_area;
        s->share_volume = s->n_mastic > 0 ? accounted / (double)s->n_mastic * t : 0;
        double rmax = 0;
        for (int64_t k = 0; k < s->n_peb; ++k)
            rmax = fmax(rmax, s->peb_rad[k]);
        s->is_section = 1;
        s->cut_axis = axis;
        for (int k = 0; k < 3; ++k)
            s->sec_point[k] = 0.5 * (src->lo[k] + src->hi[k]);
        s->sec_point[axis] = pos;
        s->sec_normal[axis] = 1.0;
        s->sec_thickness = t;
        s->sec_protrusion = fmax(0.0, fmax(rmax, s->n_mastic > 0 ? r : 0) - 0.5 * t);
    }
    goto done;
nomem_rej:
    free(rej);
nomem:
    st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", FN);
done:
    free(amap);
    free(dfirst);
    free(box);
    free(perm);
    free(stack);
    ctx_free(&c);
    if (st) {
        adem_specimen_destroy(s);
        return st;
    }
    *out = s;
    return ADEM_OK;
}

/* ---------------------------------------------------------------- statistics */

/* The section on a raster of pixel h: outside the polygons (*out_area), of that the area no
 * kept ball centre is within sqrt(2) r of (*void_any, today's rule), the area whose nearest
 * site (kept ball or deleted site) within sqrt(2) r is not a kept ball (*void_true: the
 * Voronoi rule; NaN when the deleted sites are not known) and the area no site is within
 * sqrt(2) r of (*unreached), m^2. */
static int measure_voids(const adem_specimen *s, const pagg *ag, double h, double *void_any,
                         double *void_true, double *unreached, double *out_area)
{
    const adem_spc_plane *P = &s->plane;
    int rn[2] = {(int)ceil((P->rect_hi[0] - P->rect_lo[0]) / h),
                 (int)ceil((P->rect_hi[1] - P->rect_lo[1]) / h)};
    size_t npx = (size_t)rn[0] * rn[1];
    const int known = s->n_void_sites == s->mastic_deleted;
    const int64_t ns = s->n_mastic + (known ? s->n_void_sites : 0);
    const double r = s->def.mastic_radius, R = sqrt(2.0) * r, R2 = R * R;
    unsigned char *out = malloc(npx);
    double *site = malloc(((size_t)ns + 1) * 2 * sizeof *site);
    double *box = malloc(((size_t)ns + 1) * 4 * sizeof *box);
    grid2 gs = {0};
    int ok = out && site && box;
    if (ok) {
        for (int64_t i = 0; i < ns; ++i) {
            const double *x =
                i < s->n_mastic ? s->mastic_pos + 3 * i : s->void_pos + 3 * (i - s->n_mastic);
            site[2 * i] = x[P->iu], site[2 * i + 1] = x[P->iv];
            box[4 * i] = site[2 * i] - R, box[4 * i + 1] = site[2 * i + 1] - R;
            box[4 * i + 2] = site[2 * i] + R, box[4 * i + 3] = site[2 * i + 1] + R;
        }
        grid2_setup(&gs, P->rect_lo, P->rect_hi, R);
        ok = grid2_build(&gs, ns, box) == 0;
    }
    free(box);
    if (!ok) {
        free(out);
        free(site);
        grid2_free(&gs);
        return -1;
    }
    raster_mask(out, P->rect_lo, h, rn, ag, s->n_agg);
    const double *lo = P->rect_lo;
    int64_t n_out = 0, n_any = 0, n_true = 0, n_unr = 0;
    for (int y = 0; y < rn[1]; ++y)
        for (int u = 0; u < rn[0]; ++u) {
            size_t i = (size_t)y * rn[0] + u;
            double q[2] = {lo[0] + (u + 0.5) * h, lo[1] + (y + 0.5) * h};
            if (!out[i] || q[0] > P->rect_hi[0] || q[1] > P->rect_hi[1]) continue;
            ++n_out;
            size_t cell = grid2_cell(&gs, q);
            double best = R2;
            int64_t owner = -1;
            int any = 0; /* a kept ball within sqrt(2) r */
            for (int64_t e = gs.start[cell]; e < gs.start[cell + 1]; ++e) {
                int32_t k = gs.item[e];
                double dx = q[0] - site[2 * k], dy = q[1] - site[2 * k + 1];
                double dd = dx * dx + dy * dy;
                if (dd <= best && (dd < best || owner < 0 || k < owner)) best = dd, owner = k;
                any |= k < s->n_mastic && dd <= R2;
            }
            n_any += !any;
            n_unr += owner < 0;
            n_true += owner < 0 || owner >= s->n_mastic;
        }
    free(out);
    free(site);
    grid2_free(&gs);
    *void_any = (double)n_any * h * h;
    *void_true = known ? (double)n_true * h * h : NAN;
    *unreached = known ? (double)n_unr * h * h : NAN;
    *out_area = (double)n_out * h * h;
    return 0;
}

adem_status adem_specimen_plane_section_stats_get(adem_plane_section_stats *out,
                                                  const adem_specimen *spec)
{
    ADEM_CHECK_NULL(out);
    ADEM_CHECK_NULL(spec);
    adem_plane_section_stats *o = out;
    const adem_specimen *s = spec;
    if (!s->plane.on)
        return adem_fail(ADEM_ERR_STATE, "%s: the specimen is not a plane section", __func__);
    memset(o, 0, sizeof *o);
    const adem_spc_plane *P = &s->plane;
    const double r = s->def.mastic_radius, t = s->sec_thickness;
    const double L = P->rect_hi[0] - P->rect_lo[0], H = P->rect_hi[1] - P->rect_lo[1];
    const double A = L * H;
    o->section_area = A;
    o->thickness = t;
    o->position = P->position;
    o->normal_axis = P->axis;
    o->rows = P->rows;
    o->row_spacing_ratio = P->row_spacing_ratio;
    o->chips_removed = P->chips_removed;
    o->aggregates = s->n_agg;
    o->disks = s->n_peb;
    o->mastic_balls = s->n_mastic;
    o->lattice_sites = P->lattice_sites;
    o->relocated = P->relocated;
    o->gap_filled = P->gap_filled;
    o->relaxed = P->relaxed;
    o->deleted = P->deleted;
    o->stray_deleted = P->stray_deleted;
    o->attach_added = P->attach_added;
    o->attach_moved = P->attach_moved;
    o->aggregates_dropped = P->dropped;
    o->air_voids_unfillable_pct = 100.0 * P->base_void_area / A;
    o->air_voids_target_pct = P->air_target_pct;
    o->raster_pixel = 0.05 * r;
    /* polygons as the raster wants them */
    pagg *ag = calloc((size_t)s->n_agg + 1, sizeof *ag);
    double *uv = malloc(((size_t)P->n_poly_v + 1) * 2 * sizeof *uv);
    if (!ag || !uv) {
        free(ag);
        free(uv);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    }
    double a_poly = 0, a_union = 0, v_union = 0, err_max = 0, serr = 0;
    double fmin_ = 1e300, fmax_ = 0, vlight = 1e300, alight = 0;
    for (int64_t a = 0; a < s->n_agg; ++a) {
        pagg *g = &ag[a];
        g->uv = uv + 2 * P->poly_off[a];
        g->nv = (int)(P->poly_off[a + 1] - P->poly_off[a]);
        g->bb[0] = g->bb[1] = 1e300, g->bb[2] = g->bb[3] = -1e300;
        for (int k = 0; k < g->nv; ++k) {
            const double *x = P->poly_v + 3 * (P->poly_off[a] + k);
            g->uv[2 * k] = x[P->iu], g->uv[2 * k + 1] = x[P->iv];
            g->bb[0] = fmin(g->bb[0], x[P->iu]), g->bb[2] = fmax(g->bb[2], x[P->iu]);
            g->bb[1] = fmin(g->bb[1], x[P->iv]), g->bb[3] = fmax(g->bb[3], x[P->iv]);
        }
        a_poly += P->poly_area[a];
        a_union += P->union_area[a];
        v_union += P->union_volume[a];
        err_max = fmax(err_max, fabs(1.0 - P->union_area[a] / P->poly_area[a]));
        serr += P->shape_err[a];
        double f = P->poly_area[a] * t / P->union_volume[a];
        fmin_ = fmin(fmin_, f), fmax_ = fmax(fmax_, f);
        if (P->union_volume[a] < vlight) vlight = P->union_volume[a], alight = P->poly_area[a];
        int32_t nd = (int32_t)(s->peb_off[a + 1] - s->peb_off[a]);
        if (nd > o->disks_per_aggregate_max) o->disks_per_aggregate_max = nd;
    }
    o->aggregate_area_fraction = a_poly / A;
    o->aggregate_area_fraction_before = P->area_before / A;
    o->chip_area_fraction = (P->area_before - a_poly) / A;
    o->disk_area_error = a_poly > 0 ? 1.0 - a_union / a_poly : 0;
    o->disk_area_error_max = err_max;
    o->disk_shape_error = s->n_agg > 0 ? serr / (double)s->n_agg : 0;
    o->disk_fraction = a_union / A;
    double v1, t1, u1, out1, v2, t2, u2, out2;
    int bad = measure_voids(s, ag, 0.05 * r, &v1, &t1, &u1, &out1) ||
              measure_voids(s, ag, 0.025 * r, &v2, &t2, &u2, &out2);
    free(ag);
    free(uv);
    if (bad) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory (raster)", __func__);
    o->air_voids_pct = 100.0 * v1 / A;
    o->air_voids_raster_error_pct = 100.0 * fabs(v1 - v2) / A;
    o->mastic_area_fraction = (out1 - v1) / A;
    o->air_voids_true_pct = 100.0 * t1 / A;
    o->air_voids_true_raster_error_pct = 100.0 * fabs(t1 - t2) / A;
    o->air_voids_unreached_pct = 100.0 * u1 / A;
    o->mastic_true_area_fraction = (out1 - t1) / A;
    const double vball = 4.0 / 3.0 * ADEM_SPC_PI * r * r * r;
    const double accounted = isfinite(t1) ? out1 - t1 : out1 - v1;
    o->mastic_density = s->design.mastic_density;
    o->mastic_ball_density =
        s->n_mastic > 0 ? o->mastic_density * accounted / (double)s->n_mastic * t / vball : 0;
    /* gradation of the section: its stones by sieve size and polygon area */
    {
        const adem_specimen_def *d = &s->def;
        const int c = s->design.coarse_index, ns = d->n_sieves;
        const double pc = d->passing_pct[c];
        o->n_sieves = ns;
        double m_coarse = d->aggregate_density * a_poly * t;
        double m_fine = accounted * t * s->design.mastic_density * s->design.fines_mass_ratio;
        for (int i = 0; i < ns; ++i) {
            o->sieve_size[i] = d->sieve_size[i];
            o->passing_target_pct[i] = d->passing_pct[i];
            if (i > c) continue;
            o->coarse_passing_target_pct[i] = 100.0 * (d->passing_pct[i] - pc) / (100.0 - pc);
            double pass = 0, s2 = 0, pt = o->coarse_passing_target_pct[i] / 100.0;
            for (int64_t a = 0; a < s->n_agg; ++a) {
                if (s->agg_size[a] < d->sieve_size[i]) pass += P->poly_area[a];
                s2 += P->poly_area[a] * P->poly_area[a];
            }
            o->coarse_passing_pct[i] = a_poly > 0 ? 100.0 * pass / a_poly : 0;
            o->coarse_passing_se_pct[i] =
                a_poly > 0 ? 100.0 * sqrt(pt * (1 - pt) * s2) / a_poly : 0;
            o->passing_pct[i] =
                m_coarse + m_fine > 0
                    ? 100.0 * (m_fine + d->aggregate_density * pass * t) / (m_coarse + m_fine)
                    : 0;
        }
        for (int i = c + 1; i < ns; ++i)
            o->passing_pct[i] = pc > 0 ? o->passing_pct[c] * d->passing_pct[i] / pc : 0;
    }
    o->mastic_ball_mass = o->mastic_ball_density * vball;
    o->aggregate_clump_density = v_union > 0 ? s->def.aggregate_density * a_poly * t / v_union : 0;
    o->clump_factor_min = s->n_agg > 0 ? fmin_ : 0;
    o->clump_factor_max = fmax_;
    o->lightest_aggregate_mass = s->n_agg > 0 ? o->aggregate_clump_density * vlight : 0;
    o->lightest_aggregate_area = alight;
    o->bonds = s->n_bond;
    /* clusters of the bond graph */
    const int64_t nbody = s->n_agg + s->n_mastic;
    int64_t *uf = malloc(((size_t)nbody + 1) * sizeof *uf), *size = NULL;
    int64_t *deg = calloc((size_t)nbody + 1, sizeof *deg);
    if (!uf || !deg) {
        free(uf);
        free(deg);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    }
    for (int64_t i = 0; i < nbody; ++i)
        uf[i] = i;
    for (int64_t b = 0; b < s->n_bond; ++b) {
        if (s->bond_type[b] == ADEM_BOND_MASTIC_MASTIC)
            ++o->bonds_mastic_mastic;
        else
            ++o->bonds_mastic_aggregate;
        uf_union(uf, s->bond_body[2 * b], s->bond_body[2 * b + 1]);
        ++deg[s->bond_body[2 * b]];
        ++deg[s->bond_body[2 * b + 1]];
    }
    size = calloc((size_t)nbody + 1, sizeof *size);
    if (!size) {
        free(uf);
        free(deg);
        return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", __func__);
    }
    for (int64_t i = s->n_agg; i < nbody; ++i) {
        ++size[uf_find(uf, i)];
        if (deg[i] == 0) ++o->isolated_balls;
    }
    int64_t best = -1;
    for (int64_t i = 0; i < nbody; ++i)
        if (size[i] > 0 && (best < 0 || size[i] > size[best])) best = i;
    if (best >= 0) {
        o->cluster_mastic_fraction = (double)size[best] / (double)s->n_mastic;
        for (int64_t a = 0; a < s->n_agg; ++a)
            o->cluster_aggregates += uf_find(uf, a) == best;
    }
    free(uf);
    free(deg);
    free(size);
    /* the balls against the mould's section; every sphere's excess */
    double top = -1e300, bottom = 1e300, ex = 0;
    for (int64_t i = 0; i < s->n_mastic; ++i) {
        double v = s->mastic_pos[3 * i + P->iv];
        top = fmax(top, v + r), bottom = fmin(bottom, v - r);
    }
    for (int64_t i = 0; i < s->n_peb + s->n_mastic; ++i) {
        const double *x = i < s->n_peb ? s->peb_pos + 3 * i : s->mastic_pos + 3 * (i - s->n_peb);
        double rr = i < s->n_peb ? s->peb_rad[i] : r;
        for (int k = 0; k < 2; ++k) {
            int ax = k ? P->iv : P->iu;
            ex = fmax(ex, P->rect_lo[k] - (x[ax] - rr));
            ex = fmax(ex, x[ax] + rr - P->rect_hi[k]);
        }
    }
    o->top_gap = s->n_mastic > 0 ? P->rect_hi[1] - top : H;
    o->bottom_gap = s->n_mastic > 0 ? bottom - P->rect_lo[1] : H;
    o->max_mould_excess = ex;
    return ADEM_OK;
}

adem_status adem_specimen_get_section_polygon(const adem_specimen *spec, int64_t index,
                                              double *vertices, size_t cap, int32_t *n_vertices)
{
    ADEM_CHECK_NULL(spec);
    if (!spec->plane.on)
        return adem_fail(ADEM_ERR_STATE, "%s: the specimen is not a plane section", __func__);
    if (index < 0 || index >= spec->n_agg)
        return adem_fail(ADEM_ERR_RANGE, "%s: aggregate index %lld outside [0, %lld)", __func__,
                         (long long)index, (long long)spec->n_agg);
    const adem_spc_plane *P = &spec->plane;
    size_t n = (size_t)(P->poly_off[index + 1] - P->poly_off[index]);
    if (n_vertices) *n_vertices = (int32_t)n;
    if (!vertices) return ADEM_OK;
    if (cap < n)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap %zu < %zu vertices", __func__, cap, n);
    memcpy(vertices, P->poly_v + 3 * P->poly_off[index], 3 * n * sizeof *vertices);
    return ADEM_OK;
}
