/* The step loop: contact detection -> contact forces -> fixtures -> integration. */
#include "world/world_priv.h"

#include "core/omp.h"
#include "integrate/motion.h"
#include "world/world_link.h"

static double kfloor_cb(const void *ctx, int32_t mat, double r)
{
    return world_max_stiffness(ctx, mat, r);
}

static void fill_motion(adem_world *w, const step_params *p, motion_params *mp)
{
    mp->dt = p->dt;
    mp->alpha = p->alpha;
    mp->density_scaling = p->density_scaling;
    mp->safety = p->safety > 0 ? p->safety : 1.0;
    mp->max_speed = p->max_speed > 0 ? p->max_speed : 1e300;
    mp->gravity = w->def.gravity;
    mp->kfloor = kfloor_cb;
    mp->kfloor_ctx = w;
    mp->threads = world_threads(w);
    mp->split = &w->split;
}

static adem_status resolve_skin(adem_world *w)
{
    if (w->skin > 0) return ADEM_OK;
    if (w->def.skin > 0) {
        w->skin = w->def.skin;
        return ADEM_OK;
    }
    double rmin = INFINITY;
    for (size_t i = 0; i < w->s.ns; ++i)
        if (w->s.r[i] < rmin) rmin = w->s.r[i];
    w->skin = isfinite(rmin) ? 0.2 * rmin : 1e-3;
    return ADEM_OK;
}

/* bound2: an upper bound on every sphere's squared displacement since the last build (< 0:
 * none); keeps w->drift, the bound on the free spheres' displacement, in step with it */
static adem_status update_lists(adem_world *w, double wall_travel, double bound2)
{
    resolve_skin(w);
    bp_config cfg = {.skin = w->skin, .threads = world_threads(w), .nmat = w->capmat,
                     .table = w->table};
    static adem_contact_model *const empty[1] = {NULL};
    if (!w->table) cfg.table = empty, cfg.nmat = 1;
    for (int d = 0; d < 3; ++d) {
        cfg.periodic[d] = w->def.periodic[d];
        cfg.lo[d] = w->def.lo[d];
        cfg.hi[d] = w->def.hi[d];
    }
    int rebuilt = 0;
    double exact2;
    adem_status st = bp_update(w->bp, &w->s, &cfg, wall_travel, bound2, &rebuilt, &exact2);
    if (st) return st;
    if (exact2 >= 0.0) w->drift = sqrt(exact2); /* measured: the tighter bound */
    if (rebuilt) {
        w->drift = 0.0;
        st = fs_rebuild(w->fs, &w->s, w->skin, cfg.nmat, cfg.table);
        world_free_retired(w); /* no list refers to a replaced model any more */
    }
    return st;
}

/* The motion workspace lives with the world (scaled masses of the current step). */
static motion_ws *world_ws(adem_world *w) { return &w->ws; }

/* Pair then wall forces; *t_pairs_done (if not NULL) gets the time between the two. The
 * split is timed by steps only (NULL: equal shares, untimed). */
static void eval_forces(adem_world *w, const contact_ctx *ctx, adem_split *split,
                        double *t_pairs_done)
{
    int threads = world_threads(w);
    bp_forces(w->bp, &w->s, ctx, threads, split);
    if (t_pairs_done) *t_pairs_done = adem_omp_time();
    fs_forces(w->fs, &w->s, ctx, threads, split);
}

adem_status world_setup_forces_p(adem_world *w, const step_params *p)
{
    adem_status st = update_lists(w, 0.0, -1.0);
    if (st) return st;
    contact_ctx ctx = {.dt = p->dt, .update = 0, .want_stiffness = 1};
    eval_forces(w, &ctx, NULL, NULL);
    /* user fixtures contribute to the forces of the initial state as to every step's */
    if (fs_run_user(w->fs, w, w->time, 0.0))
        return adem_fail(ADEM_ERR_CALLBACK, "a user fixture stopped the run at its set-up");
    motion_params mp;
    fill_motion(w, p, &mp);
    mp.split = NULL; /* a set-up is not a step: it does not move the shares */
    st = motion_finish_forces(&w->s, world_ws(w), &mp, 0, 0);
    if (st) return st;
    w->forces_valid = 1;
    return ADEM_OK;
}

adem_status world_setup_forces(adem_world *w)
{
    step_params p = {.dt = w->dt_last > 0 ? w->dt_last : 0.0, .safety = 1.0};
    return world_setup_forces_p(w, &p);
}

/* One team for the forces and their completion (no user fixture runs in between): pair
 * forces (one barrier), wall forces of each thread's own spheres, then the completion and
 * second half kick of the same spheres; thread 0 notes when its parts ended. */
typedef struct step_team_job {
    adem_world *w;
    const contact_ctx *ctx;
    motion_finish_job *fin;
    int nth; /* threads of the team */
    double t_pairs, t_walls;
} step_team_job;

static void step_team(void *arg)
{
    step_team_job *job = arg;
    adem_world *w = job->w;
    size_t n = bp_forces_team(w->bp, &w->s, job->ctx, &w->split);
    double t4 = adem_omp_time();
    fs_forces_team(w->fs, &w->s, job->ctx, &w->split);
    double t5 = adem_omp_time();
    motion_finish_team(job->fin);
    int tid = adem_omp_thread();
    adem_tslot(&w->tred, tid)[0] = (double)n; /* summed after the team, in thread order */
    if (tid == 0) job->t_pairs = t4, job->t_walls = t5, job->nth = adem_omp_nthreads();
}

adem_status world_step(adem_world *w, const step_params *p, int chain)
{
    if (w->half_done && (p->dt != w->half_dt || !w->forces_valid)) {
        w->half_done = 0;
        w->unstable = 1;
        return adem_fail(ADEM_ERR_STATE, "internal: a chained step (dt %g s) followed by a step "
                         "with dt %g s", w->half_dt, p->dt);
    }
    if (w->unstable)
        return adem_fail(ADEM_ERR_STATE,
                         "the world became unstable at step %lld; set its state again before "
                         "running on", (long long)w->steps);
    adem_status st;
    if (!w->forces_valid && (st = world_setup_forces_p(w, p))) return st;
    if (w->split.nt != world_threads(w) && adem_split_reset(&w->split, world_threads(w)))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %d threads", world_threads(w));
    motion_params mp;
    fill_motion(w, p, &mp);
    motion_ws *ws = world_ws(w);
    if ((st = motion_reserve(ws, mp.threads))) return st;
    if (adem_tslots_reserve(&w->tred, mp.threads))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %d threads", mp.threads);
    if (ws->scaled != p->density_scaling) {
        /* the kicks need the masses of this mode: redo the completion of the forces */
        if ((st = world_setup_forces_p(w, p))) return st;
    }
    adem_world_timings *tm = &w->timing;
    double t0 = adem_omp_time();
    const double *x0 = bp_reference(w->bp, &w->s);
    double drift, peb2;
    if (w->half_done) { /* run by the last step */
        drift = w->half_drift, peb2 = w->half_peb2;
        w->half_done = 0;
    } else {
        peb2 = motion_first_half(&w->s, ws, &mp, x0, &drift);
    }
    /* the free spheres moved at most w->drift since the last build (a sum of this step's
     * largest drifts), the clumps' pebbles peb2 (measured) */
    w->drift += drift;
    double bound2 = w->drift * w->drift;
    if (peb2 > bound2 || isnan(peb2)) bound2 = peb2; /* a NaN means "measure" (and fail) */
    double t1 = adem_omp_time();
    double travel = fs_move(w->fs, p->dt);
    double t2 = adem_omp_time();
    if ((st = update_lists(w, travel, x0 ? bound2 : -1.0))) {
        w->unstable = st == ADEM_ERR_UNSTABLE;
        return st;
    }
    double t3 = adem_omp_time();
    contact_ctx ctx = {.dt = p->dt, .update = 1, .want_stiffness = p->density_scaling};
    double t4, t5, t6, t7;
    int stop = 0;
    if (!fs_has_user(w->fs)) {
        motion_finish_job fin;
        if ((st = motion_finish_begin(&fin, &w->s, ws, &mp, 1))) return st;
        /* chained: the next step's first half in the same pass (its list check then reads
         * the reference positions of this step's lists, which it would have read anyway) */
        fin.half = chain;
        fin.x0 = chain ? bp_reference(w->bp, &w->s) : NULL;
        step_team_job job = {w, &ctx, &fin, 1, 0.0, 0.0};
        adem_omp_run(world_threads(w), step_team, &job);
        size_t nact = 0;
        for (int t = 0; t < job.nth; ++t) nact += (size_t)adem_tslot(&w->tred, t)[0];
        bp_forces_end(w->bp, nact);
        fs_reactions(w->fs);
        t4 = job.t_pairs, t5 = t6 = job.t_walls;
        st = motion_finish_end(&fin, w->steps + 1);
        if (chain && !st) {
            w->half_done = 1, w->half_dt = p->dt;
            w->half_drift = fin.drift;
            w->half_peb2 = fin.m;
        }
    } else {
        eval_forces(w, &ctx, &w->split, &t4);
        t5 = adem_omp_time();
        /* a user fixture that asks to stop still lets this step complete, so that positions
         * and velocities belong to the same time; user code runs outside any team */
        stop = fs_run_user(w->fs, w, w->time + p->dt, p->dt);
        t6 = adem_omp_time();
        st = motion_finish_forces(&w->s, ws, &mp, 1, w->steps + 1);
    }
    adem_split_update(&w->split);
    t7 = adem_omp_time();
    tm->integrate += (t1 - t0) + (t7 - t6);
    tm->fixture += (t2 - t1) + (t6 - t5);
    tm->neighbour += t3 - t2;
    tm->pair += t4 - t3;
    tm->wall += t5 - t4;
    tm->total += t7 - t0;
    tm->steps++;
    w->steps++;
    w->time += p->dt;
    w->dt_last = p->dt;
    if (st) {
        w->unstable = 1;
        return st;
    }
    if (stop)
        return adem_fail(ADEM_ERR_CALLBACK, "a user fixture stopped the run at step %lld",
                         (long long)w->steps);
    return ADEM_OK;
}

double world_critical_dt(adem_world *w)
{
    step_params p = {.dt = 0.0, .safety = 1.0};
    motion_params mp;
    fill_motion(w, &p, &mp);
    return motion_critical_dt(&w->s, &mp);
}
