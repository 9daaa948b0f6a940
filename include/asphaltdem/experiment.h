/**
 * @file experiment.h
 * @brief Laboratory experiments built on the public API: the stress servo platen and the
 *        virtual uniaxial creep test of the mastic, with the calibration of its contact
 *        parameters on the DEM specimen itself.
 *
 * Everything here composes world.h, contact.h, fixture.h, integrator.h and material.h; it
 * uses no engine internals, so it is also a worked example of a user-written protocol.
 */
#ifndef ASPHALTDEM_EXPERIMENT_H
#define ASPHALTDEM_EXPERIMENT_H

#include <asphaltdem/base.h>
#include <asphaltdem/fixture.h>
#include <asphaltdem/material.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* Stress servo platen                                                                      */
/* ---------------------------------------------------------------------------------------- */

/** What the servo holds. */
typedef enum adem_servo_mode {
    ADEM_SERVO_STRESS = 0, /**< target is a stress, Pa: force = stress x area */
    ADEM_SERVO_FORCE = 1   /**< target is a force, N */
} adem_servo_mode;

/**
 * Definition of a servo-controlled plane wall; fill with adem_servo_def_init().
 *
 * Control law. The measured force is the compressive force of the spheres on the wall,
 * F_m = -F_wall . n (> 0 when the spheres push the wall back; n points into the spheres).
 * Every `interval` steps the wall velocity is set, PFC style, to
 *
 *     v = [G (F_t - F_m) + v_i] n,   clipped to |v| <= max_velocity,
 *
 * so that the wall advances into the spheres while the force is below the target F_t and
 * backs off above it. v_i is an optional integral term (`integral_time` T_i > 0):
 * v_i += G (F_t - F_m) interval dt / T_i, which makes the servo a PI controller.
 *
 * Gain. The automatic gain (gain = 0) is G = relax / (k N_c interval dt), with k the normal
 * stiffness of one sphere-wall contact (`contact_stiffness`), N_c the number of contacts on
 * the wall at the update (when it has none, the last nonzero count, 1 before its first
 * contact, so that a wall that rebounds does not rush back with the gain of one contact) and
 * dt the largest step so far (a step shortened to land on an output time does not raise the
 * gain for the full steps after it). Over one update the wall then moves by the displacement that changes the
 * force of its contacts by relax x the error: with relax <= 1 it never moves farther than
 * what would cancel the error at once, which is the stability limit of the servo, because
 * k N_c bounds the stiffness the wall meets from above (the specimen behind the contacts
 * only adds compliance).
 *
 * Accuracy. In a steady creep at wall speed v the proportional servo holds F_t - v / G,
 * i.e. it lags by relax^-1 k N_c dt v with the automatic gain: small while the wall moves
 * much less per step than the contacts' overlap, and removed by the integral term. Choose
 * T_i longer than the time the specimen needs to carry a change of the platen force across
 * it (a few axial wave periods), or the PI loop rings.
 *
 * The target rises linearly from 0 over `ramp_time` from the time the servo first runs
 * (0 = a step load), like the loading ramp of a test machine. Calls of the user fixture in
 * which the world's time has not moved on (the force set-up before a run or after a change,
 * step estimates) only measure the force; the wall velocity changes at steps only.
 */
typedef struct adem_servo_def {
    uint32_t version;        /**< set by adem_servo_def_init(); do not touch */
    adem_servo_mode mode;    /**< stress or force target; default ADEM_SERVO_STRESS */
    double target;           /**< target stress, Pa (compressive > 0), or force, N; default
                                  0.07e6 (the creep test's 0.07 MPa) */
    double area;             /**< loaded area, m^2, that turns force into stress; > 0 in
                                  stress mode, 0 allowed in force mode (then no stress is
                                  reported); default 0 (must be set in stress mode) */
    double gain;             /**< G, m/(N s); 0 = automatic from contact_stiffness (see
                                  above); default 0 */
    double contact_stiffness;/**< k, normal stiffness of one sphere-wall contact, N/m, for the
                                  automatic gain (for a Burger's contact its Maxwell spring
                                  K_mn); required (> 0) when gain = 0; default 0 */
    double relax;            /**< fraction of the force error corrected per update by the
                                  automatic gain, in (0, 1]; default 0.5 */
    double max_velocity;     /**< largest wall speed, m/s; 0 = no limit; default 0 */
    double integral_time;    /**< integral time T_i of the PI law, s (>= 0); 0 = proportional
                                  only (the PFC servo); default 0 */
    int interval;            /**< steps between velocity updates (>= 1); the wall keeps its
                                  velocity in between; default 1 */
    double ramp_time;        /**< time over which the target rises from 0, s (>= 0; 0 = step);
                                  default 0 */
    double point[3];         /**< a point on the wall at creation, m; default (0, 0, 0) */
    double normal[3];        /**< wall normal pointing into the spheres (normalised on
                                  creation); default (0, 0, -1): a top platen pressing down */
    int32_t material;        /**< material of the wall (selects the contact model); default 0 */
    double half_extent[2];   /**< half sizes of the wall along two in-plane axes, m; 0 =
                                  infinite; default 0 0 */
} adem_servo_def;

/** Fills `def` with the defaults listed in adem_servo_def. NULL is a no-op. */
ADEM_API void adem_servo_def_init(adem_servo_def *def);

/**
 * Adds a servo platen to `world`: a plane wall (adem_fixture_plane_create) moved by a user
 * fixture (adem_fixture_user_create) that runs the control law of adem_servo_def each step,
 * after the contact forces. `*out` is the servo handle for the adem_fixture_servo_*
 * accessors; destroy it with adem_fixture_servo_destroy() (which removes the wall too).
 *
 * Ownership note: the servo's small control state (about 200 bytes) is freed by
 * adem_fixture_servo_destroy(). Destroying the world first frees the wall and the user
 * fixture but not that state (the public fixture API has no destroy hook for user
 * fixtures), so destroy servos before their world. Do not pass the servo handle to
 * adem_fixture_destroy().
 *
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_UNINIT; ADEM_ERR_INVALID (non-finite or out of
 *         range field, zero normal, area <= 0 in stress mode, gain = 0 without a contact
 *         stiffness); ADEM_ERR_RANGE (undefined material); ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_fixture_servo_create(adem_fixture **out, adem_world *world,
                                               const adem_servo_def *def);

/** Removes a servo (its wall and its control fixture) and frees it. NULL, or a fixture
 *  that is not a servo, is a no-op. */
ADEM_API void adem_fixture_servo_destroy(adem_fixture *servo);

/**
 * Compressive stress on the servo wall measured at the last step, Pa (F_m / area).
 * @return ADEM_OK, ADEM_ERR_NULL, ADEM_ERR_INVALID (not a servo handle) or ADEM_ERR_STATE
 *         (force mode without an area)
 */
ADEM_API adem_status adem_fixture_servo_stress(const adem_fixture *servo, double *out);

/** Compressive force on the servo wall measured at the last step, N (F_m). */
ADEM_API adem_status adem_fixture_servo_force(const adem_fixture *servo, double *out);

/** The target the servo holds after its ramp (the def's, or the last one set), Pa or N as
 *  the mode says. */
ADEM_API adem_status adem_fixture_servo_target(const adem_fixture *servo, double *out);

/** Changes the target (Pa or N as the mode says; finite) from the next step on; ends any
 *  ramp still running. */
ADEM_API adem_status adem_fixture_servo_set_target(adem_fixture *servo, double target);

/** Current position of the wall's point, m. */
ADEM_API adem_status adem_fixture_servo_position(const adem_fixture *servo, double out[3]);

/** Displacement of the wall along its normal since creation, m (> 0 = moved into the
 *  spheres, i.e. the compression of the specimen between the platens). */
ADEM_API adem_status adem_fixture_servo_displacement(const adem_fixture *servo, double *out);

/** The servo's plane wall, for the generic fixture queries (adem_fixture_wall_force,
 *  adem_fixture_contact_count); it belongs to the servo, do not destroy it. */
ADEM_API adem_status adem_fixture_servo_wall(const adem_fixture *servo, adem_fixture **out);

/* ---------------------------------------------------------------------------------------- */
/* Virtual uniaxial creep test of the mastic                                                */
/* ---------------------------------------------------------------------------------------- */

/** Contact model between the mastic balls and the two platens. */
typedef enum adem_creep_wall_model {
    /** the mastic's own Burger's model, frictionless, compression only (default): the
     *  whole specimen then responds linearly to the one Burger's operator, so that its
     *  creep compliance is the contact compliance times a factor of the lattice alone */
    ADEM_CREEP_WALL_BURGERS = 0,
    /** frictionless linear spring k_n = K_mn (no shear stiffness) */
    ADEM_CREEP_WALL_LINEAR = 1
} adem_creep_wall_model;

/** How adem_creep_test_calibrate() corrects the micro parameters. */
typedef enum adem_creep_correction {
    /** one factor for all eight parameters from an elastic run of the specimen (the Burger's
     *  model reduced to its Maxwell springs): every parameter is multiplied by
     *  f = E1 eps_elastic / sigma0, the specimen's elastic compliance per macro 1/E1 */
    ADEM_CREEP_CORRECT_ELASTIC = 0,
    /** fit-and-rescale, `fit_iterations` times: fit a macro Burger's model to the DEM creep
     *  curve over t >= error_from (adem_burgers_fit; the first iteration fits the run before
     *  the correction, each further one costs a creep run) and multiply each element's two
     *  contact parameters by target / fitted of its macro parameter (K_mn, K_ms by E1; C_mn,
     *  C_ms by eta1; K_kn, K_ks by E2; C_kn, C_ks by eta2). The fit is used only when it
     *  determines all four parameters (converged, relative standard errors <= 20 %, every
     *  factor within a factor 3 of the elastic one); otherwise the elastic factor is used
     *  for all (E1 and E2 trade off when the data start after the retardation time, and a
     *  partial update would mix an undetermined split with a determined sum). Besides the
     *  lattice's modulus the fit also absorbs the inertial lag of a large lambda, so the
     *  corrected parameters belong to the lambda they were fitted at (default) */
    ADEM_CREEP_CORRECT_FIT = 1
} adem_creep_correction;

struct adem_creep_progress;

/**
 * Output callback of a virtual creep test (adem_creep_test_def.on_output): called at each
 * output time of every creep run, after the strain and stress of that output are recorded,
 * with the test's `world` as it stands then (valid during the call only; read it with the
 * world's getters, write it with adem_snapshot_write, do not keep it), the physical `time`
 * of the output (s), its `index` (0 .. n_output - 1) and the `progress` of the run at that
 * output (stage, run, strain, stress, steps). Return nonzero to stop the test (it then
 * returns ADEM_ERR_CALLBACK).
 */
typedef int (*adem_creep_output_fn)(const adem_world *world, double time, size_t index,
                                    const struct adem_creep_progress *progress, void *user);

/** Version of adem_creep_test_def (set by adem_creep_test_def_init()): 2 since the def
 *  ends with on_output and output_user; a def of the earlier layout (version
 *  ADEM_DEF_VERSION) is refused with ADEM_ERR_UNINIT. */
#define ADEM_CREEP_TEST_DEF_VERSION 0x43540002u

/** Most output times of a creep test (adem_creep_test_def.n_output): more is
 *  ADEM_ERR_INVALID, refused before anything is allocated. */
#define ADEM_CREEP_TEST_MAX_OUTPUT 1000000

/** Most balls a creep test's cylinder may hold: the count is estimated from the lattice's
 *  packing density, 0.7405 (diameter/2)^2 height / (4/3 ball_radius^3), before the lattice
 *  is built, and a cylinder over this limit is ADEM_ERR_INVALID at once (the default
 *  specimen holds about 2e5 balls; a 1e7-ball creep test would run for days). */
#define ADEM_CREEP_TEST_MAX_BALLS 10000000

/**
 * Definition of a virtual creep test; fill with adem_creep_test_def_init().
 *
 * Procedure. Balls of one radius r on a face-centred cubic lattice of touching balls
 * (nearest-neighbour distance 2r, cube axes along x, y, z, a site on the cylinder axis) fill
 * the cylinder of `diameter` x `height` standing on z = 0: a ball is kept when its centre
 * lies within radius diameter/2 - r of the axis and r <= z <= height - r. The bottom platen
 * is a fixed plane wall at z = 0, the top platen a stress servo (adem_fixture_servo_create)
 * starting at the top of the highest balls; the lateral surface is free; there is no
 * gravity. Every sphere pair within `bond_gap` is bonded (adem_world_bond_contacts) with the
 * mastic's Burger's model, with its dashpots divided by `lambda`; the platen contacts follow
 * `wall_model`. The servo (automatic gain with k = K_mn, PI with an integral time of two
 * axial wave periods) ramps the axial stress, over the platen area pi (diameter/2)^2, to
 * `stress` over `ramp_time` and holds it until `duration`. The integrator runs with PFC local
 * damping `local_damping` and the real masses. The axial strain is the platen displacement
 * divided by the specimen's height (top of the highest balls), recorded at the output
 * times.
 *
 * Time scaling: the DEM runs with all dashpots C / lambda and all durations / lambda; the
 * quasi-static response is then exactly the physical one at time lambda x t_DEM (the
 * Burger's law is first order in time), and only inertia makes a difference, which grows
 * with lambda. Reported times are physical.
 *
 * Comparison: the macro strain is the Burger's response (adem_burgers_response) of `macro`
 * to the nominal loading, a linear ramp to `stress` over `ramp_time` and hold.
 */
typedef struct adem_creep_test_def {
    uint32_t version;      /**< set by adem_creep_test_def_init() to
                                ADEM_CREEP_TEST_DEF_VERSION; do not touch */
    double diameter;       /**< cylinder diameter, m (>= 4 ball_radius); default 0.1 */
    double height;         /**< cylinder height, m (>= 4 ball_radius); default 0.15 */
    double ball_radius;    /**< mastic ball radius r, m (> 0); default 1e-3 */
    double density;        /**< density of the mastic balls, kg/m^3 (> 0); default 2300 */
    adem_burgers_params macro; /**< macro Burger's model of the mastic (the target curve and,
                                    unless `micro` is set, the source of the contact
                                    parameters), Pa and Pa s; default 50e6, 5e9, 12e6, 180e6
                                    (the SBS mastic of examples/data at 60 C) */
    double nu;             /**< Poisson's ratio for the Liu/Dai/You conversion (-1 < nu <
                                0.5); default 0.35 */
    adem_burgers_micro micro; /**< contact parameters, N/m and N s/m, physical (before the
                                   time scaling); all zero = converted from `macro` with
                                   adem_burgers_micro_from_macro(L = 2 r, nu); default all
                                   zero. Otherwise K_m finite > 0, K_k > 0 or INFINITY, C_m
                                   > 0 or INFINITY, C_k finite >= 0 (normal and shear) */
    adem_creep_wall_model wall_model; /**< platen contact model; default
                                           ADEM_CREEP_WALL_BURGERS */
    double stress;         /**< axial stress, Pa (> 0, compressive); default 0.07e6 */
    double ramp_time;      /**< loading time of the stress, physical s (>= 0); default 0.5 */
    double duration;       /**< test time after the start of loading, physical s (> 0);
                                default 1800 */
    double lambda;         /**< time scaling factor (>= 1); default 1000 (see
                                adem_creep_result.wave_period for the choice) */
    double dt;             /**< DEM step, s; 0 = automatic: safety x the critical step of
                                the bonded specimen; default 0 */
    double safety;         /**< safety factor of the automatic step, in (0, 1]; default 0.8
                                (the bonded lattice is stable at 1: the critical-step
                                estimate is conservative; tests/bench/bench_creep.c measures
                                the step's error, ~1e-6) */
    double local_damping;  /**< PFC local damping alpha of the integrator, in [0, 1); it
                                removes the elastic waves of the load step and acts only on
                                the out-of-balance force; default 0.7 */
    double bond_gap;       /**< bonding tolerance on the gap between balls, m; 0 = 1e-3 r;
                                default 0 */
    const double *output_times; /**< physical output times, s (finite, 0 < t <= duration,
                                     increasing), or NULL for `n_output` times log-spaced from
                                     duration/1000 to duration; default NULL */
    size_t n_output;       /**< number of output times (>= 2 with output_times NULL, at
                                most ADEM_CREEP_TEST_MAX_OUTPUT); default 40 */
    double error_from;     /**< the error statistics and the fit of the correction use the
                                output times t >= error_from, physical s (>= 0, before the
                                last output time); it leaves out the loading transient, which
                                lasts a few lambda x result.wave_period; default 5 */
    int threads;           /**< OpenMP threads of the world (0 = default); default 0 */
    adem_creep_correction correction; /**< method of adem_creep_test_calibrate(); default
                                           ADEM_CREEP_CORRECT_FIT */
    int fit_iterations;    /**< fit-and-rescale iterations of ADEM_CREEP_CORRECT_FIT (>= 0;
                                0 = the elastic factor); default 1 */
    adem_creep_output_fn on_output; /**< called at every output time of every creep run (of
                                         adem_creep_test_calibrate: the runs before and after
                                         the correction and the fit runs, not the elastic
                                         run), with the world: for snapshots of the specimen
                                         (adem_creep_output_fn); default NULL (none) */
    void *output_user;     /**< passed to on_output; default NULL */
} adem_creep_test_def;

/** Fills `def` with the defaults listed in adem_creep_test_def. NULL is a no-op. */
ADEM_API void adem_creep_test_def_init(adem_creep_test_def *def);

/** What a virtual creep test is doing, for the progress callback. */
typedef enum adem_creep_stage {
    ADEM_CREEP_STAGE_CREEP = 0,     /**< the creep run with the current parameters */
    ADEM_CREEP_STAGE_ELASTIC = 1,   /**< the elastic run of the calibration */
    ADEM_CREEP_STAGE_FIT = 2        /**< a creep run of a fit-and-rescale iteration */
} adem_creep_stage;

/** Progress of a virtual creep test, passed to the callback at each output time and about
 *  every 2 % of the run (and to the output callback at each output time). */
typedef struct adem_creep_progress {
    adem_creep_stage stage; /**< what is running */
    int run;                /**< number of the DEM run in this call, from 0 */
    double time;            /**< physical time, s */
    double duration;        /**< physical time at the end of the run, s */
    double strain;          /**< axial strain now */
    double stress;          /**< platen stress now, Pa */
    int64_t steps;          /**< DEM steps of this run so far */
    double wall_seconds;    /**< elapsed wall-clock time of this run, s */
} adem_creep_progress;

/** Progress callback; return nonzero to stop (the test then returns ADEM_ERR_CALLBACK). */
typedef int (*adem_creep_progress_fn)(const adem_creep_progress *progress, void *user);

/** Result of a virtual creep test (output only; free the arrays with
 *  adem_creep_result_free()). */
typedef struct adem_creep_result {
    size_t n;              /**< number of output times */
    double *t;             /**< n physical times, s (the output times asked for; each state
                                is that of the last whole step at or before its time, less
                                than one step earlier) */
    double *strain;        /**< n DEM axial strains (platen displacement / height) */
    double *strain_macro;  /**< n macro Burger's strains for the same loading */
    double *stress;        /**< n platen stresses measured at the output times, Pa */
    double max_rel_error;  /**< max |strain - strain_macro| / |strain_macro| over the output
                                times t >= error_from */
    double rms_rel_error;  /**< RMS of the same relative errors */
    double mean_stress_error; /**< mean |stress - target| / target over the same times */
    adem_burgers_micro micro; /**< contact parameters used, physical (before / lambda) */
    int64_t balls;         /**< mastic balls */
    int64_t bonds;         /**< bonds made */
    int64_t steps;         /**< DEM steps */
    double dt;             /**< DEM step, s */
    double ramp_time;      /**< loading time used, physical s (the def's ramp_time) */
    double wave_period;    /**< estimate of the specimen's axial wave period, DEM s:
                                4 H sqrt(0.74 density 2r / K_mn), with the lattice's packing
                                0.74 and the Maxwell springs. The DEM curve lags the
                                quasi-static one by about lambda x wave_period / 4 physical
                                s: keep lambda x wave_period well below the retardation time
                                eta2 / E2 */
    double height;         /**< specimen height (top of the highest balls), m */
    double area;           /**< platen area used for the stress, pi (diameter/2)^2, m^2 */
    double wall_seconds;   /**< wall-clock time of the DEM run, s */
} adem_creep_result;

/** Frees the arrays of a result and zeroes it. NULL is a no-op. */
ADEM_API void adem_creep_result_free(adem_creep_result *result);

/**
 * Runs one virtual creep test with the parameters of `def` (see adem_creep_test_def).
 *
 * @param out       receives the result (zeroed on failure; free with adem_creep_result_free)
 * @param def       the test (initialised by adem_creep_test_def_init())
 * @param progress  callback (may be NULL)
 * @param user      passed to the callback
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_UNINIT; ADEM_ERR_INVALID (a field out of range,
 *         named in the message; also a cylinder too small to hold a ball); ADEM_ERR_NOMEM;
 *         ADEM_ERR_UNSTABLE (dt too large); ADEM_ERR_CALLBACK; ADEM_ERR_SOLVER
 */
ADEM_API adem_status adem_creep_test_run(adem_creep_result *out, const adem_creep_test_def *def,
                                         adem_creep_progress_fn progress, void *user);

/** Result of adem_creep_test_calibrate() (output only; free with
 *  adem_creep_calibration_free()). */
typedef struct adem_creep_calibration {
    adem_burgers_micro micro_initial;   /**< contact parameters before the correction */
    adem_burgers_micro micro_corrected; /**< corrected contact parameters of this specimen:
                                             another size or ball radius has another size
                                             factor and misses the macro curve with them
                                             (-24 % at twice the volume of the creep
                                             example's cylinder); predict its parameters
                                             with adem_creep_test_micro_predict() */
    double elastic_factor;  /**< E1 eps_elastic / sigma0 of the specimen with the initial
                                 parameters: its elastic compliance per macro 1/E1 (its
                                 Maxwell modulus is E1 / factor); the ELASTIC correction
                                 multiplies every contact parameter by it */
    double elastic_strain;  /**< strain of the elastic run */
    double scale[4];        /**< total factors applied to the (Maxwell spring, Maxwell
                                 dashpot, Kelvin spring, Kelvin dashpot) parameters */
    adem_burgers_params fit_before; /**< macro Burger's model fitted to the DEM curve before
                                         the correction (zeros if the fit failed) */
    adem_burgers_params fit_after;  /**< the same after the correction */
    int fit_used;           /**< 1 if the factors come from the fit, 0 if they are the
                                 elastic factor (method ELASTIC, or the fit could not
                                 determine the four parameters: see ADEM_CREEP_CORRECT_FIT) */
    int iterations;         /**< fit-and-rescale iterations done */
    adem_creep_result before; /**< creep test with the initial parameters */
    adem_creep_result after;  /**< creep test with the corrected parameters */
    double size_factor;     /**< the calibration specimen's geometric size factor (its elastic
                                 compliance over that of the unbounded lattice of the same
                                 contacts, from the elastic run: elastic_factor / the bulk
                                 factor of adem_creep_test_elastic_run) */
    adem_burgers_micro micro_bulk; /**< micro_corrected / size_factor: the corrected
                                        parameters of the unbounded lattice (no free surface,
                                        no platens), for balls of ball_radius.
                                        adem_creep_test_micro_predict() turns them into the
                                        parameters of another specimen (another size or ball
                                        radius) */
    double ball_radius;     /**< the calibration's ball radius, m (def->ball_radius) */
    double lambda;          /**< the time scaling the corrections were fitted at (def->lambda) */
    double height;          /**< the calibration specimen's height, m (after.height) */
} adem_creep_calibration;

/** Frees the results inside a calibration and zeroes it. NULL is a no-op. */
ADEM_API void adem_creep_calibration_free(adem_creep_calibration *cal);

/**
 * Corrects the contact parameters so that the DEM creep curve of the specimen of `def`
 * matches the macro curve of def->macro (method: def->correction). Runs the creep test with
 * the initial parameters (result `before`), an elastic run (the Burger's model with
 * C_m = K_k = INFINITY, run until the strain changes by less than 1e-5 relative over a wave
 * period; some 20 wave periods), the fit-and-rescale iterations after the first, and the
 * final creep test with the corrected parameters (result `after`): 1 + max(fit_iterations, 1)
 * creep runs and one short elastic run.
 *
 * Why one elastic factor is nearly the whole correction: with the Liu/Dai/You conversion
 * every contact element is the macro element times the same length (and the shear ones
 * times the same 1 / (2 (1 + nu))), and the platen contacts use the same model, so by the
 * correspondence principle the quasi-static creep compliance of the specimen is the macro
 * compliance times one factor of the lattice, its coordination and its surfaces; the elastic
 * run measures that factor. The fit then removes what is left: inertia (large lambda),
 * large-strain geometry, the stress the servo actually held.
 *
 * @return as adem_creep_test_run(), and ADEM_ERR_NOT_CONVERGED if the elastic run does not
 *         settle in 200 wave periods
 */
ADEM_API adem_status adem_creep_test_calibrate(adem_creep_calibration *out,
                                               const adem_creep_test_def *def,
                                               adem_creep_progress_fn progress, void *user);

/* ---------------------------------------------------------------------------------------- */
/* Experimental: the elastic stage alone, and the pieces of the specimen's size effect       */
/* The fields and the split of the elastic factor below may change in a minor release.      */
/* ---------------------------------------------------------------------------------------- */

/**
 * Result of adem_creep_test_elastic_run(): the elastic run of a creep test's specimen and
 * the pieces of its elastic factor (output only; no arrays to free).
 *
 * The factor splits exactly into four pieces, factor = bulk_factor x area_ratio x
 * surface_factor x end_factor:
 *  - bulk_factor: E1 over the modulus of the unbounded FCC lattice of the contacts along a
 *    cube axis (closed form, see adem_creep_test_elastic_run);
 *  - area_ratio = area / lattice_area: the nominal stress over the stress on the lattice's
 *    own cross-section;
 *  - surface_factor = gauge strain of the specimen / that of the unbounded lattice under the
 *    stress on lattice_area: what the free lateral surface, with its balls' missing bonds,
 *    adds;
 *  - end_factor = strain / gauge_strain: the platen contacts and the end layers against the
 *    gauge length in the middle.
 */
typedef struct adem_creep_elastic_result {
    double strain;         /**< platen displacement / height in the steady state, as in the
                                calibration's elastic run (adem_creep_calibration.elastic_strain) */
    double factor;         /**< E1 strain / stress: the elastic factor (the calibration's
                                elastic_factor) */
    double gauge_strain;   /**< axial strain between the layers gauge_layer[0] and
                                gauge_layer[1] (their mean displacement along z over their
                                distance) */
    int64_t gauge_layer[2];/**< the gauge's lattice layers (0 = the bottom layer): a quarter of
                                the layers in from each end */
    double bulk_factor;    /**< E1 / the bulk lattice's modulus (see above) */
    double size_factor;    /**< factor / bulk_factor = area_ratio x surface_factor x end_factor:
                                the specimen's elastic compliance over the unbounded lattice's
                                (the geometric size effect; 1 for an unbounded specimen). It
                                does not depend on the magnitude of the contact parameters,
                                only on the geometry in units of r, K_ms / K_mn and the
                                platen model */
    double area;           /**< nominal area pi (diameter/2)^2, m^2 */
    double lattice_area;   /**< the lattice's cross-section: balls / layers x 4 r^2 (a site of
                                a (001) layer holds 4 r^2 of it), m^2 */
    double area_ratio;     /**< area / lattice_area */
    double surface_factor; /**< see above */
    double end_factor;     /**< see above */
    double height;         /**< specimen height (top of the highest balls), m */
    int64_t balls;         /**< mastic balls */
    int64_t bonds;         /**< bonds made */
    int64_t layers;        /**< lattice layers along z */
    int64_t end_balls[2];  /**< balls of the bottom and of the top layer (the platen contacts) */
    int64_t surface_balls; /**< balls with one of their 12 lattice neighbours outside the
                                cylinder's radius (the lateral surface) */
    int64_t steps;         /**< DEM steps */
    double wall_seconds;   /**< wall-clock time of the run, s */
} adem_creep_elastic_result;

/**
 * Runs the elastic stage of adem_creep_test_calibrate() alone on the specimen of `def` (the
 * contact parameters of def->micro, or converted from def->macro; their Maxwell springs
 * only: C_m = K_k = INFINITY; run until the platen strain changes by less than 1e-5
 * relative over a wave period) and splits its elastic factor into its pieces (see
 * adem_creep_elastic_result).
 *
 * Bulk factor. Under a uniform strain every ball of an unbounded FCC lattice stays in
 * equilibrium without rotating (each site is a centre of symmetry), so its moduli follow
 * from the bond springs: with k_n, k_s the normal and shear springs of a bond of length
 * d = 2r and b = k_s / k_n, C11 = sqrt(2) (k_n + k_s) / d and C12 = sqrt(2) (k_n - k_s) / (2 d),
 * and the modulus along a cube axis is E = (C11 - C12)(C11 + 2 C12) / (C11 + C12)
 * = 2 sqrt(2) k_n (1 + 3b) / ((3 + b) d); bulk_factor = E1 / E with the Maxwell springs.
 * With the Liu/Dai/You conversion (k_n = E1 d, b = 1 / (2 (1 + nu))) it is
 * (3 + b) / (2 sqrt(2) (1 + 3b)), 0.564 at nu = 0.35.
 *
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_UNINIT; ADEM_ERR_INVALID (as adem_creep_test_run;
 *         also fewer than 3 layers); ADEM_ERR_NOMEM; ADEM_ERR_UNSTABLE; ADEM_ERR_CALLBACK;
 *         ADEM_ERR_NOT_CONVERGED (no steady strain in 200 wave periods)
 */
ADEM_API adem_status adem_creep_test_elastic_run(adem_creep_elastic_result *out,
                                                 const adem_creep_test_def *def,
                                                 adem_creep_progress_fn progress, void *user);

/**
 * Predicts the contact parameters with which the specimen of `def` follows the macro creep
 * curve, from a calibration on another specimen (adem_creep_test_calibrate): `*out` =
 * cal->micro_bulk x (def->ball_radius / cal->ball_radius) x the size factor of def's
 * specimen, and `*lambda` = cal->lambda x cal->height / the height of def's specimen, the
 * time scaling to run it at. The calibration's fields read are micro_bulk, ball_radius,
 * lambda and height only (a caller may fill a zeroed struct with saved values).
 *
 * Why it predicts. Every contact of the specimen, the platen contacts included, has the same
 * Burger's time function (the corrections scale the normal and shear parameters of an
 * element together), so by the correspondence principle the quasi-static creep compliance of
 * any specimen of the lattice is that of the unbounded lattice times the specimen's elastic
 * size factor, which an elastic run of def's specimen measures (adem_creep_test_elastic_run
 * with the radius-scaled bulk parameters; `*size_factor` gets it). The ball radius enters as
 * the conversion's length: every contact parameter of a lattice of given moduli is
 * proportional to the ball diameter (as in adem_burgers_micro_from_macro). The fit-and-rescale
 * also absorbs the inertial lag of the calibration run, which lasts about a wave period of
 * the specimen times lambda; at the same moduli the wave period is proportional to the
 * height, so `*lambda` keeps that lag, in physical time, the calibration's (at the
 * calibration's own lambda a cylinder of 4 times the volume misses the macro curve by 3.1 %
 * at t = 6 s, by 0.9 % at the scaled lambda: tests/bench/README.md, "Creep calibration").
 * The ball radius alone changes neither.
 *
 * @param out          receives the predicted parameters, physical (zeroed on failure)
 * @param lambda       receives the time scaling to run def's specimen at (may be NULL)
 * @param size_factor  receives the size factor of def's specimen (may be NULL)
 * @param def          the specimen and test (its `micro` and `lambda` are not used)
 * @param cal          the calibration (micro_bulk: all eight parameters, K_m > 0 finite, K_k
 *                     > 0 or INFINITY, C_m > 0 or INFINITY, C_k >= 0 finite; ball_radius,
 *                     height > 0 finite; lambda finite >= 1)
 * @return as adem_creep_test_elastic_run(); ADEM_ERR_NULL for a NULL `cal`; ADEM_ERR_INVALID
 *         for a field of `cal` out of range
 */
ADEM_API adem_status adem_creep_test_micro_predict(adem_burgers_micro *out, double *lambda,
                                                   double *size_factor,
                                                   const adem_creep_test_def *def,
                                                   const adem_creep_calibration *cal,
                                                   adem_creep_progress_fn progress, void *user);

#ifdef __cplusplus
}
#endif

#endif /* ASPHALTDEM_EXPERIMENT_H */
