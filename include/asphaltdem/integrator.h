/**
 * @file integrator.h
 * @brief The explicit integrator: time step, local damping, density scaling, running.
 *
 * Velocity Verlet (equivalent to PFC's centred differences): half kick, drift, forces, half
 * kick. Clumps rotate with a symmetric splitting of the free rigid-body motion into exact
 * rotations about the principal axes (Dullweber, Leimkuhler & McLachlan 1997), which keeps the
 * angular momentum of a free body exact up to rounding and its energy bounded.
 */
#ifndef ASPHALTDEM_INTEGRATOR_H
#define ASPHALTDEM_INTEGRATOR_H

#include <asphaltdem/base.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque integrator handle. */
typedef struct adem_integrator adem_integrator;

/** Definition of an integrator; fill with adem_integrator_def_init(). */
typedef struct adem_integrator_def {
    uint32_t version;       /**< set by adem_integrator_def_init() */
    double dt;              /**< time step, s; 0 = automatic: safety x the critical step
                                 estimate (see adem_integrator_critical_dt); default 0 */
    double safety;          /**< safety factor of the automatic step, in (0, 1]; default 0.2 */
    int auto_dt_interval;   /**< with dt = 0, re-estimate the step every this many steps
                                 (0 = only at the first step); default 0 */
    double local_damping;   /**< PFC local damping alpha in [0, 1): each force and torque
                                 component is reduced by alpha |F| sign(v); 0.7 is PFC's
                                 quasi-static default; default 0 */
    int density_scaling;    /**< 1: inertial masses scaled so that each body's critical
                                 step equals dt / safety (quasi-static runs only: the
                                 dynamics change); dt must be given; default 0 */
    double max_speed;       /**< a body faster than this (m/s) counts as unstable; default 1e3 */
    int plane_axis;         /**< -1 (default): 3-D motion. 0, 1 or 2: plane mode (a 2-D
                                 section model) with the section normal along x, y or z:
                                 every body keeps its coordinate along that axis (velocity 0
                                 along it) and rotates only about it (angular velocity along
                                 it only). The force component along the axis and the torque
                                 components across it are dropped (the body's reported force
                                 and torque are what remains). A clump turns about the fixed
                                 world axis with its moment of inertia about that axis. The
                                 velocity along the axis and the angular velocity (for a
                                 clump: the angular momentum) across it are set to 0 whenever
                                 the run sets up the forces: at its first step and after
                                 every adem_world_set_state (in a step callback too) */
} adem_integrator_def;

/** Fills `def` with the defaults listed in adem_integrator_def. */
ADEM_API void adem_integrator_def_init(adem_integrator_def *def);

/** Creates an integrator for `world` (the world must outlive it). */
ADEM_API adem_status adem_integrator_create(adem_integrator **out, adem_world *world,
                                            const adem_integrator_def *def);

/** Destroys an integrator. NULL is a no-op. */
ADEM_API void adem_integrator_destroy(adem_integrator *it);

/**
 * Per-step callback of a run: called after every completed step with the world at time
 * `time`. It may read state, set external forces, move fixtures. Return nonzero to stop the
 * run; the run then returns ADEM_ERR_CALLBACK.
 */
typedef int (*adem_step_fn)(adem_world *world, int64_t step, double time, void *user);

/**
 * Runs `nsteps` steps, calling `fn` (may be NULL) after each. A step is unstable when a
 * body's speed exceeds max_speed, when it moves more than half its radius in one step, or when
 * a force or velocity is not finite; the run then stops with ADEM_ERR_UNSTABLE and a message
 * naming the step, the body and what diverged. The world keeps the state of that step (the
 * step counter includes it) for inspection, and refuses to run on (ADEM_ERR_STATE) until
 * its state is set again with adem_world_set_state.
 */
ADEM_API adem_status adem_integrator_run_steps(adem_integrator *it, int64_t nsteps,
                                               adem_step_fn fn, void *user);

/** Runs until the world's time reaches `t_end` (s); the last step is shortened to land on it. */
ADEM_API adem_status adem_integrator_run_until(adem_integrator *it, double t_end,
                                               adem_step_fn fn, void *user);

/** Current time step, s (the estimate if automatic, after the first step or estimate). */
ADEM_API double adem_integrator_dt(const adem_integrator *it);

/** Sets a fixed time step (s); 0 returns to automatic. */
ADEM_API adem_status adem_integrator_set_dt(adem_integrator *it, double dt);

/**
 * Critical-step estimate of the world now, s: the minimum over bodies of sqrt(m / K) with K
 * the sum of the normal and shear stiffnesses of the body's contacts (at least one contact
 * with the stiffest model its material can meet), and likewise sqrt(I / (K r^2)) for
 * rotation (r: the ball radius or the clump's bounding radius; K includes the normal
 * stiffness, a conservative bound).
 */
ADEM_API adem_status adem_integrator_critical_dt(adem_integrator *it, double *out);

#ifdef __cplusplus
}
#endif

#endif
