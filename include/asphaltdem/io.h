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
#include <asphaltdem/fixture.h>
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

/* ---------------------------------------------------------------- snapshots (experimental)
 * Snapshots are output for viewing and post-processing (ParaView, h5py), not for restarts:
 * per step the spheres, bodies, sphere-sphere contacts and the surfaces of chosen fixtures,
 * in an HDF5 file with an XDMF file beside it (path.h5 -> path.xdmf; another name gets
 * ".xdmf" appended) that ParaView opens as a time series (File > Open, the Xdmf3 reader).
 *
 * SCHEMA (ADEM_SNAPSHOT_SCHEMA_VERSION 1). Root attributes: `format` = "asphaltdem-snapshot",
 * `schema_version` (int32), `library_version` (string). One group per write, /step_000000,
 * /step_000001, ... with attributes `time` (float64), `time_units` = "s", `steps` (int64,
 * the world's step count) and `index` (int64). n spheres, b bodies, c contacts, in a step:
 *   spheres/position          (n, 3) float64  m      centres, in order of creation
 *   spheres/radius            (n)    float64  m
 *   spheres/velocity          (n, 3) float64  m/s
 *   spheres/body              (n)    int64           body id of each sphere
 *   spheres/material          (n)    int32           material id
 *   spheres/id                (n)    int64           0, 1, ..., n - 1 (the vertex cells)
 *   bodies/position           (b, 3) float64  m      centre of mass, by body id
 *   bodies/velocity           (b, 3) float64  m/s
 *   bodies/orientation        (b, 4) float64  1      quaternion (w, x, y, z), body -> world
 *   bodies/angular_velocity   (b, 3) float64  rad/s
 *   bodies/type               (b)    int32           0 ball, 1 clump (aggregates and mastic
 *                                                    differ by material)
 *   bodies/material           (b)    int32           material (a clump's first pebble's)
 *   bodies/id                 (b)    int64           0, 1, ..., b - 1: the body ids
 *   contacts/body             (c, 2) int64           the two body ids (adem_contact_info)
 *   contacts/bonded           (c)    int32           0 no bond, 1 intact, 2 broken in contact
 *   contacts/normal_force     (c)    float64  N      F . n, > 0 pushing apart, < 0 a bond
 *                                                    in tension
 *   contacts/shear_force      (c)    float64  N      |F - (F . n) n|
 *   contacts/point            (c, 3) float64  m      contact point
 *   fixtures/NAME/points      (p, 3) float64  m      surface vertices where the walls stand
 *   fixtures/NAME/triangles   (t, 3) int64           vertex indices (0-based) of each triangle
 *   fixtures/NAME/wall        (t)    int32           wall index of each triangle
 * Groups `contacts` (def.contacts = 0) and `fixtures` (none added) may be absent. Every
 * dataset has a `units` attribute where it has units ("1": dimensionless), is chunked and,
 * with def.deflate > 0, shuffled and deflated. A plane with half extents is its rectangle
 * (2 triangles); an infinite plane is clipped to the box of the spheres at the first write
 * (1.2 times its size plus the largest diameter; a 1 m square about the plane's point if
 * there are none then), projected on the plane; a box is its six faces; a cylinder is a closed surface
 * of 48 segments (lateral surface and both ends).
 *
 * XDMF (version 3): one Temporal collection; each step is a Spatial collection of the grids
 * `spheres` (Polyvertex, one vertex cell per point over spheres/id; attributes radius,
 * velocity, body, material), `bodies` (Polyvertex over bodies/id,
 * velocity, orientation, angular_velocity, type, material), `contacts` (Polyline from body
 * centre to body centre over the bodies' points, cell attributes bonded, normal_force,
 * shear_force, point; left out of a step without contacts) and one Triangle grid per fixture
 * (cell attribute wall).
 *
 * Crash safety: in a time series (one file) each write ends with H5Fflush and then the XDMF
 * is replaced (crash-safe, as checkpoints) by one that lists the steps written so far: a
 * crash between writes leaves an XDMF of the complete steps (a crash inside a write may leave
 * the .h5 damaged past that step, as HDF5 1.10 gives no stronger guarantee). With
 * one_file_per_step each step is its own file path_000000.h5, ... written crash-safe. To
 * read a time series while it is written, open it read-only with HDF5's file locking off
 * (HDF5_USE_FILE_LOCKING=FALSE). */

/** Schema version of the snapshot files this library writes. */
#define ADEM_SNAPSHOT_SCHEMA_VERSION 1

/** Version of adem_snapshot_def (set by adem_snapshot_def_init()). */
#define ADEM_SNAPSHOT_DEF_VERSION 0x534E0001u

/** Definition of a snapshot writer; fill with adem_snapshot_def_init(). */
typedef struct adem_snapshot_def {
    uint32_t version;      /**< set by adem_snapshot_def_init(); do not touch */
    int one_file_per_step; /**< 0: a time series in one file (default); 1: path_000000.h5, ...
                                one file per write (the XDMF lists them) */
    int contacts;          /**< 1: write the sphere-sphere contacts (default 1); 0: not */
    int deflate;           /**< deflate level 0 (off) to 9; default 4 */
} adem_snapshot_def;

/** Fills `def` with the defaults listed in adem_snapshot_def. */
ADEM_API void adem_snapshot_def_init(adem_snapshot_def *def);

/** Opaque snapshot writer. */
typedef struct adem_snapshot adem_snapshot;

/**
 * Starts a snapshot series at `path_h5` (created or truncated, with the XDMF beside it;
 * see the schema above). ADEM_ERR_UNINIT for a def not set by adem_snapshot_def_init,
 * ADEM_ERR_INVALID for a bad field or an empty path, ADEM_ERR_IO if the files cannot be
 * created. *out = NULL on failure.
 */
ADEM_API adem_status adem_snapshot_create(adem_snapshot **out, const char *path_h5,
                                          const adem_snapshot_def *def);

/**
 * Adds the surface of `fixture` (a plane, box or cylinder; a user fixture has none) under
 * `name` (1 to 63 characters of A-Z a-z 0-9 _ - ., each once) to every following write, where
 * the fixture stands at that write. The fixture must live as long as the writer and belong to
 * the world written (checked at each write).
 */
ADEM_API adem_status adem_snapshot_fixture_add(adem_snapshot *s, const adem_fixture *fixture,
                                               const char *name);

/**
 * Writes one step of `world` at `time` (s, finite; usually the world's time), between steps.
 * ADEM_ERR_INVALID for a non-finite time or a fixture of another world; ADEM_ERR_IO if the
 * file cannot be written (the XDMF keeps the steps before).
 */
ADEM_API adem_status adem_snapshot_write(adem_snapshot *s, const adem_world *world, double time);

/** Number of steps written so far (0 for NULL). */
ADEM_API int64_t adem_snapshot_step_count(const adem_snapshot *s);

/** Closes the files (the XDMF is complete after every write already) and frees the writer.
 *  NULL is a no-op. */
ADEM_API void adem_snapshot_close(adem_snapshot *s);

#ifdef __cplusplus
}
#endif

#endif
