/* The particle store: structure-of-arrays data of spheres, clumps and bodies.
 *
 * This is the internal interface between the world module (which owns it) and the modules
 * that run the step (broadphase, contact, integrate, fixture): they read and write the arrays
 * below and nothing else of the world. Spheres are the contact entities (balls and the pebbles
 * of clumps); bodies are what the user sees (a ball or a clump), with stable ids.
 *
 * Hot per-sphere arrays (3 doubles per sphere where vectorial): x, v, w, f, t, r, inv_mb.
 * For a ball: m_dyn = mass (0 if fixed), inv_m = 1/mass (0 if fixed), inv_i likewise.
 * For a pebble: m_dyn = inv_m = inv_i = 0, so that the ball kernels leave it alone; its
 * state is set from its clump.
 */
#ifndef ADEM_STORE_H
#define ADEM_STORE_H

#include "core/core.h"

typedef struct adem_store {
    /* spheres */
    size_t ns, cap_s;
    double *x, *v, *w;     /* 3 ns */
    double *f, *t;         /* 3 ns: contact force and torque (about the sphere centre) */
    double *r;             /* ns */
    double *m_dyn;         /* ns: mass that gravity and damping act on (0 for pebbles/fixed) */
    double *inv_m, *inv_i; /* ns: inverse mass and inertia of a ball (0 for pebbles/fixed) */
    double *inv_mb;        /* ns: inverse mass of the sphere's body (0 if fixed), for damping */
    double *kstiff;        /* ns: sum of contact stiffnesses of the last force evaluation */
    double *alt;           /* 2 ns: a ball's total force and torque of the last step (before
                              damping) projected on fixed directions, for the instability
                              check (motion.c) */
    uint8_t *alt_n;        /* ns: the steps in a row whose force or torque reversed and grew */
    int32_t *mat;          /* ns */
    int32_t *clump;        /* ns: clump index, -1 for a ball */
    int64_t *sid;          /* ns: stable sphere id */
    int64_t *body;         /* ns: body id */

    /* clumps */
    size_t nc, cap_c;
    double *cx, *cv, *cL;  /* 3 nc: centre, velocity, angular momentum (world frame) */
    double *cw;            /* 3 nc: angular velocity (world), derived from cL */
    double *cq;            /* 4 nc: orientation quaternion body -> world (w, x, y, z) */
    double *cI;            /* 3 nc: principal inertia */
    double *cm;            /* nc: mass */
    double *cvol;          /* nc: volume */
    double *crad;          /* nc: bounding radius about the centre */
    double *cf, *ct;       /* 3 nc: total force and torque of the last step */
    uint8_t *cfixed;       /* nc */
    int64_t *cbody;        /* nc: body id */
    size_t *peb_start;     /* nc + 1: CSR into peb_idx / peb_b */
    size_t npeb, cap_peb;
    size_t *peb_idx;       /* npeb: sphere index of each pebble (updated on reorder) */
    double *peb_b;         /* 3 npeb: pebble centre in the body frame */

    /* bodies */
    size_t nb, cap_b;
    uint8_t *bkind;        /* nb: 0 ball, 1 clump */
    size_t *bidx;          /* nb: sphere index of a ball, clump index of a clump */
    double *bx0;           /* 3 nb: position at creation (for displacement) */
    double *bext;          /* 6 nb: external force and torque, or NULL if never set */
    uint8_t *bfixed;       /* nb */

    /* set by the broadphase at each rebuild: near[i] = 1 iff sphere i has neighbours in the
     * contact list (used by the stability check); NULL before */
    const uint8_t *near;

    int64_t next_sid;
    int sphere_order_changed; /* set when spheres were reordered (lists must be rebuilt) */
    void *scratch;            /* store_permute's buffer, kept between reorderings */
    size_t cap_scratch;       /* bytes */
    /* (written at every chained step, read by every thread: a line of its own) */
    ADEM_LINE_PAD(pad0_);
    /* 1: f and t of every sphere are zero: the last force completion, fused with the next
     * step's first half (motion_finish_job.half: nobody reads the totals in between), wrote
     * zeros instead of the totals, and the next force evaluation adds to them without
     * clearing them first (bp_forces_team); that evaluation sets it back to 0
     * (bp_forces_end). A reordering keeps the zeros. */
    int f_zero;
    ADEM_LINE_PAD(pad1_);
} adem_store;

adem_status store_reserve_spheres(adem_store *s, size_t n);
adem_status store_reserve_bodies(adem_store *s, size_t n);
adem_status store_reserve_clumps(adem_store *s, size_t nc, size_t npeb);
void store_free(adem_store *s);

/* Reorders the spheres so that new index k holds old sphere perm[k]; keeps the body and clump
 * maps consistent. The arrays are moved by up to `threads` threads (one array each at a
 * time). */
adem_status store_permute(adem_store *s, const size_t *perm, int threads);

/* Sets pebble positions, velocities and angular velocities of clump c from its rigid state. */
void store_clump_update_pebbles(adem_store *s, size_t c);

/* Derives the clump's world angular velocity from its angular momentum and orientation. */
void store_clump_update_omega(adem_store *s, size_t c);

#endif
