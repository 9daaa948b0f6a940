#include "specimen/specimen_impl.h"

#include <stdlib.h>
#include <string.h>

#include "specimen/geom.h"
#include "specimen/rng.h"

/* Uniform hash grid over the mould; a pebble is entered in every cell its bounding box
 * touches, so a query looks only at the cells of its own box. */
typedef struct place_grid {
    double lo[3], h;
    int n[3];
    int32_t *head;
    int32_t *next, *item;
    size_t n_ent, cap_ent;
    double *pos, *rad;
    int32_t *owner;
    size_t n_peb;
    uint32_t *stamp;
    uint32_t cur;
} place_grid;

static void cell_range(const place_grid *g, const double *x, double r, int lo[3], int hi[3])
{
    for (int k = 0; k < 3; ++k) {
        double a = (x[k] - r - g->lo[k]) / g->h, b = (x[k] + r - g->lo[k]) / g->h;
        int ia = (int)floor(a), ib = (int)floor(b);
        lo[k] = ia < 0 ? 0 : ia >= g->n[k] ? g->n[k] - 1 : ia;
        hi[k] = ib < 0 ? 0 : ib >= g->n[k] ? g->n[k] - 1 : ib;
    }
}

static adem_status grid_insert(place_grid *g, const double *x, double r, int32_t owner)
{
    size_t id = g->n_peb++;
    memcpy(g->pos + 3 * id, x, 3 * sizeof *x);
    g->rad[id] = r;
    g->owner[id] = owner;
    int lo[3], hi[3];
    cell_range(g, x, r, lo, hi);
    size_t need = g->n_ent + (size_t)(hi[0] - lo[0] + 1) * (size_t)(hi[1] - lo[1] + 1) *
                                 (size_t)(hi[2] - lo[2] + 1);
    if (need > (size_t)INT32_MAX)
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: placement grid overflow");
    if (need > g->cap_ent) {
        size_t cap = g->cap_ent;
        if (adem_grow((void **)&g->next, &cap, need, sizeof *g->next)) return ADEM_ERR_NOMEM;
        cap = g->cap_ent;
        if (adem_grow((void **)&g->item, &cap, need, sizeof *g->item)) return ADEM_ERR_NOMEM;
        g->cap_ent = cap;
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
            for (int xx = lo[0]; xx <= hi[0]; ++xx) {
                size_t c = ((size_t)z * g->n[1] + y) * g->n[0] + xx;
                g->item[g->n_ent] = (int32_t)id;
                g->next[g->n_ent] = g->head[c];
                g->head[c] = (int32_t)g->n_ent;
                ++g->n_ent;
            }
    return ADEM_OK;
}

/* Clearance field on voxels: for each voxel centre, the distance to the nearest placed pebble
 * surface or mould wall, kept exact up to a cap that shrinks as smaller aggregates come (a
 * value above the cap only needs to stay above the cap). Trial positions are drawn among
 * voxels with enough clearance for the aggregate's largest pebble, so that trials do not fall
 * into occupied space once the mould fills up. */
typedef struct clear_field {
    double lo[3], h;
    int n[3];
    size_t nv;
    float *d;
} clear_field;

static adem_status field_init(clear_field *f, const double lo[3], const double hi[3], double hmin,
                              int cylinder, double cap)
{
    double vol = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    f->h = fmax(hmin, cbrt(vol / 4e6));
    f->nv = 1;
    for (int k = 0; k < 3; ++k) {
        f->lo[k] = lo[k];
        f->n[k] = (int)ceil((hi[k] - lo[k]) / f->h);
        if (f->n[k] < 1) f->n[k] = 1;
        f->nv *= (size_t)f->n[k];
    }
    f->d = malloc(f->nv * sizeof *f->d);
    if (!f->d) return ADEM_ERR_NOMEM;
    double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]), R = 0.5 * (hi[0] - lo[0]);
    for (int z = 0; z < f->n[2]; ++z)
        for (int y = 0; y < f->n[1]; ++y)
            for (int x = 0; x < f->n[0]; ++x) {
                double p[3] = {lo[0] + (x + 0.5) * f->h, lo[1] + (y + 0.5) * f->h,
                               lo[2] + (z + 0.5) * f->h};
                double d = fmin(p[2] - lo[2], hi[2] - p[2]);
                if (cylinder)
                    d = fmin(d, R - sqrt((p[0] - cx) * (p[0] - cx) + (p[1] - cy) * (p[1] - cy)));
                else
                    for (int k = 0; k < 2; ++k)
                        d = fmin(d, fmin(p[k] - lo[k], hi[k] - p[k]));
                f->d[((size_t)z * f->n[1] + y) * f->n[0] + x] = (float)fmin(d, cap);
            }
    return ADEM_OK;
}

static void field_insert(clear_field *f, const double *c, double r, double cap)
{
    const double R = r + cap, R2 = R * R;
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
        int a = (int)floor((c[k] - R - f->lo[k]) / f->h);
        int b = (int)floor((c[k] + R - f->lo[k]) / f->h);
        lo[k] = a < 0 ? 0 : a;
        hi[k] = b >= f->n[k] ? f->n[k] - 1 : b;
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
        double dz = f->lo[2] + (z + 0.5) * f->h - c[2];
        if (dz * dz > R2) continue;
        for (int y = lo[1]; y <= hi[1]; ++y) {
            double dy = f->lo[1] + (y + 0.5) * f->h - c[1];
            double rem = R2 - dz * dz - dy * dy;
            if (rem < 0) continue;
            double w = sqrt(rem);
            int x0 = (int)floor((c[0] - w - f->lo[0]) / f->h - 0.5),
                x1 = (int)ceil((c[0] + w - f->lo[0]) / f->h - 0.5);
            x0 = x0 < lo[0] ? lo[0] : x0;
            x1 = x1 > hi[0] ? hi[0] : x1;
            float *row = f->d + ((size_t)z * f->n[1] + y) * f->n[0];
            double dyz = dy * dy + dz * dz;
            for (int x = x0; x <= x1; ++x) {
                double dx = f->lo[0] + (x + 0.5) * f->h - c[0];
                double dd = dx * dx + dyz, t = (double)row[x] + r;
                if (t <= 0 || dd >= t * t) continue;
                row[x] = (float)(sqrt(dd) - r);
            }
        }
    }
}

/* A voxel centre with clearance >= need, or 0 if none was found in `tries` draws. */
static int field_sample(const clear_field *f, adem_spc_rng *rng, double need, int tries,
                        double out[3])
{
    for (int i = 0; i < tries; ++i) {
        size_t v = (size_t)adem_spc_below(rng, f->nv);
        if (f->d[v] < need) continue;
        size_t x = v % (size_t)f->n[0], y = (v / (size_t)f->n[0]) % (size_t)f->n[1],
               z = v / ((size_t)f->n[0] * f->n[1]);
        out[0] = f->lo[0] + (x + 0.5) * f->h;
        out[1] = f->lo[1] + (y + 0.5) * f->h;
        out[2] = f->lo[2] + (z + 0.5) * f->h;
        return 1;
    }
    return 0;
}

typedef struct candidate {
    int np;
    const double *r;
    double *q; /* 3 np rotated offsets */
    double t[3];
    double push[3];
    int pairs;
    double pen; /* summed penetration, m */
} candidate;

/* Overlaps of the candidate at its pose with placed pebbles and the cylinder wall: the number
 * of overlapping pairs, and the push that would separate each pair, summed. */
static int evaluate(place_grid *g, candidate *c, double gap, int cylinder, const double *cyl)
{
    c->pairs = 0;
    c->pen = 0;
    c->push[0] = c->push[1] = c->push[2] = 0;
    for (int k = 0; k < c->np; ++k) {
        double x[3] = {c->t[0] + c->q[3 * k], c->t[1] + c->q[3 * k + 1], c->t[2] + c->q[3 * k + 2]};
        double r = c->r[k];
        if (cylinder) {
            double dx = x[0] - cyl[0], dy = x[1] - cyl[1];
            double rho = sqrt(dx * dx + dy * dy), ex = rho + r - cyl[2];
            if (ex > 0) {
                ++c->pairs;
                c->pen += ex;
                if (rho > 0) c->push[0] -= ex * dx / rho, c->push[1] -= ex * dy / rho;
            }
        }
        if (++g->cur == 0) {
            memset(g->stamp, 0, g->n_peb * sizeof *g->stamp);
            g->cur = 1;
        }
        int lo[3], hi[3];
        cell_range(g, x, r + gap, lo, hi);
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int xx = lo[0]; xx <= hi[0]; ++xx) {
                    size_t cell = ((size_t)z * g->n[1] + y) * g->n[0] + xx;
                    for (int32_t e = g->head[cell]; e >= 0; e = g->next[e]) {
                        int32_t j = g->item[e];
                        if (g->stamp[j] == g->cur) continue;
                        g->stamp[j] = g->cur;
                        const double *p = g->pos + 3 * j;
                        double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
                        double s = r + g->rad[j] + gap;
                        double d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                        if (d2 >= s * s) continue;
                        double dist = sqrt(d2), pen = s - dist;
                        ++c->pairs;
                        c->pen += pen;
                        if (dist > 0)
                            for (int i = 0; i < 3; ++i)
                                c->push[i] += pen * d[i] / dist;
                    }
                }
    }
    return c->pairs;
}

/* The placed polyhedra in the world frame (vertices and face planes n . x <= d), on a coarse
 * grid by their bounding spheres, so that a candidate's corners are kept out of them and
 * theirs out of the candidate: no vertex of one more than ADEM_SPC_POLY_TOL inside another. */
typedef struct poly_set {
    double *v, *pl;       /* 3 per vertex, 4 per face */
    int64_t *voff, *foff; /* per placed aggregate (n + 1) */
    int64_t n;
    place_grid g; /* their bounding spheres (centre, radius: g.pos, g.rad), cells of about the
                     mean diameter */
} poly_set;

/* Depth of x inside the polyhedron of nf planes (> 0 inside) and the outward normal of the
 * nearest face. */
static double plane_depth(const double *pl, int nf, const double *x, const double **normal)
{
    double best = 1e300;
    for (int f = 0; f < nf; ++f) {
        const double *q = pl + 4 * f;
        double d = q[3] - (q[0] * x[0] + q[1] * x[1] + q[2] * x[2]);
        if (d <= 0) return d;
        if (d < best) best = d, *normal = q;
    }
    return best;
}

/* Corners of the candidate (nv vertices cv, nf planes cpl, bounding sphere ct, cr) inside
 * placed polyhedra and theirs inside it, deeper than tol: their number, the summed push that
 * takes the candidate out, the deepest. */
static int poly_overlaps(poly_set *P, const double *cv, int nv, const double *cpl, int nf,
                         const double ct[3], double cr, double tol, double push[3], double *pen)
{
    int pairs = 0;
    *pen = 0;
    push[0] = push[1] = push[2] = 0;
    place_grid *g = &P->g;
    if (++g->cur == 0) {
        memset(g->stamp, 0, g->n_peb * sizeof *g->stamp);
        g->cur = 1;
    }
    int lo[3], hi[3];
    cell_range(g, ct, cr, lo, hi);
    for (int z = lo[2]; z <= hi[2]; ++z)
        for (int y = lo[1]; y <= hi[1]; ++y)
            for (int xx = lo[0]; xx <= hi[0]; ++xx) {
                size_t cell = ((size_t)z * g->n[1] + y) * g->n[0] + xx;
                for (int32_t e = g->head[cell]; e >= 0; e = g->next[e]) {
                    int32_t b = g->item[e];
                    if (g->stamp[b] == g->cur) continue;
                    g->stamp[b] = g->cur;
                    const double *bc = g->pos + 3 * b;
                    double dx = ct[0] - bc[0], dy = ct[1] - bc[1], dz = ct[2] - bc[2];
                    double sr = cr + g->rad[b];
                    if (dx * dx + dy * dy + dz * dz >= sr * sr) continue;
                    const double *bpl = P->pl + 4 * P->foff[b];
                    int bnf = (int)(P->foff[b + 1] - P->foff[b]);
                    for (int i = 0; i < nv; ++i) {
                        const double *nrm = NULL;
                        double d = plane_depth(bpl, bnf, cv + 3 * i, &nrm);
                        if (d <= tol) continue;
                        ++pairs;
                        *pen = fmax(*pen, d);
                        for (int j = 0; j < 3; ++j)
                            push[j] += d * nrm[j];
                    }
                    for (int64_t i = P->voff[b]; i < P->voff[b + 1]; ++i) {
                        const double *nrm = NULL;
                        double d = plane_depth(cpl, nf, P->v + 3 * i, &nrm);
                        if (d <= tol) continue;
                        ++pairs;
                        *pen = fmax(*pen, d);
                        for (int j = 0; j < 3; ++j)
                            push[j] -= d * nrm[j];
                    }
                }
            }
    return pairs;
}

adem_status adem_spc_place(adem_spc_agg *aggs, int64_t n, const adem_specimen_def *def,
                           const adem_spc_design *ds, const double lo[3], const double hi[3],
                           int64_t *n_placed)
{
    *n_placed = 0;
    if (n == 0) return ADEM_OK;
    size_t total_peb = 0;
    double rsum = 0;
    int max_np = 0;
    for (int64_t i = 0; i < n; ++i) {
        total_peb += (size_t)aggs[i].np;
        max_np = aggs[i].np > max_np ? aggs[i].np : max_np;
        for (int k = 0; k < aggs[i].np; ++k)
            rsum += aggs[i].pr[k];
    }
    place_grid g;
    memset(&g, 0, sizeof g);
    double span = 0;
    for (int k = 0; k < 3; ++k) {
        g.lo[k] = lo[k];
        span = hi[k] - lo[k] > span ? hi[k] - lo[k] : span;
    }
    /* Cells about one mean pebble diameter: most pebbles touch a few cells. */
    g.h = 2.0 * rsum / (double)total_peb;
    if (g.h < span / 2048) g.h = span / 2048;
    for (;;) {
        double cells = 1;
        for (int k = 0; k < 3; ++k)
            cells *= ceil((hi[k] - lo[k]) / g.h) + 1;
        if (cells <= 3e7) break;
        g.h *= 1.25;
    }
    size_t ncell = 1;
    for (int k = 0; k < 3; ++k) {
        g.n[k] = (int)ceil((hi[k] - lo[k]) / g.h);
        if (g.n[k] < 1) g.n[k] = 1;
        ncell *= (size_t)g.n[k];
    }
    adem_status st = ADEM_OK;
    const double gap = def->aggregate_gap;
    g.head = malloc(ncell * sizeof *g.head);
    g.pos = malloc(total_peb * 3 * sizeof *g.pos);
    g.rad = malloc(total_peb * sizeof *g.rad);
    g.owner = malloc(total_peb * sizeof *g.owner);
    g.stamp = calloc(total_peb, sizeof *g.stamp);
    double *q = malloc((size_t)max_np * 3 * sizeof *q);
    double *rbig = malloc(((size_t)n + 1) * sizeof *rbig);
    double *rbound = malloc(((size_t)n + 1) * sizeof *rbound);
    double *rv = NULL, *cv = NULL, *rpl = NULL, *cpl = NULL;
    poly_set P;
    memset(&P, 0, sizeof P);
    clear_field field = {0};
    if (!g.head || !g.pos || !g.rad || !g.owner || !g.stamp || !q || !rbig || !rbound) {
        st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (placement)");
        goto done;
    }
    for (size_t c = 0; c < ncell; ++c)
        g.head[c] = -1;
    /* the polyhedra: world-frame store, bounding spheres on their own grid */
    size_t tot_v = 0, tot_f = 0;
    int max_nv = 0, max_nf = 0;
    double rb_sum = 0;
    for (int64_t i = 0; i < n; ++i) {
        tot_v += (size_t)aggs[i].nv, tot_f += (size_t)aggs[i].nf;
        max_nv = aggs[i].nv > max_nv ? aggs[i].nv : max_nv;
        max_nf = aggs[i].nf > max_nf ? aggs[i].nf : max_nf;
        double rb = 0;
        for (int k = 0; k < aggs[i].nv; ++k) {
            const double *x = aggs[i].v + 3 * k;
            rb = fmax(rb, sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]));
        }
        rbound[i] = rb;
        rb_sum += rb;
    }
    P.v = malloc((tot_v + 1) * 3 * sizeof *P.v);
    P.pl = malloc((tot_f + 1) * 4 * sizeof *P.pl);
    P.voff = calloc((size_t)n + 1, sizeof *P.voff);
    P.foff = calloc((size_t)n + 1, sizeof *P.foff);
    rv = malloc(((size_t)max_nv + 1) * 3 * sizeof *rv);
    cv = malloc(((size_t)max_nv + 1) * 3 * sizeof *cv);
    rpl = malloc(((size_t)max_nf + 1) * 4 * sizeof *rpl);
    cpl = malloc(((size_t)max_nf + 1) * 4 * sizeof *cpl);
    P.g.h = 2.0 * rb_sum / (double)n;
    size_t pcell = 1;
    for (int k = 0; k < 3; ++k) {
        P.g.lo[k] = lo[k];
        P.g.n[k] = (int)ceil((hi[k] - lo[k]) / P.g.h);
        if (P.g.n[k] < 1) P.g.n[k] = 1;
        pcell *= (size_t)P.g.n[k];
    }
    P.g.head = malloc(pcell * sizeof *P.g.head);
    P.g.pos = malloc(((size_t)n + 1) * 3 * sizeof *P.g.pos);
    P.g.rad = malloc(((size_t)n + 1) * sizeof *P.g.rad);
    P.g.owner = malloc(((size_t)n + 1) * sizeof *P.g.owner);
    P.g.stamp = calloc((size_t)n + 1, sizeof *P.g.stamp);
    if (!P.v || !P.pl || !P.voff || !P.foff || !rv || !cv || !rpl || !cpl || !P.g.head ||
        !P.g.pos || !P.g.rad || !P.g.owner || !P.g.stamp) {
        st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (placement)");
        goto done;
    }
    for (size_t c = 0; c < pcell; ++c)
        P.g.head[c] = -1;
    /* rbig[i]: the largest pebble radius of aggregates i.. (the field's cap from then on). */
    rbig[n] = 0;
    double rmin_all = 1e300;
    for (int64_t i = n - 1; i >= 0; --i) {
        double m = 0;
        for (int k = 0; k < aggs[i].np; ++k)
            m = fmax(m, aggs[i].pr[k]);
        rmin_all = fmin(rmin_all, m);
        rbig[i] = fmax(m, rbig[i + 1]);
    }
    if (field_init(&field, lo, hi, 0.8 * rmin_all, ds->cylinder, rbig[0] + gap)) {
        st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (placement)");
        goto done;
    }

    adem_spc_rng rng;
    adem_spc_rng_seed(&rng, def->seed, ADEM_SPC_STREAM_PLACE);
    double cyl[3] = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (hi[0] - lo[0])};
    /* Push-out relaxation: up to 16 moves, abandoned after 3 that do not reduce the summed
     * penetration. */
    const int relax = 16, stag = 3;
    int64_t placed = 0;
    unsigned char window[64] = {0};
    int window_fail = 0;
    for (int64_t i = 0; i < n; ++i) {
        adem_spc_agg *a = &aggs[i];
        candidate c = {.np = a->np, .r = a->pr, .q = q};
        double tiny = 1e-9 * a->size;
        a->placed = 0;
        /* When half of the last 64 aggregates found no room the mould is as good as full:
         * the rest get an eighth of the trials until the failure rate drops again. */
        int attempts =
            window_fail >= 32 ? (def->placement_attempts + 7) / 8 : def->placement_attempts;
        for (int attempt = 0; attempt < attempts && !a->placed; ++attempt) {
            adem_spc_rotation(&rng, a->R);
            double bmin[3] = {1e300, 1e300, 1e300}, bmax[3] = {-1e300, -1e300, -1e300};
            for (int k = 0; k < a->np; ++k) {
                const double *p = a->pp + 3 * k;
                for (int j = 0; j < 3; ++j) {
                    double x = a->R[3 * j] * p[0] + a->R[3 * j + 1] * p[1] + a->R[3 * j + 2] * p[2];
                    q[3 * k + j] = x;
                    bmin[j] = fmin(bmin[j], x - a->pr[k]);
                    bmax[j] = fmax(bmax[j], x + a->pr[k]);
                }
            }
            for (int k = 0; k < a->nv; ++k) {
                const double *x = a->v + 3 * k;
                for (int j = 0; j < 3; ++j)
                    rv[3 * k + j] =
                        a->R[3 * j] * x[0] + a->R[3 * j + 1] * x[1] + a->R[3 * j + 2] * x[2];
            }
            adem_spc_mesh_planes(rv, a->f, a->nf, rpl);
            double tlo[3], thi[3];
            int fits = 1;
            for (int j = 0; j < 3; ++j) {
                tlo[j] = lo[j] - bmin[j];
                thi[j] = hi[j] - bmax[j];
                fits &= tlo[j] <= thi[j];
            }
            if (!fits) continue;
            double core[3];
            if (field_sample(&field, &rng, a->pr[0] + gap, 4096, core)) {
                /* pebble 0 is the cover's first and largest: put it where it fits */
                for (int j = 0; j < 3; ++j) {
                    double t = core[j] - q[j] + (adem_spc_uniform(&rng) - 0.5) * field.h;
                    c.t[j] = t < tlo[j] ? tlo[j] : t > thi[j] ? thi[j] : t;
                }
            } else
                for (int j = 0; j < 3; ++j)
                    c.t[j] = tlo[j] + adem_spc_uniform(&rng) * (thi[j] - tlo[j]);
            double best_pen = 1e300;
            int since = 0;
            for (int it = 0; it <= relax; ++it) {
                if (evaluate(&g, &c, gap, ds->cylinder, cyl) == 0) {
                    /* the pebbles are clear: now the polyhedra's corners */
                    for (int k = 0; k < a->nv; ++k)
                        for (int j = 0; j < 3; ++j)
                            cv[3 * k + j] = rv[3 * k + j] + c.t[j];
                    for (int f = 0; f < a->nf; ++f) {
                        memcpy(cpl + 4 * f, rpl + 4 * f, 3 * sizeof *cpl);
                        cpl[4 * f + 3] = rpl[4 * f + 3] + rpl[4 * f] * c.t[0] +
                                         rpl[4 * f + 1] * c.t[1] + rpl[4 * f + 2] * c.t[2];
                    }
                    c.pairs = poly_overlaps(&P, cv, a->nv, cpl, a->nf, c.t, rbound[i],
                                            ADEM_SPC_POLY_TOL, c.push, &c.pen);
                    if (c.pairs == 0) {
                        a->placed = 1;
                        break;
                    }
                }
                if (it == relax) break;
                if (c.pen < best_pen)
                    best_pen = c.pen, since = 0;
                else if (++since >= stag)
                    break;
                double s = 1.05 / c.pairs;
                for (int j = 0; j < 3; ++j) {
                    double step = c.push[j] * s;
                    step += step > 0 ? tiny : step < 0 ? -tiny : 0;
                    double t = c.t[j] + step;
                    c.t[j] = t < tlo[j] ? tlo[j] : t > thi[j] ? thi[j] : t;
                }
            }
        }
        window_fail -= window[i % 64];
        window[i % 64] = (unsigned char)!a->placed;
        window_fail += window[i % 64];
        if (!a->placed) continue;
        memcpy(a->t, c.t, sizeof c.t);
        P.voff[P.n + 1] = P.voff[P.n] + a->nv;
        P.foff[P.n + 1] = P.foff[P.n] + a->nf;
        memcpy(P.v + 3 * P.voff[P.n], cv, (size_t)a->nv * 3 * sizeof *cv);
        memcpy(P.pl + 4 * P.foff[P.n], cpl, (size_t)a->nf * 4 * sizeof *cpl);
        st = grid_insert(&P.g, c.t, rbound[i], (int32_t)P.n);
        if (st) goto done;
        ++P.n;
        for (int k = 0; k < a->np; ++k) {
            double x[3] = {c.t[0] + q[3 * k], c.t[1] + q[3 * k + 1], c.t[2] + q[3 * k + 2]};
            st = grid_insert(&g, x, a->pr[k], (int32_t)i);
            if (st) goto done;
            field_insert(&field, x, a->pr[k], rbig[i + 1] + gap + field.h);
        }
        ++placed;
    }
    *n_placed = placed;
done:
    free(g.head);
    free(g.next);
    free(g.item);
    free(g.pos);
    free(g.rad);
    free(g.owner);
    free(g.stamp);
    free(q);
    free(rbig);
    free(rbound);
    free(rv);
    free(cv);
    free(rpl);
    free(cpl);
    free(P.v);
    free(P.pl);
    free(P.voff);
    free(P.foff);
    free(P.g.head);
    free(P.g.next);
    free(P.g.item);
    free(P.g.pos);
    free(P.g.rad);
    free(P.g.owner);
    free(P.g.stamp);
    free(field.d);
    return st;
}
