/* Checkpoints of a world (io/ckset.h): the particle store, the step's counters and flags,
 * the masses of the last completion (motion), the contact list (broadphase) and the
 * fixtures, each module through its own entry points. lib/io writes and reads the sets. */
#ifndef ADEM_WORLD_CKPT_H
#define ADEM_WORLD_CKPT_H

#include <asphaltdem/world.h>

#include "io/ckset.h"

/* The world's state into `out` (it borrows the world's arrays: write it before the next
 * step). ADEM_ERR_STATE for an unstable world or models changed since the last step. */
adem_status world_ckpt_save(const adem_world *w, ck_set *out);

/* Validates a stored set against this world (its make-up: counts, materials, models,
 * spheres, clumps, fixtures) and every array (shapes, indices, finite values); changes
 * nothing. ADEM_ERR_STATE names what differs, ADEM_ERR_FORMAT the bad dataset. */
adem_status world_ckpt_check(const adem_world *w, const ck_set *in);

/* As world_ckpt_check, but the contact models need only have the checkpoint's laws (their
 * parameters may differ: a copy of the state into a world of another time scaling); *equal
 * gets whether every model equals the checkpoint's. */
adem_status world_ckpt_check_laws(const adem_world *w, const ck_set *in, int *equal);

/* Installs a checked set: first makes room everywhere (failing, out of memory, before any
 * change), then copies. */
adem_status world_ckpt_load(adem_world *w, const ck_set *in);

#endif
