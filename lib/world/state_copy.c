/* A world's state copied into another of the same make-up (world.h, "state copy"): the
 * checkpoint sets of each module, in memory, with the contact models' laws checked in place of
 * their parameters. */
#include "world/world_ckpt.h"
#include "world/world_priv.h"

#define FN "adem_world_state_copy"

static void scale(double *v, size_t n, double f)
{
    for (size_t k = 0; k < n; ++k) v[k] *= f;
}

adem_status adem_world_state_copy(adem_world *dst, const adem_world *src, double velocity_factor)
{
    ADEM_CHECK_NULL(dst);
    ADEM_CHECK_NULL(src);
    if (dst == src)
        return adem_fail(ADEM_ERR_INVALID, "%s: dst and src are the same world", FN);
    if (!(isfinite(velocity_factor) && velocity_factor > 0.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: velocity_factor = %g must be finite and > 0", FN,
                         velocity_factor);
    ck_set set = {0};
    int equal = 0;
    adem_status st = world_ckpt_save(src, &set);
    if (!st) st = world_ckpt_check_laws(dst, &set, &equal);
    if (!st) st = world_ckpt_load(dst, &set);
    ck_free(&set);
    if (st) return adem_fail_in(st, FN);
    if (velocity_factor != 1.0) {
        adem_store *s = &dst->s;
        scale(s->v, 3 * s->ns, velocity_factor);
        scale(s->w, 3 * s->ns, velocity_factor);
        scale(s->cv, 3 * s->nc, velocity_factor);
        scale(s->cw, 3 * s->nc, velocity_factor);
        scale(s->cL, 3 * s->nc, velocity_factor);
        fs_scale_velocities(dst->fs, velocity_factor);
    }
    /* other models: their pair constants (the linear law's damping) at the next rebuild */
    if (!equal) bp_invalidate(dst->bp);
    return ADEM_OK;
}

adem_status adem_world_time_set(adem_world *world, double time)
{
    ADEM_CHECK_NULL(world);
    if (!(isfinite(time) && time >= 0.0))
        return adem_fail(ADEM_ERR_INVALID, "adem_world_time_set: time = %g s must be finite and "
                         ">= 0", time);
    world->time = time;
    return ADEM_OK;
}
