#include "specimen/geom.h"

#include <math.h>
#include <string.h>

static void sub3(const double *a, const double *b, double *o)
{
    o[0] = a[0] - b[0], o[1] = a[1] - b[1], o[2] = a[2] - b[2];
}
static void cross3(const double *a, const double *b, double *o)
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}
static double dot3(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

typedef struct hull_face {
    int32_t v[3];
    double n[3], d;
} hull_face;

static void face_plane(const double *pts, hull_face *f)
{
    double e1[3], e2[3];
    const double *a = pts + 3 * f->v[0], *b = pts + 3 * f->v[1], *c = pts + 3 * f->v[2];
    sub3(b, a, e1);
    sub3(c, a, e2);
    cross3(e1, e2, f->n);
    double l = sqrt(dot3(f->n, f->n));
    if (l > 0) f->n[0] /= l, f->n[1] /= l, f->n[2] /= l;
    f->d = dot3(f->n, a);
}

int adem_spc_hull(const double *pts, int n, int32_t *faces, double eps)
{
    enum { MAXN = 256, MAXF = 2 * MAXN };
    if (n < 4 || n > MAXN) return -1;
    hull_face F[MAXF], G[MAXF];
    unsigned char mark[MAXN * MAXN];
    unsigned char vis[MAXF];
    /* Initial tetrahedron from extreme points. */
    int i0 = 0, i1 = -1, i2 = -1, i3 = -1;
    double best = 0;
    for (int i = 1; i < n; ++i) {
        double d[3];
        sub3(pts + 3 * i, pts, d);
        double s = dot3(d, d);
        if (s > best) best = s, i1 = i;
    }
    if (i1 < 0 || best <= eps * eps) return -1;
    double e[3];
    sub3(pts + 3 * i1, pts, e);
    best = 0;
    for (int i = 1; i < n; ++i) {
        double d[3], c[3];
        sub3(pts + 3 * i, pts, d);
        cross3(e, d, c);
        double s = dot3(c, c);
        if (s > best) best = s, i2 = i;
    }
    if (i2 < 0 || best <= eps * eps * dot3(e, e)) return -1;
    double e2[3], nrm[3];
    sub3(pts + 3 * i2, pts, e2);
    cross3(e, e2, nrm);
    double nl = sqrt(dot3(nrm, nrm));
    best = 0;
    double sgn = 0;
    for (int i = 1; i < n; ++i) {
        double d[3];
        sub3(pts + 3 * i, pts, d);
        double s = dot3(nrm, d) / nl;
        if (fabs(s) > best) best = fabs(s), i3 = i, sgn = s;
    }
    if (i3 < 0 || best <= eps) return -1;
    if (sgn < 0) {
        int t = i1;
        i1 = i2;
        i2 = t;
    }
    int nf = 4;
    int init[4][3] = {{i0, i2, i1}, {i0, i1, i3}, {i1, i2, i3}, {i0, i3, i2}};
    for (int k = 0; k < 4; ++k) {
        memcpy(F[k].v, init[k], sizeof F[k].v);
        face_plane(pts, &F[k]);
    }
    memset(mark, 0, (size_t)n * (size_t)n);
    for (int p = 0; p < n; ++p) {
        if (p == i0 || p == i1 || p == i2 || p == i3) continue;
        const double *x = pts + 3 * p;
        int nvis = 0;
        for (int k = 0; k < nf; ++k) {
            vis[k] = dot3(F[k].n, x) - F[k].d > eps;
            nvis += vis[k];
        }
        if (!nvis) continue;
        for (int k = 0; k < nf; ++k)
            if (vis[k])
                for (int j = 0; j < 3; ++j)
                    mark[F[k].v[j] * n + F[k].v[(j + 1) % 3]] = 1;
        int ng = 0;
        for (int k = 0; k < nf; ++k)
            if (!vis[k]) G[ng++] = F[k];
        for (int k = 0; k < nf; ++k) {
            if (!vis[k]) continue;
            for (int j = 0; j < 3; ++j) {
                int a = F[k].v[j], b = F[k].v[(j + 1) % 3];
                if (mark[b * n + a]) continue; /* interior edge of the visible region */
                if (ng >= MAXF) return -1;
                G[ng].v[0] = a, G[ng].v[1] = b, G[ng].v[2] = p;
                face_plane(pts, &G[ng]);
                ++ng;
            }
        }
        for (int k = 0; k < nf; ++k)
            if (vis[k])
                for (int j = 0; j < 3; ++j)
                    mark[F[k].v[j] * n + F[k].v[(j + 1) % 3]] = 0;
        memcpy(F, G, (size_t)ng * sizeof *G);
        nf = ng;
    }
    for (int k = 0; k < nf; ++k)
        memcpy(faces + 3 * k, F[k].v, sizeof F[k].v);
    return nf;
}

void adem_spc_mesh_mass(const double *v, const int32_t *f, int nf, double *vol, double c[3],
                        double S[9])
{
    /* Signed tetrahedra from the first vertex (better conditioned than the origin):
     * integral over a tetrahedron (0, a, b, c) of x x^T = V/20 (sum p p^T + s s^T). */
    const double *o = v + 3 * f[0];
    double V = 0, m1[3] = {0, 0, 0}, m2[9] = {0};
    for (int k = 0; k < nf; ++k) {
        double a[3], b[3], cc[3], x[3];
        sub3(v + 3 * f[3 * k], o, a);
        sub3(v + 3 * f[3 * k + 1], o, b);
        sub3(v + 3 * f[3 * k + 2], o, cc);
        cross3(b, cc, x);
        double t = dot3(a, x) / 6.0;
        V += t;
        double s[3] = {a[0] + b[0] + cc[0], a[1] + b[1] + cc[1], a[2] + b[2] + cc[2]};
        for (int i = 0; i < 3; ++i) {
            m1[i] += t * s[i] / 4.0;
            for (int j = 0; j < 3; ++j)
                m2[3 * i + j] +=
                    t / 20.0 * (a[i] * a[j] + b[i] * b[j] + cc[i] * cc[j] + s[i] * s[j]);
        }
    }
    *vol = V;
    double cl[3];
    for (int i = 0; i < 3; ++i)
        cl[i] = V != 0 ? m1[i] / V : 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            S[3 * i + j] = m2[3 * i + j] - V * cl[i] * cl[j];
    for (int i = 0; i < 3; ++i)
        c[i] = cl[i] + o[i];
}

double adem_spc_mesh_area(const double *v, const int32_t *f, int nf)
{
    double A = 0;
    for (int k = 0; k < nf; ++k) {
        double e1[3], e2[3], x[3];
        sub3(v + 3 * f[3 * k + 1], v + 3 * f[3 * k], e1);
        sub3(v + 3 * f[3 * k + 2], v + 3 * f[3 * k], e2);
        cross3(e1, e2, x);
        A += 0.5 * sqrt(dot3(x, x));
    }
    return A;
}

double adem_spc_mesh_clip_volume(const double *v, const int32_t *f, int nf, const double normal[3],
                                 double offset)
{
    /* The cut face lies in the plane; taking the apex q on it makes its contribution zero,
     * so the clipped triangles alone give the volume by the divergence theorem. */
    double q[3] = {normal[0] * offset, normal[1] * offset, normal[2] * offset};
    double V = 0;
    for (int k = 0; k < nf; ++k) {
        double in[3][3], out[4][3];
        double s[3];
        for (int j = 0; j < 3; ++j) {
            memcpy(in[j], v + 3 * f[3 * k + j], sizeof in[j]);
            s[j] = dot3(normal, in[j]) - offset;
        }
        int no = 0;
        for (int j = 0; j < 3; ++j) {
            int jn = (j + 1) % 3;
            if (s[j] <= 0) memcpy(out[no++], in[j], sizeof in[j]);
            if ((s[j] <= 0) != (s[jn] <= 0)) {
                double t = s[j] / (s[j] - s[jn]);
                for (int i = 0; i < 3; ++i)
                    out[no][i] = in[j][i] + t * (in[jn][i] - in[j][i]);
                ++no;
            }
        }
        for (int j = 1; j + 1 < no; ++j) {
            double a[3], b[3], c[3], x[3];
            sub3(out[0], q, a);
            sub3(out[j], q, b);
            sub3(out[j + 1], q, c);
            cross3(b, c, x);
            V += dot3(a, x) / 6.0;
        }
    }
    return V;
}

void adem_spc_sym3_eigen(const double A[9], double w[3], double V[9])
{
    double a[3][3];
    double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            a[i][j] = 0.5 * (A[3 * i + j] + A[3 * j + i]);
    for (int sweep = 0; sweep < 50; ++sweep) {
        double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
        double diag = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
        if (off <= 1e-15 * diag || off == 0) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                if (a[p][q] == 0) continue;
                double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                double c = 1 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 3; ++k) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    double vkp = v[k][p], vkq = v[k][q];
                    v[k][p] = c * vkp - s * vkq;
                    v[k][q] = s * vkp + c * vkq;
                }
            }
    }
    int idx[3] = {0, 1, 2};
    for (int i = 0; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j)
            if (a[idx[j]][idx[j]] < a[idx[i]][idx[i]]) {
                int t = idx[i];
                idx[i] = idx[j];
                idx[j] = t;
            }
    for (int i = 0; i < 3; ++i) {
        w[i] = a[idx[i]][idx[i]];
        for (int k = 0; k < 3; ++k)
            V[3 * k + i] = v[k][idx[i]];
    }
}

void adem_spc_mesh_planes(const double *v, const int32_t *f, int nf, double *planes)
{
    for (int k = 0; k < nf; ++k) {
        hull_face h;
        memcpy(h.v, f + 3 * k, sizeof h.v);
        face_plane(v, &h);
        planes[4 * k] = h.n[0], planes[4 * k + 1] = h.n[1], planes[4 * k + 2] = h.n[2];
        planes[4 * k + 3] = h.d;
    }
}

double adem_spc_ellipsoid_area(double a, double b, double c)
{
    const double p = 1.6075;
    double ap = pow(a, p), bp = pow(b, p), cp = pow(c, p);
    return 4.0 * ADEM_SPC_PI * pow((ap * bp + ap * cp + bp * cp) / 3.0, 1.0 / p);
}
