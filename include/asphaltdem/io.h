/**
 * @file io.h
 * @brief Output and restart: checkpoints that a run continues from bit for bit.
 *
 * A checkpoint holds everything the next step of a world and its integrator reads. The
 * model of a restart: the caller builds a world of the same make-up again (the same
 * materials and contact models, bodies added in the same order, fixtures created in the same
 * order, user fixtures with their callbacks, an integrator with the same definition) and
 * restores the state into it; the run then goes on as if never stopped: the same states
 * (adem_world_state_hash) and contact forces, bit for bit, for any thread count on either
 * side. What a caller's own protocol keeps (a servo's integral, a wheel's pass counter, a
 * user fixture's state) travels as named extra arrays.
 *
 * Files are written crash-safe: to path + ".tmp.<pid>" in the same folder, flushed to disk,
 * renamed over `path` and the folder flushed; a writer killed at any point leaves the
 * previous checkpoint whole. Temporaries of writers that died are removed at the next write
 * or read of the same path.
 *
 * HDF5 layout (schema version ADEM_CHECKPOINT_SCHEMA_VERSION): the root carries the
 * attributes `format` = "asphaltdem-checkpoint", `schema_version` (int), `library_version`
 * (string), `time` (s) and `steps`. Every other item is a 1-D dataset of float64 or int64,
 * chunked and compressed (shuffle, deflate, Fletcher-32 checksums, so that a damaged chunk
 * reads as an error), with a `units` attribute where it has units. Groups:
 * - `/world`: counts (bodies, spheres, clumps, pebbles, materials, stable ids), flags,
 *   steps, time and last step, gravity, material densities, the contact models' laws and
 *   parameter hashes; per sphere in the engine's order: x, v, w, f, t (3 each), r, masses,
 *   kstiff, mat, clump, sid, body; per clump: centre, velocity, angular momentum and
 *   velocity, orientation, inertia, mass, volume, radius, force, torque, fixed, body,
 *   pebble lists; per body: kind, index, creation position, external load, fixed.
 * - `/motion`: the inertial masses of the last step (density scaling), its mode.
 * - `/bp`: the neighbour list in its order (pairs, periodic images), each pair's contact
 *   law state (shear springs, Burger's elements, bond flags), its last force, stiffness,
 *   overlap and constant, the reference positions of the list and its counters.
 * - `/fs`: every wall's position, velocity, angular velocity, travel and reactions; the
 *   sphere-wall candidates with their history.
 * - `/integrator`: the step, steps since the last estimate, the definition's key fields.
 * - `/extra`: the caller's arrays, one dataset each, by name.
 */
#ifndef ASPHALTDEM_IO_H
#define ASPHALTDEM_IO_H

#include <asphaltdem/base.h>
#include <asphaltdem/integrator.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------- experimental API
 * Checkpoint/restart is experimental: its functions and the file layout may change in a
 * minor release (a file of a newer schema is refused with ADEM_ERR_VERSION). */

/** Schema version of the checkpoints this library writes (and the newest it reads). */
#define ADEM_CHECKPOINT_SCHEMA_VERSION 1

/** One named array of doubles that the caller stores with a checkpoint (an experiment's
 * own state). Names: 1 to 63 characters, no '/', each once per checkpoint. */
typedef struct adem_io_extra {
    const char *name;   /**< dataset name under /extra */
    const double *data; /**< n values (may be NULL if n = 0) */
    size_t n;           /**< number of values */
} adem_io_extra;

/**
 * Writes a checkpoint of `world` and `it` (its integrator) to `path`, with `n_extra` caller
 * arrays (`extra` may be NULL if n_extra = 0), between steps (not from inside a step
 * callback's step: any point where the caller may call adem_world_get_state). Crash-safe
 * (see above). ADEM_ERR_STATE if the world is unstable or its contact models were replaced
 * since the last step, ADEM_ERR_INVALID for a bad extra, ADEM_ERR_IO if the file cannot be
 * written (the old file is then left as it was).
 */
ADEM_API adem_status adem_io_checkpoint_write(const char *path, const adem_world *world,
                                              const adem_integrator *it,
                                              const adem_io_extra *extra, size_t n_extra);

/**
 * Restores the checkpoint at `path` into `world` and `it` (built again with the same
 * make-up, see above). All or nothing: everything is read and checked before the world
 * changes. ADEM_ERR_STATE (naming what differs) if the make-up is not the checkpoint's
 * (body, sphere, clump, material, fixture counts, radii, masses, contact models, the
 * integrator definition's safety, local_damping, max_speed, min_body_mass, auto_dt_interval,
 * density_scaling, plane_axis and whether dt is automatic); ADEM_ERR_VERSION for a newer
 * schema; ADEM_ERR_FORMAT (naming the dataset) for a truncated or damaged file, a missing or
 * mis-shaped dataset, an index out of range or a non-finite value; ADEM_ERR_IO if the file
 * cannot be opened; ADEM_ERR_INVALID if `it` does not belong to `world`. The thread count
 * stays the world's own.
 */
ADEM_API adem_status adem_io_checkpoint_restore(adem_world *world, adem_integrator *it,
                                                const char *path);

/**
 * Reads the extra array `name` of the checkpoint at `path`: *count gets its length; `out`
 * (capacity `cap` doubles) its values, or NULL to count only. ADEM_ERR_CAPACITY if cap is
 * smaller than the length (nothing written), ADEM_ERR_RANGE if the checkpoint has no such
 * array, ADEM_ERR_FORMAT / ADEM_ERR_VERSION / ADEM_ERR_IO as adem_io_checkpoint_restore.
 */
ADEM_API adem_status adem_io_checkpoint_extra_get(double *out, size_t cap, size_t *count,
                                                  const char *path, const char *name);

#ifdef __cplusplus
}
#endif

#endif
