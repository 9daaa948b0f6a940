/* The contact-law interface: how a law plugs into the step without the step knowing it.
 *
 * A law is an ops table. The world keeps one "bucket" per assigned model; at each
 * neighbour-list rebuild the pairs are sorted into buckets, and at each step the bucket's
 * `pair_kernel` runs over its pairs in one tight loop (no branch on the law inside). Sphere-
 * wall contacts are fewer and go one by one through `single`. Each contact owns
 * `state_size` doubles of history (zero = no history; a pair whose state is all zero is not
 * carried across rebuilds), which the law may rotate with the contact frame.
 */
#ifndef ADEM_LAW_H
#define ADEM_LAW_H

#include <asphaltdem/contact.h>

#include "core/core.h"

/* Geometry and kinematics of one contact: side 1 and side 2, n from 1 to 2. */
typedef struct contact_geom {
    double n[3];       /* unit normal from side 1 to side 2 */
    double delta;      /* overlap, m (> 0 in contact) */
    double vr[3];      /* velocity of side 2 relative to side 1 at the contact point, m/s */
    double r1, r2;     /* radii (r1 = 0 for a wall) */
    double inv_m1, inv_m2; /* inverse body masses (0 = infinite: wall or fixed body) */
    int wall;          /* 1 if side 1 is a wall */
    double pc;         /* the law's pair constant of this contact (law_ops.pair_const) if the
                          caller keeps it, else NaN (the law computes it) */
} contact_geom;

/* What the law returns for one contact. */
typedef struct contact_out {
    double force[3];   /* on side 2, N */
    double kstiff;     /* k_n + k_s of the contact now (for the step estimate), N/m */
} contact_out;

/* Per-step context of the force evaluation. */
typedef struct contact_ctx {
    double dt;         /* s */
    int update;        /* 0 during the initial force evaluation: history is not advanced */
    int want_stiffness;/* 1: sum the contact stiffnesses per sphere (step estimate, scaling) */
} contact_ctx;

/* Doubles per pair in pair_batch.out, and per sphere in pair_batch.own. */
#define PAIR_OUT 6
#define OWN_W 8

/* A bucket's pairs and the arrays the pair kernel reads and writes; c in [begin, end).
 *
 * Within a bucket the pairs are sorted by side 1, their "owner", and a kernel call always
 * gets whole runs of owners. The sum a sphere's force is made of has one order, whatever
 * the threads: the pairs in order (bucket after bucket), each adding what it does to its
 * side 2 where it comes, and each run of pairs of one owner adding, at its end, the sum (in
 * registers, in pair order) of what they do to that owner. One thread (span NULL) adds all
 * that at once into sf, st, sk. With several threads, thread t runs the owners [lo, hi) and
 * adds at once only what goes to "local" spheres: sphere i is local if span[2i] >= lo and
 * span[2i + 1] < hi, where span holds the lowest and the highest index among i and the
 * owners of all pairs where i is side 2; then every term of i's sum comes from this thread,
 * in order. For the others, side 2 goes to out only and an owner's run sum to `own`, and
 * they are summed in the same order afterwards (bp_forces). */
typedef struct pair_batch {
    const double *x, *v, *w, *r, *inv_mb;  /* sphere arrays */
    const uint32_t *pi, *pj;               /* sphere indices of side 1 (owner) and side 2 */
    const double *shift;                   /* 3 per pair (added to x_j - x_i), or NULL */
    double *state;                         /* state_size per pair, bucket-local index */
    size_t state_offset;                   /* global index of the bucket's first pair */
    double *out;                           /* PAIR_OUT per pair: force [0..2] and torque
                                              [3..5] on side 2 (zero when apart), always */
    double *kst;                           /* 1 per pair: stiffness, > 0 iff the pair acts;
                                              0 also means "its state is zero" (a rebuild
                                              marks pairs with carried history -1) */
    double *ov;                            /* 1 per pair: overlap if > 0; < 0 when apart */
    const double *pc;                      /* 1 per pair: the law's pair constant */
    double *own;                           /* OWN_W per sphere, this bucket's block: the run
                                              sum of a non-local owner, force [0..2], torque
                                              [3..5], stiffness [6], and [7] = 1 + the run's
                                              first pair (0: no run stored) */
    double *sf, *st, *sk;                  /* force, torque (3 per sphere) and stiffness (1;
                                              NULL: not summed) added to at once */
    const uint32_t *span;
    uint32_t lo, hi;
} pair_batch;

static inline int pair_local(const pair_batch *b, size_t i)
{
    return !b->span || (b->span[2 * i] >= b->lo && b->span[2 * i + 1] < b->hi);
}

/* The running sums of one owner inside a kernel call. */
typedef struct pair_acc {
    uint32_t i;
    int any;
    size_t c0; /* the run's first pair */
    double f[3], t[3], k;
} pair_acc;

static inline void pair_acc_flush(const pair_batch *b, pair_acc *a)
{
    if (!a->any) return;
    a->any = 0;
    if (pair_local(b, a->i)) {
        double *f = b->sf + 3 * (size_t)a->i, *t = b->st + 3 * (size_t)a->i;
        f[0] += a->f[0], f[1] += a->f[1], f[2] += a->f[2];
        t[0] += a->t[0], t[1] += a->t[1], t[2] += a->t[2];
        if (b->sk) b->sk[a->i] += a->k;
        return;
    }
    double *o = b->own + (size_t)OWN_W * a->i;
    o[0] = a->f[0], o[1] = a->f[1], o[2] = a->f[2];
    o[3] = a->t[0], o[4] = a->t[1], o[5] = a->t[2];
    o[6] = a->k;
    o[7] = (double)(a->c0 + 1);
}

/* Stores the result of pair c from the force F on side 2 and the torques t1 on side 1 (the
 * owner) and t2 on side 2, k the stiffness (0: apart) and ov the overlap. */
static inline void pair_emit_t(const pair_batch *b, size_t c, pair_acc *a, const double *F,
                               const double *t1, const double *t2, double k, double ov)
{
    uint32_t i = b->pi[c];
    if (!a->any || a->i != i) {
        pair_acc_flush(b, a);
        a->i = i, a->any = 1, a->c0 = c;
        a->f[0] = a->f[1] = a->f[2] = a->t[0] = a->t[1] = a->t[2] = a->k = 0.0;
    }
    /* out is complete in both ways of summing: a run may change its thread count, and a
     * pair that stops acting is not written again */
    double *o = b->out + PAIR_OUT * c;
    o[0] = F[0], o[1] = F[1], o[2] = F[2];
    o[3] = t2[0], o[4] = t2[1], o[5] = t2[2];
    size_t j = b->pj[c];
    if (pair_local(b, j)) {
        /* the same sums, in the same order, as the gather (which starts from +0 too) */
        double *f = b->sf + 3 * j, *t = b->st + 3 * j;
        f[0] += F[0], f[1] += F[1], f[2] += F[2];
        t[0] += t2[0], t[1] += t2[1], t[2] += t2[2];
        if (b->sk) b->sk[j] += k;
    }
    a->f[0] -= F[0], a->f[1] -= F[1], a->f[2] -= F[2];
    a->t[0] += t1[0], a->t[1] += t1[1], a->t[2] += t1[2];
    a->k += k;
    b->kst[c] = k;
    b->ov[c] = ov;
}

/* As pair_emit_t, from the unit normal n and the lever arms a1, a2: with T = n x F, the
 * torque on side 1 (arm a1 n, force -F) is -a1 T, on side 2 (arm -a2 n) -a2 T. */
static inline void pair_emit(const pair_batch *b, size_t c, pair_acc *a, const double *F,
                             const double *n, double a1, double a2, double k, double ov)
{
    double T0 = n[1] * F[2] - n[2] * F[1], T1 = n[2] * F[0] - n[0] * F[2],
           T2 = n[0] * F[1] - n[1] * F[0];
    const double t1[3] = {-(a1 * T0), -(a1 * T1), -(a1 * T2)},
                 t2[3] = {-(a2 * T0), -(a2 * T1), -(a2 * T2)};
    pair_emit_t(b, c, a, F, t1, t2, k, ov);
}

/* Stores "no force" for a pair apart (the owner's sums do not change). */
static inline void pair_emit_zero(const pair_batch *b, size_t c, double ov)
{
    double *o = b->out + PAIR_OUT * c;
    o[0] = o[1] = o[2] = o[3] = o[4] = o[5] = 0.0;
    b->kst[c] = 0.0;
    b->ov[c] = ov;
}

typedef struct law_ops {
    adem_contact_law law;
    const char *name;
    size_t state_size;   /* doubles per contact */
    size_t param_size;   /* bytes of the parameter block */
    /* returns the number of pairs of [begin, end) that act */
    size_t (*pair_kernel)(const void *params, const pair_batch *b, size_t begin, size_t end,
                          const contact_ctx *ctx);
    void (*single)(const void *params, const contact_geom *g, double *state,
                   const contact_ctx *ctx, contact_out *out);
    /* k_n + k_s of a contact between radii r1 and r2 (r1 = 0: wall), N/m */
    double (*stiffness)(const void *params, double r1, double r2);
    /* elastic energy stored in a contact, J */
    double (*energy)(const void *params, double r1, double r2, double delta,
                     const double *state);
    /* optional: a constant of the pair computed at each rebuild (e.g. the damping
     * coefficient), from the radii and inverse body masses */
    double (*pair_const)(const void *params, double r1, double r2, double im1, double im2);
    /* optional (NULL for laws without bonds): makes a fresh state a bond at overlap delta */
    void (*bond)(const void *params, double *state, double delta);
    /* optional: 0 no bond, 1 intact bond (the pair stays in the list), 2 broken bond */
    int (*bond_state)(const double *state);
    /* optional: 1 if a (finite) state read from a checkpoint is one the law can hold (its
     * flags, say), else 0 */
    int (*state_valid)(const double *state);
} law_ops;

/* The handle behind adem_contact_model: a law and its parameter block. */
struct adem_contact_model {
    const law_ops *ops;
    void *params;
};

/* Copies a model (for the world's tables). */
adem_status contact_model_clone(const adem_contact_model *m, adem_contact_model **out);

extern const law_ops adem_linear_ops;
extern const law_ops adem_burgers_ops;

/* Shared geometry of a sphere pair for pair kernels: fills g and arms; returns 0 if the
 * spheres do not overlap (g->delta then holds the negative gap and, unless `always`, the
 * rest of g is not filled). */
static inline int pair_geometry_ex(const pair_batch *b, size_t c, contact_geom *g, double *a1,
                                   double *a2, int always)
{
    size_t i = b->pi[c], j = b->pj[c];
    const double *xi = b->x + 3 * i, *xj = b->x + 3 * j;
    double d[3] = {xj[0] - xi[0], xj[1] - xi[1], xj[2] - xi[2]};
    if (b->shift) {
        d[0] += b->shift[3 * c], d[1] += b->shift[3 * c + 1], d[2] += b->shift[3 * c + 2];
    }
    double r1 = b->r[i], r2 = b->r[j], rs = r1 + r2;
    double dist2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    g->r1 = r1, g->r2 = r2;
    int touching = dist2 < rs * rs;
    if (!touching && !always) {
        g->delta = -1.0; /* apart; the gap itself is not needed (saves a square root) */
        return 0;
    }
    double dist = sqrt(dist2), inv = 1.0 / dist;
    double n[3] = {d[0] * inv, d[1] * inv, d[2] * inv};
    double delta = rs - dist;
    *a1 = r1 - 0.5 * delta;
    *a2 = r2 - 0.5 * delta;
    /* contact point velocities: v + w x arm, arm_1 = a1 n, arm_2 = -a2 n */
    const double *vi = b->v + 3 * i, *vj = b->v + 3 * j;
    const double *wi = b->w + 3 * i, *wj = b->w + 3 * j;
    double s1 = *a1, s2 = *a2;
    double wsum[3] = {s1 * wi[0] + s2 * wj[0], s1 * wi[1] + s2 * wj[1],
                      s1 * wi[2] + s2 * wj[2]};
    /* (vj - a2 wj x n) - (vi + a1 wi x n) = vj - vi - (a1 wi + a2 wj) x n */
    g->vr[0] = vj[0] - vi[0] - (wsum[1] * n[2] - wsum[2] * n[1]);
    g->vr[1] = vj[1] - vi[1] - (wsum[2] * n[0] - wsum[0] * n[2]);
    g->vr[2] = vj[2] - vi[2] - (wsum[0] * n[1] - wsum[1] * n[0]);
    g->n[0] = n[0], g->n[1] = n[1], g->n[2] = n[2];
    g->delta = delta;
    g->inv_m1 = b->inv_mb[i];
    g->inv_m2 = b->inv_mb[j];
    g->wall = 0;
    g->pc = b->pc[c];
    return touching;
}

static inline int pair_geometry(const pair_batch *b, size_t c, contact_geom *g, double *a1,
                                double *a2)
{
    return pair_geometry_ex(b, c, g, a1, a2, 0);
}

#endif
