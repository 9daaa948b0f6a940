#include <asphaltdem/integrator.h>

#include <string.h>

#include "core/core.h"
#include "integrate/integrator_ckpt.h"
#include "integrate/motion.h"
#include "world/world_link.h"

struct adem_integrator {
    adem_world *world;
    adem_integrator_def def;
    double dt;        /* current step (auto or fixed) */
    int64_t since_estimate;
    uint64_t revision; /* world_revision at the last estimate of an automatic step */
};

void adem_integrator_def_init(adem_integrator_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->safety = 0.2;
    def->max_speed = 1e3;
    def->plane_axis = -1;
}

adem_status adem_integrator_create(adem_integrator **out, adem_world *world,
                                   const adem_integrator_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(world);
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    ADEM_CHECK_NONNEG(def->dt, "s");
    if (!(isfinite(def->safety) && def->safety > 0.0 && def->safety <= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->safety = %g must be in (0, 1]", __func__,
                         def->safety);
    if (!(isfinite(def->local_damping) && def->local_damping >= 0.0 && def->local_damping < 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->local_damping = %g must be in [0, 1)",
                         __func__, def->local_damping);
    if (def->density_scaling < ADEM_DENSITY_SCALING_OFF ||
        def->density_scaling > ADEM_DENSITY_SCALING_RAISE)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->density_scaling = %d must be 0 (off), 1 (all) or 2 (raise)",
                         __func__, def->density_scaling);
    ADEM_CHECK_NONNEG(def->min_body_mass, "kg");
    if (def->min_body_mass > 0.0 && def->density_scaling)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->min_body_mass = %g kg needs density scaling off (it is %d)",
                         __func__, def->min_body_mass, def->density_scaling);
    if (def->density_scaling && def->dt == 0.0)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: density scaling needs a given time step (def->dt = 0)", __func__);
    if (def->auto_dt_interval < 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->auto_dt_interval = %d must be >= 0",
                         __func__, def->auto_dt_interval);
    ADEM_CHECK_POS(def->max_speed, "m/s");
    if (def->plane_axis < -1 || def->plane_axis > 2)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->plane_axis = %d must be -1 (3-D) or an axis 0, 1 or 2",
                         __func__, def->plane_axis);
    adem_integrator *it = adem_calloc(1, sizeof *it);
    if (!it) return ADEM_ERR_NOMEM;
    it->world = world;
    it->def = *def;
    it->dt = def->dt;
    *out = it;
    return ADEM_OK;
}

void adem_integrator_destroy(adem_integrator *it) { free(it); }

static step_params params_of(const adem_integrator *it)
{
    int scaling = it->def.density_scaling;
    if (!scaling && it->def.min_body_mass > 0.0) scaling = MOTION_SCALE_MIN_MASS;
    step_params p = {.dt = it->dt, .alpha = it->def.local_damping, .density_scaling = scaling,
                     .safety = it->def.safety, .min_mass = it->def.min_body_mass,
                     .max_speed = it->def.max_speed, .plane = it->def.plane_axis + 1};
    return p;
}

static adem_status estimate(adem_integrator *it)
{
    step_params p = params_of(it);
    if (p.dt == 0.0) p.dt = 1e-300; /* unused by the set-up without density scaling */
    adem_status st = world_setup_forces_p(it->world, &p);
    if (st) return st;
    double dc = world_critical_dt(it->world);
    if (!isfinite(dc))
        return adem_fail(ADEM_ERR_STATE,
                         "automatic time step: no body can meet a contact (no contact model "
                         "assigned to its material), give dt explicitly");
    it->dt = it->def.safety * dc;
    it->since_estimate = 0;
    it->revision = world_revision(it->world);
    return ADEM_OK;
}

adem_status adem_integrator_critical_dt(adem_integrator *it, double *out)
{
    ADEM_CHECK_NULL(it);
    ADEM_CHECK_NULL(out);
    step_params p = params_of(it);
    if (p.dt == 0.0) p.dt = 1e-300;
    if (!world_forces_valid(it->world)) {
        adem_status st = world_setup_forces_p(it->world, &p);
        if (st) return adem_fail_in(st, __func__);
    }
    *out = world_critical_dt(it->world);
    return ADEM_OK;
}

double adem_integrator_dt(const adem_integrator *it)
{
    ADEM_NULL_RETURN(it, 0.0);
    return it->dt;
}

adem_status adem_integrator_set_dt(adem_integrator *it, double dt)
{
    ADEM_CHECK_NULL(it);
    ADEM_CHECK_NONNEG(dt, "s");
    if (it->def.density_scaling && dt == 0.0)
        return adem_fail(ADEM_ERR_INVALID, "%s: density scaling needs a given time step", __func__);
    it->def.dt = dt;
    it->dt = dt;
    return ADEM_OK;
}

adem_status adem_integrator_mass_scaling_get(double *out_added_fraction, double *out_max_factor,
                                             const adem_integrator *it)
{
    ADEM_CHECK_NULL(out_added_fraction);
    ADEM_CHECK_NULL(out_max_factor);
    ADEM_CHECK_NULL(it);
    return adem_fail_in(world_mass_scaling(it->world, out_added_fraction, out_max_factor),
                        __func__);
}

/* Whether a whole step of dt from time t ends at or before t_end (a step ending within 1e-9 dt
 * past t_end counts as ending on it: the rounding of the accumulated time does not drop it). */
static int step_fits(double t, double dt, double t_end) { return t + dt <= t_end + 1e-9 * dt; }

/* How many whole steps of dt, from the world's time, end at or before t_end; at most 2^20. */
static int64_t whole_steps(const adem_world *w, double dt, double t_end)
{
    double t = world_time(w);
    int64_t n = 0;
    for (; n < ((int64_t)1 << 20) && step_fits(t, dt, t_end); ++n) t += dt;
    return n;
}

static adem_status run(adem_integrator *it, int64_t nsteps, double t_end, adem_step_fn fn,
                       void *user)
{
    adem_world *w = it->world;
    for (int64_t k = 0; nsteps < 0 || k < nsteps; ++k) {
        adem_status st;
        /* an automatic step: estimated at the first step, every auto_dt_interval steps, and
         * whenever bodies, fixtures or contact models changed since the last estimate */
        if (it->def.dt == 0.0 &&
            (it->dt == 0.0 || world_revision(w) != it->revision ||
             (it->def.auto_dt_interval > 0 && it->since_estimate >= it->def.auto_dt_interval))) {
            if ((st = estimate(it))) return st;
        }
        step_params p = params_of(it);
        if (!fn) {
            /* the steps up to the end (run to a time: its whole steps) or the next estimate
             * of dt, all chained but the last (as below, step by step: the same states), in
             * one team of threads where they can */
            int64_t block = nsteps >= 0 ? nsteps - k : whole_steps(w, p.dt, t_end);
            if (it->def.dt == 0.0 && it->def.auto_dt_interval > 0 &&
                it->def.auto_dt_interval - it->since_estimate < block)
                block = it->def.auto_dt_interval - it->since_estimate;
            if (block > 1) {
                if ((st = world_step_chained(w, &p, block))) return st;
                it->since_estimate += block;
                k += block - 1; /* (the loop adds the last) */
                continue;
            }
        }
        /* run to a time: whole steps only (none shortened), so that a run in pieces is the
         * same run as one call */
        if (nsteps < 0 && !step_fits(world_time(w), p.dt, t_end)) break;
        /* chained (the next step's first half run with this step's completion) when the
         * next step surely follows with the same parameters and nothing looks in between */
        int chain = !fn;
        if (it->def.dt == 0.0 && it->def.auto_dt_interval > 0 &&
            it->since_estimate + 1 >= it->def.auto_dt_interval)
            chain = 0; /* the next step re-estimates dt */
        if (nsteps >= 0) {
            chain = chain && k + 1 < nsteps;
        } else if (chain) {
            chain = step_fits(world_time(w) + p.dt, p.dt, t_end); /* another one follows */
        }
        if ((st = world_step(w, &p, chain))) return st;
        it->since_estimate++;
        if (fn && fn(w, world_steps(w), world_time(w), user))
            return adem_fail(ADEM_ERR_CALLBACK, "the step callback stopped the run at step %lld",
                             (long long)world_steps(w));
    }
    return ADEM_OK;
}

adem_status adem_integrator_run_steps(adem_integrator *it, int64_t nsteps, adem_step_fn fn,
                                      void *user)
{
    ADEM_CHECK_NULL(it);
    if (nsteps < 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: nsteps = %lld must be >= 0", __func__,
                         (long long)nsteps);
    if (nsteps > INT64_MAX - world_steps(it->world))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: nsteps = %lld would take the world's step counter (%lld) past "
                         "INT64_MAX",
                         __func__, (long long)nsteps, (long long)world_steps(it->world));
    return adem_fail_in(run(it, nsteps, 0.0, fn, user), __func__);
}

adem_status adem_integrator_run_until(adem_integrator *it, double t_end, adem_step_fn fn,
                                      void *user)
{
    ADEM_CHECK_NULL(it);
    if (!isfinite(t_end))
        return adem_fail(ADEM_ERR_INVALID, "%s: t_end = %g s must be finite", __func__, t_end);
    /* (the last run may have ended up to 1e-9 dt past its t_end: see step_fits) */
    if (t_end < world_time(it->world) - 1e-9 * it->dt)
        return adem_fail(ADEM_ERR_INVALID, "%s: t_end = %g s is before the world's time %g s",
                         __func__, t_end, world_time(it->world));
    /* (a known step: the steps to t_end must fit the world's step counter) */
    if (it->dt > 0.0 && (t_end - world_time(it->world)) / it->dt > 1e18)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: t_end = %g s is more than 1e18 steps of dt = %g s after the "
                         "world's time %g s",
                         __func__, t_end, it->dt, world_time(it->world));
    return adem_fail_in(run(it, -1, t_end, fn, user), __func__);
}

/* ------------------------------------------------------------------ checkpoints */

const adem_world *integrator_world(const adem_integrator *it) { return it->world; }

adem_status integrator_ckpt_save(const adem_integrator *it, ck_set *out)
{
    const adem_integrator_def *d = &it->def;
    double f[7] = {it->dt, d->dt, d->safety, d->local_damping, d->max_speed, d->min_body_mass,
                   0.0};
    int64_t i[4] = {it->since_estimate, d->auto_dt_interval, d->density_scaling, d->plane_axis};
    adem_status st;
    if ((st = ck_put_copy(out, "integrator/scalars", "s, s, 1, 1, m/s, kg, -", CK_F64, 7, f)) ||
        (st = ck_put_copy(out, "integrator/ints", NULL, CK_I64, 4, i)))
        return st;
    return ADEM_OK;
}

adem_status integrator_ckpt_check(const adem_integrator *it, const ck_set *in)
{
    adem_status st = ADEM_OK;
    const ck_array *a;
    if ((st = ck_get(in, "integrator/scalars", CK_F64, 7, &a)) || (st = ck_finite(a)))
        return st;
    const double *f = a->data;
    const int64_t *i = ck_i64(in, "integrator/ints", 4, &st);
    if (st) return st;
    if (!(f[0] >= 0.0) || !(f[1] >= 0.0) || i[0] < 0)
        return adem_fail(ADEM_ERR_FORMAT, "checkpoint: dataset 'integrator/scalars' holds a "
                         "negative step (%g s, %g s) or count", f[0], f[1]);
    const adem_integrator_def *d = &it->def;
    const char *what = NULL;
    double have = 0.0, got = 0.0;
    if (f[2] != d->safety) what = "safety", have = d->safety, got = f[2];
    else if (f[3] != d->local_damping) what = "local_damping", have = d->local_damping, got = f[3];
    else if (f[4] != d->max_speed) what = "max_speed", have = d->max_speed, got = f[4];
    else if (f[5] != d->min_body_mass) what = "min_body_mass", have = d->min_body_mass, got = f[5];
    else if (i[1] != d->auto_dt_interval)
        what = "auto_dt_interval", have = d->auto_dt_interval, got = (double)i[1];
    else if (i[2] != d->density_scaling)
        what = "density_scaling", have = d->density_scaling, got = (double)i[2];
    else if (i[3] != d->plane_axis) what = "plane_axis", have = d->plane_axis, got = (double)i[3];
    else if ((f[1] == 0.0) != (d->dt == 0.0))
        what = "dt (automatic or given)", have = d->dt, got = f[1];
    if (what)
        return adem_fail(ADEM_ERR_STATE, "adem_io_checkpoint_restore: the integrator's %s is %g "
                         "in the checkpoint, %g in the integrator", what, got, have);
    return ADEM_OK;
}

void integrator_ckpt_apply(adem_integrator *it, const ck_set *in)
{
    adem_status st = ADEM_OK;
    const double *f = ck_f64(in, "integrator/scalars", 7, &st);
    const int64_t *i = ck_i64(in, "integrator/ints", 4, &st);
    if (st) return;
    it->dt = f[0], it->def.dt = f[1];
    it->since_estimate = i[0];
    /* the restored step is that of the restored world: no new estimate at the next step */
    it->revision = world_revision(it->world);
}
