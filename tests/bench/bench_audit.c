/* The specimen audit of issue 14, by definitions independent of the library's own statistics
 * (public API only): gradation by square aperture, true air voids, ball density, polyhedron
 * interpenetration, for the AC13 slab and its plane section (and the thin box of the wheel
 * tracking run and its section).
 *
 * - Sieve size of an aggregate: the smallest square aperture its polyhedron passes
 *   (adem_specimen_aperture_compute on the polyhedron's vertices in the world frame); passing
 *   per coarse sieve by mass (polyhedron volume; in a plane section polygon area x thickness).
 *   Whole-mix passing: with the fines of the mix design (the passing at the coarse limit of
 *   Table 1), and at the coarse limit also with the fines the mastic's share of aggregate (the
 *   mix design's fines / (fines + binder)) of the true mastic volume below. The sampling error
 *   of a cut: sqrt(P (1 - P) sum m_i^2) / sum m_i (P the target passing, m_i its stones'
 *   masses).
 * - True air voids: volume (area) outside the polyhedra (polygons) that no kept mastic ball
 *   accounts for, a kept ball accounting for its Voronoi cell among all lattice sites (kept
 *   and deleted, relocated balls as sites) truncated at sqrt(2) r. The sites are those of the
 *   same specimen made with air_voids_pct = 0 at the same coarse fraction (the sites do not
 *   depend on the air voids; the kept balls are a subset in the same order). Monte Carlo on
 *   a stratified sample (one point in each cell of a grid), standard error
 *   sqrt(p (1 - p) / N) (an upper bound for stratified sampling); in the section a raster of
 *   r / 20. "Covered by no ball": outside the aggregates and farther than sqrt(2) r from every
 *   kept ball.
 * - Interpenetration: the deepest vertex of a polyhedron inside another one (distance to
 *   its nearest face).
 *
 *   bench-specimen-audit [slab|box|all] [threads] [seed] [samples]   default all 0 1 1000000 */
#include <asphaltdem/asphaltdem.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double max_rss_mb(void)
{
    struct rusage u;
    getrusage(RUSAGE_SELF, &u);
    return (double)u.ru_maxrss / 1024.0;
}

#define CHECK(call)                                                                                \
    do {                                                                                           \
        adem_status st_ = (call);                                                                  \
        if (st_) {                                                                                 \
            fprintf(stderr, "%s: %s\n", #call, adem_last_error());                                 \
            exit(1);                                                                               \
        }                                                                                          \
    } while (0)

/* ---------------------------------------------------------------- aggregates */

typedef struct poly {
    int nv, nf;
    double *v, *pl; /* vertices; face planes n, d with n . x <= d inside */
    double lo[3], hi[3];
    double volume, aperture, sieve_size, mid_extent;
} poly;

static void polys_load(const adem_specimen *s, poly **out, int64_t *n_out)
{
    int64_t na = adem_specimen_aggregate_count(s);
    poly *p = calloc((size_t)na + 1, sizeof *p);
    for (int64_t a = 0; a < na; ++a) {
        adem_aggregate_info in;
        CHECK(adem_specimen_get_aggregate(s, a, &in));
        poly *g = &p[a];
        g->nv = in.n_vertices, g->nf = in.n_faces;
        g->v = malloc((size_t)g->nv * 3 * sizeof *g->v);
        int32_t *f = malloc((size_t)g->nf * 3 * sizeof *f);
        g->pl = malloc((size_t)g->nf * 4 * sizeof *g->pl);
        CHECK(
            adem_specimen_get_aggregate_shape(s, a, g->v, 3 * (size_t)g->nv, f, 3 * (size_t)g->nf));
        for (int k = 0; k < 3; ++k)
            g->lo[k] = 1e300, g->hi[k] = -1e300;
        for (int i = 0; i < g->nv; ++i)
            for (int k = 0; k < 3; ++k) {
                g->lo[k] = fmin(g->lo[k], g->v[3 * i + k]);
                g->hi[k] = fmax(g->hi[k], g->v[3 * i + k]);
            }
        for (int t = 0; t < g->nf; ++t) {
            const double *A = g->v + 3 * f[3 * t], *B = g->v + 3 * f[3 * t + 1],
                         *C = g->v + 3 * f[3 * t + 2];
            double e1[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]};
            double e2[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
            double n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                           e1[0] * e2[1] - e1[1] * e2[0]};
            double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            for (int k = 0; k < 3; ++k)
                g->pl[4 * t + k] = n[k] / l;
            g->pl[4 * t + 3] = (n[0] * A[0] + n[1] * A[1] + n[2] * A[2]) / l;
        }
        free(f);
        g->volume = in.volume;
        g->sieve_size = in.sieve_size;
        g->mid_extent = in.extent[1];
    }
    int bad = 0;
#pragma omp parallel for schedule(dynamic, 64) reduction(| : bad)
    for (int64_t a = 0; a < na; ++a)
        bad |= adem_specimen_aperture_compute(&p[a].aperture, NULL, p[a].v, (size_t)p[a].nv) != 0;
    if (bad) {
        fprintf(stderr, "adem_specimen_aperture_compute failed\n");
        exit(1);
    }
    *out = p;
    *n_out = na;
}

static void polys_free(poly *p, int64_t n)
{
    for (int64_t a = 0; a < n; ++a)
        free(p[a].v), free(p[a].pl);
    free(p);
}

/* Depth of x inside g (> 0 inside: distance to the nearest face plane). */
static double depth(const poly *g, const double *x)
{
    double d = 1e300;
    for (int t = 0; t < g->nf; ++t) {
        const double *q = g->pl + 4 * t;
        d = fmin(d, q[3] - (q[0] * x[0] + q[1] * x[1] + q[2] * x[2]));
    }
    return d;
}

/* Cell grid of boxes (compressed rows). */
typedef struct cgrid {
    double lo[3], h;
    int n[3];
    int64_t *start;
    int64_t *item;
} cgrid;

static int clampi(int a, int n) { return a < 0 ? 0 : a >= n ? n - 1 : a; }

static void cgrid_build(cgrid *g, const double lo[3], const double hi[3], double h, int64_t n,
                        const double *blo, const double *bhi, size_t stride)
{
    g->h = h;
    size_t nc = 1;
    for (int k = 0; k < 3; ++k) {
        g->lo[k] = lo[k];
        g->n[k] = (int)ceil((hi[k] - lo[k]) / h);
        if (g->n[k] < 1) g->n[k] = 1;
        nc *= (size_t)g->n[k];
    }
    g->start = calloc(nc + 1, sizeof *g->start);
    for (int pass = 0; pass < 2; ++pass) {
        for (int64_t i = 0; i < n; ++i) {
            const double *a = blo + stride * (size_t)i, *b = bhi + stride * (size_t)i;
            int c0[3], c1[3];
            for (int k = 0; k < 3; ++k) {
                c0[k] = clampi((int)floor((a[k] - g->lo[k]) / h), g->n[k]);
                c1[k] = clampi((int)floor((b[k] - g->lo[k]) / h), g->n[k]);
            }
            for (int z = c0[2]; z <= c1[2]; ++z)
                for (int y = c0[1]; y <= c1[1]; ++y)
                    for (int x = c0[0]; x <= c1[0]; ++x) {
                        size_t c = ((size_t)z * g->n[1] + y) * g->n[0] + x;
                        if (pass == 0)
                            ++g->start[c + 1];
                        else
                            g->item[g->start[c]++] = i;
                    }
        }
        if (pass == 0) {
            for (size_t c = 0; c < nc; ++c)
                g->start[c + 1] += g->start[c];
            g->item = malloc(((size_t)g->start[nc] + 1) * sizeof *g->item);
        } else {
            for (size_t c = nc; c > 0; --c)
                g->start[c] = g->start[c - 1];
            g->start[0] = 0;
        }
    }
}

static size_t cgrid_cell(const cgrid *g, const double *x)
{
    int c[3];
    for (int k = 0; k < 3; ++k)
        c[k] = clampi((int)floor((x[k] - g->lo[k]) / g->h), g->n[k]);
    return ((size_t)c[2] * g->n[1] + c[1]) * g->n[0] + c[0];
}

static void cgrid_free(cgrid *g)
{
    free(g->start);
    free(g->item);
}

/* Grid of points for nearest-point queries within a radius. */
typedef struct pgrid {
    cgrid g;
    const double *x;
    double r;
} pgrid;

static void pgrid_build(pgrid *p, const double *x, int64_t n, const double lo[3],
                        const double hi[3], double r)
{
    p->x = x, p->r = r;
    cgrid_build(&p->g, lo, hi, r, n, x, x, 3);
}

/* Nearest point within p->r of y: its index, or -1; *d2 its squared distance. */
static int64_t pgrid_nearest(const pgrid *p, const double *y, double *d2)
{
    const cgrid *g = &p->g;
    int c[3];
    for (int k = 0; k < 3; ++k)
        c[k] = clampi((int)floor((y[k] - g->lo[k]) / g->h), g->n[k]);
    int64_t best = -1;
    double bd = p->r * p->r;
    for (int z = c[2] - 1; z <= c[2] + 1; ++z) {
        if (z < 0 || z >= g->n[2]) continue;
        for (int yy = c[1] - 1; yy <= c[1] + 1; ++yy) {
            if (yy < 0 || yy >= g->n[1]) continue;
            for (int x = c[0] - 1; x <= c[0] + 1; ++x) {
                if (x < 0 || x >= g->n[0]) continue;
                size_t cell = ((size_t)z * g->n[1] + yy) * g->n[0] + x;
                for (int64_t e = g->start[cell]; e < g->start[cell + 1]; ++e) {
                    const double *q = p->x + 3 * g->item[e];
                    double dx = y[0] - q[0], dy = y[1] - q[1], dz = y[2] - q[2];
                    double dd = dx * dx + dy * dy + dz * dz;
                    if (dd <= bd) bd = dd, best = g->item[e];
                }
            }
        }
    }
    *d2 = bd;
    return best;
}

/* kept[i] = 1 if site i of `sites` (n_sites) is among `balls` (same order, a subset). */
static unsigned char *kept_flags(const double *sites, int64_t n_sites, const double *balls,
                                 int64_t n_balls, int64_t *matched)
{
    unsigned char *k = calloc((size_t)n_sites + 1, 1);
    int64_t j = 0;
    for (int64_t i = 0; i < n_sites && j < n_balls; ++i)
        if (memcmp(sites + 3 * i, balls + 3 * j, 3 * sizeof *sites) == 0) k[i] = 1, ++j;
    *matched = j;
    return k;
}

/* The kept balls of s, the sites (the balls of s0, the same made without air voids) and
 * which sites are kept. */
static unsigned char *load_sites(const adem_specimen *s, const adem_specimen *s0, double **kept,
                                 size_t *nk, double **sites, size_t *ns, int64_t *matched)
{
    CHECK(adem_specimen_get_mastic(s, NULL, 0, nk));
    CHECK(adem_specimen_get_mastic(s0, NULL, 0, ns));
    *kept = malloc((*nk + 1) * 3 * sizeof **kept);
    *sites = malloc((*ns + 1) * 3 * sizeof **sites);
    CHECK(adem_specimen_get_mastic(s, *kept, *nk, NULL));
    CHECK(adem_specimen_get_mastic(s0, *sites, *ns, NULL));
    return kept_flags(*sites, (int64_t)*ns, *kept, (int64_t)*nk, matched);
}

/* ---------------------------------------------------------------- gradation */

static void gradation(const char *name, const adem_specimen_def *d, const poly *p, int64_t n,
                      const double *weight, double fines_mass, double rho_a, int with_se)
{
    int c = 0;
    while (c < d->n_sieves && d->sieve_size[c] > d->coarse_limit * (1 + 1e-12))
        ++c;
    double pc = d->passing_pct[c], total = 0;
    for (int64_t a = 0; a < n; ++a)
        total += weight[a];
    printf("  %s gradation by aperture (coarse part, by mass; target = Table 1 on the coarse "
           "part):\n",
           name);
    double worst = 0, worst_z = 0;
    for (int i = 0; i <= c; ++i) {
        double pass = 0, pass_old = 0, s2 = 0;
        for (int64_t a = 0; a < n; ++a) {
            if (p[a].aperture < d->sieve_size[i]) pass += weight[a];
            if (p[a].sieve_size < d->sieve_size[i]) pass_old += weight[a];
        }
        double P = total > 0 ? pass / total : 0;
        double target = 100.0 * (d->passing_pct[i] - pc) / (100.0 - pc), pt = target / 100.0;
        /* the spread of the mass passing of these stones drawn from the target gradation */
        for (int64_t a = 0; a < n; ++a)
            s2 += weight[a] * weight[a];
        double se = total > 0 ? 100.0 * sqrt(pt * (1 - pt) * s2) / total : 0;
        double got = 100.0 * P, dev = got - target;
        /* whole mix with the fines of the mix design (pc % of the aggregate mass) */
        double whole = pc + (100.0 - pc) * P;
        worst = fmax(worst, fabs(dev));
        if (se > 0) worst_z = fmax(worst_z, fabs(dev) / se);
        printf("    %6.2f mm: %6.2f %% (target %6.2f, %+6.2f pts; whole mix %6.2f %%, %+6.2f "
               "pts",
               d->sieve_size[i] * 1e3, got, target, dev, whole, whole - d->passing_pct[i]);
        if (with_se) printf(", sampling SE %.2f pts, %+.2f SE", se, se > 0 ? dev / se : 0);
        printf("; by the stored sieve size %6.2f %%)\n", 100.0 * pass_old / total);
    }
    double m_c = rho_a * total, m_pass = 0;
    for (int64_t a = 0; a < n; ++a)
        if (p[a].aperture < d->coarse_limit) m_pass += rho_a * weight[a];
    printf("    worst coarse sieve %.2f pts%s; coarse mass passing %.2f mm by aperture %.2f %%; "
           "whole-mix passing at %.2f mm (fines from the true mastic) %.2f %%\n",
           worst, with_se ? "" : "", d->coarse_limit * 1e3, 100.0 * m_pass / m_c,
           d->coarse_limit * 1e3, 100.0 * (fines_mass + m_pass) / (fines_mass + m_c));
    if (with_se) printf("    largest |deviation| / SE %.2f\n", worst_z);
    double dmin = 1e300, dmax = -1e300, amin = 1e300, amax = -1e300;
    for (int64_t a = 0; a < n; ++a) {
        dmin = fmin(dmin, p[a].mid_extent - p[a].sieve_size);
        dmax = fmax(dmax, p[a].mid_extent - p[a].sieve_size);
        amin = fmin(amin, (p[a].sieve_size - p[a].aperture) / p[a].aperture);
        amax = fmax(amax, (p[a].sieve_size - p[a].aperture) / p[a].aperture);
    }
    printf("    middle principal extent - stored sieve size %.2f .. %.2f mm; (stored - aperture) "
           "/ aperture %+.2e .. %+.2e\n",
           dmin * 1e3, dmax * 1e3, amin, amax);
}

/* ---------------------------------------------------------------- 3-D audit */

static double fines_ratio(const adem_specimen_def *d)
{
    int c = 0;
    while (c < d->n_sieves && d->sieve_size[c] > d->coarse_limit * (1 + 1e-12))
        ++c;
    double Pb = d->asphalt_content_pct / 100.0;
    double m_fine = (1 - Pb) * d->passing_pct[c] / 100.0;
    return m_fine / (m_fine + Pb);
}

static void audit_3d(const char *name, adem_specimen *s, adem_specimen *s0, long samples)
{
    adem_specimen_def d;
    CHECK(adem_specimen_get_def(s, &d));
    adem_specimen_stats st;
    CHECK(adem_specimen_stats_get(s, &st));
    poly *p;
    int64_t na;
    double t0 = now();
    polys_load(s, &p, &na);
    double t_ap = now() - t0;
    double lo[3], hi[3];
    CHECK(adem_specimen_bounds(s, lo, hi));
    const double r = adem_specimen_mastic_radius(s), R = sqrt(2.0) * r;
    /* aggregates on a grid by their boxes */
    double *blo = calloc((size_t)(na + 1) * 3, sizeof *blo),
           *bhi = calloc((size_t)(na + 1) * 3, sizeof *bhi);
    double vsum = 0;
    for (int64_t a = 0; a < na; ++a) {
        memcpy(blo + 3 * a, p[a].lo, 3 * sizeof *blo);
        memcpy(bhi + 3 * a, p[a].hi, 3 * sizeof *bhi);
        vsum += p[a].volume;
    }
    cgrid ga;
    cgrid_build(&ga, lo, hi, 3e-3, na, blo, bhi, 3);
    /* interpenetration: deepest vertex of one polyhedron inside another */
    double pen = 0;
    int64_t pairs = 0;
    unsigned char *seen = calloc((size_t)na + 1, 1);
    for (int64_t a = 0; a < na; ++a) {
        for (int i = 0; i < p[a].nv; ++i) {
            const double *x = p[a].v + 3 * i;
            size_t c = cgrid_cell(&ga, x);
            for (int64_t e = ga.start[c]; e < ga.start[c + 1]; ++e) {
                int64_t b = ga.item[e];
                if (b == a) continue;
                double dd = depth(&p[b], x);
                if (dd > pen) pen = dd;
                if (dd > 1e-4 && !seen[b]) seen[b] = 1, ++pairs;
            }
        }
        for (int i = 0; i < p[a].nv; ++i) {
            const double *x = p[a].v + 3 * i;
            size_t c = cgrid_cell(&ga, x);
            for (int64_t e = ga.start[c]; e < ga.start[c + 1]; ++e)
                seen[ga.item[e]] = 0;
        }
    }
    free(seen);
    /* sites and kept balls */
    size_t nk = 0, ns = 0;
    double *kept, *sites;
    int64_t matched = 0;
    unsigned char *kf = load_sites(s, s0, &kept, &nk, &sites, &ns, &matched);
    pgrid gs, gk;
    pgrid_build(&gs, sites, (int64_t)ns, lo, hi, R);
    pgrid_build(&gk, kept, (int64_t)nk, lo, hi, R);
    /* stratified sample */
    double V = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    double h = cbrt(V / (double)samples);
    int n[3];
    for (int k = 0; k < 3; ++k)
        n[k] = (int)ceil((hi[k] - lo[k]) / h);
    uint64_t rs = 0x9e3779b97f4a7c15ull;
    int64_t N = 0, n_out = 0, n_void = 0, n_nob = 0, N_in = 0, n_void_in = 0, n_nob_in = 0;
    for (int z = 0; z < n[2]; ++z)
        for (int y = 0; y < n[1]; ++y)
            for (int x = 0; x < n[0]; ++x) {
                double q[3];
                int ijk[3] = {x, y, z};
                for (int k = 0; k < 3; ++k) {
                    rs ^= rs << 13, rs ^= rs >> 7, rs ^= rs << 17;
                    q[k] = lo[k] + (ijk[k] + (double)(rs >> 11) * 0x1.0p-53) * h;
                }
                if (q[0] > hi[0] || q[1] > hi[1] || q[2] > hi[2]) continue;
                ++N;
                int inner = 1;
                for (int k = 0; k < 3; ++k)
                    inner &= q[k] - lo[k] >= 2 * r && hi[k] - q[k] >= 2 * r;
                N_in += inner;
                size_t c = cgrid_cell(&ga, q);
                int inside = 0;
                for (int64_t e = ga.start[c]; e < ga.start[c + 1] && !inside; ++e) {
                    const poly *g = &p[ga.item[e]];
                    if (q[0] < g->lo[0] || q[0] > g->hi[0] || q[1] < g->lo[1] || q[1] > g->hi[1] ||
                        q[2] < g->lo[2] || q[2] > g->hi[2])
                        continue;
                    inside = depth(g, q) > 0;
                }
                if (inside) continue;
                ++n_out;
                double d2;
                int64_t i = pgrid_nearest(&gs, q, &d2);
                int v = i < 0 || !kf[i];
                n_void += v;
                n_void_in += v && inner;
                int nob = pgrid_nearest(&gk, q, &d2) < 0;
                n_nob += nob;
                n_nob_in += nob && inner;
            }
    double pv = (double)n_void / (double)N, pn = (double)n_nob / (double)N;
    double pa = 1.0 - (double)n_out / (double)N;
    double m_mastic = ((double)n_out - (double)n_void) / (double)N * V * st.mastic_density;
    printf("%s: %lld aggregates (apertures %.2f s), %zu mastic balls of %zu sites (%lld "
           "matched), sample %lld points (cell %.3g mm)\n",
           name, (long long)na, t_ap, nk, ns, (long long)matched, (long long)N, h * 1e3);
    printf("  aggregate fraction %.4f (polyhedra by the sample %.4f); air voids: stats %.3f %%, "
           "true %.3f %% (+- %.3f), away from the walls %.3f %%; covered by no ball %.3f %% "
           "(away from the walls %.3f %%)\n",
           vsum / V, pa, st.air_voids_pct, 100 * pv, 100 * sqrt(pv * (1 - pv) / N),
           100.0 * (double)n_void_in / (double)N_in, 100 * pn,
           100.0 * (double)n_nob_in / (double)N_in);
    printf("  mastic ball density %.1f kg/m^3 = %.3f x the mastic's %.1f; balls' mass / true "
           "mastic mass %.3f\n",
           st.mastic_ball_density, st.mastic_ball_density / st.mastic_density, st.mastic_density,
           st.mastic_ball_density * (double)nk * 4.0 / 3.0 * 3.14159265358979 * r * r * r /
               m_mastic);
    printf("  polyhedron interpenetration: deepest vertex %.3f mm, %lld pairs deeper than 0.1 mm\n",
           pen * 1e3, (long long)pairs);
    double *w = malloc((size_t)(na + 1) * sizeof *w);
    for (int64_t a = 0; a < na; ++a)
        w[a] = p[a].volume;
    gradation(name, &d, p, na, w, m_mastic * fines_ratio(&d), d.aggregate_density, 0);
    printf("    (stats: worst coarse sieve by the stored size, whole-mix passing at %.2f mm "
           "%.2f %%)\n",
           d.coarse_limit * 1e3, st.passing_pct[4]);
    fflush(stdout);
    free(w);
    free(kf);
    free(kept);
    free(sites);
    cgrid_free(&gs.g);
    cgrid_free(&gk.g);
    cgrid_free(&ga);
    free(blo);
    free(bhi);
    polys_free(p, na);
}

/* ---------------------------------------------------------------- 2-D audit */

static void audit_plane(const char *name, const adem_specimen *src, double slab_y)
{
    adem_plane_section_def pd;
    adem_plane_section_def_init(&pd);
    pd.position = slab_y;
    adem_specimen *ps = NULL, *p0 = NULL;
    double t0 = now();
    CHECK(adem_specimen_plane_section_create(&ps, src, &pd));
    double t_sec = now() - t0;
    pd.air_voids_pct = 0;
    CHECK(adem_specimen_plane_section_create(&p0, src, &pd));
    adem_plane_section_stats pst;
    adem_specimen_stats st;
    CHECK(adem_specimen_plane_section_stats_get(&pst, ps));
    CHECK(adem_specimen_stats_get(ps, &st));
    adem_specimen_def d;
    CHECK(adem_specimen_get_def(ps, &d));
    double lo[3], hi[3];
    CHECK(adem_specimen_bounds(ps, lo, hi));
    const double r = adem_specimen_mastic_radius(ps), R = sqrt(2.0) * r, t = pst.thickness;
    int64_t na = adem_specimen_aggregate_count(ps);
    poly *p;
    int64_t nap;
    polys_load(ps, &p, &nap);
    /* polygons in (x, z) */
    double **pg = calloc((size_t)na + 1, sizeof *pg);
    int *pn = calloc((size_t)na + 1, sizeof *pn);
    double *area = calloc((size_t)na + 1, sizeof *area);
    double *blo = calloc((size_t)(na + 1) * 3, sizeof *blo),
           *bhi = calloc((size_t)(na + 1) * 3, sizeof *bhi);
    double atot = 0;
    for (int64_t a = 0; a < na; ++a) {
        int32_t nv = 0;
        CHECK(adem_specimen_get_section_polygon(ps, a, NULL, 0, &nv));
        double *v = malloc((size_t)nv * 3 * sizeof *v);
        CHECK(adem_specimen_get_section_polygon(ps, a, v, (size_t)nv, NULL));
        pg[a] = malloc((size_t)nv * 2 * sizeof *pg[a]);
        pn[a] = nv;
        blo[3 * a] = blo[3 * a + 1] = 1e300, bhi[3 * a] = bhi[3 * a + 1] = -1e300;
        blo[3 * a + 2] = bhi[3 * a + 2] = 0;
        for (int k = 0; k < nv; ++k) {
            pg[a][2 * k] = v[3 * k], pg[a][2 * k + 1] = v[3 * k + 2];
            blo[3 * a] = fmin(blo[3 * a], v[3 * k]), bhi[3 * a] = fmax(bhi[3 * a], v[3 * k]);
            blo[3 * a + 1] = fmin(blo[3 * a + 1], v[3 * k + 2]);
            bhi[3 * a + 1] = fmax(bhi[3 * a + 1], v[3 * k + 2]);
        }
        for (int k = 0; k < nv; ++k) {
            int j = (k + 1) % nv;
            area[a] += 0.5 * (pg[a][2 * k] * pg[a][2 * j + 1] - pg[a][2 * j] * pg[a][2 * k + 1]);
        }
        atot += area[a];
        free(v);
    }
    double lo2[3] = {lo[0], lo[2], -1}, hi2[3] = {hi[0], hi[2], 1};
    cgrid ga;
    cgrid_build(&ga, lo2, hi2, 3e-3, na, blo, bhi, 3);
    size_t nk = 0, ns = 0;
    double *kept, *sites;
    int64_t matched = 0;
    unsigned char *kf = load_sites(ps, p0, &kept, &nk, &sites, &ns, &matched);
    /* the points in (x, z, 0) for the grids */
    double *s2 = malloc((ns + 1) * 3 * sizeof *s2), *k2 = malloc((nk + 1) * 3 * sizeof *k2);
    for (size_t i = 0; i < ns; ++i)
        s2[3 * i] = sites[3 * i], s2[3 * i + 1] = sites[3 * i + 2], s2[3 * i + 2] = 0;
    for (size_t i = 0; i < nk; ++i)
        k2[3 * i] = kept[3 * i], k2[3 * i + 1] = kept[3 * i + 2], k2[3 * i + 2] = 0;
    pgrid gs, gk;
    pgrid_build(&gs, s2, (int64_t)ns, lo2, hi2, R);
    pgrid_build(&gk, k2, (int64_t)nk, lo2, hi2, R);
    const double h = 0.05 * r;
    int nu = (int)floor((hi[0] - lo[0]) / h), nw = (int)floor((hi[2] - lo[2]) / h);
    int64_t N = 0, n_out = 0, n_void = 0, n_nob = 0;
    for (int j = 0; j < nw; ++j)
        for (int i = 0; i < nu; ++i) {
            double q[3] = {lo[0] + (i + 0.5) * h, lo[2] + (j + 0.5) * h, 0};
            ++N;
            size_t c = cgrid_cell(&ga, q);
            int inside = 0;
            for (int64_t e = ga.start[c]; e < ga.start[c + 1] && !inside; ++e) {
                int64_t a = ga.item[e];
                const double *P = pg[a];
                int in = 1;
                for (int k = 0; k < pn[a] && in; ++k) {
                    const double *A = P + 2 * k, *B = P + 2 * ((k + 1) % pn[a]);
                    in = (B[0] - A[0]) * (q[1] - A[1]) - (B[1] - A[1]) * (q[0] - A[0]) > 0;
                }
                inside = in;
            }
            if (inside) continue;
            ++n_out;
            double d2;
            int64_t s = pgrid_nearest(&gs, q, &d2);
            n_void += s < 0 || !kf[s];
            n_nob += pgrid_nearest(&gk, q, &d2) < 0;
        }
    double A = (double)N * h * h, pv = (double)n_void / (double)N;
    printf("%s: %lld aggregates, %zu balls of %zu sites (%lld matched), made in %.2f s, "
           "raster %lld px of %.3g mm\n",
           name, (long long)na, nk, ns, (long long)matched, t_sec, (long long)N, h * 1e3);
    printf("  aggregate area fraction %.4f; air voids: stats %.3f %%, true %.3f %% (raster "
           "error ~%.3f), covered by no ball %.3f %% (stats' unfillable %.3f %%)\n",
           atot / A, pst.air_voids_pct, 100 * pv, pst.air_voids_raster_error_pct,
           100.0 * (double)n_nob / (double)N, pst.air_voids_unfillable_pct);
    double m_mastic = ((double)n_out - (double)n_void) * h * h * t * pst.mastic_density;
    printf("  mastic ball density %.1f kg/m^3 = %.3f x the mastic's; balls' mass / true mastic "
           "mass %.3f; max disk overlap of different aggregates: (separated by construction)\n",
           pst.mastic_ball_density, pst.mastic_ball_density / pst.mastic_density,
           pst.mastic_ball_density * (double)nk * 4.0 / 3.0 * 3.14159265358979 * r * r * r /
               m_mastic);
    double *w = malloc((size_t)(na + 1) * sizeof *w);
    for (int64_t a = 0; a < na; ++a)
        w[a] = area[a] * t;
    gradation(name, &d, p, na, w, m_mastic * fines_ratio(&d), d.aggregate_density, 1);
    printf("    (stats: whole-mix passing at %.2f mm %.2f %%)\n", d.coarse_limit * 1e3,
           st.passing_pct[4]);
    fflush(stdout);
    free(w);
    for (int64_t a = 0; a < na; ++a)
        free(pg[a]);
    free(pg);
    free(pn);
    free(area);
    free(blo);
    free(bhi);
    free(kf);
    free(kept);
    free(sites);
    free(s2);
    free(k2);
    cgrid_free(&gs.g);
    cgrid_free(&gk.g);
    cgrid_free(&ga);
    polys_free(p, nap);
    adem_specimen_destroy(ps);
    adem_specimen_destroy(p0);
}

static void run(const char *name, const double *box, int threads, uint64_t seed, long samples)
{
    adem_specimen_def d;
    adem_specimen_def_init(&d);
    if (box) {
        d.mould = ADEM_MOULD_BOX;
        memcpy(d.mould_size, box, sizeof d.mould_size);
    }
    d.threads = threads;
    d.seed = seed;
    adem_specimen *s = NULL, *s0 = NULL;
    double rss0 = max_rss_mb(), t0 = now();
    CHECK(adem_specimen_generate(&s, &d));
    double t1 = now(), rss1 = max_rss_mb();
    adem_specimen_stats st;
    CHECK(adem_specimen_stats_get(s, &st));
    adem_specimen_def d0 = d;
    d0.air_voids_pct = 0;
    d0.coarse_fraction = st.aggregate_fraction_target;
    CHECK(adem_specimen_generate(&s0, &d0));
    printf("== %s, seed %llu: generate %.2f s (max RSS %.0f MB before, %.0f MB after)\n", name,
           (unsigned long long)seed, t1 - t0, rss0, rss1);
    audit_3d(name, s, s0, samples);
    adem_specimen_destroy(s0);
    double lo[3], hi[3];
    CHECK(adem_specimen_bounds(s, lo, hi));
    char sec[128];
    snprintf(sec, sizeof sec, "%s, plane section y = %.0f mm", name, 0.5e3 * (lo[1] + hi[1]));
    audit_plane(sec, s, 0.5 * (lo[1] + hi[1]));
    adem_specimen_destroy(s);
}

int main(int argc, char **argv)
{
    const char *which = argc > 1 ? argv[1] : "all";
    int threads = argc > 2 ? atoi(argv[2]) : 0;
    uint64_t seed = argc > 3 ? strtoull(argv[3], NULL, 10) : 1;
    long samples = argc > 4 ? atol(argv[4]) : 1000000;
    static const double thin[3] = {0.3, 0.06, 0.05};
    if (strcmp(which, "box") == 0 || strcmp(which, "all") == 0)
        run("box 300x60x50 (wheel tracking)", thin, threads, seed, samples);
    if (strcmp(which, "slab") == 0 || strcmp(which, "all") == 0)
        run("slab 300x300x50", NULL, threads, seed, samples);
    return 0;
}
