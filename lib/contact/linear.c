/* Linear spring-dashpot law with a Coulomb-limited incremental tangential spring.
 * State per contact: the shear force vector on side 2 (3 doubles), rotated into the current
 * tangent plane at every step. */
#include "contact/linear.h"

#include <string.h>

#include "core/vec.h"
#include "contact/rotate.h"

static inline void linear_stiff(const linear_params *p, double r1, double r2, double *kn,
                                double *ks)
{
    if (p->mode == ADEM_STIFFNESS_CONTACT) {
        *kn = p->kn, *ks = p->ks;
        return;
    }
    /* PFC deformability: k_n = E* A / L, A = pi r_min^2, L = r1 + r2 (wall: L = r) */
    double rmin = (r1 > 0 && r1 < r2) ? r1 : r2;
    double L = r1 + r2;
    *kn = p->emod * 3.14159265358979323846 * rmin * rmin / L;
    *ks = *kn / p->kratio;
}

/* c_n = 2 zeta sqrt(m_eff k_n), m_eff = 1 / (1/m1 + 1/m2) */
static inline double linear_cn(const linear_params *p, double kn, double im1, double im2)
{
    double im = im1 + im2;
    return (p->zeta > 0.0 && im > 0.0) ? 2.0 * p->zeta * sqrt(kn / im) : 0.0;
}

static inline void linear_force(const linear_params *p, const contact_geom *g, double cn,
                                double *fs, const contact_ctx *ctx, contact_out *out)
{
    double kn, ks;
    linear_stiff(p, g->r1, g->r2, &kn, &ks);
    const double *n = g->n;
    double vn = v3_dot(g->vr, n);
    double fn = kn * g->delta - cn * vn;
    if (p->clip && fn < 0.0) fn = 0.0;
    if (ctx->update) {
        /* rotate the stored shear force into the new tangent plane, keeping its size */
        rotate_into_plane(fs, n);
        double dt = ctx->dt;
        for (int k = 0; k < 3; ++k) fs[k] -= ks * (g->vr[k] - vn * n[k]) * dt;
        double cap = p->mu * fabs(fn);
        double fs2 = v3_dot(fs, fs);
        if (fs2 > cap * cap) {
            double sc = cap / sqrt(fs2);
            for (int k = 0; k < 3; ++k) fs[k] *= sc;
        }
    }
    for (int k = 0; k < 3; ++k) out->force[k] = fn * n[k] + fs[k];
    out->kstiff = kn + ks;
}

/* The pair kernel gathers the data of its pairs into the lane arrays of a block of LIN_BLOCK
 * pairs; the arithmetic of a block then runs lane by lane without branches (the compiler
 * makes SIMD code of it; lanes apart give zero), and the results are stored pair by pair in
 * order. The rare cases (a contact plane that turned by more than ~0.01 rad in one step, a
 * contact sliding at the Coulomb limit) are finished in scalar code for the lanes that need
 * them, so that the common lane costs one square root and two divisions. Each lane does the
 * same IEEE operations, in the same order, as linear_force() and rotate_into_plane(), so a
 * wall contact and a pair contact obey the same arithmetic. */
#define LIN_BLOCK 16
#define LIN_PREFETCH 32 /* pairs ahead */

typedef struct lin_lanes {
    double dx[LIN_BLOCK], dy[LIN_BLOCK], dz[LIN_BLOCK], r1[LIN_BLOCK], r2[LIN_BLOCK];
    double vx[LIN_BLOCK], vy[LIN_BLOCK], vz[LIN_BLOCK];    /* v_j - v_i */
    double w1x[LIN_BLOCK], w1y[LIN_BLOCK], w1z[LIN_BLOCK];
    double w2x[LIN_BLOCK], w2y[LIN_BLOCK], w2z[LIN_BLOCK];
    double fx[LIN_BLOCK], fy[LIN_BLOCK], fz[LIN_BLOCK];    /* shear force (state), in/out */
    double cn[LIN_BLOCK];
    /* between the phases */
    double vrx[LIN_BLOCK], vry[LIN_BLOCK], vrz[LIN_BLOCK], vn[LIN_BLOCK], ks[LIN_BLOCK],
        fn[LIN_BLOCK], sc[LIN_BLOCK], old2[LIN_BLOCK], new2[LIN_BLOCK], cap[LIN_BLOCK],
        fs2[LIN_BLOCK];
    int touch[LIN_BLOCK], rare[LIN_BLOCK];
    /* results */
    double nx[LIN_BLOCK], ny[LIN_BLOCK], nz[LIN_BLOCK], a1[LIN_BLOCK], a2[LIN_BLOCK];
    /* results, per lane: force on side 2, torques on side 1 and 2 (as pair_emit()) */
    double F[LIN_BLOCK][3], t1[LIN_BLOCK][3], t2[LIN_BLOCK][3], k[LIN_BLOCK], ov[LIN_BLOCK];
} lin_lanes;

typedef struct lin_consts {
    double kn, ks, ek, kratio, mu, dt;
    int contact_mode, clip;
} lin_consts;

/* Phase 1: geometry, relative velocity, normal force; the shear force projected into the
 * new tangent plane with the series factor (rare[l]: the series is not enough). */
ADEM_INLINE int lin_phase1(lin_lanes *restrict L, const lin_consts *restrict q,
                             const int update, const int cmode)
{
    const double fn_floor = q->clip ? 0.0 : -INFINITY; /* clip_attraction: 0, else -inf */
    const double kn0 = q->kn, ks0 = q->ks, ek = q->ek, kratio = q->kratio;
    int any = 0;
    ADEM_SIMD(reduction(| : any))
    for (int l = 0; l < LIN_BLOCK; ++l) {
        double dx = L->dx[l], dy = L->dy[l], dz = L->dz[l], r1 = L->r1[l], r2 = L->r2[l];
        double rs = r1 + r2, d2 = dx * dx + dy * dy + dz * dz, rs2 = rs * rs;
        int touch = d2 < rs2;
        double dist = sqrt(touch ? d2 : rs2), inv = 1.0 / dist;
        double nx = dx * inv, ny = dy * inv, nz = dz * inv;
        double delta = rs - dist;
        double a1 = r1 - 0.5 * delta, a2 = r2 - 0.5 * delta;
        double sx = a1 * L->w1x[l] + a2 * L->w2x[l], sy = a1 * L->w1y[l] + a2 * L->w2y[l],
               sz = a1 * L->w1z[l] + a2 * L->w2z[l];
        double vrx = L->vx[l] - (sy * nz - sz * ny), vry = L->vy[l] - (sz * nx - sx * nz),
               vrz = L->vz[l] - (sx * ny - sy * nx);
        double vn = vrx * nx + vry * ny + vrz * nz;
        double kn = kn0, ks = ks0;
        if (!cmode) {
            double rmin = r1 < r2 ? r1 : r2;
            rmin = r1 > 0 ? rmin : r2;
            kn = ek * rmin * rmin / rs;
            ks = kn / kratio;
        }
        double fn = kn * delta - L->cn[l] * vn;
        fn = fn < fn_floor ? fn_floor : fn;
        L->nx[l] = nx, L->ny[l] = ny, L->nz[l] = nz;
        L->a1[l] = a1, L->a2[l] = a2;
        L->vrx[l] = vrx, L->vry[l] = vry, L->vrz[l] = vrz, L->vn[l] = vn;
        L->fn[l] = fn, L->ks[l] = ks;
        L->k[l] = touch ? kn + ks : 0.0;
        L->ov[l] = touch ? delta : -1.0;
        L->touch[l] = touch;
        if (update) {
            double fx = L->fx[l], fy = L->fy[l], fz = L->fz[l];
            double old2 = fx * fx + fy * fy + fz * fz;
            double fsn = fx * nx + fy * ny + fz * nz;
            double px = fx - fsn * nx, py = fy - fsn * ny, pz = fz - fsn * nz;
            double vn2 = fsn * fsn;
            double qq = vn2 / (old2 > 0.0 ? old2 : 1.0);
            int small = vn2 < 1e-4 * old2, zero = old2 == 0.0;
            int rare = touch & !small & !zero;
            L->sc[l] = 1.0 + qq * (0.5 + 0.375 * qq);
            L->old2[l] = old2, L->new2[l] = old2 - vn2;
            L->rare[l] = rare;
            any |= rare;
            /* a zero shear force stays as it is */
            L->fx[l] = zero ? fx : px;
            L->fy[l] = zero ? fy : py;
            L->fz[l] = zero ? fz : pz;
        }
    }
    return any;
}

/* Phase 2: the shear force scaled back to its size, its increment, the Coulomb test. */
ADEM_INLINE int lin_phase2(lin_lanes *restrict L, const lin_consts *restrict q)
{
    const double mu = q->mu, dt = q->dt;
    int any = 0;
    ADEM_SIMD(reduction(| : any))
    for (int l = 0; l < LIN_BLOCK; ++l) {
        double sc = L->old2[l] == 0.0 ? 1.0 : L->sc[l]; /* x 1 is exact */
        double nx = L->nx[l], ny = L->ny[l], nz = L->nz[l], vn = L->vn[l], ks = L->ks[l];
        double fx = L->fx[l] * sc, fy = L->fy[l] * sc, fz = L->fz[l] * sc;
        fx -= ks * (L->vrx[l] - vn * nx) * dt;
        fy -= ks * (L->vry[l] - vn * ny) * dt;
        fz -= ks * (L->vrz[l] - vn * nz) * dt;
        double cap = mu * fabs(L->fn[l]), fs2 = fx * fx + fy * fy + fz * fz;
        int slip = L->touch[l] & (fs2 > cap * cap); /* lanes apart are dropped anyway */
        L->fx[l] = fx, L->fy[l] = fy, L->fz[l] = fz;
        L->cap[l] = cap, L->fs2[l] = fs2;
        L->rare[l] = slip;
        any |= slip;
    }
    return any;
}

/* Phase 3: the force on side 2 and the torques; lanes apart give nothing and forget their
 * shear force. */
ADEM_INLINE void lin_phase3(lin_lanes *restrict L)
{
    ADEM_SIMD()
    for (int l = 0; l < LIN_BLOCK; ++l) {
        int touch = L->touch[l];
        double fn = L->fn[l], fx = L->fx[l], fy = L->fy[l], fz = L->fz[l];
        double nx = L->nx[l], ny = L->ny[l], nz = L->nz[l], a1 = L->a1[l], a2 = L->a2[l];
        double Fx = fn * nx + fx, Fy = fn * ny + fy, Fz = fn * nz + fz;
        Fx = touch ? Fx : 0.0, Fy = touch ? Fy : 0.0, Fz = touch ? Fz : 0.0;
        double T0 = ny * Fz - nz * Fy, T1 = nz * Fx - nx * Fz, T2 = nx * Fy - ny * Fx;
        L->fx[l] = touch ? fx : 0.0;
        L->fy[l] = touch ? fy : 0.0;
        L->fz[l] = touch ? fz : 0.0;
        L->F[l][0] = Fx, L->F[l][1] = Fy, L->F[l][2] = Fz;
        L->t1[l][0] = -(a1 * T0), L->t1[l][1] = -(a1 * T1), L->t1[l][2] = -(a1 * T2);
        L->t2[l][0] = -(a2 * T0), L->t2[l][1] = -(a2 * T1), L->t2[l][2] = -(a2 * T2);
    }
}

ADEM_INLINE void lin_block(lin_lanes *restrict L, const lin_consts *restrict q,
                             const int update, const int cmode)
{
    int rare = lin_phase1(L, q, update, cmode);
    if (update) {
        if (rare) /* the plane turned too far for the series: the exact factor */
            for (int l = 0; l < LIN_BLOCK; ++l)
                if (L->rare[l]) L->sc[l] = L->new2[l] > 0.0 ? sqrt(L->old2[l] / L->new2[l]) : 1.0;
        if (lin_phase2(L, q)) /* sliding: the shear force back on the Coulomb limit */
            for (int l = 0; l < LIN_BLOCK; ++l)
                if (L->rare[l]) {
                    double sl = L->cap[l] / sqrt(L->fs2[l]);
                    L->fx[l] *= sl, L->fy[l] *= sl, L->fz[l] *= sl;
                }
    }
    lin_phase3(L);
}

/* Runs the block on its first nl lanes (the others are padded as far apart) and stores the
 * results of the pairs idx[0..nl) in order. */
ADEM_INLINE size_t lin_flush(lin_lanes *restrict L, const size_t *idx, int nl,
                               const lin_consts *q, int update, const pair_batch *b,
                               pair_acc *acc)
{
    for (int l = nl; l < LIN_BLOCK; ++l) {
        L->dx[l] = 1.0, L->dy[l] = L->dz[l] = 0.0, L->r1[l] = L->r2[l] = 0.25;
        L->vx[l] = L->vy[l] = L->vz[l] = L->w1x[l] = L->w1y[l] = L->w1z[l] = 0.0;
        L->w2x[l] = L->w2y[l] = L->w2z[l] = L->fx[l] = L->fy[l] = L->fz[l] = L->cn[l] = 0.0;
    }
    if (q->contact_mode) {
        if (update) lin_block(L, q, 1, 1);
        else lin_block(L, q, 0, 1);
    } else {
        if (update) lin_block(L, q, 1, 0);
        else lin_block(L, q, 0, 0);
    }
    size_t acting = 0;
    for (int l = 0; l < nl; ++l) {
        size_t c = idx[l];
        double *fs = b->state + 3 * (c - b->state_offset);
        fs[0] = L->fx[l], fs[1] = L->fy[l], fs[2] = L->fz[l];
        pair_emit_t(b, c, acc, L->F[l], L->t1[l], L->t2[l], L->k[l], L->ov[l]);
        acting += L->k[l] != 0.0;
    }
    return acting;
}

/* Gathers pair c (i, j, the separation d, the radii) into lane l. */
ADEM_INLINE void lin_fill(lin_lanes *restrict L, int l, const pair_batch *b, size_t c,
                            size_t i, size_t j, double dx, double dy, double dz, double r1,
                            double r2)
{
    L->dx[l] = dx, L->dy[l] = dy, L->dz[l] = dz, L->r1[l] = r1, L->r2[l] = r2;
    const double *vi = b->v + 3 * i, *vj = b->v + 3 * j;
    const double *wi = b->w + 3 * i, *wj = b->w + 3 * j;
    L->vx[l] = vj[0] - vi[0], L->vy[l] = vj[1] - vi[1], L->vz[l] = vj[2] - vi[2];
    L->w1x[l] = wi[0], L->w1y[l] = wi[1], L->w1z[l] = wi[2];
    L->w2x[l] = wj[0], L->w2y[l] = wj[1], L->w2z[l] = wj[2];
    const double *fs = b->state + 3 * (c - b->state_offset);
    L->fx[l] = fs[0], L->fy[l] = fs[1], L->fz[l] = fs[2];
    L->cn[l] = b->pc[c];
}

ADEM_HOT_CLONES static size_t linear_pair_kernel(const void *params, const pair_batch *b_in,
                                                 size_t begin, size_t end,
                                                 const contact_ctx *ctx)
{
    /* a local copy: stores through out/state cannot alias it, so its pointers stay in
     * registers across the loop */
    const pair_batch bl = *b_in;
    const pair_batch *b = &bl;
    const linear_params *p = params;
    const lin_consts q = {.kn = p->kn, .ks = p->ks, .ek = p->emod * 3.14159265358979323846,
                          .kratio = p->kratio, .mu = p->mu, .dt = ctx->dt,
                          .contact_mode = p->mode == ADEM_STIFFNESS_CONTACT, .clip = p->clip};
    const int update = ctx->update;
    lin_lanes L;
    size_t idx[LIN_BLOCK];
    int nl = 0;
    pair_acc acc = {0};
    /* Two ways through the pairs, with the same results: where most pairs acted at the last
     * step (a dense pack), every pair goes through the lanes (the lane arithmetic drops those
     * apart: no branch to mispredict); where few did (a loose scene), only the pairs in
     * contact are gathered. The choice depends on the chunk's own state only. */
    size_t acting = 0;
    for (size_t c = begin; c < end; ++c) acting += b->kst[c] != 0.0;
    const int dense = 2 * acting >= end - begin;
    size_t now = 0;
    for (size_t c = begin; c < end; ++c) {
        size_t i = b->pi[c], j = b->pj[c];
        if (c + LIN_PREFETCH < end) {
            /* side 2 of a pair further on: its data is spread in memory, the owner's is not
             * (loose: most pairs need the position only) */
            size_t jn = b->pj[c + LIN_PREFETCH];
            ADEM_PREFETCH(b->x + 3 * jn);
            if (dense) {
                ADEM_PREFETCH(b->v + 3 * jn);
                ADEM_PREFETCH(b->w + 3 * jn);
            }
        }
        const double *xi = b->x + 3 * i, *xj = b->x + 3 * j;
        double dx = xj[0] - xi[0], dy = xj[1] - xi[1], dz = xj[2] - xi[2];
        if (b->shift) {
            const double *sh = b->shift + 3 * c;
            dx += sh[0], dy += sh[1], dz += sh[2];
        }
        double r1 = b->r[i], r2 = b->r[j], rs = r1 + r2;
        if (!dense && !(dx * dx + dy * dy + dz * dz < rs * rs)) {
            /* apart: the tangential spring is released; a pair that acted (or carries
             * history) is cleared, the others have nothing to clear (pair_batch.kst) */
            if (b->kst[c] != 0.0) {
                double *fs = b->state + 3 * (c - b->state_offset);
                fs[0] = fs[1] = fs[2] = 0.0;
                pair_emit_zero(b, c, -1.0);
            }
            continue;
        }
        lin_fill(&L, nl, b, c, i, j, dx, dy, dz, r1, r2);
        idx[nl++] = c;
        if (nl == LIN_BLOCK) {
            now += lin_flush(&L, idx, nl, &q, update, b, &acc);
            nl = 0;
        }
    }
    if (nl) now += lin_flush(&L, idx, nl, &q, update, b, &acc);
    pair_acc_flush(b, &acc);
    return now;
}

static void linear_single(const void *params, const contact_geom *g, double *state,
                          const contact_ctx *ctx, contact_out *out)
{
    if (g->delta <= 0.0) {
        state[0] = state[1] = state[2] = 0.0;
        memset(out, 0, sizeof *out);
        return;
    }
    const linear_params *p = params;
    double kn, ks;
    linear_stiff(p, g->r1, g->r2, &kn, &ks);
    /* the damping coefficient: kept by the caller (walls keep it per contact), or computed */
    double cn = g->pc == g->pc ? g->pc : linear_cn(p, kn, g->inv_m1, g->inv_m2);
    linear_force(p, g, cn, state, ctx, out);
}

static double linear_pair_const(const void *params, double r1, double r2, double im1,
                                double im2)
{
    double kn, ks;
    linear_stiff(params, r1, r2, &kn, &ks);
    return linear_cn(params, kn, im1, im2);
}

static double linear_stiffness(const void *params, double r1, double r2)
{
    double kn, ks;
    linear_stiff(params, r1, r2, &kn, &ks);
    return kn + ks;
}

static double linear_energy(const void *params, double r1, double r2, double delta,
                            const double *state)
{
    if (delta <= 0.0) return 0.0;
    double kn, ks;
    linear_stiff(params, r1, r2, &kn, &ks);
    return 0.5 * kn * delta * delta + (ks > 0 ? 0.5 * v3_dot(state, state) / ks : 0.0);
}

const law_ops adem_linear_ops = {
    .law = ADEM_LAW_LINEAR,
    .name = "linear",
    .state_size = 3,
    .param_size = sizeof(linear_params),
    .pair_kernel = linear_pair_kernel,
    .single = linear_single,
    .stiffness = linear_stiffness,
    .energy = linear_energy,
    .pair_const = linear_pair_const,
};
