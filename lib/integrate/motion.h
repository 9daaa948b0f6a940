/* Kernels of the explicit integrator over the particle store: velocity-Verlet kicks and
 * drifts, force completion (gravity, external loads, clump sums, local damping, density
 * scaling), the clump rotation and the stability check. */
#ifndef ADEM_MOTION_H
#define ADEM_MOTION_H

#include <asphaltdem/integrator.h>

#include "core/part.h"
#include "core/split.h"
#include "core/tslot.h"
#include "io/ckset.h"
#include "world/store.h"

/* motion_params.density_scaling beyond the public modes: bodies lighter than min_mass get
 * that inertial mass (adem_integrator_def.min_body_mass). */
#define MOTION_SCALE_MIN_MASS 3

/* A body whose total force or torque reverses and grows at this many steps in a row is
 * unstable (see alt_check in motion.c). */
#define MOTION_ALT_STEPS 16

typedef struct motion_ws {
    size_t cap_s, cap_c;
    double *im, *ii;   /* per sphere: inverse (possibly scaled) mass and inertia */
    double *cim, *cis; /* per clump: inverse scaled mass, inertia scale factor */
    double *calt;      /* 2 per clump: force and torque of the last step, projected (motion.c) */
    uint8_t *calt_n;   /* per clump: the steps in a row whose force or torque reversed, grew */
    size_t cap_alt;
    int scaled;
    int plane; /* motion_params.plane of the last completion */
    size_t ns_done, nc_done; /* spheres and clumps of the last completion */
    adem_tslots red; /* the threads' partial results (largest speeds, divergence) */
} motion_ws;

typedef struct motion_params {
    double dt;
    double alpha;      /* local damping */
    int density_scaling;
    double safety;
    double min_mass; /* kg, with density_scaling = MOTION_SCALE_MIN_MASS */
    double max_speed;
    int plane; /* 0: 3-D motion; 1, 2, 3: plane mode, normal along axis plane - 1 */
    const double *gravity;
    double (*kfloor)(const void *ctx, int32_t mat, double r); /* stiffness floor */
    const void *kfloor_ctx;
    int threads;
    adem_split *split; /* shares of the sphere passes (NULL: equal); finish times itself */
} motion_params;

void motion_ws_free(motion_ws *ws);

/* Completes the forces after the contact evaluation: f and t of balls become the total
 * (damped) force and torque; cf and ct of clumps likewise; sets the inverse masses used by
 * the kicks (scaled under density scaling). With `kick`, also the second half kick of the
 * step `step` and the stability check: ADEM_ERR_UNSTABLE (with the message) if a body
 * diverged. */
adem_status motion_finish_forces(adem_store *s, motion_ws *ws, const motion_params *p, int kick,
                                 int64_t step);

/* motion_finish_forces in three parts, for a caller that runs the force evaluation and the
 * completion in one team of threads: _begin (one thread, before), _team (every thread of
 * the team, or one thread alone without a team) and _end (one thread, after). A thread may
 * call _team once per part of its range (adem_part; NULL: all of it), each part when the
 * forces of its spheres are complete, `first` set at its first call of the evaluation; the
 * call with `last` set does the clumps, after one barrier of the team if there are clumps
 * (their pebbles' forces must be complete): every thread of the team makes that call.
 * A job kept from one step to the next with the same inputs is not written again by _begin
 * (its lines stay in the other threads' caches). */
typedef struct motion_finish_job {
    adem_store *s;
    motion_ws *ws;
    const motion_params *p;
    int kick;
    /* half = 1 (with kick; set by the caller, _begin leaves half and x0 as they are: zero in
     * a new job): the next step's first half kick and drift follow in the same pass, for the
     * same p (as motion_first_half with x0, which may be NULL); then m is its largest
     * squared pebble displacement from x0 and, after _end, drift the largest distance a
     * sphere drifted (as motion_first_half's). A body found unstable is not advanced. */
    int half;
    const double *x0;
    /* the results, written at every step: a line of their own */
    ADEM_LINE_PAD(pad_);
    int bad;             /* set if a body diverged */
    double m, vv, drift; /* vv: the largest squared drift speed (combined by _end) */
    int nth;             /* threads that ran _team (set by its thread 0) */
} motion_finish_job;
adem_status motion_finish_begin(motion_finish_job *job, adem_store *s, motion_ws *ws,
                                const motion_params *p, int kick);
void motion_finish_team(motion_finish_job *job, const adem_part *part, int first, int last);
adem_status motion_finish_end(motion_finish_job *job, int64_t step);

/* Makes room for the partial results of `threads` threads (motion_first_half runs on at
 * most as many threads as there is room for; motion_finish_begin makes room itself). */
adem_status motion_reserve(motion_ws *ws, int threads);

/* First half kick and drift (balls and clumps, pebbles follow their clumps). Returns the
 * largest squared displacement of a clump's pebble from x0 (3 per sphere; NULL: returns 0),
 * and in *drift the largest distance a sphere drifted in this step (dt |v|, rounded up): the
 * caller sums these into a bound on the displacements of the others since x0, which needs
 * no pass over x0. */
double motion_first_half(adem_store *s, motion_ws *ws, const motion_params *p,
                         const double *x0, double *drift);

/* Plane mode with the normal along `axis`: zeroes every body's velocity along the axis and
 * its angular velocity (a clump's angular momentum) across it, and the force and torque
 * components that plane mode drops; the clumps' pebbles follow. */
void motion_plane_project(adem_store *s, int axis);

/* The inertial masses of the last completion over the free bodies: (sum - true sum) / true
 * sum and the largest inertial / true ratio (adem_integrator_mass_scaling_get). */
adem_status motion_mass_scaling(const adem_store *s, const motion_ws *ws, double *added,
                                double *max_factor);

/* Critical step estimate (see adem_integrator_critical_dt). */
double motion_critical_dt(const adem_store *s, const motion_params *p);

/* Checkpoints (io/ckset.h, group "motion/"): the inertial masses of the last completion,
 * which the next step's first half kick reads, and its mode. */
adem_status motion_ckpt_save(const motion_ws *ws, const adem_store *s, ck_set *out);
adem_status motion_ckpt_check(const ck_set *in, size_t ns, size_t nc);
adem_status motion_ckpt_reserve(motion_ws *ws, size_t ns, size_t nc);
void motion_ckpt_apply(motion_ws *ws, const ck_set *in);

#endif
