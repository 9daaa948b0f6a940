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

ADEM_HOT_CLONES static void linear_pair_kernel(const void *params, const pair_batch *b_in, size_t begin,
                               size_t end, const contact_ctx *ctx)
{
    /* a local copy: stores through out/state cannot alias it, so its pointers stay in
     * registers across the loop */
    const pair_batch bl = *b_in;
    const pair_batch *b = &bl;
    const linear_params *p = params;
    for (size_t c = begin; c < end; ++c) {
        contact_geom g;
        double a1 = 0, a2 = 0;
        double *fs = b->state + 3 * (c - b->state_offset);
        if (!pair_geometry(b, c, &g, &a1, &a2)) {
            fs[0] = fs[1] = fs[2] = 0.0; /* separated: the tangential spring is released */
            pair_store_zero(b, c, g.delta);
            continue;
        }
        contact_out o;
        linear_force(p, &g, b->pc[c], fs, ctx, &o);
        pair_store(b, c, &g, &o, a1, a2);
    }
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
    linear_force(p, g, linear_cn(p, kn, g->inv_m1, g->inv_m2), state, ctx, out);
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
