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

/** adem_integrator_def.density_scaling: the bodies' own masses and inertias (default). */
#define ADEM_DENSITY_SCALING_OFF 0
/** adem_integrator_def.density_scaling: every free body's inertial mass set to K tau^2 (K: the
 * summed stiffness of its contacts this step, at least the stiffest its material can meet;
 * tau = dt / safety), so that each body's critical step is tau; a ball's inertia m r^2 of that
 * mass, a clump's moments scaled alike so that the smallest is K r^2 tau^2 (r: the bounding
 * radius). Heavy bodies get lighter too. */
#define ADEM_DENSITY_SCALING_ALL 1
/** adem_integrator_def.density_scaling: masses and inertias only raised, where a body's own
 * critical step is below tau: mass max(m, K tau^2); a ball's inverse inertia min(1 / I,
 * 1 / (K tau^2 r^2)); a clump's moments times max(1, K r^2 tau^2 / I_min). Bodies whose
 * critical step is at least tau move exactly as without scaling. */
#define ADEM_DENSITY_SCALING_RAISE 2

/** Opaque integrator handle. */
typedef struct adem_integrator adem_integrator;

/** Definition of an integrator; fill with adem_integrator_def_init(). */
typedef struct adem_integrator_def {
    uint32_t version;       /**< set by adem_integrator_def_init() */
    double dt;              /**< time step, s; 0 = automatic: safety x the critical step
                                 estimate (see adem_integrator_critical_dt), estimated at the
                                 first step, every auto_dt_interval steps and whenever bodies,
                                 fixtures or contact models were added, changed or removed, or
                                 bodies fixed or freed, since the last estimate; default 0 */
    double safety;          /**< safety factor of the automatic step, in (0, 1]; default 0.2 */
    int auto_dt_interval;   /**< with dt = 0, re-estimate the step every this many steps
                                 (0 = only at the first step); default 0 */
    double local_damping;   /**< PFC local damping alpha in [0, 1): each force and torque
                                 component is reduced by alpha |F| sign(v); 0.7 is PFC's
                                 quasi-static default; default 0 */
    int density_scaling;    /**< ADEM_DENSITY_SCALING_OFF (0, default), _ALL (1: inertial
                                 masses scaled so that each body's critical step equals
                                 dt / safety) or _RAISE (2: raised only where a body's
                                 critical step is below dt / safety); quasi-static runs only
                                 (the dynamics change; gravity acts on the true masses); dt
                                 must be given */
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
    double min_body_mass;   /**< kg; with density scaling off: bodies lighter than this get
                                 this inertial mass (inertia scaled alike: times
                                 min_body_mass / m; gravity acts on the true mass), 0 = off;
                                 default 0 */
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
 * body's speed exceeds max_speed, when it moves more than half its radius in one step, when
 * a force or velocity is not finite, or when the body's total force (or torque) has reversed
 * its direction and grown at each of the last 16 steps: the signature of a mode above the
 * stability limit of the explicit step (omega dt > 2: Verlet then amplifies it by a real
 * factor below -1 a step), which a mode the step resolves does not show (even at omega dt =
 * 1.9976 it grows for fewer steps in a row), caught while its amplitude is still small,
 * before it throws the body about with status OK. The run then stops with
 * ADEM_ERR_UNSTABLE and a message naming the step, the body, what diverged, dt and the
 * critical step estimate. The world keeps the state of that step (the
 * step counter includes it) for inspection, and refuses to run on (ADEM_ERR_STATE) until
 * its state is set again with adem_world_set_state. ADEM_ERR_INVALID for nsteps < 0 or more
 * steps than the world's step counter (int64) can count.
 */
ADEM_API adem_status adem_integrator_run_steps(adem_integrator *it, int64_t nsteps,
                                               adem_step_fn fn, void *user);

/**
 * Runs whole steps until the next one would end after `t_end` (s): the world's time then lies
 * within one step below t_end (or on it; a step that ends within 1e-9 dt past t_end counts as
 * ending on it, so that the rounding of the accumulated time does not drop a step). No step is
 * shortened: run_until(t1) then run_until(t2) makes the same steps, and the same state bit for
 * bit, as run_until(t2) alone. A caller that needs the state at an exact time takes the state
 * of the step at or below it (or chooses dt so that the time is a multiple of it).
 * ADEM_ERR_INVALID for a t_end that is not finite, before the world's time, or (with a known
 * dt) more than 1e18 steps away.
 */
ADEM_API adem_status adem_integrator_run_until(adem_integrator *it, double t_end,
                                               adem_step_fn fn, void *user);

/** Current time step, s (the estimate if automatic, after the first step or estimate); 0 for
 *  NULL (the last error names the argument). */
ADEM_API double adem_integrator_dt(const adem_integrator *it);

/** Sets a fixed time step (s); 0 returns to automatic. */
ADEM_API adem_status adem_integrator_set_dt(adem_integrator *it, double dt);

/**
 * Critical-step estimate of the world now, s: the minimum over bodies of sqrt(m / K) with K
 * the sum of the normal and shear stiffnesses of the body's contacts (at least one contact
 * with the stiffest model its material can meet), and likewise sqrt(I / (K r^2)) for
 * rotation (r: the ball radius or the clump's bounding radius; K includes the normal
 * stiffness, a conservative bound). The contacts are those of the last step whose count is
 * a multiple of 64 (the steps sum the stiffnesses then, and at every step under density
 * scaling), or of the present state before the first step and after a change of bodies,
 * fixtures or contact models. The true masses: under density scaling or min_body_mass the
 * bodies move with larger ones. A fixed dt up to about 1.5 times this estimate is often
 * still stable (the rotational bound is conservative); the run's instability check tells.
 */
ADEM_API adem_status adem_integrator_critical_dt(adem_integrator *it, double *out);

/**
 * The inertial masses of the last step (density scaling or min_body_mass), over the free
 * bodies: *out_added_fraction = (sum of inertial masses - sum of true masses) / sum of true
 * masses, *out_max_factor = the largest inertial / true mass ratio (0 and 1 without scaling
 * or without free bodies). Computed on the caller's thread from what the step kept, at no
 * cost to the step. ADEM_ERR_STATE if bodies were added since the last step.
 */
ADEM_API adem_status adem_integrator_mass_scaling_get(double *out_added_fraction,
                                                      double *out_max_factor,
                                                      const adem_integrator *it);

#ifdef __cplusplus
}
#endif

#endif
