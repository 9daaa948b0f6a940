/* A 3-D slice of a specimen with its stones cut flat at the two faces
 * (adem_specimen_slice_create): the pieces of the cut polyhedra get pebble covers of their
 * own and the mastic is filled anew in the slice's box. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geom.h"
#include "specimen_impl.h"

void adem_slice_def_init(adem_slice_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_SLICE_DEF_VERSION;
    def->normal_axis = 1;
    def->position = NAN;
    def->thickness = 0.01;
    def->min_chip_volume = NAN;
}

/* The points of the convex polyhedron (v, f) inside lo <= x[axis] <= hi: its vertices there
 * and the crossings of its edges with the two planes (each undirected edge of the closed
 * mesh once: as the pair a < b), points closer than `eps` to an earlier one left out.
 * Returns the count, or -1 when more than `cap`. */
static int clip_points(const double *v, const int32_t *f, int nf, int nv, int axis, double lo,
                       double hi, double eps, double *out, int cap)
{
    int n = 0;
#define ADD_POINT(p)                                                                               \
    do {                                                                                           \
        int dup_ = 0;                                                                              \
        for (int q_ = 0; q_ < n && !dup_; ++q_) {                                                  \
            double d0 = out[3 * q_] - (p)[0], d1 = out[3 * q_ + 1] - (p)[1],                      \
                   d2 = out[3 * q_ + 2] - (p)[2];                                                  \
            dup_ = d0 * d0 + d1 * d1 + d2 * d2 < eps * eps;                                        \
        }                                                                                          \
        if (!dup_) {                                                                               \
            if (n == cap) return -1;                                                               \
            memcpy(out + 3 * n, (p), 3 * sizeof(double));                                          \
            ++n;                                                                                   \
        }                                                                                          \
    } while (0)
    for (int i = 0; i < nv; ++i) {
        double x = v[3 * i + axis];
        if (x >= lo && x <= hi) ADD_POINT(v + 3 * i);
    }
    const double cut[2] = {lo, hi};
    for (int t = 0; t < nf; ++t)
        for (int j = 0; j < 3; ++j) {
            int a = f[3 * t + j], b = f[3 * t + (j + 1) % 3];
            if (a > b) continue;
            const double *pa = v + 3 * a, *pb = v + 3 * b;
            for (int c = 0; c < 2; ++c) {
                double sa = pa[axis] - cut[c], sb = pb[axis] - cut[c];
                if (!((sa < 0 && sb > 0) || (sa > 0 && sb < 0))) continue;
                double u = sa / (sa - sb), p[3];
                for (int k = 0; k < 3; ++k)
                    p[k] = pa[k] + u * (pb[k] - pa[k]);
                p[axis] = cut[c];
                ADD_POINT(p);
            }
        }
#undef ADD_POINT
    return n;
}

/* Volume of the polyhedron (v, f) between the two planes. */
static double slab_part(const double *v, const int32_t *f, int nf, int axis, double lo, double hi)
{
    double n[3] = {0, 0, 0};
    n[axis] = 1.0;
    double below_hi = adem_spc_mesh_clip_volume(v, f, nf, n, hi);
    double below_lo = adem_spc_mesh_clip_volume(v, f, nf, n, lo);
    return below_hi - below_lo;
}

/* One source aggregate's piece: a->v local about its centroid `c`, pebbles covering it in the
 * same frame, trimmed to the slice's box; *ok = 0 when the piece is degenerate (no hull). */
static adem_status make_piece(adem_spc_agg *a, const adem_specimen *src, int64_t q, int axis,
                              double lo, double hi, double c[3], double *trim, int *ok)
{
    const double *box_lo = src->lo, *box_hi = src->hi;
    const char *fn = "adem_specimen_slice_create";
    enum { CAP = 256 };
    double pts[3 * CAP];
    int32_t faces[3 * (2 * CAP - 4)];
    const int64_t v0 = src->vert_off[q], f0 = src->face_off[q];
    const int nv = (int)(src->vert_off[q + 1] - v0), nf = (int)(src->face_off[q + 1] - f0);
    /* the mesh's faces index its own vertices (0 .. nv) */
    const double scale = src->agg_size[q] > 0 ? src->agg_size[q] : 1e-3;
    int n = clip_points(src->vert + 3 * v0, src->face + 3 * f0, nf, nv, axis, lo, hi,
                        1e-9 * scale, pts, CAP);
    *ok = 0;
    memset(a, 0, sizeof *a);
    if (n < 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: the cut of aggregate %lld has more than %d "
                         "vertices", fn, (long long)q, CAP);
    if (n < 4) return ADEM_OK;
    int nh = adem_spc_hull(pts, n, faces, 1e-9 * scale);
    if (nh < 4) return ADEM_OK;
    adem_status st = adem_spc_shape_mesh(a, pts, n, faces, nh, fn);
    if (st) return st;
    adem_spc_shape_measure(a, c);
    a->index = (uint64_t)q;
    if (!(a->volume > 0)) {
        adem_spc_agg_free(a);
        return ADEM_OK;
    }
    if ((st = adem_spc_shape_cover(a, &src->def))) {
        adem_spc_agg_free(a);
        return adem_fail(st, "%s: out of memory (pebble cover)", fn);
    }
    /* a volume-matched cover grows the pebbles a little past the polyhedron: not past the
     * faces nor the source's mould walls (the slice's box), where the walls are */
    for (int k = 0; k < a->np; ++k) {
        double room = INFINITY;
        for (int j = 0; j < 3; ++j) {
            double x = c[j] + a->pp[3 * k + j];
            double b0 = j == axis ? lo : box_lo[j], b1 = j == axis ? hi : box_hi[j];
            room = fmin(room, fmin(x - b0, b1 - x));
        }
        if (room < a->pr[k]) {
            double cut = a->pr[k] - (room > 0 ? room : 0);
            *trim = cut > *trim ? cut : *trim;
            a->pr[k] = room > 0 ? room : 0;
        }
    }
    /* pebbles trimmed to nothing (centres on a face) are left out */
    int m = 0;
    for (int k = 0; k < a->np; ++k)
        if (a->pr[k] > 0) {
            memmove(a->pp + 3 * m, a->pp + 3 * k, 3 * sizeof(double));
            a->pr[m++] = a->pr[k];
        }
    a->np = m;
    *ok = m > 0;
    if (!*ok) adem_spc_agg_free(a);
    return ADEM_OK;
}

static int cmp_i64(const void *a, const void *b)
{
    int64_t x = *(const int64_t *)a, y = *(const int64_t *)b;
    return (x > y) - (x < y);
}

/* The new covers of the cut pieces are volume-matched (grown past their polyhedra), so they
 * may overlap the pebbles of neighbouring stones, which the source's placement kept apart:
 * each pebble of a cut piece (fresh[aggregate] = 1) shrinks until it only touches every pebble
 * of another aggregate, in pebble order (of two fresh ones the first shrinks). The largest
 * shrink goes to *most. */
static adem_status separate_pieces(adem_specimen *s, const unsigned char *fresh, double *most)
{
    const int64_t n = s->n_peb;
    double rmax = 0;
    for (int64_t p = 0; p < n; ++p)
        rmax = s->peb_rad[p] > rmax ? s->peb_rad[p] : rmax;
    if (n == 0 || !(rmax > 0)) return ADEM_OK;
    const double h = 2.0 * rmax;
    int64_t dim[3];
    for (int k = 0; k < 3; ++k) {
        dim[k] = (int64_t)ceil((s->hi[k] - s->lo[k]) / h) + 3;
        if (dim[k] > 4096) dim[k] = 4096;
    }
    int64_t *key = malloc((size_t)n * 2 * sizeof *key), *owner = malloc((size_t)n * sizeof *owner);
    if (!key || !owner) {
        free(key), free(owner);
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_slice_create: out of memory");
    }
    for (int64_t a = 0; a < s->n_agg; ++a)
        for (int64_t p = s->peb_off[a]; p < s->peb_off[a + 1]; ++p)
            owner[p] = a;
#define CELL_OF(x, k)                                                                                  (int64_t) fmin(fmax(floor(((x) - s->lo[k]) / h) + 1, 0), (double)(dim[k] - 1))
    for (int64_t p = 0; p < n; ++p) {
        const double *x = s->peb_pos + 3 * p;
        int64_t c = (CELL_OF(x[2], 2) * dim[1] + CELL_OF(x[1], 1)) * dim[0] + CELL_OF(x[0], 0);
        key[2 * p] = c, key[2 * p + 1] = p;
    }
    qsort(key, (size_t)n, 2 * sizeof *key, cmp_i64);
    for (int64_t p = 0; p < n; ++p) {
        if (!fresh[owner[p]]) continue;
        const double *x = s->peb_pos + 3 * p;
        int64_t c0[3] = {CELL_OF(x[0], 0), CELL_OF(x[1], 1), CELL_OF(x[2], 2)};
        for (int64_t dz = -1; dz <= 1; ++dz)
            for (int64_t dy = -1; dy <= 1; ++dy)
                for (int64_t dx = -1; dx <= 1; ++dx) {
                    int64_t cx = c0[0] + dx, cy = c0[1] + dy, cz = c0[2] + dz;
                    if (cx < 0 || cy < 0 || cz < 0 || cx >= dim[0] || cy >= dim[1] ||
                        cz >= dim[2])
                        continue;
                    int64_t c = (cz * dim[1] + cy) * dim[0] + cx;
                    /* first entry of cell c (keys sorted by cell) */
                    int64_t lo = 0, hi = n;
                    while (lo < hi) {
                        int64_t mid = (lo + hi) / 2;
                        if (key[2 * mid] < c) lo = mid + 1;
                        else hi = mid;
                    }
                    for (int64_t e = lo; e < n && key[2 * e] == c; ++e) {
                        int64_t q = key[2 * e + 1];
                        if (owner[q] == owner[p]) continue;
                        const double *y = s->peb_pos + 3 * q;
                        double d = sqrt((x[0] - y[0]) * (x[0] - y[0]) +
                                        (x[1] - y[1]) * (x[1] - y[1]) +
                                        (x[2] - y[2]) * (x[2] - y[2]));
                        double over = s->peb_rad[p] + s->peb_rad[q] - d;
                        if (over <= 0) continue;
                        /* (a centre inside the other pebble keeps a tenth of its radius) */
                        double r_new = fmax(d - s->peb_rad[q], 0.1 * s->peb_rad[p]);
                        *most = fmax(*most, s->peb_rad[p] - r_new);
                        s->peb_rad[p] = r_new;
                    }
                }
    }
#undef CELL_OF
    free(key), free(owner);
    return ADEM_OK;
}

adem_status adem_specimen_slice_create(adem_specimen **out, const adem_specimen *src,
                                       const adem_slice_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(src);
    ADEM_CHECK_NULL(def);
    const char *fn = __func__;
    if (def->version != ADEM_SLICE_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: 'def' was not initialised by adem_slice_def_init (version field "
                         "0x%x)",
                         fn, (unsigned)def->version);
    if (src->loose)
        return adem_fail(ADEM_ERR_INVALID, "%s: src is loose (compact it first)", fn);
    if (src->design.cylinder)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: src is in a cylinder mould (slice a specimen of a box mould)", fn);
    if (src->is_section || src->plane.on)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: src is a section (slice a 3-D specimen in its mould)", fn);
    const int axis = def->normal_axis;
    if (axis < 0 || axis > 2)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->normal_axis = %d must be 0, 1 or 2", fn,
                         axis);
    const double r = src->def.mastic_radius;
    double mid = isnan(def->position) ? 0.5 * (src->lo[axis] + src->hi[axis]) : def->position;
    if (!(isfinite(mid) && fabs(mid) <= ADEM_MAX_LENGTH))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->position = %g m must be finite (or NAN for the middle)", fn,
                         def->position);
    const double t = def->thickness;
    if (!(isfinite(t) && t >= 4.0 * r))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->thickness = %g m must be finite and at least two mastic "
                         "ball diameters (%g m)",
                         fn, t, 4.0 * r);
    const double lo = mid - 0.5 * t, hi = mid + 0.5 * t;
    if (lo < src->lo[axis] - 1e-12 || hi > src->hi[axis] + 1e-12)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: the slice [%g, %g] m along axis %d leaves the source's box "
                         "[%g, %g] m (def->position = %g, def->thickness = %g)",
                         fn, lo, hi, axis, src->lo[axis], src->hi[axis], def->position, t);
    const double v_ball = 4.0 / 3.0 * ADEM_SPC_PI * r * r * r;
    const double min_chip = isnan(def->min_chip_volume) ? v_ball : def->min_chip_volume;
    if (!(isfinite(min_chip) && min_chip >= 0))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->min_chip_volume = %g m^3 must be finite and >= 0 (or NAN)", fn,
                         def->min_chip_volume);

    adem_status st = ADEM_OK;
    const int64_t na = src->n_agg;
    /* per source aggregate: 0 outside, 1 whole, 2 cut (piece in pieces[q]), 3 dropped chip */
    unsigned char *kind = calloc((size_t)na + 1, 1);
    adem_spc_agg *pieces = calloc((size_t)na + 1, sizeof *pieces);
    double *centre = malloc(((size_t)na + 1) * 3 * sizeof *centre);
    adem_specimen *s = NULL;
    if (!kind || !pieces || !centre) {
        st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", fn);
        goto done;
    }
    adem_slice_stats S;
    memset(&S, 0, sizeof S);
    double v_cut = 0.0, v_kept = 0.0, v_chip = 0.0;
    size_t np = 0, nv = 0, nf = 0;
    for (int64_t q = 0; q < na; ++q) {
        const int64_t v0 = src->vert_off[q], v1 = src->vert_off[q + 1];
        double xmin = INFINITY, xmax = -INFINITY;
        for (int64_t i = v0; i < v1; ++i) {
            double x = src->vert[3 * i + axis];
            xmin = x < xmin ? x : xmin;
            xmax = x > xmax ? x : xmax;
        }
        if (xmax <= lo || xmin >= hi) continue;
        const int nfq = (int)(src->face_off[q + 1] - src->face_off[q]);
        const double *vq = src->vert + 3 * v0;
        const int32_t *fq = src->face + 3 * src->face_off[q];
        if (xmin >= lo && xmax <= hi) {
            /* whole: its pebbles may still poke out of a face (a volume-matched cover grows
             * past the polyhedron): those are trimmed when copied */
            kind[q] = 1;
            double vol = src->agg_volume[q];
            v_cut += vol, v_kept += vol;
            np += (size_t)(src->peb_off[q + 1] - src->peb_off[q]);
            nv += (size_t)(v1 - v0), nf += (size_t)nfq;
            ++S.aggregates_whole;
            continue;
        }
        double part = slab_part(vq, fq, nfq, axis, lo, hi);
        v_cut += part;
        if (part < min_chip) {
            kind[q] = 3, v_chip += part, ++S.chips_dropped;
            continue;
        }
        int ok = 0;
        if ((st = make_piece(&pieces[q], src, q, axis, lo, hi, centre + 3 * q, &S.max_trim, &ok)))
            goto done;
        if (!ok) {
            kind[q] = 3, v_chip += part, ++S.chips_dropped;
            continue;
        }
        kind[q] = 2;
        v_kept += pieces[q].volume;
        np += (size_t)pieces[q].np, nv += (size_t)pieces[q].nv, nf += (size_t)pieces[q].nf;
        ++S.aggregates_cut;
    }
    int64_t nk = S.aggregates_whole + S.aggregates_cut;
    s = adem_spc_alloc();
    if (!s) {
        st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", fn);
        goto done;
    }
    s->def = src->def;
    s->design = src->design;
    memcpy(s->lo, src->lo, sizeof s->lo);
    memcpy(s->hi, src->hi, sizeof s->hi);
    s->lo[axis] = lo, s->hi[axis] = hi;
    /* (the def stays the source's, so that a saved slice loads: its box is the slice's) */
    for (int k = 0; k < 3; ++k)
        s->design.mould_size[k] = s->hi[k] - s->lo[k];
    const double box = s->design.mould_size[0] * s->design.mould_size[1] * s->design.mould_size[2];
    s->design.mould_volume = box;
    if ((st = adem_spc_alloc_aggregates(s, nk, (int64_t)np, (int64_t)nv, (int64_t)nf))) goto done;
    {
        int64_t a = 0, p = 0, v = 0, f = 0;
        for (int64_t q = 0; q < na; ++q) {
            if (kind[q] != 1 && kind[q] != 2) continue;
            s->peb_off[a] = p, s->vert_off[a] = v, s->face_off[a] = f;
            if (kind[q] == 1) {
                s->agg_size[a] = src->agg_size[q];
                s->agg_volume[a] = src->agg_volume[q];
                s->agg_err[a] = src->agg_err[q];
                s->agg_shape_err[a] = src->agg_shape_err[q];
                memcpy(s->agg_centroid + 3 * a, src->agg_centroid + 3 * q, 3 * sizeof(double));
                memcpy(s->agg_extent + 3 * a, src->agg_extent + 3 * q, 3 * sizeof(double));
                s->agg_angularity[a] = src->agg_angularity[q];
                for (int64_t k = src->peb_off[q]; k < src->peb_off[q + 1]; ++k, ++p) {
                    memcpy(s->peb_pos + 3 * p, src->peb_pos + 3 * k, 3 * sizeof(double));
                    double x = src->peb_pos[3 * k + axis], room = fmin(x - lo, hi - x);
                    double rk = src->peb_rad[k];
                    if (room < rk) {
                        S.max_trim = fmax(S.max_trim, rk - room);
                        rk = room > 0 ? room : 0.0;
                    }
                    s->peb_rad[p] = rk;
                }
                int64_t v0 = src->vert_off[q], nvq = src->vert_off[q + 1] - v0;
                memcpy(s->vert + 3 * v, src->vert + 3 * v0, (size_t)nvq * 3 * sizeof(double));
                int64_t f0 = src->face_off[q], nfq = src->face_off[q + 1] - f0;
                memcpy(s->face + 3 * f, src->face + 3 * f0, (size_t)nfq * 3 * sizeof(int32_t));
                v += nvq, f += nfq;
            } else {
                const adem_spc_agg *g = &pieces[q];
                const double *c = centre + 3 * q;
                s->agg_size[a] = g->size;
                s->agg_volume[a] = g->volume;
                s->agg_err[a] = g->err;
                s->agg_shape_err[a] = g->shape_err;
                memcpy(s->agg_centroid + 3 * a, c, 3 * sizeof(double));
                memcpy(s->agg_extent + 3 * a, g->extent, 3 * sizeof(double));
                s->agg_angularity[a] = g->angularity;
                for (int k = 0; k < g->np; ++k, ++p) {
                    for (int j = 0; j < 3; ++j)
                        s->peb_pos[3 * p + j] = c[j] + g->pp[3 * k + j];
                    s->peb_rad[p] = g->pr[k];
                }
                for (int k = 0; k < g->nv; ++k, ++v)
                    for (int j = 0; j < 3; ++j)
                        s->vert[3 * v + j] = c[j] + g->v[3 * k + j];
                memcpy(s->face + 3 * f, g->f, (size_t)g->nf * 3 * sizeof(int32_t));
                f += g->nf;
            }
            ++a;
        }
        s->peb_off[a] = p, s->vert_off[a] = v, s->face_off[a] = f;
    }
    /* a whole aggregate's pebble trimmed to nothing keeps a zero radius: none is expected
     * (its centre would lie on a face while its polyhedron stays inside) */
    for (int64_t p = 0; p < s->n_peb; ++p)
        if (!(s->peb_rad[p] > 0)) {
            st = adem_fail(ADEM_ERR_INVALID,
                           "%s: pebble %lld lies on a cut face (an aggregate's cover pokes "
                           "%g m out of its polyhedron)",
                           fn, (long long)p, S.max_trim);
            goto done;
        }
    {
        unsigned char *fresh = calloc((size_t)nk + 1, 1);
        if (!fresh) {
            st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", fn);
            goto done;
        }
        for (int64_t q = 0, a = 0; q < na; ++q)
            if (kind[q] == 1 || kind[q] == 2) fresh[a++] = kind[q] == 2;
        st = separate_pieces(s, fresh, &S.max_separation);
        free(fresh);
        if (st) goto done;
    }
    if ((st = adem_spc_fill_mastic(s))) goto done;
    S.aggregate_fraction_cut = v_cut / box;
    S.aggregate_fraction = v_kept / box;
    S.chip_fraction = v_chip / box;
    S.position = mid, S.thickness = t, S.normal_axis = axis;
    s->is_slice = 1;
    s->slice = S;
done:
    if (pieces)
        for (int64_t q = 0; q < na; ++q)
            if (kind && kind[q] == 2) adem_spc_agg_free(&pieces[q]);
    free(pieces);
    free(kind);
    free(centre);
    if (st) {
        adem_specimen_destroy(s);
        return st;
    }
    *out = s;
    return ADEM_OK;
}

adem_status adem_specimen_slice_stats_get(adem_slice_stats *out, const adem_specimen *spec)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(spec);
    if (!spec->is_slice)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: spec was not made by adem_specimen_slice_create in this process",
                         __func__);
    *out = spec->slice;
    return ADEM_OK;
}
