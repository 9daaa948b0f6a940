/* Mass properties of a union of overlapping spheres.
 *
 * Without overlaps the union is the sum of the spheres (exact, parallel-axis theorem). With
 * overlaps the volume integrals are taken column by column: on a square grid of columns
 * perpendicular to z (`resolution` columns across the longest edge of the bounding box), the
 * chords of the spheres along each column centre are merged into disjoint intervals and the
 * integrals of 1, z and z^2 along them are exact; the in-plane integration is the midpoint
 * rule with the exact second moment of each cell (h^2/12 correction). */
#include "world/world_priv.h"

#include <string.h>

typedef struct interval {
    double a, b;
} interval;

static int cmp_interval(const void *p, const void *q)
{
    double a = ((const interval *)p)->a, b = ((const interval *)q)->a;
    return (a > b) - (a < b);
}

adem_status clump_mass_props(size_t n, const double *x, const double *r, int res,
                             double *volume, double cen[3], double J[9])
{
    const double pi = 3.14159265358979323846;
    int overlap = 0;
    for (size_t i = 0; i < n && !overlap; ++i)
        for (size_t j = i + 1; j < n; ++j) {
            double d2 = 0;
            for (int k = 0; k < 3; ++k) d2 += (x[3 * i + k] - x[3 * j + k]) * (x[3 * i + k] - x[3 * j + k]);
            if (d2 < (r[i] + r[j]) * (r[i] + r[j])) {
                overlap = 1;
                break;
            }
        }
    /* the column integration's work space */
    size_t *cstart = NULL, *col = NULL;
    int *range = NULL;
    interval *iv = NULL;
    /* raw moments: V, first moments S[3], second moments M[6] (xx yy zz xy xz yz) */
    double V = 0, S[3] = {0, 0, 0}, M[6] = {0, 0, 0, 0, 0, 0};
    if (!overlap) {
        for (size_t i = 0; i < n; ++i) {
            double v = 4.0 / 3.0 * pi * r[i] * r[i] * r[i];
            double own = 0.2 * v * r[i] * r[i]; /* integral of x^2 over a sphere at the origin */
            const double *c = x + 3 * i;
            V += v;
            for (int k = 0; k < 3; ++k) S[k] += v * c[k];
            M[0] += own + v * c[0] * c[0];
            M[1] += own + v * c[1] * c[1];
            M[2] += own + v * c[2] * c[2];
            M[3] += v * c[0] * c[1];
            M[4] += v * c[0] * c[2];
            M[5] += v * c[1] * c[2];
        }
    } else {
        double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) {
                if (x[3 * i + k] - r[i] < lo[k]) lo[k] = x[3 * i + k] - r[i];
                if (x[3 * i + k] + r[i] > hi[k]) hi[k] = x[3 * i + k] + r[i];
            }
        double ext = hi[0] - lo[0];
        for (int k = 1; k < 3; ++k)
            if (hi[k] - lo[k] > ext) ext = hi[k] - lo[k];
        double h = ext / res;
        int nx = (int)ceil((hi[0] - lo[0]) / h), ny = (int)ceil((hi[1] - lo[1]) / h);
        /* the pebbles that may cross each column (a range of columns per pebble, one
         * column wider than its disk), in pebble order */
        size_t ncol = (size_t)nx * ny;
        cstart = adem_calloc(ncol + 2, sizeof *cstart);
        range = adem_calloc(4 * n + 1, sizeof *range);
        iv = adem_calloc(n, sizeof *iv);
        if (!cstart || !range || !iv) goto nomem;
        for (size_t i = 0; i < n; ++i) {
            int *g = range + 4 * i;
            for (int k = 0; k < 2; ++k) {
                int c0 = (int)floor((x[3 * i + k] - r[i] - lo[k]) / h - 0.5) - 1;
                int c1 = (int)ceil((x[3 * i + k] + r[i] - lo[k]) / h - 0.5) + 1;
                int nk = k ? ny : nx;
                g[2 * k] = c0 < 0 ? 0 : c0, g[2 * k + 1] = c1 > nk - 1 ? nk - 1 : c1;
            }
            for (int ix = g[0]; ix <= g[1]; ++ix)
                for (int iy = g[2]; iy <= g[3]; ++iy) ++cstart[(size_t)ix * ny + iy + 2];
        }
        for (size_t c = 0; c < ncol; ++c) cstart[c + 2] += cstart[c + 1];
        col = adem_calloc(cstart[ncol + 1] + 1, sizeof *col);
        if (!col) goto nomem;
        for (size_t i = 0; i < n; ++i) {
            const int *g = range + 4 * i;
            for (int ix = g[0]; ix <= g[1]; ++ix)
                for (int iy = g[2]; iy <= g[3]; ++iy) col[cstart[(size_t)ix * ny + iy + 1]++] = i;
        }
        double A = h * h;
        for (int ix = 0; ix < nx; ++ix) {
            double px = lo[0] + (ix + 0.5) * h;
            for (int iy = 0; iy < ny; ++iy) {
                double py = lo[1] + (iy + 0.5) * h;
                size_t m = 0, c = (size_t)ix * ny + iy;
                for (size_t e = cstart[c]; e < cstart[c + 1]; ++e) {
                    size_t i = col[e];
                    double dx = px - x[3 * i], dy = py - x[3 * i + 1];
                    double s2 = r[i] * r[i] - dx * dx - dy * dy;
                    if (s2 <= 0) continue;
                    double s = sqrt(s2);
                    iv[m].a = x[3 * i + 2] - s, iv[m].b = x[3 * i + 2] + s;
                    ++m;
                }
                if (!m) continue;
                /* (the union, and so every sum below, does not depend on how intervals
                 * that start at the same point are ordered) */
                if (m > 24) {
                    qsort(iv, m, sizeof *iv, cmp_interval);
                } else {
                    for (size_t k = 1; k < m; ++k)
                        for (size_t q = k; q > 0 && iv[q - 1].a > iv[q].a; --q) {
                            interval t = iv[q];
                            iv[q] = iv[q - 1], iv[q - 1] = t;
                        }
                }
                double L0 = 0, L1 = 0, L2 = 0, a = iv[0].a, b = iv[0].b;
                for (size_t k = 1; k <= m; ++k) {
                    if (k < m && iv[k].a <= b) {
                        if (iv[k].b > b) b = iv[k].b;
                        continue;
                    }
                    L0 += b - a;
                    L1 += 0.5 * (b * b - a * a);
                    L2 += (b * b * b - a * a * a) / 3.0;
                    if (k < m) a = iv[k].a, b = iv[k].b;
                }
                V += A * L0;
                S[0] += A * px * L0;
                S[1] += A * py * L0;
                S[2] += A * L1;
                M[0] += A * (px * px + h * h / 12.0) * L0;
                M[1] += A * (py * py + h * h / 12.0) * L0;
                M[2] += A * L2;
                M[3] += A * px * py * L0;
                M[4] += A * px * L1;
                M[5] += A * py * L1;
            }
        }
        free(iv), free(col), free(range), free(cstart);
    }
    if (!(V > 0))
        return adem_fail(ADEM_ERR_INVALID, "the union of the pebbles has no volume on a grid of %d "
                         "columns (resolution)", res);
    for (int k = 0; k < 3; ++k) cen[k] = S[k] / V;
    /* central second moments */
    double cxx = M[0] - V * cen[0] * cen[0], cyy = M[1] - V * cen[1] * cen[1],
           czz = M[2] - V * cen[2] * cen[2];
    double cxy = M[3] - V * cen[0] * cen[1], cxz = M[4] - V * cen[0] * cen[2],
           cyz = M[5] - V * cen[1] * cen[2];
    J[0] = cyy + czz, J[4] = cxx + czz, J[8] = cxx + cyy;
    J[1] = J[3] = -cxy;
    J[2] = J[6] = -cxz;
    J[5] = J[7] = -cyz;
    *volume = V;
    return ADEM_OK;
nomem:
    free(iv), free(col), free(range), free(cstart);
    return ADEM_ERR_NOMEM;
}
