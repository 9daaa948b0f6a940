#include "specimen/specimen_impl.h"

#include <stdlib.h>
#include <string.h>

#include "specimen/rng.h"

/* Cell grid in compressed-row form: entries of cell c are item[start[c] .. start[c+1]). */
typedef struct csr_grid {
    double lo[3], h;
    int n[3];
    size_t ncell;
    int64_t *start;
    int32_t *item;
} csr_grid;

static void csr_free(csr_grid *g)
{
    free(g->start);
    free(g->item);
    g->start = NULL;
    g->item = NULL;
}

static void box_cells(const csr_grid *g, const double *bmin, const double *bmax, int lo[3],
                      int hi[3])
{
    for (int k = 0; k < 3; ++k) {
        int a = (int)floor((bmin[k] - g->lo[k]) / g->h),
            b = (int)floor((bmax[k] - g->lo[k]) / g->h);
        lo[k] = a < 0 ? 0 : a >= g->n[k] ? g->n[k] - 1 : a;
        hi[k] = b < 0 ? 0 : b >= g->n[k] ? g->n[k] - 1 : b;
    }
}

static size_t cell_of(const csr_grid *g, const double *x)
{
    int c[3];
    for (int k = 0; k < 3; ++k) {
        int a = (int)floor((x[k] - g->lo[k]) / g->h);
        c[k] = a < 0 ? 0 : a >= g->n[k] ? g->n[k] - 1 : a;
    }
    return ((size_t)c[2] * g->n[1] + c[1]) * g->n[0] + c[0];
}

/* Builds the grid from n boxes (box(i) fills bmin, bmax), each entered in every cell it
 * touches, items in increasing index within a cell. */
typedef void (*box_fn)(const void *ctx, int64_t i, double bmin[3], double bmax[3]);

static adem_status csr_build(csr_grid *g, int64_t n, box_fn box, const void *ctx)
{
    g->ncell = (size_t)g->n[0] * g->n[1] * g->n[2];
    g->start = calloc(g->ncell + 1, sizeof *g->start);
    if (!g->start) return ADEM_ERR_NOMEM;
    for (int pass = 0; pass < 2; ++pass) {
        for (int64_t i = 0; i < n; ++i) {
            double bmin[3], bmax[3];
            int lo[3], hi[3];
            box(ctx, i, bmin, bmax);
            box_cells(g, bmin, bmax, lo, hi);
            for (int z = lo[2]; z <= hi[2]; ++z)
                for (int y = lo[1]; y <= hi[1]; ++y)
                    for (int x = lo[0]; x <= hi[0]; ++x) {
                        size_t c = ((size_t)z * g->n[1] + y) * g->n[0] + x;
                        if (pass == 0)
                            ++g->start[c + 1];
                        else
                            g->item[g->start[c]++] = (int32_t)i;
                    }
        }
        if (pass == 0) {
            for (size_t c = 0; c < g->ncell; ++c)
                g->start[c + 1] += g->start[c];
            g->item = malloc(((size_t)g->start[g->ncell] + 1) * sizeof *g->item);
            if (!g->item) return ADEM_ERR_NOMEM;
        } else {
            for (size_t c = g->ncell; c > 0; --c)
                g->start[c] = g->start[c - 1];
            g->start[0] = 0;
        }
    }
    return ADEM_OK;
}

typedef struct fill_ctx {
    const adem_specimen *s;
    double reach; /* how far beyond its radius a pebble is entered */
} fill_ctx;

static void pebble_box(const void *vctx, int64_t i, double bmin[3], double bmax[3])
{
    const fill_ctx *ctx = vctx;
    double r = ctx->s->peb_rad[i] + ctx->reach;
    for (int k = 0; k < 3; ++k) {
        bmin[k] = ctx->s->peb_pos[3 * i + k] - r;
        bmax[k] = ctx->s->peb_pos[3 * i + k] + r;
    }
}

static void aggregate_box(const void *vctx, int64_t a, double bmin[3], double bmax[3])
{
    const fill_ctx *ctx = vctx;
    const adem_specimen *s = ctx->s;
    for (int k = 0; k < 3; ++k)
        bmin[k] = 1e300, bmax[k] = -1e300;
    for (int64_t v = s->vert_off[a]; v < s->vert_off[a + 1]; ++v)
        for (int k = 0; k < 3; ++k) {
            bmin[k] = fmin(bmin[k], s->vert[3 * v + k]);
            bmax[k] = fmax(bmax[k], s->vert[3 * v + k]);
        }
}

/* Face f of aggregate a: its first vertex (*p) and its outward normal, not normalised. */
static void face_normal(const adem_specimen *s, int64_t a, int64_t f, const double **p, double n[3])
{
    const double *V = s->vert + 3 * s->vert_off[a];
    const double *q = V + 3 * s->face[3 * f + 1], *r = V + 3 * s->face[3 * f + 2];
    *p = V + 3 * s->face[3 * f];
    double e1[3] = {q[0] - (*p)[0], q[1] - (*p)[1], q[2] - (*p)[2]};
    double e2[3] = {r[0] - (*p)[0], r[1] - (*p)[1], r[2] - (*p)[2]};
    n[0] = e1[1] * e2[2] - e1[2] * e2[1];
    n[1] = e1[2] * e2[0] - e1[0] * e2[2];
    n[2] = e1[0] * e2[1] - e1[1] * e2[0];
}

static int inside_polyhedron(const adem_specimen *s, int64_t a, const double *x)
{
    for (int64_t f = s->face_off[a]; f < s->face_off[a + 1]; ++f) {
        const double *p;
        double n[3];
        face_normal(s, a, f, &p, n);
        if (n[0] * (x[0] - p[0]) + n[1] * (x[1] - p[1]) + n[2] * (x[2] - p[2]) >= 0) return 0;
    }
    return 1;
}

static adem_status sample_sites(const adem_specimen *s, const double *sites, int64_t n_sites,
                                int64_t n_samples, uint64_t seed, int64_t *count, int64_t *N_out,
                                int64_t *n_agg_out, int64_t *n_unr_out);

/* Lattice layer k: site coordinates along x and y, z. FCC uses the cubic lattice of spacing
 * sqrt(2) r with i + j + k even; HCP stacks triangular layers ABAB. */
typedef struct lattice {
    adem_lattice type;
    double r, lo[3], hi[3];
    int nk;
} lattice;

static int layer_sites(const lattice *L, int k, double **out, size_t *cap)
{
    double r = L->r;
    int n = 0;
    double z, dx, dy;
    if (L->type == ADEM_LATTICE_FCC) {
        dx = dy = sqrt(2.0) * r;
        z = L->lo[2] + r + k * dx;
    } else {
        dx = 2 * r;
        dy = sqrt(3.0) * r;
        z = L->lo[2] + r + k * 2 * r * sqrt(2.0 / 3.0);
    }
    double eps = 1e-9 * r;
    for (int j = 0;; ++j) {
        double y0 =
            L->lo[1] + r + j * dy + (L->type == ADEM_LATTICE_HCP && (k & 1) ? r / sqrt(3.0) : 0);
        if (y0 > L->hi[1] - r + eps) break;
        for (int i = 0;; ++i) {
            double x;
            if (L->type == ADEM_LATTICE_FCC) {
                if ((i + j + k) & 1) continue;
                x = L->lo[0] + r + i * dx;
                if (x > L->hi[0] - r + eps) break;
            } else {
                x = L->lo[0] + r + i * dx + ((j & 1) ? r : 0) + ((k & 1) ? r : 0);
                if (x > L->hi[0] - r + eps) break;
            }
            if ((size_t)n + 1 > *cap) {
                size_t c = *cap ? 2 * *cap : 1024;
                double *p = realloc(*out, c * 3 * sizeof *p);
                if (!p) return -1;
                *out = p;
                *cap = c;
            }
            (*out)[3 * n] = x, (*out)[3 * n + 1] = y0, (*out)[3 * n + 2] = z;
            ++n;
        }
    }
    return n;
}

void adem_spc_free_mastic(adem_specimen *s)
{
    free(s->void_pos);
    s->void_pos = NULL;
    s->n_void_sites = 0;
    free(s->mastic_pos);
    free(s->bond_body);
    free(s->bond_peb);
    free(s->bond_type);
    s->mastic_pos = NULL;
    s->bond_body = NULL;
    s->bond_peb = NULL;
    s->bond_type = NULL;
    s->n_mastic = s->n_bond = s->mastic_sites = s->mastic_deleted = 0;
    s->share_volume = 0;
}

/* The balls kept so far on a grid of cells 2 r wide (linked lists), for the spacing test. */
typedef struct ball_grid {
    csr_grid g; /* geometry only */
    int64_t *head, *next;
    size_t cap;
} ball_grid;

static int ball_grid_add(ball_grid *b, const double *sites, int64_t i)
{
    if ((size_t)i >= b->cap) {
        size_t cap = b->cap;
        if (adem_grow((void **)&b->next, &cap, (size_t)i + 1, sizeof *b->next)) return -1;
        b->cap = cap;
    }
    size_t c = cell_of(&b->g, sites + 3 * i);
    b->next[i] = b->head[c];
    b->head[c] = i;
    return 0;
}

/* Is every ball of b at least d from x? */
static int ball_grid_clear(const ball_grid *b, const double *sites, const double *x, double d)
{
    int cc[3];
    for (int j = 0; j < 3; ++j) {
        int a = (int)floor((x[j] - b->g.lo[j]) / b->g.h);
        cc[j] = a < 0 ? 0 : a >= b->g.n[j] ? b->g.n[j] - 1 : a;
    }
    for (int z = cc[2] - 1; z <= cc[2] + 1; ++z)
        for (int y = cc[1] - 1; y <= cc[1] + 1; ++y)
            for (int xx = cc[0] - 1; xx <= cc[0] + 1; ++xx) {
                if (z < 0 || y < 0 || xx < 0 || z >= b->g.n[2] || y >= b->g.n[1] || xx >= b->g.n[0])
                    continue;
                size_t cell = ((size_t)z * b->g.n[1] + y) * b->g.n[0] + xx;
                for (int64_t e = b->head[cell]; e >= 0; e = b->next[e]) {
                    const double *w = sites + 3 * e;
                    double ex = x[0] - w[0], ey = x[1] - w[1], ez = x[2] - w[2];
                    if (ex * ex + ey * ey + ez * ez < d * d) return 0;
                }
            }
    return 1;
}

/* Gap rule at x: the push out of the pebbles a ball there overlaps by more than tol (summed
 * over them), and their number (0: it passes). */
static int gap_push(const adem_specimen *s, const csr_grid *gp, const double *x, double tol,
                    double push[3])
{
    const double r = s->def.mastic_radius;
    int np = 0;
    push[0] = push[1] = push[2] = 0;
    size_t c = cell_of(gp, x);
    for (int64_t e = gp->start[c]; e < gp->start[c + 1]; ++e) {
        int32_t p = gp->item[e];
        const double *y = s->peb_pos + 3 * p;
        double dv[3] = {x[0] - y[0], x[1] - y[1], x[2] - y[2]};
        double dd = dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2];
        double lim = r + s->peb_rad[p] - tol;
        if (dd >= lim * lim) continue;
        double dist = sqrt(dd);
        ++np;
        if (dist > 0)
            for (int j = 0; j < 3; ++j)
                push[j] += (lim - dist) * dv[j] / dist;
    }
    return np;
}

static int outside_polyhedra(const adem_specimen *s, const csr_grid *ga, const double *x)
{
    size_t ca = cell_of(ga, x);
    for (int64_t e = ga->start[ca]; e < ga->start[ca + 1]; ++e)
        if (inside_polyhedron(s, ga->item[e], x)) return 0;
    return 1;
}

/* Second chance for lattice sites the gap rule rejected (with mastic_relocate): push the ball
 * out of the pebbles it overlaps (at most 8 moves, at most one radius in all), keep it if it
 * then passes the gap rule, lies outside every polyhedron and inside the mould, and is at least
 * 1.9 r from every ball kept so far. Then the gap fill (mastic_fill_spacing > 0): candidate
 * centres on a grid of r / 2, in order, kept where they pass the same tests at least
 * mastic_fill_spacing r from every ball. Serial, in a fixed order, so the result is
 * deterministic. */
static adem_status relocate(const adem_specimen *s, const csr_grid *gp, const csr_grid *ga,
                            double **sites_io, int64_t *n_sites, double **rej, const int *rej_n,
                            int nk, double tol)
{
    const double r = s->def.mastic_radius, mm = 1.9 * r;
    const int cylinder = s->design.cylinder;
    const double cx = 0.5 * (s->lo[0] + s->hi[0]), cy = 0.5 * (s->lo[1] + s->hi[1]),
                 rc = 0.5 * (s->hi[0] - s->lo[0]) - r;
    ball_grid bg = {0};
    const double hm = 2.0 * r;
    for (int k = 0; k < 3; ++k) {
        bg.g.lo[k] = s->lo[k];
        bg.g.n[k] = (int)ceil((s->hi[k] - s->lo[k]) / hm);
        if (bg.g.n[k] < 1) bg.g.n[k] = 1;
    }
    bg.g.h = hm;
    bg.g.ncell = (size_t)bg.g.n[0] * bg.g.n[1] * bg.g.n[2];
    double *sites = *sites_io;
    size_t cap = (size_t)*n_sites;
    for (int k = 0; k < nk; ++k)
        cap += (size_t)rej_n[k];
    bg.head = malloc(bg.g.ncell * sizeof *bg.head);
    adem_status st = ADEM_OK;
    if (!bg.head) goto nomem;
    for (size_t c = 0; c < bg.g.ncell; ++c)
        bg.head[c] = -1;
    int64_t n = *n_sites;
    for (int64_t i = 0; i < n; ++i)
        if (ball_grid_add(&bg, sites, i)) goto nomem;
    for (int k = 0; k < nk; ++k)
        for (int q = 0; q < rej_n[k]; ++q) {
            const double *x0 = rej[k] + 3 * q;
            double x[3] = {x0[0], x0[1], x0[2]}, push[3];
            int clear = 0;
            for (int it = 0; it <= 8; ++it) {
                int np = gap_push(s, gp, x, tol, push);
                if (np == 0) {
                    clear = 1;
                    break;
                }
                if (it == 8) break;
                for (int j = 0; j < 3; ++j) {
                    x[j] += 1.05 * push[j] / np;
                    x[j] = fmax(s->lo[j] + r, fmin(s->hi[j] - r, x[j]));
                }
                if (cylinder) {
                    double ex = x[0] - cx, ey = x[1] - cy, rho = sqrt(ex * ex + ey * ey);
                    if (rho > rc) x[0] = cx + ex * rc / rho, x[1] = cy + ey * rc / rho;
                }
            }
            if (!clear) continue;
            double dv[3] = {x[0] - x0[0], x[1] - x0[1], x[2] - x0[2]};
            if (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2] > r * r) continue;
            if (!outside_polyhedra(s, ga, x) || !ball_grid_clear(&bg, sites, x, mm)) continue;
            memcpy(sites + 3 * n, x, sizeof x);
            if (ball_grid_add(&bg, sites, n)) goto nomem;
            ++n;
        }
    const double fill_spacing = s->def.mastic_fill_spacing;
    if (fill_spacing > 0) {
        const double step = 0.5 * r;
        int ng[3];
        for (int k = 0; k < 3; ++k)
            ng[k] = (int)floor((s->hi[k] - s->lo[k] - 2 * r) / step + 1e-9) + 1;
        for (int z = 0; z < ng[2]; ++z)
            for (int y = 0; y < ng[1]; ++y)
                for (int xx = 0; xx < ng[0]; ++xx) {
                    double x[3] = {s->lo[0] + r + xx * step, s->lo[1] + r + y * step,
                                   s->lo[2] + r + z * step},
                           push[3];
                    if (cylinder && (x[0] - cx) * (x[0] - cx) + (x[1] - cy) * (x[1] - cy) > rc * rc)
                        continue;
                    if (!ball_grid_clear(&bg, sites, x, fill_spacing * r) ||
                        gap_push(s, gp, x, tol, push) || !outside_polyhedra(s, ga, x))
                        continue;
                    if ((size_t)n >= cap) {
                        size_t c2 = cap;
                        if (adem_grow((void **)&sites, &c2, (size_t)n + 1, 3 * sizeof *sites))
                            goto nomem;
                        cap = c2;
                    }
                    memcpy(sites + 3 * n, x, sizeof x);
                    if (ball_grid_add(&bg, sites, n)) goto nomem;
                    ++n;
                }
    }
    *n_sites = n;
    goto done;
nomem:
    st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (mastic)");
done:
    *sites_io = sites;
    free(bg.head);
    free(bg.next);
    return st;
}

adem_status adem_spc_fill_mastic(adem_specimen *s)
{
    adem_spc_free_mastic(s);
    const adem_specimen_def *d = &s->def;
    const double r = d->mastic_radius, tol = d->mastic_overlap_ratio * r,
                 bgap = d->bond_gap_ratio * r;
    const int nt = ADEM_SPC_THREADS(d);
    adem_status st = ADEM_OK;
    csr_grid gp = {0}, ga = {0}, gb = {0};
    double *sites = NULL, **layer = NULL, **rej = NULL;
    int *layer_n = NULL, *rej_n = NULL;
    int64_t *cnt = NULL, *ma_off = NULL;
    int32_t *owner = NULL;
    fill_ctx ctx = {s, r + bgap};
    lattice L = {d->lattice, r, {0}, {0}, 0};
    double h = 2.5 * r;
    for (int k = 0; k < 3; ++k) {
        gp.lo[k] = ga.lo[k] = s->lo[k];
        gp.n[k] = ga.n[k] = (int)ceil((s->hi[k] - s->lo[k]) / h);
        if (gp.n[k] < 1) gp.n[k] = ga.n[k] = 1;
    }
    gp.h = ga.h = h;
    if (csr_build(&gp, s->n_peb, pebble_box, &ctx) || csr_build(&ga, s->n_agg, aggregate_box, &ctx))
        goto nomem;
    owner = malloc(((size_t)s->n_peb + 1) * sizeof *owner);
    if (!owner) goto nomem;
    for (int64_t a = 0; a < s->n_agg; ++a)
        for (int64_t p = s->peb_off[a]; p < s->peb_off[a + 1]; ++p)
            owner[p] = (int32_t)a;

    memcpy(L.lo, s->lo, sizeof L.lo);
    memcpy(L.hi, s->hi, sizeof L.hi);
    double dz = d->lattice == ADEM_LATTICE_FCC ? sqrt(2.0) * r : 2 * r * sqrt(2.0 / 3.0);
    L.nk = (int)floor((s->hi[2] - s->lo[2] - 2 * r) / dz + 1e-9) + 1;
    if (s->hi[2] - s->lo[2] < 2 * r) L.nk = 0;
    layer = calloc((size_t)L.nk + 1, sizeof *layer);
    layer_n = calloc((size_t)L.nk + 1, sizeof *layer_n);
    rej = calloc((size_t)L.nk + 1, sizeof *rej);
    rej_n = calloc((size_t)L.nk + 1, sizeof *rej_n);
    if (!layer || !layer_n || !rej || !rej_n) goto nomem;
    const int cylinder = s->design.cylinder;
    const double cx = 0.5 * (s->lo[0] + s->hi[0]), cy = 0.5 * (s->lo[1] + s->hi[1]),
                 rc = 0.5 * (s->hi[0] - s->lo[0]) - r;
    int failed = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (int k = 0; k < L.nk; ++k) {
        double *buf = NULL;
        size_t cap = 0;
        int n = layer_sites(&L, k, &buf, &cap);
        if (n < 0) {
#pragma omp atomic write
            failed = 1;
            free(buf);
            continue;
        }
        int kept = 0, nrej = 0;
        double *rbuf = malloc(((size_t)n + 1) * 3 * sizeof *rbuf);
        if (!rbuf) {
#pragma omp atomic write
            failed = 1;
            free(buf);
            continue;
        }
        for (int i = 0; i < n; ++i) {
            const double *x = buf + 3 * i;
            if (cylinder) {
                double ex = x[0] - cx, ey = x[1] - cy;
                if (ex * ex + ey * ey > rc * rc * (1 + 1e-12)) continue;
            }
            size_t c = cell_of(&gp, x);
            int ok = 1;
            for (int64_t e = gp.start[c]; e < gp.start[c + 1] && ok; ++e) {
                int32_t p = gp.item[e];
                const double *y = s->peb_pos + 3 * p;
                double ddx = x[0] - y[0], ddy = x[1] - y[1], ddz = x[2] - y[2];
                double lim = r + s->peb_rad[p] - tol;
                if (ddx * ddx + ddy * ddy + ddz * ddz < lim * lim) ok = 0;
            }
            int inside = 0;
            for (int64_t e = ga.start[c]; e < ga.start[c + 1] && !inside; ++e)
                inside = inside_polyhedron(s, ga.item[e], x);
            if (ok && !inside) {
                memmove(buf + 3 * kept, x, 3 * sizeof *x);
                ++kept;
            } else if (!inside) {
                memcpy(rbuf + 3 * nrej, x, 3 * sizeof *x);
                ++nrej;
            }
        }
        layer[k] = buf;
        layer_n[k] = kept;
        rej[k] = rbuf;
        rej_n[k] = nrej;
    }
    if (failed) goto nomem;
    int64_t n_sites = 0, n_rej = 0;
    for (int k = 0; k < L.nk; ++k)
        n_sites += layer_n[k], n_rej += rej_n[k];
    sites = malloc(((size_t)(n_sites + n_rej) + 1) * 3 * sizeof *sites);
    if (!sites) goto nomem;
    {
        int64_t o = 0;
        for (int k = 0; k < L.nk; ++k) {
            if (layer_n[k] > 0)
                memcpy(sites + 3 * o, layer[k], (size_t)layer_n[k] * 3 * sizeof *sites);
            o += layer_n[k];
        }
    }
    if (d->mastic_relocate || d->mastic_fill_spacing > 0) {
        int relocate_n[1] = {0};
        st = relocate(s, &gp, &ga, &sites, &n_sites, d->mastic_relocate ? rej : NULL,
                      d->mastic_relocate ? rej_n : relocate_n, d->mastic_relocate ? L.nk : 1, tol);
        if (st) goto done;
    }

    /* Air voids by the true measure: every site accounts for its Voronoi cell among all
     * sites, truncated at sqrt(2) r, outside the polyhedra (estimated on a stratified sample
     * of about 8 points a site); what no site reaches is void from the start; sites are
     * deleted in random order until the voids come as close to the target as one more
     * deletion allows. Each site also stands for an equal share of the volume the polyhedra
     * leave (the count measure of the stats, air_voids_pct). */
    double v_agg = 0;
    for (int64_t a = 0; a < s->n_agg; ++a)
        v_agg += s->agg_volume[a];
    double v_free = s->design.mould_volume - v_agg;
    s->mastic_sites = n_sites;
    s->share_volume = n_sites > 0 && v_free > 0 ? v_free / (double)n_sites : 0;
    int64_t n_del = 0;
    {
        int64_t *idx = malloc(((size_t)n_sites + 1) * sizeof *idx);
        unsigned char *del = calloc((size_t)n_sites + 1, 1);
        int64_t *cellc = calloc((size_t)n_sites + 1, sizeof *cellc);
        if (!idx || !del || !cellc) {
            free(idx);
            free(del);
            free(cellc);
            goto nomem;
        }
        int64_t N = 0, n_agg = 0, n_unr = 0;
        if (n_sites > 0) {
            st = sample_sites(s, sites, n_sites, 8 * n_sites, d->seed ^ 0x13198a2e03707344ull,
                              cellc, &N, &n_agg, &n_unr);
            if (st) {
                free(idx);
                free(del);
                free(cellc);
                goto done;
            }
        }
        for (int64_t i = 0; i < n_sites; ++i)
            idx[i] = i;
        adem_spc_rng rng;
        adem_spc_rng_seed(&rng, d->seed, ADEM_SPC_STREAM_VOIDS);
        const double target = s->design.air_fraction * (double)N;
        double voids = (double)n_unr;
        for (int64_t i = 0; i < n_sites && voids < target; ++i) {
            int64_t j = i + (int64_t)adem_spc_below(&rng, (uint64_t)(n_sites - i));
            int64_t t = idx[i];
            idx[i] = idx[j];
            idx[j] = t;
            double next = voids + (double)cellc[idx[i]];
            if (next - target > target - voids) break; /* one more overshoots by more */
            voids = next;
            del[idx[i]] = 1;
            ++n_del;
        }
        free(cellc);
        s->void_pos = malloc(((size_t)n_del + 1) * 3 * sizeof *s->void_pos);
        if (!s->void_pos) {
            free(idx);
            free(del);
            goto nomem;
        }
        int64_t m = 0, v = 0;
        for (int64_t i = 0; i < n_sites; ++i)
            if (!del[i]) {
                memmove(sites + 3 * m, sites + 3 * i, 3 * sizeof *sites);
                ++m;
            } else
                memcpy(s->void_pos + 3 * v++, sites + 3 * i, 3 * sizeof *sites);
        s->n_void_sites = v;
        free(idx);
        free(del);
        s->mastic_deleted = n_del;
        s->n_mastic = m;
        s->mastic_pos = sites;
        sites = NULL;
    }

    /* Bonds. Mastic-aggregate first (side 0 = aggregate), then mastic-mastic. */
    const int64_t nm = s->n_mastic, na = s->n_agg;
    cnt = calloc((size_t)nm + 1, sizeof *cnt);
    ma_off = calloc((size_t)nm + 1, sizeof *ma_off);
    if (!cnt || !ma_off) goto nomem;
    /* Balls on their own grid, cells at least one bond reach wide. */
    double hb = 2 * r + bgap;
    for (int k = 0; k < 3; ++k) {
        gb.lo[k] = s->lo[k];
        gb.n[k] = (int)ceil((s->hi[k] - s->lo[k]) / hb);
        if (gb.n[k] < 1) gb.n[k] = 1;
    }
    gb.h = hb;
    gb.ncell = (size_t)gb.n[0] * gb.n[1] * gb.n[2];
    gb.start = calloc(gb.ncell + 1, sizeof *gb.start);
    gb.item = malloc(((size_t)nm + 1) * sizeof *gb.item);
    if (!gb.start || !gb.item) goto nomem;
    for (int64_t i = 0; i < nm; ++i)
        ++gb.start[cell_of(&gb, s->mastic_pos + 3 * i) + 1];
    for (size_t c = 0; c < gb.ncell; ++c)
        gb.start[c + 1] += gb.start[c];
    for (int64_t i = 0; i < nm; ++i)
        gb.item[gb.start[cell_of(&gb, s->mastic_pos + 3 * i)]++] = (int32_t)i;
    for (size_t c = gb.ncell; c > 0; --c)
        gb.start[c] = gb.start[c - 1];
    gb.start[0] = 0;

    const double mm_lim2 = (2 * r + bgap) * (2 * r + bgap);
    for (int pass = 0; pass < 2; ++pass) {
#pragma omp parallel for schedule(dynamic, 256) num_threads(nt)
        for (int64_t i = 0; i < nm; ++i) {
            const double *x = s->mastic_pos + 3 * i;
            int64_t nma = 0, nmm = 0;
            int64_t o_ma = pass ? ma_off[i] : 0;
            int64_t o_mm = pass ? cnt[i] : 0;
            size_t c = cell_of(&gp, x);
            for (int64_t e = gp.start[c]; e < gp.start[c + 1]; ++e) {
                int32_t p = gp.item[e];
                const double *y = s->peb_pos + 3 * p;
                double ddx = x[0] - y[0], ddy = x[1] - y[1], ddz = x[2] - y[2];
                double lim = r + s->peb_rad[p] + bgap;
                if (ddx * ddx + ddy * ddy + ddz * ddz > lim * lim) continue;
                if (pass) {
                    int64_t b = o_ma + nma;
                    int32_t a = owner[p];
                    s->bond_body[2 * b] = a;
                    s->bond_body[2 * b + 1] = na + i;
                    s->bond_peb[2 * b] = (int32_t)(p - s->peb_off[a]);
                    s->bond_peb[2 * b + 1] = -1;
                    s->bond_type[b] = ADEM_BOND_MASTIC_AGGREGATE;
                }
                ++nma;
            }
            int cc[3];
            for (int k = 0; k < 3; ++k) {
                int a = (int)floor((x[k] - gb.lo[k]) / gb.h);
                cc[k] = a < 0 ? 0 : a >= gb.n[k] ? gb.n[k] - 1 : a;
            }
            for (int z = cc[2] - 1; z <= cc[2] + 1; ++z) {
                if (z < 0 || z >= gb.n[2]) continue;
                for (int y = cc[1] - 1; y <= cc[1] + 1; ++y) {
                    if (y < 0 || y >= gb.n[1]) continue;
                    for (int xx = cc[0] - 1; xx <= cc[0] + 1; ++xx) {
                        if (xx < 0 || xx >= gb.n[0]) continue;
                        size_t cell = ((size_t)z * gb.n[1] + y) * gb.n[0] + xx;
                        for (int64_t e = gb.start[cell]; e < gb.start[cell + 1]; ++e) {
                            int32_t j = gb.item[e];
                            if (j <= i) continue;
                            const double *w = s->mastic_pos + 3 * j;
                            double ddx = x[0] - w[0], ddy = x[1] - w[1], ddz = x[2] - w[2];
                            if (ddx * ddx + ddy * ddy + ddz * ddz > mm_lim2) continue;
                            if (pass) {
                                int64_t b = o_mm + nmm;
                                s->bond_body[2 * b] = na + i;
                                s->bond_body[2 * b + 1] = na + j;
                                s->bond_peb[2 * b] = s->bond_peb[2 * b + 1] = -1;
                                s->bond_type[b] = ADEM_BOND_MASTIC_MASTIC;
                            }
                            ++nmm;
                        }
                    }
                }
            }
            if (!pass) {
                ma_off[i] = nma;
                cnt[i] = nmm;
            }
        }
        if (pass == 0) {
            int64_t n_ma = 0, n_mm = 0;
            for (int64_t i = 0; i < nm; ++i) {
                int64_t a = ma_off[i], b = cnt[i];
                ma_off[i] = n_ma;
                n_ma += a;
                cnt[i] = n_mm;
                n_mm += b;
            }
            for (int64_t i = 0; i < nm; ++i)
                cnt[i] += n_ma; /* mastic-mastic after them */
            s->n_bond = n_ma + n_mm;
            s->bond_body = malloc(((size_t)s->n_bond + 1) * 2 * sizeof *s->bond_body);
            s->bond_peb = malloc(((size_t)s->n_bond + 1) * 2 * sizeof *s->bond_peb);
            s->bond_type = malloc(((size_t)s->n_bond + 1) * sizeof *s->bond_type);
            if (!s->bond_body || !s->bond_peb || !s->bond_type) goto nomem;
        }
    }
    /* Order: mastic-aggregate bonds by (aggregate, pebble, ball); mastic-mastic bonds are
     * already by (i, j) up to the order inside a ball's neighbourhood, fixed below. */
    {
        int64_t n_ma = nm > 0 ? cnt[0] : 0;
        /* Counting sort of the mastic-aggregate bonds by global pebble index (stable, so
         * the balls stay ascending within a pebble). */
        int64_t *pc = calloc((size_t)s->n_peb + 1, sizeof *pc);
        int64_t *tb = malloc(((size_t)n_ma + 1) * 2 * sizeof *tb);
        int32_t *tp = malloc(((size_t)n_ma + 1) * 2 * sizeof *tp);
        if (!pc || !tb || !tp) {
            free(pc);
            free(tb);
            free(tp);
            goto nomem;
        }
        for (int64_t b = 0; b < n_ma; ++b)
            ++pc[s->peb_off[s->bond_body[2 * b]] + s->bond_peb[2 * b] + 1];
        for (int64_t p = 0; p < s->n_peb; ++p)
            pc[p + 1] += pc[p];
        for (int64_t b = 0; b < n_ma; ++b) {
            int64_t o = pc[s->peb_off[s->bond_body[2 * b]] + s->bond_peb[2 * b]]++;
            tb[2 * o] = s->bond_body[2 * b];
            tb[2 * o + 1] = s->bond_body[2 * b + 1];
            tp[2 * o] = s->bond_peb[2 * b];
            tp[2 * o + 1] = -1;
        }
        memcpy(s->bond_body, tb, (size_t)n_ma * 2 * sizeof *tb);
        memcpy(s->bond_peb, tp, (size_t)n_ma * 2 * sizeof *tp);
        free(pc);
        free(tb);
        free(tp);
        /* Within one ball, sort its mastic-mastic partners (insertion sort: at most 12). */
        for (int64_t i = 0; i < nm; ++i) {
            int64_t b0 = cnt[i], b1 = i + 1 < nm ? cnt[i + 1] : s->n_bond;
            for (int64_t b = b0 + 1; b < b1; ++b) {
                int64_t v = s->bond_body[2 * b + 1], q = b;
                while (q > b0 && s->bond_body[2 * (q - 1) + 1] > v) {
                    s->bond_body[2 * q + 1] = s->bond_body[2 * (q - 1) + 1];
                    --q;
                }
                s->bond_body[2 * q + 1] = v;
            }
        }
    }
    goto done;
nomem:
    st = adem_fail(ADEM_ERR_NOMEM, "adem_specimen_generate: out of memory (mastic fill)");
    adem_spc_free_mastic(s);
done:
    csr_free(&gp);
    csr_free(&ga);
    csr_free(&gb);
    if (layer)
        for (int k = 0; k < L.nk; ++k)
            free(layer[k]);
    if (rej)
        for (int k = 0; k < L.nk; ++k)
            free(rej[k]);
    free(layer);
    free(rej);
    free(rej_n);
    free(layer_n);
    free(sites);
    free(cnt);
    free(ma_off);
    free(owner);
    return st;
}

typedef struct overlap_ctx {
    const adem_specimen *s;
} overlap_ctx;

static void plain_pebble_box(const void *vctx, int64_t i, double bmin[3], double bmax[3])
{
    const adem_specimen *s = ((const overlap_ctx *)vctx)->s;
    for (int k = 0; k < 3; ++k) {
        bmin[k] = s->peb_pos[3 * i + k] - s->peb_rad[i];
        bmax[k] = s->peb_pos[3 * i + k] + s->peb_rad[i];
    }
}

adem_status adem_spc_max_overlap(const adem_specimen *s, double *out)
{
    *out = 0;
    if (s->n_peb < 2) return ADEM_OK;
    double rsum = 0;
    for (int64_t i = 0; i < s->n_peb; ++i)
        rsum += s->peb_rad[i];
    csr_grid g = {0};
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k)
        lo[k] = 1e300, hi[k] = -1e300;
    for (int64_t i = 0; i < s->n_peb; ++i)
        for (int k = 0; k < 3; ++k) {
            lo[k] = fmin(lo[k], s->peb_pos[3 * i + k]);
            hi[k] = fmax(hi[k], s->peb_pos[3 * i + k]);
        }
    g.h = 2.0 * rsum / (double)s->n_peb;
    for (;;) {
        double cells = 1;
        for (int k = 0; k < 3; ++k)
            cells *= floor((hi[k] - lo[k]) / g.h) + 1;
        if (cells <= 2e7) break;
        g.h *= 1.25;
    }
    for (int k = 0; k < 3; ++k) {
        g.lo[k] = lo[k];
        g.n[k] = (int)floor((hi[k] - lo[k]) / g.h) + 1;
    }
    overlap_ctx ctx = {s};
    if (csr_build(&g, s->n_peb, plain_pebble_box, &ctx)) {
        csr_free(&g);
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_stats_get: out of memory");
    }
    int32_t *owner = malloc((size_t)s->n_peb * sizeof *owner);
    if (!owner) {
        csr_free(&g);
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_stats_get: out of memory");
    }
    for (int64_t a = 0; a < s->n_agg; ++a)
        for (int64_t p = s->peb_off[a]; p < s->peb_off[a + 1]; ++p)
            owner[p] = (int32_t)a;
    double worst = 0;
    for (size_t c = 0; c < g.ncell; ++c)
        for (int64_t e = g.start[c]; e < g.start[c + 1]; ++e)
            for (int64_t f = e + 1; f < g.start[c + 1]; ++f) {
                int32_t i = g.item[e], j = g.item[f];
                if (owner[i] == owner[j]) continue;
                const double *x = s->peb_pos + 3 * i, *y = s->peb_pos + 3 * j;
                double dx = x[0] - y[0], dy = x[1] - y[1], dz = x[2] - y[2];
                double sr = s->peb_rad[i] + s->peb_rad[j];
                double d2 = dx * dx + dy * dy + dz * dz;
                if (d2 >= sr * sr) continue;
                double ov = sr - sqrt(d2);
                worst = ov > worst ? ov : worst;
            }
    free(owner);
    csr_free(&g);
    *out = worst;
    return ADEM_OK;
}

/* ---------------------------------------------------------------- true volumetrics */

typedef struct site_ctx {
    const double *x;
    double R;
} site_ctx;

static void site_box(const void *vctx, int64_t i, double bmin[3], double bmax[3])
{
    const site_ctx *c = vctx;
    for (int k = 0; k < 3; ++k)
        bmin[k] = c->x[3 * i + k] - c->R, bmax[k] = c->x[3 * i + k] + c->R;
}

/* The true-volumetrics sample: one point in each cell of a grid of about n_samples cells over
 * the region (the mould, or a section's slab), jittered by the cell's own stream (seed); each
 * point inside a polyhedron (*n_agg), or owned by its nearest site within sqrt(2) r (count[i]
 * += 1), or by none (*n_unr); *N the points in the region. */
static adem_status sample_sites(const adem_specimen *s, const double *sites, int64_t n_sites,
                                int64_t n_samples, uint64_t seed, int64_t *count, int64_t *N_out,
                                int64_t *n_agg_out, int64_t *n_unr_out)
{
    const double r = s->def.mastic_radius, R = sqrt(2.0) * r;
    double lo[3], hi[3], c_sec = 0, half = 1e300;
    memcpy(lo, s->lo, sizeof lo);
    memcpy(hi, s->hi, sizeof hi);
    if (s->is_section) {
        c_sec = s->sec_normal[0] * s->sec_point[0] + s->sec_normal[1] * s->sec_point[1] +
                s->sec_normal[2] * s->sec_point[2];
        half = 0.5 * s->sec_thickness;
        if (s->cut_axis >= 0) {
            int k = s->cut_axis;
            lo[k] = fmax(lo[k], s->sec_point[k] - half);
            hi[k] = fmin(hi[k], s->sec_point[k] + half);
        }
    }
    const int cylinder = s->design.cylinder;
    const double cx = 0.5 * (s->lo[0] + s->hi[0]), cy = 0.5 * (s->lo[1] + s->hi[1]),
                 rc = 0.5 * (s->hi[0] - s->lo[0]);
    double V = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    double h = cbrt(V / (double)n_samples);
    int n[3];
    for (int k = 0; k < 3; ++k) {
        n[k] = (int)ceil((hi[k] - lo[k]) / h - 1e-9);
        if (n[k] < 1) n[k] = 1;
    }
    csr_grid ga = {0}, gs = {0};
    fill_ctx actx = {s, 0};
    site_ctx sctx = {sites, R};
    const double hg = 2.5 * r;
    for (int k = 0; k < 3; ++k) {
        ga.lo[k] = gs.lo[k] = lo[k];
        ga.n[k] = (int)ceil((hi[k] - lo[k]) / hg);
        if (ga.n[k] < 1) ga.n[k] = 1;
        gs.n[k] = ga.n[k];
    }
    ga.h = gs.h = hg;
    if (csr_build(&ga, s->n_agg, aggregate_box, &actx) ||
        csr_build(&gs, n_sites, site_box, &sctx)) {
        csr_free(&ga);
        csr_free(&gs);
        return adem_fail(ADEM_ERR_NOMEM, "out of memory (true air voids)");
    }
    int64_t N = 0, n_agg = 0, n_unr = 0;
    const int nt = ADEM_SPC_THREADS(&s->def);
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt) reduction(+ : N, n_agg, n_unr)
    for (int z = 0; z < n[2]; ++z)
        for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0]; ++x) {
                uint64_t key =
                    seed +
                    (((uint64_t)z * (uint64_t)n[1] + (uint64_t)y) * (uint64_t)n[0] + (uint64_t)x) *
                        3u;
                double q[3];
                int ijk[3] = {x, y, z};
                for (int k = 0; k < 3; ++k) {
                    uint64_t u = adem_spc_splitmix64(&key);
                    q[k] = lo[k] + (ijk[k] + (double)(u >> 11) * 0x1.0p-53) * h;
                }
                if (q[0] > hi[0] || q[1] > hi[1] || q[2] > hi[2]) continue;
                if (cylinder && (q[0] - cx) * (q[0] - cx) + (q[1] - cy) * (q[1] - cy) > rc * rc)
                    continue;
                if (s->is_section && s->cut_axis < 0 &&
                    fabs(s->sec_normal[0] * q[0] + s->sec_normal[1] * q[1] +
                         s->sec_normal[2] * q[2] - c_sec) > half)
                    continue;
                ++N;
                size_t c = cell_of(&ga, q);
                int inside = 0;
                for (int64_t e = ga.start[c]; e < ga.start[c + 1] && !inside; ++e)
                    inside = inside_polyhedron(s, ga.item[e], q);
                if (inside) {
                    ++n_agg;
                    continue;
                }
                c = cell_of(&gs, q);
                int64_t best = -1;
                double bd = R * R;
                for (int64_t e = gs.start[c]; e < gs.start[c + 1]; ++e) {
                    const double *w = sites + 3 * gs.item[e];
                    double dx = q[0] - w[0], dy = q[1] - w[1], dz = q[2] - w[2];
                    double dd = dx * dx + dy * dy + dz * dz;
                    if (dd < bd || (dd == bd && best >= 0 && gs.item[e] < best))
                        bd = dd, best = gs.item[e];
                }
                if (best < 0)
                    ++n_unr;
                else {
#pragma omp atomic
                    ++count[best];
                }
            }
    csr_free(&ga);
    csr_free(&gs);
    *N_out = N, *n_agg_out = n_agg, *n_unr_out = n_unr;
    return ADEM_OK;
}

adem_status adem_spc_true_voids(const adem_specimen *s, int64_t n_samples, adem_spc_voids *out)
{
    out->void_frac = out->se = out->unreached_frac = out->mastic_frac = out->agg_frac = NAN;
    out->samples = 0;
    if (s->loose || s->n_void_sites != s->mastic_deleted || s->mastic_sites == 0) return ADEM_OK;
    const int64_t ns = s->n_mastic + s->n_void_sites;
    double *sites = malloc(((size_t)ns + 1) * 3 * sizeof *sites);
    int64_t *count = calloc((size_t)ns + 1, sizeof *count);
    if (!sites || !count) {
        free(sites);
        free(count);
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_stats_get: out of memory (air voids)");
    }
    if (s->n_mastic > 0) memcpy(sites, s->mastic_pos, (size_t)s->n_mastic * 3 * sizeof *sites);
    if (s->n_void_sites > 0)
        memcpy(sites + 3 * s->n_mastic, s->void_pos, (size_t)s->n_void_sites * 3 * sizeof *sites);
    int64_t N = 0, n_agg = 0, n_unr = 0;
    adem_status st = sample_sites(s, sites, ns, n_samples, s->def.seed ^ 0x243f6a8885a308d3ull,
                                  count, &N, &n_agg, &n_unr);
    int64_t kept = 0;
    for (int64_t i = 0; i < s->n_mastic; ++i)
        kept += count[i];
    free(sites);
    free(count);
    if (st) return st;
    if (N == 0) return ADEM_OK;
    const double dn = (double)N, p = (double)(N - n_agg - kept) / dn;
    out->samples = N;
    out->void_frac = p;
    out->se = sqrt(p * (1 - p) / dn);
    out->unreached_frac = (double)n_unr / dn;
    out->agg_frac = (double)n_agg / dn;
    out->mastic_frac = (double)kept / dn;
    return ADEM_OK;
}

/* Depth of x inside polyhedron a: the distance to its nearest face plane (<= 0 outside). */
static double polyhedron_depth(const adem_specimen *s, int64_t a, const double *x)
{
    double best = 1e300;
    for (int64_t f = s->face_off[a]; f < s->face_off[a + 1]; ++f) {
        const double *p;
        double n[3];
        face_normal(s, a, f, &p, n);
        double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
        if (!(l > 0)) continue;
        double d = -(n[0] * (x[0] - p[0]) + n[1] * (x[1] - p[1]) + n[2] * (x[2] - p[2])) / l;
        if (d <= 0) return d;
        best = d < best ? d : best;
    }
    return best;
}

adem_status adem_spc_max_penetration(const adem_specimen *s, double *out)
{
    *out = 0;
    if (s->n_agg < 2) return ADEM_OK;
    csr_grid ga = {0};
    fill_ctx ctx = {s, 0};
    const double h = 2.5 * s->def.coarse_limit;
    for (int k = 0; k < 3; ++k) {
        ga.lo[k] = s->lo[k];
        ga.n[k] = (int)ceil((s->hi[k] - s->lo[k]) / h);
        if (ga.n[k] < 1) ga.n[k] = 1;
    }
    ga.h = h;
    if (csr_build(&ga, s->n_agg, aggregate_box, &ctx)) {
        csr_free(&ga);
        return adem_fail(ADEM_ERR_NOMEM, "adem_specimen_stats_get: out of memory");
    }
    double worst = 0;
    const int nt = ADEM_SPC_THREADS(&s->def);
#pragma omp parallel for schedule(dynamic, 64) num_threads(nt) reduction(max : worst)
    for (int64_t a = 0; a < s->n_agg; ++a)
        for (int64_t v = s->vert_off[a]; v < s->vert_off[a + 1]; ++v) {
            const double *x = s->vert + 3 * v;
            size_t c = cell_of(&ga, x);
            for (int64_t e = ga.start[c]; e < ga.start[c + 1]; ++e) {
                int64_t b = ga.item[e];
                if (b == a) continue;
                double d = polyhedron_depth(s, b, x);
                worst = d > worst ? d : worst;
            }
        }
    csr_free(&ga);
    *out = worst;
    return ADEM_OK;
}
