/* The wheel's rubber tuned on the frozen specimen surface: see rubber.h. */
#include "analysis/rubber.h"

#include <math.h>
#include <stdlib.h>

#include "core/core.h"

/* deepest sinking tried below the first touch, m: far beyond a rubber's ~1 mm */
#define SINK_CAP 0.02

typedef struct cand {
    double dx, z, reach; /* x offset from the axle, height, R + r */
} cand;

typedef struct prepared {
    cand *c;      /* candidates of every position, concatenated */
    size_t *off;  /* position p's candidates are c[off[p] .. off[p + 1]) */
    double *h0;   /* axle height of the first touch at each position */
    int np;
    double R;
} prepared;

static void prepared_free(prepared *p) { free(p->c), free(p->off), free(p->h0); }

static int cmp_x(const void *a, const void *b)
{
    double u = **(const double *const *)a, v = **(const double *const *)b;
    return (u > v) - (u < v);
}

static adem_status prepare(prepared *P, const rubber_surface *s)
{
    P->c = NULL, P->off = NULL, P->h0 = NULL, P->np = 0, P->R = s->radius;
    const double R = s->radius;
    double rmax = 0.0;
    size_t nb = 0;
    const double **band = malloc((s->n ? s->n : 1) * sizeof *band);
    if (!band) return ADEM_ERR_NOMEM;
    for (size_t i = 0; i < s->n; ++i) {
        const double *x = s->x + 3 * i;
        if (fabs(x[1] - s->y_centre) > s->half_width) continue;
        if (x[0] < s->x_from - R - s->r[i] || x[0] > s->x_to + R + s->r[i]) continue;
        band[nb++] = x; /* sorted by x below; r found from the pointer */
        if (s->r[i] > rmax) rmax = s->r[i];
    }
    qsort(band, nb, sizeof *band, cmp_x);
    const int np = s->samples;
    P->off = malloc(((size_t)np + 1) * sizeof *P->off);
    P->h0 = malloc((size_t)np * sizeof *P->h0);
    size_t cap = 64, nc = 0;
    P->c = malloc(cap * sizeof *P->c);
    if (!P->off || !P->h0 || !P->c) {
        free(band);
        return ADEM_ERR_NOMEM;
    }
    size_t first = 0;
    for (int p = 0; p < np; ++p) {
        double xa = np == 1 ? 0.5 * (s->x_from + s->x_to)
                            : s->x_from + (s->x_to - s->x_from) * p / (double)(np - 1);
        P->off[p] = nc;
        while (first < nb && band[first][0] < xa - R - rmax) ++first;
        double h0 = -INFINITY;
        size_t q0 = nc;
        for (size_t q = first; q < nb && band[q][0] <= xa + R + rmax; ++q) {
            size_t i = (size_t)(band[q] - s->x) / 3;
            double reach = R + s->r[i], dx = band[q][0] - xa;
            if (fabs(dx) >= reach) continue;
            double top = band[q][2] + sqrt(reach * reach - dx * dx);
            if (top > h0) h0 = top;
            if (nc == cap) {
                cap *= 2;
                cand *c = realloc(P->c, cap * sizeof *c);
                if (!c) {
                    free(band);
                    return ADEM_ERR_NOMEM;
                }
                P->c = c;
            }
            P->c[nc++] = (cand){dx, band[q][2], reach};
        }
        /* keep those the wheel can reach within SINK_CAP of its first touch */
        size_t keep = q0;
        for (size_t q = q0; q < nc; ++q) {
            double dz = P->c[q].z - (h0 - SINK_CAP);
            if (sqrt(P->c[q].dx * P->c[q].dx + dz * dz) < P->c[q].reach) P->c[keep++] = P->c[q];
        }
        nc = keep;
        P->h0[p] = h0;
    }
    P->off[np] = nc;
    P->np = np;
    free(band);
    return ADEM_OK;
}

/* Sum of overlaps and the contacts' extent along x with the axle e below its first touch. */
static double overlap_sum(const prepared *P, int p, double e, double *extent)
{
    double h = P->h0[p] - e, sum = 0.0, a = INFINITY, b = -INFINITY;
    for (size_t q = P->off[p]; q < P->off[p + 1]; ++q) {
        const cand *c = &P->c[q];
        double dz = c->z - h, d = sqrt(c->dx * c->dx + dz * dz), delta = c->reach - d;
        if (delta <= 0.0) continue;
        sum += delta;
        if (extent) {
            /* the contact point: on the line from the axle to the centre, delta / 2 inside the
             * wheel's surface (the midpoint of the overlap, as the wall contacts report it) */
            double xp = d > 0.0 ? c->dx * (P->R - 0.5 * delta) / d : 0.0;
            if (xp < a) a = xp;
            if (xp > b) b = xp;
        }
    }
    if (extent) *extent = b >= a ? b - a : 0.0;
    return sum;
}

static void evaluate(rubber_fit *out, const prepared *P, double load, double k)
{
    double target = load / k, s1 = 0.0, s2 = 0.0, sink = 0.0;
    out->stiffness = k, out->patch_min = INFINITY, out->patch_max = 0.0, out->positions = 0;
    for (int p = 0; p < P->np; ++p) {
        if (P->off[p + 1] == P->off[p]) continue;
        double lo = 0.0, hi = 1e-4;
        while (hi < SINK_CAP && overlap_sum(P, p, hi, NULL) < target) lo = hi, hi *= 2.0;
        if (hi > SINK_CAP) hi = SINK_CAP;
        for (int it = 0; it < 48 && hi - lo > 1e-12; ++it) {
            double mid = 0.5 * (lo + hi);
            if (overlap_sum(P, p, mid, NULL) < target) lo = mid;
            else hi = mid;
        }
        double ext = 0.0;
        overlap_sum(P, p, hi, &ext);
        s1 += ext, s2 += ext * ext, sink += hi;
        if (ext < out->patch_min) out->patch_min = ext;
        if (ext > out->patch_max) out->patch_max = ext;
        out->positions++;
    }
    int n = out->positions;
    out->patch_mean = n ? s1 / n : 0.0;
    out->patch_sd = n > 1 ? sqrt(fmax(0.0, (s2 - s1 * s1 / n) / (n - 1))) : 0.0;
    out->sink_mean = n ? sink / n : 0.0;
}

adem_status rubber_patch_at(rubber_fit *out, const rubber_surface *s, double k)
{
    prepared P;
    adem_status st = prepare(&P, s);
    if (!st) evaluate(out, &P, s->load, k);
    prepared_free(&P);
    return st;
}

adem_status rubber_fit_compute(rubber_fit *out, const rubber_surface *s, double patch)
{
    prepared P;
    adem_status st = prepare(&P, s);
    if (st) {
        prepared_free(&P);
        return st;
    }
    rubber_fit lo, hi;
    double klo = 1e-3, khi = 1e12;
    evaluate(&lo, &P, s->load, klo);
    evaluate(&hi, &P, s->load, khi);
    if (lo.positions == 0 || lo.patch_mean < patch || hi.patch_mean > patch) {
        prepared_free(&P);
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "adem_wheel_tracking_create: no rubber stiffness in [%g, %g] N/m makes "
                         "a %g mm patch on the surface (%d positions under the wheel; patch "
                         "%g .. %g mm)",
                         klo, khi, 1e3 * patch, lo.positions, 1e3 * hi.patch_mean,
                         1e3 * lo.patch_mean);
    }
    /* the mean patch falls as k rises: bisection on log k to a relative 1e-6 */
    while (khi / klo > 1.0 + 1e-6) {
        double km = sqrt(klo * khi);
        rubber_fit m;
        evaluate(&m, &P, s->load, km);
        if (m.patch_mean > patch) klo = km, lo = m;
        else khi = km, hi = m;
    }
    /* the side nearer the target (the mean patch is a fine staircase in k) */
    *out = fabs(lo.patch_mean - patch) < fabs(hi.patch_mean - patch) ? lo : hi;
    prepared_free(&P);
    return ADEM_OK;
}
