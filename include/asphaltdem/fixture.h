/**
 * @file fixture.h
 * @brief Fixtures: rigid walls, boxes, moving walls and user-defined fixtures.
 *
 * A fixture belongs to the world it was created in. It is destroyed with the world, or
 * earlier by adem_fixture_destroy(). Walls interact with spheres through the contact model
 * assigned to the pair (sphere material, wall material); the wall is side 1 of the contact
 * and never moves in response to forces (use a user fixture or a servo for that), but it
 * accumulates the reaction force and torque that the spheres exert on it.
 *
 * Every wall has a geometry (a plane, a finite solid cylinder), a reference point (a plane's
 * point, a cylinder's centre), a velocity and an angular velocity about the reference point.
 * The velocity translates the wall; the angular velocity turns nothing: it only gives the
 * surface its velocity v + w x (q - p) at the surface point q under a contact (the wall's own
 * material point, delta / 2 beyond the contact point c in the middle of the overlap), which
 * enters the contacts' shear (a plane with an angular velocity is a conveyor-like surface and
 * does not tilt; a cylinder spinning about its axis is a wheel, and looks the same at every
 * angle: with w = v / R it rolls on the spheres without slip). The torque reaction takes the
 * lever c - p of the force.
 *
 * Every create checks its definition before anything is added: points within
 * +-ADEM_MAX_LENGTH, lengths and half extents finite and at most ADEM_MAX_LENGTH, normals and
 * axes of finite nonzero length, velocities finite, a defined material (ADEM_ERR_RANGE);
 * adem_fixture_translate refuses a move that takes a wall beyond ADEM_MAX_LENGTH.
 */
#ifndef ASPHALTDEM_FIXTURE_H
#define ASPHALTDEM_FIXTURE_H

#include <asphaltdem/base.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque fixture handle. */
typedef struct adem_fixture adem_fixture;

/** Definition of a plane wall; fill with adem_plane_def_init(). */
typedef struct adem_plane_def {
    uint32_t version;   /**< set by adem_plane_def_init() */
    double point[3];    /**< a point on the plane, m; default (0, 0, 0) */
    double normal[3];   /**< normal pointing to the side where the spheres are (normalised
                             on creation); default (0, 0, 1) */
    double velocity[3]; /**< prescribed velocity, m/s; default 0 */
    int32_t material;   /**< material of the wall (selects the contact model); default 0 */
    double half_extent[2]; /**< half sizes along two in-plane axes, m; 0 = infinite plane;
                                default 0 0 */
} adem_plane_def;

/** Fills `def` with the defaults listed in adem_plane_def. */
ADEM_API void adem_plane_def_init(adem_plane_def *def);

/** Adds a plane wall to `world`. */
ADEM_API adem_status adem_fixture_plane_create(adem_fixture **out, adem_world *world,
                                               const adem_plane_def *def);

/**
 * Adds the six inward-facing planes of the box [lo, hi] (one fixture). The six walls are
 * numbered 0..5 = -x, +x, -y, +y, -z, +z for adem_fixture_wall_force().
 */
ADEM_API adem_status adem_fixture_box_create(adem_fixture **out, adem_world *world,
                                             const double lo[3], const double hi[3],
                                             int32_t material);

/**
 * Per-step callback of a user fixture. Called once per step after the contact forces and
 * before integration, with the world, the time at the end of the step and the step length
 * (and, whenever the forces of a state are set up before a run or a step estimate, once with
 * the current time and dt = 0: a controller should skip those calls); it may read
 * state and apply forces (adem_world_set_external_force) or move walls. Return nonzero to
 * stop the run with ADEM_ERR_CALLBACK: the step is completed first.
 */
typedef int (*adem_fixture_fn)(adem_fixture *fixture, adem_world *world, double time,
                               double dt, void *user);

/** Adds a user fixture that runs `fn(fixture, world, t, dt, user)` every step. */
ADEM_API adem_status adem_fixture_user_create(adem_fixture **out, adem_world *world,
                                              adem_fixture_fn fn, void *user);

/** Releases the `user` data of a user fixture. */
typedef void (*adem_fixture_free_fn)(void *user);

/**
 * Makes `free_fn(user)` run once when the user fixture goes: by adem_fixture_destroy() or with
 * its world (adem_world_destroy() frees every fixture). The world may be half destroyed by
 * then: free_fn must only release the user data, not call the library. NULL removes the hook.
 * ADEM_ERR_INVALID for a fixture that is not a user fixture.
 */
ADEM_API adem_status adem_fixture_set_user_free(adem_fixture *fixture,
                                                adem_fixture_free_fn free_fn);

/**
 * The callback and `user` pointer of a user fixture (either output may be NULL);
 * ADEM_ERR_INVALID for a fixture that is not a user fixture.
 */
ADEM_API adem_status adem_fixture_user_info(const adem_fixture *fixture, adem_fixture_fn *fn,
                                            void **user);

/** Removes the fixture from its world and frees it. NULL is a no-op. */
ADEM_API void adem_fixture_destroy(adem_fixture *fixture);

/** Sets the velocity (m/s) of a wall fixture (plane, cylinder, or all six walls of a box). */
ADEM_API adem_status adem_fixture_set_velocity(adem_fixture *fixture, const double v[3]);

/** Moves a wall fixture by `dx` (m) at once (not a velocity: no contact shear follows). */
ADEM_API adem_status adem_fixture_translate(adem_fixture *fixture, const double dx[3]);

/** Current position of a wall's reference point, m: the plane's point (wall `wall` of a
 * box: its point), a cylinder's centre. */
ADEM_API adem_status adem_fixture_position(const adem_fixture *fixture, int wall,
                                           double out[3]);

/**
 * Force (N) that the spheres exert on wall `wall` (0 for a plane or a cylinder, 0..5 for a
 * box) in the last step.
 */
ADEM_API adem_status adem_fixture_wall_force(const adem_fixture *fixture, int wall,
                                             double out[3]);

/** Number of sphere contacts on wall `wall` in the last step. */
ADEM_API adem_status adem_fixture_contact_count(const adem_fixture *fixture, int wall,
                                                int64_t *out);

/** Definition of a finite solid cylinder wall (a wheel); fill with adem_cylinder_def_init().
 *
 * The spheres touch its lateral surface, its two flat end faces and its two rim circles; a
 * sphere whose centre gets inside the solid is pushed out through the nearest of the lateral
 * surface and the end faces (its overlap is then its radius plus the depth). */
typedef struct adem_cylinder_def {
    uint32_t version;           /**< set by adem_cylinder_def_init() */
    double centre[3];           /**< m; default (0, 0, 0) */
    double axis[3];             /**< direction of the axis (normalised on creation);
                                     default (0, 1, 0) */
    double radius;              /**< m, > 0; default 0.1 */
    double half_length;         /**< half its length along the axis, m, > 0; default 0.025 */
    double velocity[3];         /**< m/s; default 0 */
    double angular_velocity[3]; /**< rad/s, about the centre (spins the surface, does not turn
                                     the cylinder); default 0 */
    int32_t material;           /**< material of the wall (selects the contact model);
                                     default 0 */
} adem_cylinder_def;

/** Fills `def` with the defaults listed in adem_cylinder_def. */
ADEM_API void adem_cylinder_def_init(adem_cylinder_def *def);

/**
 * Adds a finite solid cylinder wall (one wall, number 0) to `world`. ADEM_ERR_INVALID for a
 * non-finite vector, a zero axis, a radius or half length that is not finite and > 0;
 * ADEM_ERR_RANGE for an unknown material.
 */
ADEM_API adem_status adem_fixture_cylinder_create(adem_fixture **out, adem_world *world,
                                                  const adem_cylinder_def *def);

/**
 * Sets the angular velocity `w` (rad/s, about each wall's reference point) of a wall
 * fixture (all its walls). It enters the contact velocities only (see the top of this
 * file). ADEM_ERR_STATE for a user fixture.
 */
ADEM_API adem_status adem_fixture_angular_velocity_set(adem_fixture *fixture,
                                                       const double w[3]);

/**
 * Torque (N m) that the spheres exerted on wall `wall` about its reference point in the last
 * step: the sum over its contacts of (c - p) x (-F), F the force on the sphere and c the
 * contact point.
 */
ADEM_API adem_status adem_fixture_wall_torque_get(double out[3], const adem_fixture *fixture,
                                                  int wall);

/** One sphere-wall contact with overlap > 0 (for output and analysis). */
typedef struct adem_wall_contact_info {
    int64_t body;      /**< body id of the sphere's body */
    int32_t wall;      /**< wall index within the fixture */
    double point[3];   /**< contact point (the middle of the overlap), m */
    double normal[3];  /**< unit normal, wall -> sphere */
    double force[3];   /**< force on the sphere, N */
    double overlap;    /**< m */
} adem_wall_contact_info;

/**
 * The active contacts of the walls of `fixture` in the last step, in `out` (capacity `cap`);
 * `*count` gets how many there are; with out == NULL only counts. ADEM_ERR_CAPACITY if cap
 * is smaller than the count (the first cap are written). The points are given relative to
 * where the wall stands now (ask before moving it). A user fixture has none.
 */
ADEM_API adem_status adem_fixture_contacts_get(adem_wall_contact_info *out, size_t cap,
                                               size_t *count, const adem_fixture *fixture);

#ifdef __cplusplus
}
#endif

#endif
