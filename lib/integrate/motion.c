#include "integrate/motion.h"

#include <string.h>

#include "core/omp.h"
#include "core/vec.h"

void motion_ws_free(motion_ws *ws)
{
    free(ws->im), free(ws->ii), free(ws->cim), free(ws->cis), free(ws->calt), free(ws->calt_n);
    adem_tslots_free(&ws->red);
    memset(ws, 0, sizeof *ws);
}

static inline double damp(double f, double v, double alpha)
{
    /* PFC local damping: F - alpha |F| sign(v) */
    return v > 0.0 ? f - alpha * fabs(f) : (v < 0.0 ? f + alpha * fabs(f) : f);
}

static double kfloor_of(const motion_params *p, int32_t mat, double r)
{
    return p->kfloor ? p->kfloor(p->kfloor_ctx, mat, r) : 0.0;
}

static adem_status diagnose(const adem_store *s, const motion_ws *ws, const motion_params *p,
                            int64_t step);

/* The instability check of one body. An unstable mode of the explicit step (omega dt > 2 for
 * the body's contacts: the amplification lambda of Verlet is then real and below -1) reverses
 * the body's force (or torque) at every step and multiplies it by |lambda|; a motion the step
 * resolves reverses it at most every other step, and even a stable mode at the very limit
 * (omega dt = 2 cos(eps / 2): its samples follow an envelope |cos(eps k)| over the steps k)
 * grows for at most pi / (2 eps) steps in a row, so MOTION_ALT_STEPS = 16 steps in a row needs
 * omega dt > 1.9976, beyond any mode the step resolves. The check follows the force's and the
 * torque's projections on fixed directions u (two scalars a body: a mode's force keeps its
 * direction, and a direction is orthogonal to it only by accident; plane mode gives the
 * components it drops the weight 0, as they do not move the body), before local damping:
 * h holds the last step's two projections, n the steps in a row in which one of them reversed
 * and grew. Returns 1 at MOTION_ALT_STEPS. */
typedef struct alt_dirs {
    double f[3], t[3];
} alt_dirs;

static alt_dirs alt_dirs_of(int plane)
{
    alt_dirs u = {{1.0, 0.7548776662, 0.5698402910}, {0.5698402910, 1.0, 0.7548776662}};
    if (plane) {
        const int a = plane - 1;
        u.f[a] = 0.0;
        u.t[(a + 1) % 3] = u.t[(a + 2) % 3] = 0.0;
    }
    return u;
}

static inline int alt_check(double *restrict h, uint8_t *restrict n, const alt_dirs *u,
                            double f0, double f1, double f2, double t0, double t1, double t2)
{
    const double pf = u->f[0] * f0 + u->f[1] * f1 + u->f[2] * f2;
    const double pt = u->t[0] * t0 + u->t[1] * t1 + u->t[2] * t2;
    const double hf = h[0], ht = h[1];
    /* reversed and grown: p h < 0 and |p| > |h|, that is h (p + h) < 0 */
    const unsigned grew = (unsigned)(hf * (pf + hf) < 0.0) | (unsigned)(ht * (pt + ht) < 0.0);
    const unsigned c = grew * (*n + (*n < 255u));
    *n = (uint8_t)c;
    h[0] = pf, h[1] = pt;
    return c >= MOTION_ALT_STEPS;
}

/* How far a sphere drifting at the largest squared speed vv moves in one step: dt |v|, the
 * margin covering the rounding of the drift. */
static double drift_of(const motion_params *p, double vv)
{
    return p->dt * sqrt(vv) * (1.0 + 1e-12);
}

/* One exact rotation of the body about principal axis k by the angle h Lb[k] / I[k]. */
static inline void rot_axis(double *q, double *Lb, const double *I, int k, double h)
{
    double phi = h * Lb[k] / I[k];
    int i = (k + 1) % 3, j = (k + 2) % 3;
    double c = cos(phi), sn = sin(phi);
    double li = Lb[i], lj = Lb[j];
    Lb[i] = c * li + sn * lj;
    Lb[j] = -sn * li + c * lj;
    double dq[4] = {cos(0.5 * phi), 0, 0, 0};
    dq[1 + k] = sin(0.5 * phi);
    double nq[4];
    quat_mul(q, dq, nq);
    for (int m = 0; m < 4; ++m) q[m] = nq[m];
}

/* A clump's moment of inertia about world axis a: sum_k R[a][k]^2 I_k, times the scale of
 * density scaling (constant under rotation about a). */
static inline double moment_about(const double *q, const double *I, double scale, int a)
{
    double R[9];
    quat_to_mat(q, R);
    const double *r = R + 3 * a;
    return (r[0] * r[0] * I[0] + r[1] * r[1] * I[1] + r[2] * r[2] * I[2]) * scale;
}

/* Plane mode: one exact rotation of q about world axis a by the angle phi (the quaternion
 * left-multiplied). */
static inline void rot_world_axis(double *q, int a, double phi)
{
    double dq[4] = {cos(0.5 * phi), 0, 0, 0}, nq[4];
    dq[1 + a] = sin(0.5 * phi);
    quat_mul(dq, q, nq);
    for (int m = 0; m < 4; ++m) q[m] = nq[m];
    quat_normalize(q);
}

/* First half kick and drift of clump c (its pebbles follow); returns m, or the largest
 * squared displacement of its pebbles from x0 if larger (x0 may be NULL). */
static double half_clump(adem_store *s, const motion_ws *ws, const motion_params *p, size_t c,
                         const double *x0, double m)
{
    const double dt = p->dt, hdt = 0.5 * dt;
    double *X = s->cx + 3 * c, *V = s->cv + 3 * c, *L = s->cL + 3 * c;
    const double *F = s->cf + 3 * c, *T = s->ct + 3 * c;
    double im = ws->cim[c];
    for (int k = 0; k < 3; ++k) {
        V[k] += hdt * F[k] * im;
        X[k] += dt * V[k];
    }
    if (!s->cfixed[c] && p->plane) {
        /* plane mode: rotation about the fixed world axis a (T and L across it are 0) */
        const int a = p->plane - 1;
        L[a] += hdt * T[a];
        double wa = L[a] / moment_about(s->cq + 4 * c, s->cI + 3 * c, ws->cis[c], a);
        rot_world_axis(s->cq + 4 * c, a, dt * wa);
        double *w = s->cw + 3 * c;
        w[0] = w[1] = w[2] = 0.0;
        w[a] = wa;
    } else if (!s->cfixed[c]) {
        for (int k = 0; k < 3; ++k) L[k] += hdt * T[k];
        double I[3];
        for (int k = 0; k < 3; ++k) I[k] = s->cI[3 * c + k] * ws->cis[c];
        double *q = s->cq + 4 * c, R[9], Lb[3];
        quat_to_mat(q, R);
        mat_tvec(R, L, Lb);
        /* symmetric splitting of the free rotation: x/2 y/2 z y/2 x/2 */
        rot_axis(q, Lb, I, 0, hdt);
        rot_axis(q, Lb, I, 1, hdt);
        rot_axis(q, Lb, I, 2, dt);
        rot_axis(q, Lb, I, 1, hdt);
        rot_axis(q, Lb, I, 0, hdt);
        quat_normalize(q);
        /* angular velocity from the (unchanged) world angular momentum */
        quat_to_mat(q, R);
        mat_tvec(R, L, Lb);
        for (int k = 0; k < 3; ++k) Lb[k] /= I[k];
        mat_vec(R, Lb, s->cw + 3 * c);
    }
    store_clump_update_pebbles(s, c);
    if (x0)
        for (size_t q = s->peb_start[c]; q < s->peb_start[c + 1]; ++q) {
            size_t i = s->peb_idx[q];
            double d2 = 0.0;
            for (int k = 0; k < 3; ++k)
                d2 += (s->x[3 * i + k] - x0[3 * i + k]) * (s->x[3 * i + k] - x0[3 * i + k]);
            if (!(d2 <= m)) m = d2;
        }
    return m;
}

/* The per-thread part of motion_finish_forces (motion_finish_team): the spheres of part pt
 * of the thread's range, then (last) the clumps. */
ADEM_HOT_CLONES static void finish_part(motion_finish_job *job, const adem_part *pt, int first,
                                        int last)
{
    double *slot = adem_tslot(&job->ws->red, adem_omp_thread());
    if (first) slot[0] = slot[1] = slot[2] = 0.0; /* this thread's parts combine into it */
    if (!last && pt && pt->mode == ADEM_PART_ONLY && pt->n == 0) return;
    adem_store *s = job->s;
    motion_ws *ws = job->ws;
    const motion_params *p = job->p;
    const int kick = job->kick;
    size_t ns = s->ns, nc = s->nc;
    const double g0 = p->gravity[0], g1 = p->gravity[1], g2 = p->gravity[2];
    const double alpha = p->alpha;
    const double *ext = s->bext;
    const int scale = p->density_scaling;
    const int plane = p->plane;
    const double tau2 = scale ? (p->dt / p->safety) * (p->dt / p->safety) : 0.0;
    const double mmin = p->min_mass;
    const double hdt = 0.5 * p->dt, dt2 = p->dt * p->dt;
    const double vmax2 = p->max_speed * p->max_speed;
    const uint8_t *restrict NB = s->near;
    double *restrict ALT = s->alt;
    uint8_t *restrict ALTN = s->alt_n;
    const alt_dirs U = alt_dirs_of(plane);
    /* the next step's first half in the same pass (motion_finish_job.half): then the
     * totals go into registers only, and f and t are left zero for the next force
     * evaluation (store.f_zero), which would clear them first */
    const int half = kick && job->half;
    const double dt = p->dt;
    const double *x0 = job->x0;
    double mv = 0.0, mp = 0.0; /* largest squared drift speed, pebble displacement */
    int bad = 0;
    {
        double *restrict Xs = s->x;
        /* restrict copies: the stores below cannot alias the arrays they read */
        double *restrict Fo = s->f, *restrict To = s->t, *restrict Vs = s->v, *restrict Ws = s->w;
        double *restrict IM = ws->im, *restrict II = ws->ii;
        const double *restrict Md = s->m_dyn, *restrict Rad = s->r;
        const double *restrict Im0 = s->inv_m, *restrict Ii0 = s->inv_i;
        const int32_t *restrict Cl = s->clump;
        const int tid = adem_omp_thread(), nth = adem_omp_nthreads();
        size_t s0, s1;
        adem_split_range(p->split, ns, tid, nth, &s0, &s1);
        double t_start = adem_omp_time();
        adem_part_cursor cur = adem_part_begin(s0, s1);
        size_t r0, r1;
        while (adem_part_next(pt, &cur, &r0, &r1)) {
            for (size_t i = r0; i < r1; ++i) {
                double *f = Fo + 3 * i, *t = To + 3 * i, *v = Vs + 3 * i, *w = Ws + 3 * i;
                double m = Md[i];
                if (Cl[i] >= 0) { /* pebbles: summed into their clump below */
                    if (scale) IM[i] = II[i] = 0.0;
                    continue;
                }
                double f0 = f[0] + m * g0, f1 = f[1] + m * g1, f2 = f[2] + m * g2;
                double t0 = t[0], t1 = t[1], t2 = t[2];
                if (ext && m > 0.0) {
                    const double *e = ext + 6 * s->body[i];
                    f0 += e[0], f1 += e[1], f2 += e[2], t0 += e[3], t1 += e[4], t2 += e[5];
                }
                const int grow = kick && m > 0.0 &&
                                 alt_check(ALT + 2 * i, ALTN + i, &U, f0, f1, f2, t0, t1, t2);
                if (alpha > 0.0) {
                    f0 = damp(f0, v[0], alpha), f1 = damp(f1, v[1], alpha);
                    f2 = damp(f2, v[2], alpha);
                    t0 = damp(t0, w[0], alpha), t1 = damp(t1, w[1], alpha);
                    t2 = damp(t2, w[2], alpha);
                }
                if (plane) {
                    /* plane mode: no force along the axis, no torque across it */
                    if (plane == 1)
                        f0 = 0.0, t1 = t2 = 0.0;
                    else if (plane == 2)
                        f1 = 0.0, t0 = t2 = 0.0;
                    else
                        f2 = 0.0, t0 = t1 = 0.0;
                }
                double im, ii;
                if (scale && m > 0.0) {
                    if (scale == MOTION_SCALE_MIN_MASS) {
                        im = Im0[i], ii = Ii0[i];
                        if (m < mmin) im = 1.0 / mmin, ii *= m / mmin;
                    } else {
                        double K = s->kstiff[i], kf = kfloor_of(p, s->mat[i], Rad[i]);
                        if (K < kf) K = kf;
                        double ms = K * tau2, r = Rad[i];
                        im = 1.0 / ms;
                        ii = 1.0 / (ms * r * r); /* rotational stiffness ~ K r^2 */
                        if (scale == ADEM_DENSITY_SCALING_RAISE) { /* never below the true */
                            if (!(ms > m)) im = Im0[i];
                            if (!(ii < Ii0[i])) ii = Ii0[i];
                        }
                    }
                } else {
                    im = Im0[i], ii = Ii0[i];
                }
                /* without density scaling the kicks read inv_m and inv_i themselves */
                if (scale) IM[i] = im, II[i] = ii;
                int b = 0;
                if (kick) {
                    /* second half kick, fused with the force completion (one pass) */
                    double v0 = v[0] + hdt * f0 * im, v1 = v[1] + hdt * f1 * im,
                           v2 = v[2] + hdt * f2 * im;
                    double w0 = w[0] + hdt * t0 * ii, w1 = w[1] + hdt * t1 * ii,
                           w2 = w[2] + hdt * t2 * ii;
                    v[0] = v0, v[1] = v1, v[2] = v2, w[0] = w0, w[1] = w1, w[2] = w2;
                    double vv = v0 * v0 + v1 * v1 + v2 * v2, ww = w0 * w0 + w1 * w1 + w2 * w2;
                    /* unstable: faster than max_speed, or, with neighbours, moving more than half
                     * its radius in one step (no contact is resolved there), or not finite (NaN
                     * fails every comparison) */
                    double r = Rad[i];
                    int near = NB && NB[i];
                    int fast = !(vv <= vmax2), jump = near && !(vv * dt2 <= 0.25 * r * r);
                    b = fast | jump | !(ww < INFINITY) | grow;
                    bad |= b;
                    if (half && !b) {
                        /* as motion_first_half, operation for operation */
                        double u0 = v0 + hdt * f0 * im, u1 = v1 + hdt * f1 * im,
                               u2 = v2 + hdt * f2 * im;
                        v[0] = u0, v[1] = u1, v[2] = u2;
                        w[0] = w0 + hdt * t0 * ii, w[1] = w1 + hdt * t1 * ii;
                        w[2] = w2 + hdt * t2 * ii;
                        double *x = Xs + 3 * i;
                        x[0] += dt * u0, x[1] += dt * u1, x[2] += dt * u2;
                        double uu = u0 * u0 + u1 * u1 + u2 * u2;
                        if (!(uu <= mv)) mv = uu;
                    }
                }
                if (half && !b) /* (a body found unstable keeps its totals for diagnose) */
                    f[0] = f[1] = f[2] = t[0] = t[1] = t[2] = 0.0;
                else
                    f[0] = f0, f[1] = f1, f[2] = f2, t[0] = t0, t[1] = t1, t[2] = t2;
            }
        }
        /* each thread times its share: the split follows the threads' speeds */
        adem_split_add(p->split, tid, nth, adem_omp_time() - t_start);
        /* the clumps read what the pebbles got from the pair and wall forces (the loop above
         * does not touch them): all threads must be done with those, which the caller may
         * have computed in the same team; the end of the region is a barrier */
        if (!last) nc = 0;
        if (nc) {
#pragma omp barrier
        }
#pragma omp for schedule(static) nowait
        for (size_t c = 0; c < nc; ++c) {
            double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, K = 0.0;
            const double *X = s->cx + 3 * c;
            for (size_t q = s->peb_start[c]; q < s->peb_start[c + 1]; ++q) {
                size_t i = s->peb_idx[q];
                const double *fp = s->f + 3 * i;
                double a[3] = {s->x[3 * i] - X[0], s->x[3 * i + 1] - X[1], s->x[3 * i + 2] - X[2]};
                double axf[3];
                v3_cross(a, fp, axf);
                for (int k = 0; k < 3; ++k) {
                    F[k] += fp[k];
                    T[k] += s->t[3 * i + k] + axf[k];
                }
                K += s->kstiff[i];
                if (half) /* (read: the clump's totals are in cf and ct) */
                    for (int k = 0; k < 3; ++k) s->f[3 * i + k] = s->t[3 * i + k] = 0.0;
            }
            double M = s->cm[c];
            if (!s->cfixed[c]) {
                F[0] += M * g0, F[1] += M * g1, F[2] += M * g2;
                if (ext) {
                    const double *e = ext + 6 * s->cbody[c];
                    for (int k = 0; k < 3; ++k) F[k] += e[k], T[k] += e[3 + k];
                }
                if (kick && alt_check(ws->calt + 2 * c, ws->calt_n + c, &U, F[0], F[1], F[2],
                                      T[0], T[1], T[2]))
                    bad = 1;
                if (alpha > 0.0)
                    for (int k = 0; k < 3; ++k) {
                        F[k] = damp(F[k], s->cv[3 * c + k], alpha);
                        T[k] = damp(T[k], s->cw[3 * c + k], alpha);
                    }
                if (plane) {
                    const int a = plane - 1;
                    F[a] = 0.0, T[(a + 1) % 3] = T[(a + 2) % 3] = 0.0;
                }
            }
            for (int k = 0; k < 3; ++k) s->cf[3 * c + k] = F[k], s->ct[3 * c + k] = T[k];
            if (s->cfixed[c]) {
                ws->cim[c] = 0.0;
                ws->cis[c] = 1.0;
            } else if (scale == MOTION_SCALE_MIN_MASS) {
                ws->cim[c] = M < p->min_mass ? 1.0 / p->min_mass : 1.0 / M;
                ws->cis[c] = M < p->min_mass ? p->min_mass / M : 1.0;
            } else if (scale) {
                size_t i0 = s->peb_idx[s->peb_start[c]];
                double kf = kfloor_of(p, s->mat[i0], s->r[i0]);
                if (K < kf) K = kf;
                double ms = K * tau2;
                double imin = s->cI[3 * c];
                if (s->cI[3 * c + 1] < imin) imin = s->cI[3 * c + 1];
                if (s->cI[3 * c + 2] < imin) imin = s->cI[3 * c + 2];
                double is = K * s->crad[c] * s->crad[c] * tau2; /* wanted smallest inertia */
                ws->cim[c] = 1.0 / ms;
                ws->cis[c] = is / imin; /* inertia scale: all moments times this factor */
                if (scale == ADEM_DENSITY_SCALING_RAISE) { /* never below the true */
                    if (!(ms > M)) ws->cim[c] = 1.0 / M;
                    if (!(is > imin)) ws->cis[c] = 1.0;
                }
            } else {
                ws->cim[c] = 1.0 / M;
                ws->cis[c] = 1.0;
            }
            if (kick) {
                double *V = s->cv + 3 * c, *L = s->cL + 3 * c;
                for (int k = 0; k < 3; ++k) V[k] += hdt * F[k] * ws->cim[c];
                if (!s->cfixed[c] && plane) {
                    const int a = plane - 1;
                    L[a] += hdt * T[a];
                    double *w = s->cw + 3 * c;
                    w[0] = w[1] = w[2] = 0.0;
                    w[a] = L[a] / moment_about(s->cq + 4 * c, s->cI + 3 * c, ws->cis[c], a);
                } else if (!s->cfixed[c]) {
                    for (int k = 0; k < 3; ++k) L[k] += hdt * T[k];
                    double R[9], Lb[3];
                    quat_to_mat(s->cq + 4 * c, R);
                    mat_tvec(R, L, Lb);
                    for (int k = 0; k < 3; ++k) Lb[k] /= s->cI[3 * c + k] * ws->cis[c];
                    mat_vec(R, Lb, s->cw + 3 * c);
                }
                if (!(v3_dot(V, V) <= vmax2) || !isfinite(v3_dot(L, L))) bad = 1;
                /* pebble velocities follow (used by the next contact evaluation) */
                store_clump_update_pebbles(s, c);
                if (half && !bad) mp = half_clump(s, ws, p, c, x0, mp);
            }
        }
    }
    /* this thread's results (with those of its earlier parts), combined by
     * motion_finish_end */
    if (bad) slot[0] = 1.0;
    if (!(mv <= slot[1]) && !isnan(slot[1])) slot[1] = mv; /* a NaN is kept */
    if (!(mp <= slot[2]) && !isnan(slot[2])) slot[2] = mp;
    if (adem_omp_thread() == 0) ADEM_SET(job->nth, adem_omp_nthreads());
}

static void finish_body(void *arg) { finish_part(arg, NULL, 1, 1); }

/* The largest of the threads' values in slot entry k (a NaN is kept: it means "measure"). */
static double slots_max(const adem_tslots *ts, int nth, int k)
{
    double m = 0.0;
    for (int t = 0; t < nth; ++t) {
        double v = adem_tslot(ts, t)[k];
        if (!(v <= m) && !isnan(m)) m = v;
    }
    return m;
}

adem_status motion_reserve(motion_ws *ws, int threads)
{
    if (adem_tslots_reserve(&ws->red, threads > 1 ? threads : 1))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %d threads", threads);
    return ADEM_OK;
}

/* Grows two workspace arrays to hold n entries. */
static int grow2(double **a, double **b, size_t *cap, size_t n)
{
    if (n <= *cap) return 0;
    size_t c = n + n / 4 + 16;
    double *na = realloc(*a, c * sizeof *na);
    if (na) *a = na;
    double *nb = realloc(*b, c * sizeof *nb);
    if (nb) *b = nb;
    if (!na || !nb) return 1;
    *cap = c;
    return 0;
}

adem_status motion_finish_begin(motion_finish_job *job, adem_store *s, motion_ws *ws,
                                const motion_params *p, int kick)
{
    size_t ns = s->ns, nc = s->nc;
    /* (each thread clears its own slot of ws->red at its first part; half and x0 are the
     * caller's, zero in a new job) */
    ADEM_SET(job->s, s);
    ADEM_SET(job->ws, ws);
    ADEM_SET(job->p, p);
    ADEM_SET(job->kick, kick);
    job->bad = 0, job->m = job->vv = job->drift = 0.0, job->nth = 1;
    adem_status st = motion_reserve(ws, p->threads);
    if (st) return st;
    if (grow2(&ws->im, &ws->ii, &ws->cap_s, ns))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu spheres", ns);
    if (grow2(&ws->cim, &ws->cis, &ws->cap_c, nc))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu clumps", nc);
    if (nc > ws->cap_alt) {
        /* (a new clump's history starts at zero) */
        size_t c = ws->cap_c;
        double *a = realloc(ws->calt, 2 * c * sizeof *a);
        if (a) ws->calt = a;
        uint8_t *n = realloc(ws->calt_n, c);
        if (n) ws->calt_n = n;
        if (!a || !n) return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu clumps", nc);
        memset(ws->calt + 2 * ws->cap_alt, 0, 2 * (c - ws->cap_alt) * sizeof *a);
        memset(ws->calt_n + ws->cap_alt, 0, c - ws->cap_alt);
        ws->cap_alt = c;
    }
    return ADEM_OK;
}

void motion_finish_team(motion_finish_job *job, const adem_part *part, int first, int last)
{
    finish_part(job, part, first, last);
}

adem_status motion_finish_end(motion_finish_job *job, int64_t step)
{
    const motion_params *p = job->p;
    if (p->split) ADEM_SET(p->split->work, job->s->ns);
    const adem_tslots *red = &job->ws->red;
    job->bad = slots_max(red, job->nth, 0) != 0.0;
    if (job->half) job->vv = slots_max(red, job->nth, 1), job->m = slots_max(red, job->nth, 2);
    job->drift = job->half ? drift_of(p, job->vv) : 0.0;
    /* the fused half left f and t zero (finish_part), unless a body diverged */
    if (job->half && job->kick && !job->bad) ADEM_SET(job->s->f_zero, 1);
    if (job->bad) return diagnose(job->s, job->ws, p, step);
    ADEM_SET(job->ws->scaled, p->density_scaling);
    ADEM_SET(job->ws->plane, p->plane);
    ADEM_SET(job->ws->ns_done, job->s->ns);
    ADEM_SET(job->ws->nc_done, job->s->nc);
    return ADEM_OK;
}

adem_status motion_finish_forces(adem_store *s, motion_ws *ws, const motion_params *p, int kick,
                                 int64_t step)
{
    motion_finish_job job = {0};
    adem_status st = motion_finish_begin(&job, s, ws, p, kick);
    if (st) return st;
    adem_omp_run(p->threads, finish_body, &job);
    return motion_finish_end(&job, step);
}

typedef struct half_job {
    adem_store *s;
    const motion_ws *ws;
    const motion_params *p;
    const double *x0;
    int nth; /* threads that ran half_body (set by its thread 0) */
} half_job;

/* The per-thread part of motion_first_half (run by adem_omp_run). */
ADEM_HOT_CLONES static void half_body(void *arg)
{
    half_job *job = arg;
    adem_store *s = job->s;
    const motion_ws *ws = job->ws;
    const motion_params *p = job->p;
    const double *x0 = job->x0;
    double m = 0.0, mv = 0.0; /* this thread's largest squared pebble displacement, speed */
    const double dt = p->dt, hdt = 0.5 * dt;
    size_t ns = s->ns, nc = s->nc;
    {
        double *restrict Xs = s->x, *restrict Vs = s->v, *restrict Ws = s->w;
        const double *restrict Fo = s->f, *restrict To = s->t;
        /* the masses of the last force completion: scaled, or the bodies' own */
        const double *restrict IM = ws->scaled ? ws->im : s->inv_m;
        const double *restrict II = ws->scaled ? ws->ii : s->inv_i;
        const int tid = adem_omp_thread(), nth = adem_omp_nthreads();
        size_t i0, i1;
        adem_split_range(p->split, ns, tid, nth, &i0, &i1);
        double t_start = adem_omp_time();
        for (size_t i = i0; i < i1; ++i) {
            double im = IM[i], ii = II[i];
            double vv = 0.0;
            for (int k = 0; k < 3; ++k) {
                double vk = Vs[3 * i + k] + hdt * Fo[3 * i + k] * im;
                Vs[3 * i + k] = vk;
                Ws[3 * i + k] += hdt * To[3 * i + k] * ii;
                Xs[3 * i + k] += dt * vk;
                vv += vk * vk;
            }
            if (!(vv <= mv)) mv = vv; /* a NaN counts as "rebuild" and is caught later */
        }
        adem_split_add(p->split, tid, nth, adem_omp_time() - t_start);
        /* the clumps move their pebbles, which the loop above drifted */
        if (nc) {
#pragma omp barrier
        }
#pragma omp for schedule(static) nowait
        for (size_t c = 0; c < nc; ++c) m = half_clump(s, ws, p, c, x0, m);
    }
    /* this thread's largest squared pebble displacement and drift speed */
    double *slot = adem_tslot(&ws->red, adem_omp_thread());
    slot[0] = m, slot[1] = mv;
    if (adem_omp_thread() == 0) job->nth = adem_omp_nthreads();
}

double motion_first_half(adem_store *s, motion_ws *ws, const motion_params *p,
                         const double *x0, double *drift)
{
    half_job job = {s, ws, p, x0, 1};
    /* as many threads as there are slots (motion_reserve) */
    int nt = p->threads < ws->red.n ? p->threads : ws->red.n;
    adem_omp_run(nt, half_body, &job);
    *drift = drift_of(p, slots_max(&ws->red, job.nth, 1));
    return slots_max(&ws->red, job.nth, 0); /* a NaN means "rebuild" */
}

static adem_status diagnose(const adem_store *s, const motion_ws *ws, const motion_params *p,
                            int64_t step)
{
    /* the critical step estimate of the failed step's contacts, for the message */
    const double dc = motion_critical_dt(s, p);
    /* find the first body (lowest id) that diverged and say what */
    for (size_t b = 0; b < s->nb; ++b) {
        size_t k = s->bidx[b];
        const double *v = s->bkind[b] ? s->cv + 3 * k : s->v + 3 * k;
        const double *x = s->bkind[b] ? s->cx + 3 * k : s->x + 3 * k;
        const double *f = s->bkind[b] ? s->cf + 3 * k : s->f + 3 * k;
        double sp = v3_norm(v);
        double rad = s->bkind[b] ? s->crad[k] : s->r[k];
        if (!isfinite(v3_dot(f, f)))
            return adem_fail(ADEM_ERR_UNSTABLE,
                             "step %lld: the force on body %zu is not finite (position %g %g %g m): "
                             "reduce the time step (dt = %g s, critical step estimate %g s)",
                             (long long)step, b, x[0], x[1], x[2], p->dt, dc);
        if (!(sp <= p->max_speed))
            return adem_fail(ADEM_ERR_UNSTABLE,
                             "step %lld: body %zu moves at %g m/s > max_speed %g m/s "
                             "(position %g %g %g m): dt = %g s is probably above the stability "
                             "limit (critical step estimate %g s)",
                             (long long)step, b, sp, p->max_speed, x[0], x[1], x[2], p->dt, dc);
        size_t i0 = s->bkind[b] ? s->peb_idx[s->peb_start[k]] : k;
        int near = s->near && s->near[i0];
        if (near && !(sp * p->dt <= 0.5 * rad))
            return adem_fail(ADEM_ERR_UNSTABLE,
                             "step %lld: body %zu moves %g m in one step, more than half its "
                             "radius %g m (speed %g m/s, position %g %g %g m): dt = %g s is "
                             "probably above the stability limit (critical step estimate %g s)",
                             (long long)step, b, sp * p->dt, rad, sp, x[0], x[1], x[2], p->dt, dc);
        unsigned na = s->bkind[b] ? (k < ws->cap_alt ? ws->calt_n[k] : 0u) : s->alt_n[k];
        if (na >= MOTION_ALT_STEPS)
            return adem_fail(ADEM_ERR_UNSTABLE,
                             "step %lld: the force (or torque) on body %zu has reversed and grown "
                             "at each of the last %u steps (position %g %g %g m, speed %g m/s): "
                             "dt = %g s is above the stability limit of its contacts (critical "
                             "step estimate %g s)",
                             (long long)step, b, na, x[0], x[1], x[2], sp, p->dt, dc);
    }
    return adem_fail(ADEM_ERR_UNSTABLE,
                     "step %lld: a non-finite angular velocity appeared (dt = %g s, critical step "
                     "estimate %g s)",
                     (long long)step, p->dt, dc);
}

void motion_plane_project(adem_store *s, int a)
{
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (size_t i = 0; i < s->ns; ++i) {
        if (s->clump[i] >= 0) continue; /* pebbles follow their clumps */
        s->v[3 * i + a] = s->f[3 * i + a] = 0.0;
        s->w[3 * i + b] = s->w[3 * i + c] = s->t[3 * i + b] = s->t[3 * i + c] = 0.0;
    }
    for (size_t k = 0; k < s->nc; ++k) {
        s->cv[3 * k + a] = s->cf[3 * k + a] = 0.0;
        s->cL[3 * k + b] = s->cL[3 * k + c] = s->ct[3 * k + b] = s->ct[3 * k + c] = 0.0;
        double *w = s->cw + 3 * k;
        w[b] = w[c] = 0.0;
        /* (the unscaled moment: the next kick sets w again, with the scaled one) */
        if (!s->cfixed[k])
            w[a] = s->cL[3 * k + a] / moment_about(s->cq + 4 * k, s->cI + 3 * k, 1.0, a);
        store_clump_update_pebbles(s, k);
    }
}

adem_status motion_mass_scaling(const adem_store *s, const motion_ws *ws, double *added,
                                double *max_factor)
{
    *added = 0.0, *max_factor = 1.0;
    if (!ws->scaled) return ADEM_OK;
    if (ws->ns_done != s->ns || ws->nc_done != s->nc)
        return adem_fail(ADEM_ERR_STATE, "bodies were added since the last step: no inertial "
                         "masses to report until the next step");
    double sum = 0.0, sum_true = 0.0, mx = 1.0;
    for (size_t i = 0; i < s->ns; ++i) {
        double m = s->m_dyn[i];
        if (s->clump[i] >= 0 || !(m > 0.0)) continue; /* pebbles, fixed balls */
        double ms = ws->im[i] == s->inv_m[i] ? m : 1.0 / ws->im[i];
        sum += ms, sum_true += m;
        if (ms / m > mx) mx = ms / m;
    }
    for (size_t c = 0; c < s->nc; ++c) {
        if (s->cfixed[c]) continue;
        double M = s->cm[c], ms = ws->cim[c] == 1.0 / M ? M : 1.0 / ws->cim[c];
        sum += ms, sum_true += M;
        if (ms / M > mx) mx = ms / M;
    }
    if (sum_true > 0.0) *added = (sum - sum_true) / sum_true, *max_factor = mx;
    return ADEM_OK;
}

double motion_critical_dt(const adem_store *s, const motion_params *p)
{
    double best = INFINITY;
    for (size_t b = 0; b < s->nb; ++b) {
        size_t k = s->bidx[b];
        if (s->bfixed[b]) continue;
        double m, K = 0.0, kf, rr, Imin;
        if (s->bkind[b] == 0) {
            m = 1.0 / s->inv_mb[k];
            K = s->kstiff[k];
            kf = kfloor_of(p, s->mat[k], s->r[k]);
            rr = s->r[k];
            Imin = 0.4 * m * rr * rr;
        } else {
            m = s->cm[k];
            for (size_t q = s->peb_start[k]; q < s->peb_start[k + 1]; ++q) K += s->kstiff[s->peb_idx[q]];
            size_t i0 = s->peb_idx[s->peb_start[k]];
            kf = kfloor_of(p, s->mat[i0], s->r[i0]);
            rr = s->crad[k];
            Imin = s->cI[3 * k];
        }
        if (K < kf) K = kf;
        if (!(K > 0.0)) continue;
        double dt_t = sqrt(m / K), dt_r = sqrt(Imin / (K * rr * rr));
        if (dt_t < best) best = dt_t;
        if (dt_r < best) best = dt_r;
    }
    return best;
}

/* ------------------------------------------------------------------ checkpoints */

adem_status motion_ckpt_save(const motion_ws *ws, const adem_store *s, ck_set *out)
{
    /* (the per-sphere masses are written only under scaling: otherwise the kicks read the
     * store's own) */
    const size_t ns = ws->scaled && ws->cap_s >= s->ns ? s->ns : 0;
    const size_t nc = ws->cap_c >= s->nc ? s->nc : 0;
    adem_status st;
    if ((st = ck_put(out, "motion/inv_mass", "1/kg", CK_F64, ns, ws->im)) ||
        (st = ck_put(out, "motion/inv_inertia", "1/(kg m^2)", CK_F64, ns, ws->ii)) ||
        (st = ck_put(out, "motion/clump_inv_mass", "1/kg", CK_F64, nc, ws->cim)) ||
        (st = ck_put(out, "motion/clump_inertia_scale", "1", CK_F64, nc, ws->cis)) ||
        (st = ck_put_i1(out, "motion/scaled", ws->scaled)) ||
        (st = ck_put_i1(out, "motion/plane", ws->plane)) ||
        (st = ck_put_i1(out, "motion/ns_done", (int64_t)ws->ns_done)) ||
        (st = ck_put_i1(out, "motion/nc_done", (int64_t)ws->nc_done)))
        return st;
    return ADEM_OK;
}

adem_status motion_ckpt_check(const ck_set *in, size_t ns, size_t nc)
{
    adem_status st;
    const ck_array *a;
    static const char *const names[] = {"motion/inv_mass", "motion/inv_inertia",
                                        "motion/clump_inv_mass", "motion/clump_inertia_scale"};
    for (int k = 0; k < 4; ++k) {
        size_t n = k < 2 ? ns : nc;
        if ((st = ck_get(in, names[k], CK_F64, CK_ANY, &a))) return st;
        if (a->n != 0 && a->n != n)
            return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset '%s' has %zu values, want 0 "
                             "or %zu", names[k], a->n, n);
        if ((st = ck_finite(a))) return st;
    }
    if ((st = ck_get(in, "motion/scaled", CK_I64, 1, &a)) || (st = ck_range(a, 0, 3)) ||
        (st = ck_get(in, "motion/plane", CK_I64, 1, &a)) || (st = ck_range(a, 0, 3)) ||
        (st = ck_get(in, "motion/ns_done", CK_I64, 1, &a)) ||
        (st = ck_range(a, 0, (int64_t)ns)) || (st = ck_get(in, "motion/nc_done", CK_I64, 1, &a)) ||
        (st = ck_range(a, 0, (int64_t)nc)))
        return st;
    return ADEM_OK;
}

adem_status motion_ckpt_reserve(motion_ws *ws, size_t ns, size_t nc)
{
    if (grow2(&ws->im, &ws->ii, &ws->cap_s, ns) || grow2(&ws->cim, &ws->cis, &ws->cap_c, nc))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu spheres", ns);
    return ADEM_OK;
}

void motion_ckpt_apply(motion_ws *ws, const ck_set *in)
{
    const ck_array *a;
    if (!ck_get(in, "motion/inv_mass", CK_F64, CK_ANY, &a) && a->n)
        memcpy(ws->im, a->data, a->n * sizeof(double));
    if (!ck_get(in, "motion/inv_inertia", CK_F64, CK_ANY, &a) && a->n)
        memcpy(ws->ii, a->data, a->n * sizeof(double));
    if (!ck_get(in, "motion/clump_inv_mass", CK_F64, CK_ANY, &a) && a->n)
        memcpy(ws->cim, a->data, a->n * sizeof(double));
    if (!ck_get(in, "motion/clump_inertia_scale", CK_F64, CK_ANY, &a) && a->n)
        memcpy(ws->cis, a->data, a->n * sizeof(double));
    adem_status st = ADEM_OK;
    ws->scaled = (int)*ck_i64(in, "motion/scaled", 1, &st);
    ws->plane = (int)*ck_i64(in, "motion/plane", 1, &st);
    ws->ns_done = (size_t)*ck_i64(in, "motion/ns_done", 1, &st);
    ws->nc_done = (size_t)*ck_i64(in, "motion/nc_done", 1, &st);
    /* the instability check's history starts again, as in a new run */
    if (ws->cap_alt) {
        memset(ws->calt, 0, 2 * ws->cap_alt * sizeof *ws->calt);
        memset(ws->calt_n, 0, ws->cap_alt);
    }
}
