/* Sieve size by square aperture: the smallest square hole a convex body passes through in any
 * orientation, min over passage directions n of the smallest square enclosing the body's
 * projection on the plane normal to n. The inner problem (a convex polygon, the square's
 * rotation) is solved exactly; the outer one (n on the half sphere) by a global grid and a
 * local pattern search from the best grid points. No trigonometry in the inner loop:
 * directions are unit vectors, compared by cross products. */
#include "specimen/aperture.h"

#include <asphaltdem/specimen.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/core.h"
#include "specimen/geom.h"

static double cross2(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static int cmp_xy(const void *pa, const void *pb)
{
    const double *p = pa, *q = pb;
    if (p[0] != q[0]) return p[0] < q[0] ? -1 : 1;
    return (p[1] > q[1]) - (p[1] < q[1]);
}

/* Convex hull (Andrew's monotone chain) of n points (2 doubles each, sorted in place: by an
 * insertion sort when n is small, the aggregates' case) into h (room for 4 n doubles: the stack may
 * hold a point twice on the way), counter-clockwise, collinear points dropped; returns the count (1
 * or 2 for a point or a segment). */
static int hull2(double *p, int n, double *h)
{
    if (n > 32) qsort(p, (size_t)n, 2 * sizeof *p, cmp_xy);
    for (int i = 1; i < n && n <= 32; ++i) {
        double x = p[2 * i], y = p[2 * i + 1];
        int j = i;
        while (j > 0 && (p[2 * j - 2] > x || (p[2 * j - 2] == x && p[2 * j - 1] > y))) {
            p[2 * j] = p[2 * j - 2], p[2 * j + 1] = p[2 * j - 1];
            --j;
        }
        p[2 * j] = x, p[2 * j + 1] = y;
    }
    int k = 0;
    for (int i = 0; i < n; ++i) {
        while (k >= 2 && cross2(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0)
            --k;
        h[2 * k] = p[2 * i], h[2 * k + 1] = p[2 * i + 1], ++k;
    }
    for (int i = n - 2, lo = k + 1; i >= 0; --i) {
        while (k >= lo && cross2(h + 2 * (k - 2), h + 2 * (k - 1), p + 2 * i) <= 0)
            --k;
        h[2 * k] = p[2 * i], h[2 * k + 1] = p[2 * i + 1], ++k;
    }
    if (k > 1) --k; /* the last point repeats the first */
    if (k == 2 && h[0] == h[2] && h[1] == h[3]) k = 1;
    return k;
}

/* Index of the point of h (m points, counter-clockwise) farthest along (ux, uy), starting
 * from i and walking counter-clockwise while it improves (rotating calipers: for directions
 * turning counter-clockwise the extreme point only moves on). */
static int advance(const double *h, int m, int i, double ux, double uy)
{
    double p = h[2 * i] * ux + h[2 * i + 1] * uy;
    for (int k = 0; k < m; ++k) {
        int j = i + 1 == m ? 0 : i + 1;
        double q = h[2 * j] * ux + h[2 * j + 1] * uy;
        if (!(q > p)) break;
        i = j, p = q;
    }
    return i;
}

/* Index of the point of h farthest along (ux, uy), by a full scan. */
static int farthest(const double *h, int m, double ux, double uy)
{
    int b = 0;
    double pb = h[0] * ux + h[1] * uy;
    for (int i = 1; i < m; ++i) {
        double p = h[2 * i] * ux + h[2 * i + 1] * uy;
        if (p > pb) pb = p, b = i;
    }
    return b;
}

/* Is b counter-clockwise of a (strictly)? */
static int ccw(const double *a, const double *b) { return a[0] * b[1] - a[1] * b[0] > 0; }

double adem_spc_square2(const double *pts, int n, double *work)
{
    double *p = work, *h = work + 2 * n, *dir = work + 6 * n;
    memcpy(p, pts, (size_t)n * 2 * sizeof *p);
    int m = hull2(p, n, h);
    if (m == 1) return 0.0;
    /* Breakpoints: the widths along u(theta) and u(theta + pi/2) change their extreme points
     * where u is normal to an edge; turned into the quadrant [0, pi/2) they are one set for
     * both. Sorted there by angle (insertion sort by cross products). */
    int nb = 0;
    for (int k = 0; k < m; ++k) {
        const double *a = h + 2 * k, *b = h + 2 * ((k + 1) % m);
        double x = b[1] - a[1], y = -(b[0] - a[0]), l = sqrt(x * x + y * y);
        if (!(l > 0)) continue;
        x /= l, y /= l;
        for (int q = 0; q < 4 && !(x > 0 && y >= 0); ++q) { /* a quarter turn at a time */
            double t = x;
            x = -y, y = t;
        }
        int j = nb++;
        while (j > 0 && ccw((double[2]){x, y}, dir + 2 * (j - 1))) {
            dir[2 * j] = dir[2 * j - 2], dir[2 * j + 1] = dir[2 * j - 1];
            --j;
        }
        dir[2 * j] = x, dir[2 * j + 1] = y;
    }
    if (nb == 0) return 0.0;
    dir[2 * nb] = -dir[1], dir[2 * nb + 1] = dir[0]; /* the first, a quarter turn on */
    double best = 1e300;
    int ext[4] = {-1, -1, -1, -1}; /* farthest along u, v, -u, -v (v = u turned by pi/2) */
    for (int j = 0; j < nb; ++j) {
        const double *u0 = dir + 2 * j, *u1 = dir + 2 * j + 2;
        if (!ccw(u0, u1)) continue; /* an empty interval */
        /* On (u0, u1) both widths are one sinusoid each, d1 . u and e . u (e the second width
         * vector turned by -pi/2), concave there: the larger of the two is smallest at an end
         * or where they cross. */
        double um[2] = {u0[0] + u1[0], u0[1] + u1[1]};
        double q[4][2] = {{um[0], um[1]}, {-um[1], um[0]}, {-um[0], -um[1]}, {um[1], -um[0]}};
        for (int k = 0; k < 4; ++k)
            ext[k] = ext[k] < 0 ? farthest(h, m, q[k][0], q[k][1])
                                : advance(h, m, ext[k], q[k][0], q[k][1]);
        double d1[2] = {h[2 * ext[0]] - h[2 * ext[2]], h[2 * ext[0] + 1] - h[2 * ext[2] + 1]};
        double d2[2] = {h[2 * ext[1]] - h[2 * ext[3]], h[2 * ext[1] + 1] - h[2 * ext[3] + 1]};
        double e[2] = {d2[1], -d2[0]}, g[2] = {d1[0] - e[0], d1[1] - e[1]};
        double f0 = fmax(d1[0] * u0[0] + d1[1] * u0[1], e[0] * u0[0] + e[1] * u0[1]);
        double f1 = fmax(d1[0] * u1[0] + d1[1] * u1[1], e[0] * u1[0] + e[1] * u1[1]);
        best = fmin(best, fmin(f0, f1));
        double gl = sqrt(g[0] * g[0] + g[1] * g[1]);
        if (!(gl > 0)) continue;
        double uc[2] = {-g[1] / gl, g[0] / gl}; /* normal to g: where the two are equal */
        if (uc[0] * um[0] + uc[1] * um[1] < 0) uc[0] = -uc[0], uc[1] = -uc[1];
        if (ccw(uc, u0) || ccw(u1, uc)) continue;
        best = fmin(best, d1[0] * uc[0] + d1[1] * uc[1]);
    }
    return best;
}

/* Orthonormal a, b normal to the unit vector n. */
static void basis(const double n[3], double a[3], double b[3])
{
    double ref[3] = {0, 0, 0};
    int k = fabs(n[0]) <= fabs(n[1]) ? (fabs(n[0]) <= fabs(n[2]) ? 0 : 2)
                                     : (fabs(n[1]) <= fabs(n[2]) ? 1 : 2);
    ref[k] = 1;
    a[0] = ref[1] * n[2] - ref[2] * n[1];
    a[1] = ref[2] * n[0] - ref[0] * n[2];
    a[2] = ref[0] * n[1] - ref[1] * n[0];
    double l = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    a[0] /= l, a[1] /= l, a[2] /= l;
    b[0] = n[1] * a[2] - n[2] * a[1];
    b[1] = n[2] * a[0] - n[0] * a[2];
    b[2] = n[0] * a[1] - n[1] * a[0];
}

typedef struct ap_ctx {
    const double *v;
    int nv;
    double *uv, *work;
} ap_ctx;

/* Smallest square enclosing the projection along n. */
static double along(ap_ctx *c, const double n[3])
{
    double a[3], b[3];
    basis(n, a, b);
    for (int i = 0; i < c->nv; ++i) {
        const double *x = c->v + 3 * i;
        c->uv[2 * i] = a[0] * x[0] + a[1] * x[1] + a[2] * x[2];
        c->uv[2 * i + 1] = b[0] * x[0] + b[1] * x[1] + b[2] * x[2];
    }
    return adem_spc_square2(c->uv, c->nv, c->work);
}

static void unit(double n[3])
{
    double l = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    n[0] /= l, n[1] /= l, n[2] /= l;
}

/* Pattern search on the sphere about n: ADEM_SPC_AP_DIRS directions evenly spread in its
 * tangent plane, the pattern turned by the golden angle each time the step halves (so that a
 * narrow valley between the pattern's directions is found at the next scale), steps halved
 * from h0 down to hmin rad, at most max_evals evaluations; n and *f are improved in place. */
static void refine(ap_ctx *c, double n[3], double *f, double h0, double hmin, int max_evals)
{
    double h = h0, phase = 0;
    int evals = 0;
    while (h >= hmin && evals < max_evals) {
        double a[3], b[3], bestn[3], bestf = *f;
        basis(n, a, b);
        for (int k = 0; k < ADEM_SPC_AP_DIRS; ++k, ++evals) {
            double t = phase + 2.0 * ADEM_SPC_PI * k / ADEM_SPC_AP_DIRS;
            double ca = h * cos(t), sb = h * sin(t), m[3];
            for (int j = 0; j < 3; ++j)
                m[j] = n[j] + ca * a[j] + sb * b[j];
            unit(m);
            double g = along(c, m);
            if (g < bestf) bestf = g, memcpy(bestn, m, sizeof m);
        }
        if (bestf < *f) {
            *f = bestf;
            memcpy(n, bestn, sizeof bestn);
        } else {
            h *= 0.5;
            phase += 2.399963229728653;
        }
    }
}

double adem_spc_aperture(const double *v, int nv, double *work, double n_out[3])
{
    ap_ctx c = {v, nv, work, work + 2 * nv};
    /* Global: the three axes of the body's frame (the generating axes, where boxes have their
     * optimum) and a Fibonacci grid on the half sphere. */
    double dirs[ADEM_SPC_AP_GRID + 3][3], vals[ADEM_SPC_AP_GRID + 3];
    int nd = 0;
    for (int k = 0; k < 3; ++k, ++nd) {
        dirs[nd][0] = dirs[nd][1] = dirs[nd][2] = 0;
        dirs[nd][k] = 1;
    }
    const double golden = ADEM_SPC_PI * (3.0 - sqrt(5.0));
    for (int i = 0; i < ADEM_SPC_AP_GRID; ++i, ++nd) {
        double z = 1.0 - (i + 0.5) / ADEM_SPC_AP_GRID, rho = sqrt(1.0 - z * z), phi = golden * i;
        dirs[nd][0] = rho * cos(phi), dirs[nd][1] = rho * sin(phi), dirs[nd][2] = z;
    }
    for (int i = 0; i < nd; ++i)
        vals[i] = along(&c, dirs[i]);
    /* Local: from the best grid directions at least one spacing apart. */
    const double spacing = sqrt(2.0 * ADEM_SPC_PI / ADEM_SPC_AP_GRID), cos_sep = cos(spacing);
    int start[ADEM_SPC_AP_STARTS], ns = 0;
    unsigned char used[ADEM_SPC_AP_GRID + 3] = {0};
    while (ns < ADEM_SPC_AP_STARTS) {
        int b = -1;
        for (int i = 0; i < nd; ++i)
            if (!used[i] && (b < 0 || vals[i] < vals[b])) b = i;
        if (b < 0) break;
        used[b] = 1;
        int far = 1;
        for (int k = 0; k < ns && far; ++k) {
            const double *p = dirs[start[k]], *q = dirs[b];
            far = fabs(p[0] * q[0] + p[1] * q[1] + p[2] * q[2]) < cos_sep;
        }
        if (far) start[ns++] = b;
    }
    double best = 1e300, bn[3] = {0, 0, 1};
    for (int k = 0; k < ns; ++k) {
        double n[3] = {dirs[start[k]][0], dirs[start[k]][1], dirs[start[k]][2]};
        double f = vals[start[k]];
        refine(&c, n, &f, 0.5 * spacing, ADEM_SPC_AP_HMIN, ADEM_SPC_AP_EVALS);
        if (f < best) best = f, memcpy(bn, n, sizeof bn);
    }
    if (n_out) memcpy(n_out, bn, sizeof bn);
    return best;
}

size_t adem_spc_aperture_work(int nv) { return (size_t)nv * 10 + 8; }

adem_status adem_specimen_aperture_compute(double *out, double passage[3], const double *points,
                                           size_t n_points)
{
    ADEM_CHECK_NULL(out);
    *out = NAN;
    ADEM_CHECK_NULL(points);
    if (n_points < 1 || n_points > 1000000)
        return adem_fail(ADEM_ERR_INVALID, "%s: n_points = %zu must be in [1, 1e6]", __func__,
                         n_points);
    for (size_t i = 0; i < 3 * n_points; ++i)
        if (!isfinite(points[i]))
            return adem_fail(ADEM_ERR_INVALID, "%s: points[%zu] = %g (point %zu) is not finite",
                             __func__, i, points[i], i / 3);
    double *work = adem_calloc(adem_spc_aperture_work((int)n_points), sizeof *work);
    if (!work) return ADEM_ERR_NOMEM;
    double n[3];
    *out = adem_spc_aperture(points, (int)n_points, work, n);
    if (passage) memcpy(passage, n, sizeof n);
    free(work);
    return ADEM_OK;
}
