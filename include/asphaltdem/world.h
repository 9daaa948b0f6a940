/**
 * @file world.h
 * @brief The world: domain, materials, particles (balls and clumps) and their state.
 *
 * A world holds bodies of two kinds:
 * - a **ball** is a sphere with its own translation and rotation (the mastic);
 * - a **clump** is a rigid body made of overlapping spheres ("pebbles", the aggregates); its
 *   mass, centre and inertia come from the union of the pebbles, not the sum of the spheres,
 *   and pebbles of one clump never contact each other.
 * Every body gets a stable id (0, 1, 2, ... in order of creation) that the engine's internal
 * reorderings never change; bulk state goes through caller buffers indexed by id, xyz
 * interleaved (3 doubles per body), so Python can pass numpy arrays without copies.
 */
#ifndef ASPHALTDEM_WORLD_H
#define ASPHALTDEM_WORLD_H

#include <asphaltdem/base.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque world handle. */
typedef struct adem_world adem_world;

/** Most OpenMP threads a world may be given (adem_world_def.threads, adem_world_set_threads). */
#define ADEM_WORLD_MAX_THREADS 1024

/** Definition of a world; fill with adem_world_def_init(). */
typedef struct adem_world_def {
    uint32_t version;    /**< set by adem_world_def_init(); do not touch */
    double gravity[3];   /**< m/s^2; default (0, 0, -9.81) */
    double lo[3];        /**< domain lower corner, m (within +-ADEM_MAX_LENGTH); default
                              (0, 0, 0) */
    double hi[3];        /**< domain upper corner, m; default (1, 1, 1). Non-periodic axes:
                              bodies may leave the domain (neighbour search gets slower, and
                              nothing is lost); periodic axes wrap at lo/hi */
    int periodic[3];     /**< 1 = periodic along that axis; default 0 0 0 */
    int threads;         /**< OpenMP threads for this world, 0 .. ADEM_WORLD_MAX_THREADS;
                              0 = OpenMP's default; default 0.
                              Results are bit-identical for any count. In a run without a
                              step callback or user fixture the threads wait for each other
                              by spinning (yielding the core after ~20 us), between the
                              steps too: give a world no more threads than free cores */
    double skin;         /**< Verlet skin, m; 0 = automatic (0.1 x the smallest sphere
                              diameter at the first step); default 0 */
} adem_world_def;

/** Fills `def` with the defaults listed in adem_world_def. */
ADEM_API void adem_world_def_init(adem_world_def *def);

/** Creates an empty world. Fails on lo >= hi, non-finite values, negative threads or skin. */
ADEM_API adem_status adem_world_create(adem_world **out, const adem_world_def *def);

/** Destroys the world and every fixture attached to it. NULL is a no-op. */
ADEM_API void adem_world_destroy(adem_world *world);

/** Changes the OpenMP thread count (0 = default). Does not change results. */
ADEM_API adem_status adem_world_set_threads(adem_world *world, int threads);

/** Changes gravity, m/s^2. */
ADEM_API adem_status adem_world_set_gravity(adem_world *world, const double g[3]);

/* ---------------------------------------------------------------- materials */

/** Definition of a material; fill with adem_material_def_init(). */
typedef struct adem_material_def {
    uint32_t version; /**< set by adem_material_def_init() */
    double density;   /**< kg/m^3; default 2650 */
    const char *name; /**< optional label (copied, up to 63 characters); default NULL */
} adem_material_def;

/** Fills `def` with defaults. */
ADEM_API void adem_material_def_init(adem_material_def *def);

/** Adds a material; `*out_id` gets its id (0, 1, ... in order of creation). */
ADEM_API adem_status adem_world_add_material(adem_world *world, const adem_material_def *def,
                                             int32_t *out_id);

/** Number of materials (0 for NULL, with the last error naming the argument). */
ADEM_API int32_t adem_world_material_count(const adem_world *world);

/* ---------------------------------------------------------------- bodies */

/** Kind of a body. */
typedef enum adem_body_kind { ADEM_BODY_BALL = 0, ADEM_BODY_CLUMP = 1 } adem_body_kind;

/**
 * Most spheres (balls and pebbles) a world holds. Adding more is ADEM_ERR_INVALID, refused
 * before any caller array is read (so a wrong count such as SIZE_MAX is an error, not a read
 * past the arrays).
 */
#define ADEM_WORLD_MAX_SPHERES 2147483647

/**
 * Adds a ball of `radius` (m) at `pos` (m) with the material's density; `*out_id` (may be
 * NULL) gets the body id. ADEM_ERR_INVALID for a radius that is not finite and > 0, or whose
 * mass or moment of inertia is not a finite normal number (1e300 m, 1e-300 m), or a position
 * that is not finite; ADEM_ERR_RANGE for an undefined material.
 */
ADEM_API adem_status adem_world_add_ball(adem_world *world, int32_t material,
                                         const double pos[3], double radius, int64_t *out_id);

/**
 * Adds `n` balls at once: `pos` holds 3n doubles, `radius` n doubles. The ids are
 * consecutive; `*out_first_id` (may be NULL) gets the first. All-or-nothing: on failure no
 * ball is added and the message names the first bad index. Checks as adem_world_add_ball,
 * and n = 0 or more than ADEM_WORLD_MAX_SPHERES in all is ADEM_ERR_INVALID.
 */
ADEM_API adem_status adem_world_add_balls(adem_world *world, int32_t material, size_t n,
                                          const double *pos, const double *radius,
                                          int64_t *out_first_id);

/** Definition of a clump; fill with adem_clump_def_init(). */
typedef struct adem_clump_def {
    uint32_t version;          /**< set by adem_clump_def_init() */
    int32_t material;          /**< material id; default 0 */
    size_t n_pebbles;          /**< number of pebbles (>= 1); default 0 (must be set) */
    const double *pebble_pos;  /**< 3 n_pebbles doubles: pebble centres in world coordinates, m */
    const double *pebble_radius; /**< n_pebbles radii, m */
    int resolution;            /**< columns per longest edge of the bounding box used to
                                    integrate the mass properties of the union of overlapping
                                    pebbles (relative volume error ~ 1e-4 at 128); ignored
                                    when no two pebbles overlap (then exact); default 128 */
} adem_clump_def;

/** Fills `def` with defaults. */
ADEM_API void adem_clump_def_init(adem_clump_def *def);

/**
 * Adds a rigid clump. The mass is density x volume of the union of the pebbles; the centre
 * and principal inertia come from the same union. The body frame is the principal frame, so
 * the orientation read back at creation is the rotation from principal axes to world axes.
 */
ADEM_API adem_status adem_world_add_clump(adem_world *world, const adem_clump_def *def,
                                          int64_t *out_id);

/**
 * Adds `n` clumps at once, as n calls of adem_world_add_clump() would (the same bodies to the
 * bit, ids consecutive from `*out_first_id`, which may be NULL), with the mass properties of
 * the clumps computed on the world's threads. All-or-nothing: every def is checked first
 * (the message names the first bad one, defs[k]) and on failure nothing is added.
 */
ADEM_API adem_status adem_world_add_clumps(int64_t *out_first_id, adem_world *world,
                                           const adem_clump_def *defs, size_t n);

/** Mass properties of a body. */
typedef struct adem_mass_props {
    double mass;        /**< kg */
    double volume;      /**< m^3 */
    double centre[3];   /**< centre of mass, world frame, m */
    double inertia[3];  /**< principal moments of inertia, kg m^2 (ascending for clumps) */
    double orientation[4]; /**< unit quaternion (w, x, y, z): body frame -> world frame */
} adem_mass_props;

/** Mass properties of body `id`. */
ADEM_API adem_status adem_world_body_mass_props(const adem_world *world, int64_t id,
                                                adem_mass_props *out);

/** Number of bodies (balls + clumps); 0 for NULL (the last error names the argument). */
ADEM_API int64_t adem_world_body_count(const adem_world *world);

/** Number of spheres (balls + all pebbles); 0 for NULL (the last error names the argument). */
ADEM_API int64_t adem_world_sphere_count(const adem_world *world);

/** Kind, material and number of spheres of body `id` (each output may be NULL). */
ADEM_API adem_status adem_world_body_info(const adem_world *world, int64_t id,
                                          adem_body_kind *kind, int32_t *material,
                                          int32_t *n_spheres);

/* ---------------------------------------------------------------- state by id */

/** Which quantity adem_world_get_state() and adem_world_set_state() move. */
typedef enum adem_state_field {
    ADEM_STATE_POSITION = 0,    /**< centre of mass, m (3 per body) */
    ADEM_STATE_VELOCITY = 1,    /**< m/s (3 per body) */
    ADEM_STATE_ANGVEL = 2,      /**< angular velocity, world frame, rad/s (3 per body) */
    ADEM_STATE_FORCE = 3,       /**< total force of the last step incl. gravity, N (3; read only) */
    ADEM_STATE_TORQUE = 4,      /**< total torque of the last step about the centre, N m (3; read only) */
    ADEM_STATE_ORIENTATION = 5, /**< quaternion (w, x, y, z), body -> world (4 per body);
                                     balls carry the identity (their rotation is not tracked) */
    ADEM_STATE_RADIUS = 6,      /**< radius; for a clump the bounding radius about its centre, m (1; read only) */
    ADEM_STATE_MASS = 7,        /**< mass, kg (1; read only) */
    ADEM_STATE_DISPLACEMENT = 8 /**< displacement of the centre since creation, m (3; read only) */
} adem_state_field;

/** Number of doubles per body of a state field (3, 4 or 1); 0 for an unknown field (the last
 *  error names it). */
ADEM_API int adem_state_width(adem_state_field field);

/**
 * Copies a field of bodies [first, first + count) into `out` (capacity `cap` doubles).
 * Fails with ADEM_ERR_CAPACITY if cap < count x width, ADEM_ERR_RANGE if the range exceeds
 * the body count.
 */
ADEM_API adem_status adem_world_get_state(const adem_world *world, adem_state_field field,
                                          int64_t first, int64_t count, double *out,
                                          size_t cap);

/**
 * Copies the state of every sphere (each ball and each pebble of a clump) in the order of
 * creation (a ball's sphere, a clump's pebbles in the order of its def): `pos` (3 per sphere,
 * m), `radius` (m), `velocity` (3 per sphere, m/s: a pebble's is its clump's motion at its
 * centre), `body` (the id of its body) and `material`; each output may be NULL, and each
 * holds `cap` spheres. `*count` gets the number of spheres (adem_world_sphere_count);
 * ADEM_ERR_CAPACITY if cap is smaller (nothing is written).
 */
ADEM_API adem_status adem_world_spheres_get(double *pos, double *radius, double *velocity,
                                            int64_t *body, int32_t *material, size_t cap,
                                            size_t *count, const adem_world *world);

/**
 * Sets position, velocity, angular velocity or orientation of bodies [first, first + count)
 * from `in` (count x width doubles). Moving bodies triggers a neighbour-list rebuild; contact
 * history is kept where the pair still exists. All values are checked before any body changes:
 * finite, positions within +-ADEM_MAX_LENGTH, quaternions of finite nonzero length.
 */
ADEM_API adem_status adem_world_set_state(adem_world *world, adem_state_field field,
                                          int64_t first, int64_t count, const double *in);

/**
 * Sets a persistent external force (N) and torque (N m, may be NULL) on body `id`, added at
 * every step until changed (apply zero to remove).
 */
ADEM_API adem_status adem_world_set_external_force(adem_world *world, int64_t id,
                                                   const double force[3],
                                                   const double torque[3]);

/**
 * Fixes (1) or frees (0) the translation and rotation of body `id`: a fixed body keeps its
 * velocity (zero unless set), ignores forces, and still exerts contact forces.
 */
ADEM_API adem_status adem_world_set_fixed(adem_world *world, int64_t id, int fixed);

/* ---------------------------------------------------------------- counters and energy */

/** Running counters and global quantities of a world. */
typedef struct adem_world_stats {
    int64_t steps;          /**< steps taken */
    double time;            /**< simulated time, s */
    int64_t bodies;         /**< bodies */
    int64_t spheres;        /**< spheres (balls and pebbles) */
    int64_t contacts;       /**< sphere-sphere contacts with overlap > 0 (or bonded) */
    int64_t wall_contacts;  /**< sphere-fixture contacts with overlap > 0 */
    int64_t neighbour_pairs;/**< pairs in the Verlet list */
    int64_t rebuilds;       /**< neighbour-list rebuilds */
    double ke_trans;        /**< translational kinetic energy, J (true masses) */
    double ke_rot;          /**< rotational kinetic energy, J */
    double pe_gravity;      /**< -m g . x summed, J */
    double pe_elastic;      /**< elastic energy stored in linear contacts, J */
    double dt_last;         /**< last step, s */
} adem_world_stats;

/** Fills `out` with the counters and energies (computed on demand). */
ADEM_API adem_status adem_world_get_stats(const adem_world *world, adem_world_stats *out);

/**
 * Wall-clock time spent in each part of the steps taken so far (or since the last
 * adem_world_reset_timings()), in seconds: where a run's time goes, as the breakdown LAMMPS
 * prints at the end of a run. The parts add up to `total` but for the bookkeeping between
 * them. Measured on the calling thread (a part run by several threads counts once).
 */
typedef struct adem_world_timings {
    double integrate; /**< kicks, drift, force completion, stability check */
    double neighbour; /**< neighbour-list checks and rebuilds (with the reordering) */
    double pair;      /**< sphere-sphere contact forces and their sums per sphere */
    double wall;      /**< sphere-wall contact forces */
    double fixture;   /**< wall motion and user fixtures (their callbacks included) */
    double total;     /**< whole steps */
    int64_t steps;    /**< steps timed */
    double busy;      /**< per step, the mean over the threads of the time each worked in
                           the parts shared between threads (sphere passes, pair forces);
                           summed over the steps */
    double busy_max;  /**< the same for the busiest thread of each step: busy_max / busy - 1
                           is the load imbalance; total - busy_max the time no thread could
                           share (serial parts, barriers, waking threads) */
} adem_world_timings;

/** Copies the timings (see adem_world_timings) into `out`. */
ADEM_API adem_status adem_world_get_timings(const adem_world *world, adem_world_timings *out);

/** Sets the timings back to zero (for instance after a warm-up). */
ADEM_API adem_status adem_world_reset_timings(adem_world *world);

/**
 * 64-bit FNV-1a hash of the exact bits of positions, velocities, angular velocities and
 * orientations of all bodies in id order: equal hashes mean bit-identical states. NULL gives
 * the hash of no bodies (the FNV offset basis) and sets the last error.
 */
ADEM_API uint64_t adem_world_state_hash(const adem_world *world);

/** Per-contact data of one sphere-sphere contact, for output and analysis. */
typedef struct adem_contact_info {
    int64_t body[2];     /**< body ids of the two sides */
    int32_t material[2]; /**< material ids */
    double point[3];     /**< contact point, m */
    double normal[3];    /**< unit normal from side 0 to side 1 */
    double force[3];     /**< force on side 1, N (side 0 gets the opposite) */
    double overlap;      /**< m (negative for a bonded pair apart) */
    int32_t bond;        /**< 0: not a bond; 1: an intact bond; 2: a broken bond still in
                              contact */
} adem_contact_info;

/**
 * Copies the active sphere-sphere contacts into `out` (capacity `cap`), `*count` gets the
 * number of active contacts; with out == NULL only counts. ADEM_ERR_CAPACITY if cap is too
 * small (the first cap are written).
 */
ADEM_API adem_status adem_world_get_contacts(const adem_world *world, adem_contact_info *out,
                                             size_t cap, size_t *count);

/* ---------------------------------------------------------------- state copy (experimental)
 * Experimental: what is copied may grow with the engine's state. */

/**
 * Copies the whole state of `src` into `dst`, a world of the same make-up (the same bodies,
 * spheres, materials with their densities, fixtures and walls, made in the same order; contact
 * models of the same laws, whose parameters may differ): the bodies' positions and
 * orientations, their velocities and angular velocities and the walls' times
 * `velocity_factor`, the forces of the last step, the contact list with every contact's
 * history (sphere-sphere and sphere-wall), the step count and the clock. With the same models
 * and a factor of 1, `dst` then runs on bit-identically to `src` (under the same integrator
 * settings). Where the models differ (a run's time scaling changed: the Burger's dashpots
 * over lambda, velocity_factor = lambda_dst / lambda_src), the next step rebuilds the contact
 * lists with dst's models, carrying every history over. User fixtures keep their own state
 * (a wheel's: adem_fixture_wheel_state_set). ADEM_ERR_NULL; ADEM_ERR_INVALID for dst == src or
 * a factor that is not finite and > 0; ADEM_ERR_STATE naming what differs (counts, densities,
 * laws, fixtures) or for a src that became unstable; ADEM_ERR_NOMEM; dst is unchanged after
 * any error.
 */
ADEM_API adem_status adem_world_state_copy(adem_world *dst, const adem_world *src,
                                           double velocity_factor);

/**
 * Sets the world's clock to `time` (s, finite, >= 0): for a driver that moves a run onto
 * another schedule (after adem_world_state_copy at another time scaling). Nothing else
 * changes; fixtures that follow the clock (a wheel's drive) must be set after it
 * (adem_fixture_wheel_state_set). ADEM_ERR_NULL, ADEM_ERR_INVALID naming the value.
 */
ADEM_API adem_status adem_world_time_set(adem_world *world, double time);

#ifdef __cplusplus
}
#endif

#endif
