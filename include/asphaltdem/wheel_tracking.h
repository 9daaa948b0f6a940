/**
 * @file wheel_tracking.h
 * @brief The loaded rolling wheel and the virtual wheel tracking test (rut depth, dynamic
 *        stability, the aggregate skeleton's micromechanics).
 *
 * Two layers, both on the public API of the other modules:
 * - **the wheel** (adem_fixture_wheel_create): a finite cylinder wall (adem_fixture_cylinder_create)
 *   driven back and forth along a travel by a user fixture, rolling without slip, pressed onto
 *   the specimen by a force-controlled vertical servo; it counts passes, records the axle
 *   height each time it crosses the travel's centre, and exposes its slow state for restarts and
 *   for drivers that extrapolate over passes;
 * - **the test** (adem_wheel_tracking_create): the study's protocol built from a specimen, the
 *   mastic's Burger's contacts, the aggregates' linear contacts, a rigid mould and the wheel, run
 *   pass by pass with a callback, with results per pass and the micromechanics of the skeleton.
 *
 * Units are SI (m, N, s, Pa); the progress and CSV outputs of the example program use mm, N,
 * degrees and laboratory minutes.
 */
#ifndef ASPHALTDEM_WHEEL_TRACKING_H
#define ASPHALTDEM_WHEEL_TRACKING_H

#include <asphaltdem/base.h>
#include <asphaltdem/contact.h>
#include <asphaltdem/fixture.h>
#include <asphaltdem/material.h>
#include <asphaltdem/specimen.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------------------------- */
/* The wheel                                                                                */
/* ---------------------------------------------------------------------------------------- */

/** Version of adem_wheel_def (set by adem_wheel_def_init()). */
#define ADEM_WHEEL_DEF_VERSION 0x57480001u

/** How the wheel's position along its travel follows time. */
typedef enum adem_wheel_drive {
    /** constant speed with a smooth reversal: each pass accelerates from rest along a half
     *  cosine over `reversal_fraction` of the pass time, runs at constant speed, and slows
     *  down symmetrically; the mean speed is travel / pass_time (default) */
    ADEM_WHEEL_DRIVE_CONSTANT = 0,
    /** the apparatus' crank: u(t) = -(travel / 2) cos(pi t / pass_time) about the centre */
    ADEM_WHEEL_DRIVE_CRANK = 1
} adem_wheel_drive;

/**
 * Definition of a loaded wheel; fill with adem_wheel_def_init() (the study's wheel: 200 mm
 * diameter, 50 mm wide, 765 N, 230 mm travel at 42 passes a minute).
 *
 * Motion. The wheel starts at rest at the travel's start, u = -travel / 2 along `direction`
 * from `centre`, with its axle at `centre`'s height. Its load rises linearly from 0 over
 * `load_ramp_time` while it stands there; at `start_delay` after its first step it begins
 * pass 1 (u from -travel/2 to +travel/2), pass 2 comes back, and so on. Its horizontal
 * position is prescribed (the velocity of each step is set so that the wheel lands exactly
 * on u(t) at the step's end). Rolling (`rolling` = 1) gives it the angular velocity
 * omega = v / R about its axis at every step, so that the surface point under the axle does
 * not slip (the contact point of a rigid wheel); sliding (`rolling` = 0) keeps omega = 0.
 *
 * Load. The vertical position is free and force-controlled: the measured load is the
 * component of the spheres' force on the wheel against the "down" direction
 * axis x direction. At every step the wheel's vertical speed is set, as adem_servo_def does
 * for a platen, to v_down = G (F_target - F_measured) + v_i with the automatic gain
 * G = relax / (k N_c dt) (k = `contact_stiffness`, the stiffness of one wheel contact, N_c the
 * wheel's contacts at the step, at least the last nonzero count) and, with
 * `integral_time` > 0, an integral part v_i += G e dt / T_i that removes the lag of a steady
 * sinking.
 *
 * Bookkeeping. A pass ends when its travel is complete. Each time the axle crosses the travel's
 * centre (u = 0) at full load the wheel records the axle height, the time and the load of that
 * step: the rut gauge's sample. Over each pass it accumulates the time-weighted mean load and
 * its extreme values.
 */
typedef struct adem_wheel_def {
    uint32_t version;         /**< set by adem_wheel_def_init() to ADEM_WHEEL_DEF_VERSION */
    double radius;            /**< wheel radius R, m (> 0); default 0.1 */
    double width;             /**< wheel width along its axis, m (> 0); default 0.05 */
    double centre[3];         /**< travel centre; its coordinate along "down" gives the axle's
                                   starting height, m; default (0.15, 0.15, 0.15) */
    double axis[3];           /**< axle direction (normalised on creation); default (0, 1, 0) */
    double direction[3];      /**< travel direction, perpendicular to the axis (normalised on
                                   creation); "down" = axis x direction; default (1, 0, 0) */
    double travel;            /**< length of one pass, m (> 0); default 0.23 */
    double pass_time;         /**< duration of one pass, s (> 0); default 60 / 42 */
    adem_wheel_drive drive;   /**< default ADEM_WHEEL_DRIVE_CONSTANT */
    double reversal_fraction; /**< ADEM_WHEEL_DRIVE_CONSTANT: fraction of a pass spent
                                   accelerating (and again decelerating), in (0, 0.5];
                                   default 0.1 */
    int rolling;              /**< 1: rolls without slip (omega = v / R); 0: slides (omega =
                                   0); default 1 */
    double load;              /**< vertical load, N (> 0); default 765 (78 kg) */
    double load_ramp_time;    /**< time over which the load rises from 0, s (>= 0); default
                                   0.1 */
    double start_delay;       /**< time from the wheel's first step to the start of pass 1, s
                                   (>= load_ramp_time); default 0.2 */
    double contact_stiffness; /**< k of one wheel-sphere contact for the automatic gain, N/m
                                   (> 0); default 1e4 */
    double relax;             /**< fraction of the load error corrected per step, (0, 1];
                                   default 0.5 */
    double integral_time;     /**< integral time T_i of the load servo, s (>= 0; 0 =
                                   proportional); default 0 */
    double max_velocity;      /**< largest vertical speed, m/s (>= 0; 0 = no limit); default 0 */
    int32_t material;         /**< material of the wheel (selects its contact law); default 0 */
} adem_wheel_def;

/** Fills `def` with the defaults listed in adem_wheel_def. NULL is a no-op. */
ADEM_API void adem_wheel_def_init(adem_wheel_def *def);

/**
 * Adds a wheel to `world`: a cylinder wall and the user fixture that drives it. `*out` is
 * the wheel handle for the adem_fixture_wheel_* functions; destroy it with
 * adem_fixture_wheel_destroy() (or with the world).
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_UNINIT; ADEM_ERR_INVALID (a field out of range,
 *         named in the message, e.g. a negative load, a zero radius, a direction along the
 *         axis, NaN); ADEM_ERR_RANGE (unknown material); ADEM_ERR_NOMEM
 */
ADEM_API adem_status adem_fixture_wheel_create(adem_fixture **out, adem_world *world,
                                               const adem_wheel_def *def);

/** Removes a wheel (its cylinder and its driver). NULL, or a fixture that is not a wheel, is a
 *  no-op. */
ADEM_API void adem_fixture_wheel_destroy(adem_fixture *wheel);

/**
 * The wheel's state: what a restart, or a driver that jumps over passes, reads and writes.
 * adem_fixture_wheel_state_set() takes the fields marked "set"; the others are reported.
 */
typedef struct adem_wheel_state {
    double position[3];   /**< axle centre, m (set) */
    double velocity[3];   /**< m/s (reported: the driver sets it every step) */
    double angular_velocity[3]; /**< rad/s (reported) */
    double clock;         /**< time since the wheel's first step, s (set) */
    double load;          /**< measured load of the last step, N (reported) */
    double load_target;   /**< load the servo holds now (the ramp included), N (reported) */
    double servo_integral;/**< integral part of the vertical speed, m/s (set) */
    int64_t contacts;     /**< wheel contacts of the last step (reported; set: > 0 gives the
                               servo's gain the count of a wheel that lifts off) */
    int64_t passes_done;  /**< completed passes (set) */
    int64_t crossings;    /**< centre crossings recorded so far (set) */
    double crossing_height; /**< axle height at the last centre crossing, m (set) */
    double crossing_time;   /**< world time of the last crossing, s (set) */
    double crossing_load;   /**< load measured at the last crossing, N (set) */
    int direction;          /**< +1 or -1 along `direction` in the current pass; 0 before pass
                                 1 (reported) */
} adem_wheel_state;

/** Reads the wheel's state into `out`. */
ADEM_API adem_status adem_fixture_wheel_state_get(adem_wheel_state *out,
                                                  const adem_fixture *wheel);

/** Sets the fields of the wheel's state marked "set" (finite values, the crossing values may
 *  be NaN; clock, passes_done, crossings and contacts >= 0; position within
 *  +-ADEM_MAX_LENGTH); moves the cylinder to `position` at once. */
ADEM_API adem_status adem_fixture_wheel_state_set(adem_fixture *wheel,
                                                  const adem_wheel_state *state);

/** Record of one completed pass of the wheel. */
typedef struct adem_wheel_pass {
    int64_t pass;         /**< pass number, from 1 */
    double t_begin, t_end;/**< world times of its first and last step, s */
    double load_mean;     /**< time-weighted mean load over the pass, N */
    double load_min, load_max; /**< extreme loads over the pass, N */
    double load_rms_error;/**< RMS of (load - target) / target over the pass */
    double crossing_height; /**< axle height at this pass's centre crossing, m */
    double crossing_load;   /**< load at that crossing, N */
    int64_t steps;        /**< steps of the pass */
} adem_wheel_pass;

/** Changes the load the servo holds (N, finite and > 0) from the next step on, ending any ramp:
 *  for loading protocols of one's own (creep and recovery under a standing wheel, load steps). */
ADEM_API adem_status adem_fixture_wheel_load_set(adem_fixture *wheel, double load);

/** The record of the last completed pass (ADEM_ERR_STATE before the first pass ends). */
ADEM_API adem_status adem_fixture_wheel_pass_get(adem_wheel_pass *out, const adem_fixture *wheel);

/** The wheel's cylinder, for the generic fixture queries (forces, torque, contacts); it belongs
 *  to the wheel: do not destroy it. */
ADEM_API adem_status adem_fixture_wheel_cylinder_get(adem_fixture **out,
                                                     const adem_fixture *wheel);

/**
 * Position of the wheel along its travel at time `clock` after its first step, relative to
 * the travel's centre, m, and the pass it is in (0 before pass 1, then 1, 2, ...): the drive law
 * of `def`, for planning and tests. ADEM_ERR_INVALID for a clock that is negative, not finite
 * or more than 1e18 passes.
 */
ADEM_API adem_status adem_wheel_drive_eval(double *out_u, int64_t *out_pass,
                                           const adem_wheel_def *def, double clock);


/* ---------------------------------------------------------------------------------------- */
/* The virtual wheel tracking test                                                           */
/* ---------------------------------------------------------------------------------------- */

/** Version of adem_wheel_tracking_def (set by adem_wheel_tracking_def_init()). */
#define ADEM_WHEEL_TRACKING_DEF_VERSION 0x57540003u

/** What the test runs on. */
typedef enum adem_wheel_tracking_specimen {
    /** the study's 2-D sample (default): the longitudinal x-z section along the wheel path,
     *  built by adem_specimen_plane_section_create from a 3-D specimen and run in plane mode
     *  (bodies keep their y and rotate about y only) */
    ADEM_WHEEL_TRACKING_SECTION = 0,
    /** the 3-D specimen itself in its rigid mould (bottom and four sides) */
    ADEM_WHEEL_TRACKING_SLAB = 1,
    /** a 3-D slice along the wheel path, `slice_thickness` thick (its stones cut flat at the
     *  two faces, adem_specimen_slice_create), between frictionless side walls on the faces
     *  (experimental): plane strain as the SECTION's, with the skeleton in 3-D */
    ADEM_WHEEL_TRACKING_SLICE = 2
} adem_wheel_tracking_specimen;

/** Where the rubber's patch is fitted (adem_wheel_tracking_def.rubber_fit). */
typedef enum adem_rubber_fit {
    /** the mean patch over positions along the whole travel (default) */
    ADEM_RUBBER_FIT_PATH = 0,
    /** the mean patch over the positions within half a patch of the slab's centre, where the
     *  rut depth is sampled */
    ADEM_RUBBER_FIT_CENTRE = 1
} adem_rubber_fit;

/** What adem_wheel_tracking_def.micro gives (when it is not all zero). */
typedef enum adem_micro_basis {
    /** the contact parameters to use as they are (default) */
    ADEM_MICRO_AS_GIVEN = 0,
    /** the parameters of the unbounded FCC lattice (adem_creep_calibration.micro_bulk: what
     *  a creep calibration's correction gives once its specimen's size factor is taken out):
     *  the test maps them onto its own lattice, times 1 in 3-D (SLICE, SLAB) and times the
     *  ratio of the section's lattice factor to the FCC one in SECTION (see below) */
    ADEM_MICRO_BULK = 1
} adem_micro_basis;

/**
 * Definition of a virtual wheel tracking test; fill with adem_wheel_tracking_def_init(),
 * whose defaults are the study's protocol (AC13 at 60 C, 300 x 300 x 50 mm slab in a rigid
 * mould, rubber wheel 200 x 50 mm with 765 N at 0.7 MPa, 230 mm travel at 42 passes a minute,
 * 60 minutes = 2520 passes, rut depth at the slab's centre) on the central section.
 *
 * The model. Aggregates are rigid clumps with a linear contact law among themselves and with
 * the mould (normal stiffness `aggregate_stiffness`, shear k_n / 2.5, friction
 * `aggregate_friction`); mastic balls carry the mastic's Burger's law (bonds in tension and
 * compression, other contacts compression only), mastic-aggregate contacts the mastic's law
 * with its Maxwell springs in series with the aggregate stiffness. Every mastic-mastic and
 * mastic-aggregate pair within bond_gap_ratio x r of each other at the start is bonded. The
 * wheel's rubber is a linear law (friction `wheel_friction`) whose stiffness per contact is
 * tuned as the standard tunes the wheel, on a rigid plate: the specimen's own surface, held
 * fixed, where the wheel pressed with the load makes a patch of `patch_length` (0.7 MPa over
 * 22 mm x the width), on average over positions 1 mm apart (5 mm in SLAB) along the whole
 * travel (ADEM_RUBBER_FIT_PATH, default) or over the positions within half a patch of the
 * slab's centre, where the rut gauge reads (ADEM_RUBBER_FIT_CENTRE); adem_wheel_tracking_info
 * reports the stiffness and the fit's patch, its spread and pressure.
 *
 * The micro parameters. With `micro` all zero they come from `macro` by Liu, Dai & You
 * (adem_burgers_micro_from_macro with L = 2 r) times a lattice factor: for the section's
 * hexagonal monolayer in plane mode the in-plane modulus of the lattice is
 * E_2D = 2 sqrt(3) (1 + b) k_n / (3 + b) per unit length (b = k_s / k_n, the closed form of
 * a triangular spring lattice), and the factor f = [E / (1 - nu^2)] (2 r) / E_2D makes it equal
 * to the plane-strain modulus of the macro model (0.809 at nu = 0.35); every parameter is
 * multiplied by f, so the lattice's creep compliance is the macro one by the correspondence
 * principle in that loading (its Poisson's ratio, 0.19 against 0.54 in plane strain, cannot
 * match: its shear modulus is 0.77 times the macro one then). In 3-D (SLICE, SLAB) the mastic
 * is an FCC lattice, and f = 1 / (E d / k_n) of the unbounded FCC lattice,
 * E d / k_n = 2 sqrt(2) (1 + 3b) / (3 + b), so f = 0.564 at b = 1 / 2.7: its Young's modulus is
 * E. A creep calibration's corrected parameters (adem_creep_calibration.micro) are those of
 * its finite specimen, stiffer than the bulk lattice's by its size_factor (2.39 for the
 * creep example's cylinder): give its micro_bulk with `micro_basis` = ADEM_MICRO_BULK (and
 * its lambda as `micro_lambda`), and the test maps them onto its lattice: unchanged in 3-D,
 * times f_section / f_FCC (1.43 at b = 1 / 2.7, nu = 0.35) on the section's monolayer, so
 * that the calibration's own refinement of Liu/Dai/You's parameters carries over.
 *
 * Acceleration. `lambda` (time scaling) divides every dashpot and multiplies the wheel's speed,
 * so that lab time = simulated time x lambda; `density_scale` f multiplies every density (and
 * divides gravity, so that weights are unchanged); the quasi-static response costs
 * 1 / (lambda sqrt f) and its inertia grows as lambda^2 f: acceleration = lambda sqrt f is the
 * one knob (see adem_wheel_tracking_info.acceleration). Bodies whose own critical step is below
 * dt / safety get heavier (density scaling "where it pays", ADEM_DENSITY_SCALING_RAISE) when
 * `raise_light_bodies` = 1: the added mass is reported.
 */
typedef struct adem_wheel_tracking_def {
    uint32_t version; /**< set by adem_wheel_tracking_def_init() */
    /* ---- specimen */
    adem_wheel_tracking_specimen specimen; /**< default ADEM_WHEEL_TRACKING_SECTION */
    const adem_specimen *source; /**< a 3-D specimen to cut (SECTION: the test makes its own
                                      plane section of it), or one to run as it is (a plane
                                      section, or the 3-D specimen in SLAB: it must then
                                      outlive the test, which records its world ids in it,
                                      adem_specimen_get_world_ids); NULL (default) = generate the
                                      AC13 specimen with `seed`: for SECTION and SLICE a box of
                                      300 x `slice_width` x 50 mm (its middle is the slab's
                                      interior: the cut does not see the mould's y walls), for
                                      SLAB the 300 x 300 x 50 mm slab. SLICE cuts its slice
                                      out of a 3-D source at the middle of its y extent, or runs
                                      the source as it is when that extent is
                                      slice_thickness (a slice saved by an earlier run) */
    double slice_width;          /**< y extent of the generated box for SECTION, m (>= 4 x
                                      the largest sieve); default 0.06 */
    double section_thickness;    /**< nominal thickness of the 2-D sample, m (0 = one mastic
                                      ball diameter); default 0 */
    double slice_thickness;      /**< SLICE: the slice's thickness between its side walls, m
                                      (at least two mastic ball diameters, at most
                                      slice_width); default 0.01 */
    double min_chip_area;        /**< SECTION: aggregate cross-sections smaller than this are
                                      dropped (their area becomes mastic), m^2: slivers where
                                      the plane grazes a stone, far below what the 2 mm mastic
                                      balls resolve, would set the time step; the area fraction
                                      they take is reported (adem_plane_section_stats);
                                      default 0.5e-6 (a disk of 0.4 mm radius) */
    uint64_t seed;               /**< seed of the generated specimen; default 1 */
    /* ---- mastic */
    adem_burgers_params macro; /**< macro Burger's model of the mastic, Pa and Pa s;
                                    default 50e6, 5e9, 12e6, 180e6 (examples/data, 60 C) */
    double nu;                 /**< Poisson's ratio of the mastic; default 0.35 */
    adem_burgers_micro micro;  /**< mastic-mastic contact parameters, physical (before the
                                    time scaling); all zero (default) = from `macro` (above) */
    double micro_lambda;       /**< the lambda `micro` was corrected at (0 = not corrected,
                                    default): the test then refuses another lambda */
    adem_micro_basis micro_basis; /**< what `micro` gives; default ADEM_MICRO_AS_GIVEN */
    /* ---- aggregates */
    double aggregate_stiffness;       /**< k_n of aggregate contacts, N/m; 0 (default) =
                                           aggregate_stiffness_ratio x K_mn */
    double aggregate_stiffness_ratio; /**< default 100 (the aggregates stay 100 times stiffer
                                           than a mastic contact's Maxwell spring) */
    double aggregate_friction;        /**< default 0.5 */
    /* ---- wheel and mould */
    adem_wheel_def wheel;  /**< the wheel in lab units (the study's; its centre, axis,
                                direction and start position are set by the test, its times
                                are divided by lambda, its load is per `wheel.width` and
                                scaled to the section's thickness in SECTION) */
    double patch_length;   /**< contact patch length the rubber is tuned to, m; default
                                0.022 (0.7 MPa x 50 mm x 22 mm = 765 N) */
    adem_rubber_fit rubber_fit; /**< where the patch is fitted; default ADEM_RUBBER_FIT_PATH */
    double wheel_friction; /**< rubber friction; default 0.5 */
    double mould_friction; /**< friction of the mould walls; default 0.5 */
    /* ---- protocol */
    double minutes;  /**< lab minutes to run (> 0); default 60 */
    int64_t passes;  /**< passes to run (> 0 overrides minutes); default 0 */
    double passes_per_minute; /**< default 42 */
    /* ---- acceleration and integration */
    double lambda;         /**< time scaling (>= 1); default 50 (tests/bench/README.md: the
                                mean settlement after 8 passes within 2.3 % of lambda 25, where
                                lambda 100 errs by 13 %) */
    double density_scale;  /**< density factor f (>= 1); default 1 */
    int raise_light_bodies;/**< 1: density scaling of the bodies whose critical step is below
                                dt / safety (default 1) */
    double dt;             /**< s; 0 (default) = safety x the critical step of a mastic ball
                                (and of the aggregates without raise_light_bodies), rounded
                                down to a whole number of steps per pass */
    double safety;         /**< (0, 1]; default 0.5 (0.3 -> 0.6 moves the settlement by 0.8 %) */
    double local_damping;  /**< PFC local damping; default 0.7 */
    int threads;           /**< world threads (0 = OpenMP default); default 0 */
} adem_wheel_tracking_def;

/** Fills `def` with the study's protocol. NULL is a no-op. */
ADEM_API void adem_wheel_tracking_def_init(adem_wheel_tracking_def *def);

/** Opaque wheel tracking test. */
typedef struct adem_wheel_tracking adem_wheel_tracking;

/**
 * Builds the test: the specimen (generated or given), the world, the contact models, the
 * bonds, the mould and the wheel (at rest at the start of its travel, just touching the
 * surface), and the integrator. Nothing runs yet.
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_UNINIT; ADEM_ERR_INVALID (a field out of range, named
 *         in the message, e.g. a travel longer than the specimen, lambda < 1, micro_lambda
 *         other than lambda); ADEM_ERR_NOMEM; the specimen generator's failures
 */
ADEM_API adem_status adem_wheel_tracking_create(adem_wheel_tracking **out,
                                                const adem_wheel_tracking_def *def);

/** Destroys the test and everything it made. NULL is a no-op. */
ADEM_API void adem_wheel_tracking_destroy(adem_wheel_tracking *wt);

/** What the test was built with. */
typedef struct adem_wheel_tracking_info {
    int64_t passes_planned;  /**< passes the protocol asks for */
    double lab_minutes;      /**< lab minutes of those passes */
    double lambda, density_scale, acceleration; /**< acceleration = lambda sqrt(density_scale) */
    double dt;               /**< DEM step, s */
    int64_t steps_per_pass;  /**< DEM steps of one pass */
    int64_t bodies, spheres, aggregates, mastic_balls, bonds;
    double thickness;        /**< nominal thickness (SECTION) or slab width, m */
    double wheel_load;       /**< load the wheel servo holds, N */
    double wheel_stiffness;  /**< rubber stiffness per contact, N/m */
    double surface_spacing;  /**< mean spacing of the surface spheres, m */
    double aggregate_stiffness; /**< N/m */
    double lattice_factor;   /**< f applied to the micro parameters */
    adem_burgers_micro micro;/**< mastic-mastic contact parameters, physical */
    double mass_added_fraction; /**< mass added by raise_light_bodies / true mass, at the
                                     last step (0 before one) */
    double mass_max_factor;  /**< largest scaled / true mass of a body, at the last step */
    int plane_mode;          /**< 1 for SECTION */
    double lo[3], hi[3];     /**< the mould's box, m */
    /* the rubber's tuning on the frozen surface (wheel_stiffness is its result) */
    double rubber_patch_mean; /**< mean patch at the load over the fit's positions, m
                                   (the target, patch_length, to the staircase of the fit) */
    double rubber_patch_sd;   /**< its standard deviation over the positions (the surface's
                                   roughness), m */
    double rubber_pressure;   /**< load / (rubber_patch_mean x thickness), Pa */
    double rubber_deflection; /**< mean sinking of the wheel below its first touch, m */
} adem_wheel_tracking_info;

/** Reads what the test was built with. */
ADEM_API adem_status adem_wheel_tracking_info_get(adem_wheel_tracking_info *out,
                                                  const adem_wheel_tracking *wt);

/** Results of one pass. Lengths m, forces N. */
typedef struct adem_wheel_tracking_pass {
    int64_t pass;          /**< from 1 */
    double lab_minutes;    /**< pass / passes_per_minute */
    double rut;            /**< rut depth: axle height at pass 1's centre crossing minus at
                                this one's, m (what the gauge records) */
    double settlement;     /**< mean settlement since the start of the surface bodies under
                                the loaded path (|u| <= travel / 2 + patch_length / 2: the
                                highest body of each mastic-radius bin along it), m */
    double load_mean;      /**< mean wheel load over the pass, N */
    double load_error_crossing; /**< (load at the crossing - target) / target */
    double load_error_mean;     /**< (load_mean - target) / target */
    double patch;          /**< extent of the wheel's contacts along the travel at the
                                crossing, m */
    double pressure;       /**< load at the crossing / (patch x thickness), Pa */
    double ke_ratio;       /**< kinetic / elastic energy at the pass's end (quasi-static
                                indicator: well below 1) */
    int64_t steps;         /**< steps so far */
    double wall_seconds;   /**< wall-clock time of this pass, s */
} adem_wheel_tracking_pass;

/** Per-pass callback of adem_wheel_tracking_run; return nonzero to stop (the run then returns
 *  ADEM_ERR_CALLBACK after the pass). */
typedef int (*adem_wheel_tracking_pass_fn)(adem_wheel_tracking *wt,
                                           const adem_wheel_tracking_pass *pass, void *user);

/**
 * Runs passes until `passes` passes are complete in all (0 = the protocol's passes_planned),
 * calling `fn` (may be NULL) after each. Can be called again to go on.
 */
ADEM_API adem_status adem_wheel_tracking_run(adem_wheel_tracking *wt, int64_t passes,
                                             adem_wheel_tracking_pass_fn fn, void *user);

/** The results of passes 1 .. `*count` (all completed so far) into out[cap]; out NULL only
 *  counts; ADEM_ERR_CAPACITY if cap is smaller (the first cap are written). */
ADEM_API adem_status adem_wheel_tracking_passes_get(adem_wheel_tracking_pass *out, size_t cap,
                                                    size_t *count, const adem_wheel_tracking *wt);

/**
 * Dynamic stability DS = (t60 - t45) N / (d60 - d45), passes/mm, from the rut depths d45 and
 * d60 (m) at lab minutes 45 and 60 and N passes a minute: 15 N / ((d60 - d45) in mm).
 * ADEM_ERR_ILL_POSED (with `*out` = INFINITY) when d60 <= d45, or when d60 - d45 is so small
 * that DS overflows.
 */
ADEM_API adem_status adem_wheel_tracking_ds_compute(double *out, double d45, double d60,
                                                    double passes_per_minute);

/** The test's world, wheel and the mould's bottom plate, for custom monitoring and protocols
 *  (they belong to the test). Each output may be NULL. */
ADEM_API adem_status adem_wheel_tracking_parts_get(adem_world **world, adem_fixture **wheel,
                                                   adem_fixture **mould,
                                                   const adem_wheel_tracking *wt);

/**
 * The walls of the test's mould, in this order: the bottom plate, the end walls at the low and
 * the high x, and (SLAB and SLICE) the side walls at the low and the high y (frictionless in
 * SLICE), for their reactions (adem_fixture_wall_force, adem_fixture_contacts_get); they belong
 * to the test. `out` (may be NULL when `cap` is 0) gets up to `cap` of them, `*count` (may be
 * NULL) how many there are (3 or 5).
 */
ADEM_API adem_status adem_wheel_tracking_mould_get(adem_fixture **out, size_t cap, size_t *count,
                                                   const adem_wheel_tracking *wt);

/** The specimen the test runs (the plane section in SECTION; it belongs to the test, or to the
 *  caller when given as def->source). */
ADEM_API adem_status adem_wheel_tracking_specimen_get(const adem_specimen **out,
                                                      const adem_wheel_tracking *wt);

/**
 * Writes a checkpoint of the test to `path` (adem_io_checkpoint_write: crash-safe, the previous
 * file survives a crash mid-write): the world, the integrator, the wheel's state and the
 * results of the passes so far. Call it between passes (after adem_wheel_tracking_run returns,
 * or from its pass callback).
 */
ADEM_API adem_status adem_wheel_tracking_checkpoint_write(const adem_wheel_tracking *wt,
                                                          const char *path);

/**
 * Restores a checkpoint of adem_wheel_tracking_checkpoint_write into `wt`, a test just created
 * from the same definition (and so the same specimen): adem_wheel_tracking_run then continues
 * bit-identically to the run that wrote it, and adem_wheel_tracking_passes_get lists the passes
 * before it too. ADEM_ERR_STATE if `wt` has run already or was built differently (the message
 * names what differs), and the checkpoint reader's errors (ADEM_ERR_FORMAT, ADEM_ERR_VERSION,
 * ADEM_ERR_IO).
 */
ADEM_API adem_status adem_wheel_tracking_checkpoint_restore(adem_wheel_tracking *wt,
                                                            const char *path);

/**
 * Experimental: moves the state of `src` into `dst`, a test just created from the same
 * specimen and protocol at another time scaling (lambda or the step may differ; the density
 * scale must not), so that a run goes on at another acceleration from where `src` stands:
 * after a checkpoint of one acceleration (restore it into a test of that one first), or to
 * change the acceleration along a run. Call it between passes. What moves:
 * - the world (adem_world_state_copy): bodies, with their velocities times
 *   lambda_dst / lambda_src (quasi-static flow runs lambda times faster), the contacts with
 *   their histories (the Burger's forces and Kelvin displacements, bonds intact or broken; the
 *   walls' tangential springs), the step count and the clock;
 * - the wheel: its position, its clock at the end of the passes done on dst's schedule, the
 *   servo's integral speed times lambda_dst / lambda_src, the crossings;
 * - the pass results so far and the rut reference (the first crossing), so that
 *   adem_wheel_tracking_run continues the numbering and the rut curve.
 * With the same definition, `dst` then runs on bit-identically to `src`. At another lambda
 * the rut gauge keeps src's zero (its first full-load crossing), but the wheel's dent under
 * load depends on the acceleration (the surface's inertia holds the rolling wheel up, more at
 * a higher one): the first pass after the move reads the difference as rut, and a move back
 * gives it back (test_wheel's small section at lambda 1000: 0.09 mm deeper at lambda 500 in
 * the same state; the default section: 0.24 mm from A = 200 to 100, the settlement 0.008 mm).
 * Rates and d60 - d45 (DS) over passes after the move do not see it; d60 does
 * (tests/bench/README.md, "Changing the acceleration along a run").
 * ADEM_ERR_NULL; ADEM_ERR_STATE if `dst` has run or `src` has not completed a pass, if the
 * two differ in bodies, aggregates or protocol (passes per minute, load, travel), or from
 * adem_world_state_copy (densities, laws, fixtures; the message names what differs).
 */
ADEM_API adem_status adem_wheel_tracking_state_transfer(adem_wheel_tracking *dst,
                                                        const adem_wheel_tracking *src);

/* ---------------------------------------------------------------- micromechanics */

/** Kinematics of one coarse aggregate since the start. */
typedef struct adem_wheel_tracking_aggregate {
    int64_t body;          /**< world body id */
    double sieve_size;     /**< m */
    double x0[3];          /**< centre at the start, m */
    double dx[3];          /**< displacement, m */
    double rotation[3];    /**< rotation vector (axis x angle) since the start, rad; in
                                SECTION only its y component is nonzero */
} adem_wheel_tracking_aggregate;

/** The aggregates' kinematics into out[cap], `*count` the number of aggregates. */
ADEM_API adem_status adem_wheel_tracking_aggregates_get(adem_wheel_tracking_aggregate *out,
                                                        size_t cap, size_t *count,
                                                        const adem_wheel_tracking *wt);

/** Contact types of the statistics. */
typedef enum adem_wheel_tracking_contact_type {
    ADEM_WT_CONTACT_AGG_AGG = 0,       /**< aggregate-aggregate */
    ADEM_WT_CONTACT_AGG_MASTIC = 1,    /**< aggregate-mastic */
    ADEM_WT_CONTACT_MASTIC_MASTIC = 2, /**< mastic-mastic */
    ADEM_WT_CONTACT_WHEEL = 3,         /**< wheel-specimen */
    ADEM_WT_CONTACT_MOULD = 4,         /**< mould-specimen */
    ADEM_WT_CONTACT_TYPES = 5
} adem_wheel_tracking_contact_type;

/** Statistics of one contact type (bonded or not) now. Forces N. */
typedef struct adem_wheel_tracking_contacts {
    int type;          /**< adem_wheel_tracking_contact_type */
    int bonded;        /**< 1: intact bonds; 0: the other contacts */
    int64_t count;
    double fn_mean, fn_p95, fn_max; /**< normal force magnitude (compression > 0) */
    double fs_mean;    /**< shear force magnitude */
} adem_wheel_tracking_contacts;

/**
 * Contact statistics by type, bonded and unbonded: out[2 k + b] for type k and bonded b
 * (cap >= 2 ADEM_WT_CONTACT_TYPES; walls have no bonds: their b = 1 rows are zero);
 * `*broken` (may be NULL) gets the bonds broken so far, `*coordination` (may be NULL) the
 * aggregates' mean number of contacts with other aggregates.
 */
ADEM_API adem_status adem_wheel_tracking_contacts_get(adem_wheel_tracking_contacts *out,
                                                      size_t cap, int64_t *broken,
                                                      double *coordination,
                                                      const adem_wheel_tracking *wt);

/** One strong contact (a link of a force chain): normal force above the mean of all sphere
 *  contacts. */
typedef struct adem_wheel_tracking_chain {
    int64_t body[2];   /**< body ids */
    double point[3];   /**< contact point, m */
    double fn;         /**< normal force, N */
} adem_wheel_tracking_chain;

/** The force chains (contacts whose normal force exceeds the mean) into out[cap]; `*count`
 *  their number; `*fn_mean` (may be NULL) the mean normal force. */
ADEM_API adem_status adem_wheel_tracking_chains_get(adem_wheel_tracking_chain *out, size_t cap,
                                                    size_t *count, double *fn_mean,
                                                    const adem_wheel_tracking *wt);

#ifdef __cplusplus
}
#endif

#endif /* ASPHALTDEM_WHEEL_TRACKING_H */
