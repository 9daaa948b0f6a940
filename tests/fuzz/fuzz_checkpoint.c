/* libFuzzer target: the checkpoint reader (adem_io_checkpoint_restore, _extra_get).
 * FUZZ_STRUCTURE = 0: the input is the file (seed: tests/fuzz/make_seeds); 1: an edit script
 * that fz_h5_edit applies to a good checkpoint made at start. The input is restored into a
 * world of the checkpoint's make-up (fz_make_world): a failure must leave the world as it was
 * (all or nothing: the same state hash); a success must give finite state that a step can run
 * from (or stop with a status, never a crash). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fuzz_common.h"

#ifndef FUZZ_STRUCTURE
#define FUZZ_STRUCTURE 0
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static adem_world *w;
static adem_integrator *it;
#if FUZZ_STRUCTURE
static uint8_t *good;
static size_t good_n;
#endif

static void setup(void)
{
    if (w) return;
    fz_make_world(&w, &it);
#if FUZZ_STRUCTURE
    const char *seeds = getenv("ADEM_FUZZ_SEEDS");
    char p[512];
    if (seeds && *seeds) {
        snprintf(p, sizeof p, "%s/checkpoint/world.h5", seeds);
    } else {
        snprintf(p, sizeof p, "%s", fz_path("good.h5"));
        fz_make_checkpoint(p);
    }
    good = fz_read_file(p, &good_n);
#endif
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    setup();
    const char *path = fz_path("in.h5");
#if FUZZ_STRUCTURE
    fz_write_file(path, good, good_n);
    fz_stream st = {data, size};
    fz_h5_edit(path, &st);
#else
    fz_write_file(path, data, size);
#endif
    double x[8];
    size_t n = 0;
    adem_status e = adem_io_checkpoint_extra_get(x, 8, &n, path, "servo");
    fz_h5_closed("adem_io_checkpoint_extra_get");
    FZ_ASSERT(e != ADEM_OK || n <= 8, "extra of %zu values", n);
    uint64_t before = adem_world_state_hash(w);
    adem_status r = adem_io_checkpoint_restore(w, it, path);
    fz_h5_closed("adem_io_checkpoint_restore");
    if (r) {
        FZ_ASSERT(adem_world_state_hash(w) == before, "a failed restore (%s) changed the world",
                  adem_status_name(r));
        FZ_ASSERT(!strncmp(adem_last_error(), "adem_io_checkpoint_restore:", 27),
                  "message '%s'", adem_last_error());
        return 0;
    }
    adem_world_stats ws;
    FZ_ASSERT(adem_world_get_stats(w, &ws) == ADEM_OK, "stats");
    FZ_ASSERT(isfinite(ws.time) && ws.steps >= 0, "time %g, steps %lld", ws.time,
              (long long)ws.steps);
    int64_t nb = adem_world_body_count(w);
    double *pos = malloc((size_t)nb * 3 * sizeof *pos);
    FZ_ASSERT(adem_world_get_state(w, ADEM_STATE_POSITION, 0, nb, pos, (size_t)nb * 3) == ADEM_OK,
              "positions");
    for (int64_t k = 0; k < 3 * nb; ++k) FZ_ASSERT(isfinite(pos[k]), "position %lld", (long long)k);
    free(pos);
    adem_status s = adem_integrator_run_steps(it, 2, NULL, NULL);
    FZ_ASSERT(s == ADEM_OK || s == ADEM_ERR_UNSTABLE || s == ADEM_ERR_STATE,
              "a step after the restore: %s", adem_status_name(s));
    return 0;
}
