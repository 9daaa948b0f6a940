/* Burger's viscoelastic law: Kelvin (K_k || C_k) in series with Maxwell (K_m, C_m), normal
 * and shear, with a Coulomb slider, bonds and optional bond strengths.
 *
 * Over one step the force is taken linear in time. The Maxwell element is then integrated
 * exactly by the trapezoidal rule, and the Kelvin element either by the trapezoidal rule or
 * exactly (exponential); both give u_k(t+dt) = E u_k + a F(t+dt) + b F(t), so that with the
 * displacement increment du of the step
 *   F(t+dt) = (du + (1 - E) u_k + (1/K_m - dt/(2 C_m) - b) F) / (1/K_m + dt/(2 C_m) + a).
 * Trapezoidal: E = (C_k - K_k dt/2)/(C_k + K_k dt/2), a = b = dt / (2 (C_k + K_k dt/2)),
 * which is the update of DESIGN.md section 5.
 *
 * State (BG_STATE doubles): flags, overlap of the last step, F_n, u_kn, F_s[3], u_ks[3]. */
#include "contact/burgers.h"

#include <string.h>

#include "core/vec.h"
#include "contact/rotate.h"

enum { BG_FLAGS, BG_UPREV, BG_FN, BG_UKN, BG_FS, BG_UKS = BG_FS + 3, BG_STATE = BG_UKS + 3 };
enum { BG_BONDED = 1, BG_BROKEN = 2, BG_TOUCHED = 4 }; /* TOUCHED: ADEM_TENSION_ALL only */

typedef struct bg_coef {
    double E, a, b, cf1, cf0; /* cf1 = 1/K_m + dt/(2 C_m) + a, cf0 = 1/K_m - dt/(2 C_m) - b */
    double om, inv_cf1;       /* 1 - E and 1 / cf1: the step multiplies instead of dividing */
} bg_coef;

static void coef(const bg_branch *p, double dt, int exact, bg_coef *c)
{
    double im = p->inv_km, dm = p->inv_cm * dt * 0.5;
    if (p->inv_kk == 0.0) { /* rigid Kelvin element */
        c->E = 0.0, c->a = c->b = 0.0;
    } else if (p->ck == 0.0) {
        /* plain spring, for both options: u_k = F / K_k at once. The trapezoidal form (E = -1)
         * would keep any mismatch (a Coulomb cap changes F_s and leaves u_ks) as a force that
         * alternates from step to step */
        c->E = 0.0, c->a = p->inv_kk, c->b = 0.0;
    } else if (!exact) {
        double kk = 1.0 / p->inv_kk, ac = p->ck + kk * dt * 0.5;
        c->E = (p->ck - kk * dt * 0.5) / ac;
        c->a = c->b = dt * 0.5 / ac;
    } else {
        double kk = 1.0 / p->inv_kk, tau = p->ck / kk, x = dt / tau;
        double E = exp(-x), om = -expm1(-x); /* 1 - E without cancellation */
        double g = om / x;                     /* (tau/dt)(1 - E) */
        c->E = E;
        c->a = (1.0 - g) * p->inv_kk;
        c->b = (g - E) * p->inv_kk;
    }
    c->cf1 = im + dm + c->a;
    c->cf0 = im - dm - c->b;
    c->om = 1.0 - c->E;
    c->inv_cf1 = 1.0 / c->cf1;
}

/* Advances one branch (scalar component) by the displacement increment du. */
static inline double advance(const bg_coef *c, double du, double *F, double *uk)
{
    double F0 = *F;
    double F1 = (du + c->om * *uk + c->cf0 * F0) * c->inv_cf1;
    *uk = c->E * *uk + c->a * F1 + c->b * F0;
    *F = F1;
    return F1;
}

ADEM_INLINE void bg_force(const burgers_params *p, const bg_coef *cn, const bg_coef *cs,
                          const contact_geom *g, int touching, double *st,
                          const contact_ctx *ctx, contact_out *out)
{
    int flags = (int)st[BG_FLAGS];
    int bonded = (flags & BG_BONDED) && !(flags & BG_BROKEN);
    /* under ADEM_TENSION_ALL a contact exists from its first touch (or as a bond): a pair that
     * enters the list at a gap has no reference overlap yet and must not pull */
    int exists = p->tension == ADEM_TENSION_ALL && (flags & (BG_TOUCHED | BG_BONDED));
    if (!touching && !bonded && !exists) {
        /* apart: forget the state, but a broken bond keeps its flags (it is counted) */
        memset(st, 0, BG_STATE * sizeof(double));
        if (flags & BG_BROKEN) st[BG_FLAGS] = (double)flags;
        memset(out, 0, sizeof *out);
        return;
    }
    const double *n = g->n;
    double *Fs = st + BG_FS, *uks = st + BG_UKS;
    if (ctx->update) {
        if (touching && p->tension == ADEM_TENSION_ALL)
            st[BG_FLAGS] = (double)(flags |= BG_TOUCHED);
        double du = g->delta - st[BG_UPREV];
        st[BG_UPREV] = g->delta;
        advance(cn, du, &st[BG_FN], &st[BG_UKN]);
        rotate_into_plane(Fs, n);
        rotate_into_plane(uks, n);
        double vn = v3_dot(g->vr, n), dt = ctx->dt;
        for (int k = 0; k < 3; ++k) advance(cs, (g->vr[k] - vn * n[k]) * dt, &Fs[k], &uks[k]);
        if (bonded && (p->tensile > 0.0 || p->shear > 0.0)) {
            if ((p->tensile > 0.0 && -st[BG_FN] > p->tensile) ||
                (p->shear > 0.0 && v3_dot(Fs, Fs) > p->shear * p->shear)) {
                st[BG_FLAGS] = (double)(flags | BG_BROKEN);
                bonded = 0;
            }
        }
    }
    double fn = st[BG_FN];
    int tension_ok = p->tension == ADEM_TENSION_ALL || (bonded && p->tension == ADEM_TENSION_BONDED);
    double f_s[3] = {Fs[0], Fs[1], Fs[2]};
    if (fn < 0.0 && !tension_ok) {
        fn = 0.0;
        f_s[0] = f_s[1] = f_s[2] = 0.0;
    } else if (!bonded) {
        double cap = p->mu * (fn > 0.0 ? fn : -fn);
        double fs2 = v3_dot(Fs, Fs);
        if (fs2 > cap * cap) {
            double sc = cap / sqrt(fs2);
            for (int k = 0; k < 3; ++k) Fs[k] *= sc;
            f_s[0] = Fs[0], f_s[1] = Fs[1], f_s[2] = Fs[2];
        }
    }
    /* the shear force resists the displacement of side 2: force on side 2 = -F_s */
    for (int k = 0; k < 3; ++k) out->force[k] = fn * n[k] - f_s[k];
    out->kstiff = 1.0 / cn->cf1 + 1.0 / cs->cf1;
}

ADEM_HOT_CLONES static size_t bg_pair_kernel(const void *params, const pair_batch *b_in,
                                             size_t begin, size_t end, const contact_ctx *ctx)
{
    /* a local copy: stores through out/state cannot alias it, so its pointers stay in
     * registers across the loop */
    const pair_batch bl = *b_in;
    const pair_batch *b = &bl;
    const burgers_params *p = params;
    bg_coef cn, cs;
    coef(&p->n, ctx->dt, p->exact, &cn);
    coef(&p->s, ctx->dt, p->exact, &cs);
    pair_acc acc = {0};
    size_t acting = 0;
    for (size_t c = begin; c < end; ++c) {
        contact_geom g;
        double a1 = 0, a2 = 0;
        double *st = b->state + BG_STATE * (c - b->state_offset);
        int needs_all = st[BG_FLAGS] != 0.0 || p->tension == ADEM_TENSION_ALL;
        int touching = pair_geometry_ex(b, c, &g, &a1, &a2, needs_all);
        if (!touching && !needs_all) {
            memset(st, 0, BG_STATE * sizeof(double));
            pair_emit_zero(b, c, g.delta);
            continue;
        }
        if (!touching) { /* a bond apart: arms from the radii */
            a1 = g.r1 - 0.5 * g.delta;
            a2 = g.r2 - 0.5 * g.delta;
        }
        contact_out o;
        bg_force(p, &cn, &cs, &g, touching, st, ctx, &o);
        pair_emit(b, c, &acc, o.force, g.n, a1, a2, o.kstiff, g.delta);
        acting += o.kstiff != 0.0;
    }
    pair_acc_flush(b, &acc);
    return acting;
}

static void bg_single(const void *params, const contact_geom *g, double *state,
                      const contact_ctx *ctx, contact_out *out)
{
    const burgers_params *p = params;
    bg_coef cn, cs;
    coef(&p->n, ctx->dt, p->exact, &cn);
    coef(&p->s, ctx->dt, p->exact, &cs);
    bg_force(p, &cn, &cs, g, g->delta > 0.0, state, ctx, out);
}

static double bg_stiffness(const void *params, double r1, double r2)
{
    (void)r1, (void)r2;
    const burgers_params *p = params;
    return (p->n.inv_km > 0 ? 1.0 / p->n.inv_km : 0.0) + (p->s.inv_km > 0 ? 1.0 / p->s.inv_km : 0.0);
}

static double bg_energy(const void *params, double r1, double r2, double delta,
                        const double *st)
{
    (void)r1, (void)r2, (void)delta;
    const burgers_params *p = params;
    double e = 0.5 * st[BG_FN] * st[BG_FN] * p->n.inv_km;
    e += 0.5 * v3_dot(st + BG_FS, st + BG_FS) * p->s.inv_km;
    if (p->n.inv_kk > 0) e += 0.5 * st[BG_UKN] * st[BG_UKN] / p->n.inv_kk;
    if (p->s.inv_kk > 0) e += 0.5 * v3_dot(st + BG_UKS, st + BG_UKS) / p->s.inv_kk;
    return e;
}

static void bg_bond(const void *params, double *st, double delta)
{
    (void)params;
    memset(st, 0, BG_STATE * sizeof(double));
    st[BG_FLAGS] = BG_BONDED;
    st[BG_UPREV] = delta;
}

static int bg_bond_state(const double *st)
{
    int f = (int)st[BG_FLAGS];
    return (f & BG_BROKEN) ? 2 : (f & BG_BONDED) ? 1 : 0;
}

/* the flags are a small integer: a checkpoint's must be, before the kernels cast them */
static int bg_state_valid(const double *st)
{
    double f = st[BG_FLAGS];
    return f >= 0.0 && f <= (double)(BG_BONDED | BG_BROKEN | BG_TOUCHED) && f == floor(f);
}

const law_ops adem_burgers_ops = {
    .law = ADEM_LAW_BURGERS,
    .name = "burgers",
    .state_size = BG_STATE,
    .param_size = sizeof(burgers_params),
    .pair_kernel = bg_pair_kernel,
    .single = bg_single,
    .stiffness = bg_stiffness,
    .energy = bg_energy,
    .bond = bg_bond,
    .bond_state = bg_bond_state,
    .state_valid = bg_state_valid,
};
