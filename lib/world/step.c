/* The step loop: contact detection -> contact forces -> fixtures -> integration. */
#include "world/world_priv.h"

#include "core/omp.h"
#include "core/spinbar.h"
#include "integrate/motion.h"
#include "world/world_link.h"

static double kfloor_cb(const void *ctx, int32_t mat, double r)
{
    return world_max_stiffness(ctx, mat, r);
}

/* (unchanged fields are not written: a chain's steps keep the same parameters, and the
 * other threads of the team read them at every step) */
static void fill_motion(adem_world *w, const step_params *p, motion_params *mp)
{
    ADEM_SET(mp->dt, p->dt);
    ADEM_SET(mp->alpha, p->alpha);
    ADEM_SET(mp->density_scaling, p->density_scaling);
    ADEM_SET(mp->safety, p->safety > 0 ? p->safety : 1.0);
    ADEM_SET(mp->max_speed, p->max_speed > 0 ? p->max_speed : 1e300);
    ADEM_SET(mp->min_mass, p->min_mass);
    ADEM_SET(mp->plane, p->plane);
    ADEM_SET(mp->gravity, (const double *)w->def.gravity);
    ADEM_SET(mp->kfloor, kfloor_cb);
    ADEM_SET(mp->kfloor_ctx, (const void *)w);
    ADEM_SET(mp->threads, world_threads(w));
    ADEM_SET(mp->split, &w->split);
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
    int threads = world_threads(w);
    /* the serial parts of a rebuild shared where there are spheres enough */
    int rthreads = w->s.ns >= w->rebuild_min ? threads : 1;
    bp_config cfg = {.skin = w->skin, .threads = threads, .rebuild_threads = rthreads,
                     .nmat = w->capmat, .table = w->table};
    static adem_contact_model *const empty[1] = {NULL};
    if (!w->table) cfg.table = empty, cfg.nmat = 1;
    for (int d = 0; d < 3; ++d) {
        cfg.periodic[d] = w->def.periodic[d];
        cfg.lo[d] = w->def.lo[d];
        cfg.hi[d] = w->def.hi[d];
    }
    int rebuilt = 0;
    double exact2;
    /* the pair lists by the spheres' displacement alone; the wall candidates apart, by that
     * displacement, the one at their own last rebuild and the walls' travel */
    adem_status st = bp_update(w->bp, &w->s, &cfg, 0.0, bound2, &rebuilt, &exact2);
    if (st) return st;
    if (exact2 >= 0.0) w->drift = sqrt(exact2); /* measured: the tighter bound */
    if (rebuilt) {
        w->drift = 0.0;
        w->wall_disp0 = 0.0;
        st = fs_rebuild(w->fs, &w->s, w->skin, cfg.nmat, cfg.table, rthreads);
        world_free_retired(w); /* no list refers to a replaced model any more */
        return st;
    }
    double disp = exact2 >= 0.0 ? sqrt(exact2) : sqrt(bound2);
    if (disp + w->wall_disp0 + wall_travel > 0.5 * w->skin) {
        st = fs_rebuild(w->fs, &w->s, w->skin, cfg.nmat, cfg.table, rthreads);
        w->wall_disp0 = disp;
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
    /* plane mode: the state's motion out of the plane goes before the forces see it */
    if (p->plane) motion_plane_project(&w->s, p->plane - 1);
    adem_status st = update_lists(w, 0.0, -1.0);
    if (st) return st;
    contact_ctx ctx = {.dt = p->dt, .update = 0, .want_stiffness = 1};
    eval_forces(w, &ctx, NULL, NULL);
    /* user fixtures contribute to the forces of the initial state as to every step's */
    if (fs_run_user(w->fs, w, w->time, 0.0))
        return adem_fail(ADEM_ERR_CALLBACK, "a user fixture stopped the run at its set-up");
    motion_params mp = {0};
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

/* One team for the forces and their completion (no user fixture runs in between), without
 * a barrier inside (but the clumps'). Each thread runs the pairs its spheres own, then the
 * walls, completion and kicks of the spheres whose sums it made alone, while the others
 * may still run pairs; then, once the other threads' pairs are done (by then they have
 * long been), the gather, walls and completion of its few spheres whose sums needed them.
 * Thread 0 notes how long its pair and wall parts took. */
typedef struct step_team_job {
    adem_world *w;
    const contact_ctx *ctx;
    motion_finish_job *fin;
    /* written by thread 0 at every step: a line of their own */
    ADEM_LINE_PAD(pad_);
    int nth; /* threads of the team */
    double d_pairs, d_walls;
} step_team_job;

static void step_team(void *arg)
{
    step_team_job *job = arg;
    adem_world *w = job->w;
    double t0 = adem_omp_time();
    adem_part gather;
    size_t n = bp_forces_team(w->bp, &w->s, job->ctx, &w->split, &gather);
    double t1 = adem_omp_time();
    const adem_part local = {ADEM_PART_EXCEPT, gather.list, gather.n};
    fs_forces_team(w->fs, &w->s, job->ctx, &w->split, &local);
    double t2 = adem_omp_time();
    motion_finish_team(job->fin, &local, 1, 0);
    int tid = adem_omp_thread(), nth = adem_omp_nthreads();
    double t3 = adem_omp_time();
    bp_gather_team(w->bp, &w->s, job->ctx, &w->split, &gather); /* (waits for the pairs) */
    double t4 = adem_omp_time();
    fs_forces_team(w->fs, &w->s, job->ctx, &w->split, &gather);
    double t5 = adem_omp_time();
    motion_finish_team(job->fin, &gather, 0, 1);
    adem_tslot(&w->tred, tid)[0] = (double)n; /* summed after the team, in thread order */
    if (tid == 0) {
        job->d_pairs = (t1 - t0) + (t4 - t3), job->d_walls = (t2 - t1) + (t5 - t4);
        job->nth = nth;
    }
}

/* One step's state between its parts (the team reads mp, ctx and fin: they are written
 * only where they change, on lines apart from the rest). */
typedef struct step_run {
    step_params p;
    int chain;
    const double *x0;
    double bound2, travel;
    double t0, t1, t2, t3; /* start, after the first half, after the walls moved, lists */
    ADEM_LINE_PAD(pad0_);
    motion_params mp;
    contact_ctx ctx;
    motion_finish_job fin;
} step_run;

/* The checks and set-up before a step (they may evaluate the forces of the state). */
static adem_status step_check(adem_world *w, const step_params *p)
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
    int threads = world_threads(w);
    if ((st = motion_reserve(world_ws(w), threads))) return st;
    if (adem_tslots_reserve(&w->tred, threads))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %d threads", threads);
    if (adem_flagbar_reserve(&w->barslot, &w->nbarslot, threads))
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %d threads", threads);
    if ((st = bp_reserve_threads(w->bp, threads))) return st;
    if (world_ws(w)->scaled != p->density_scaling || world_ws(w)->plane != p->plane) {
        /* the kicks need the masses (and the forces the motion) of this mode: redo the
         * completion of the forces */
        if ((st = world_setup_forces_p(w, p))) return st;
    }
    return ADEM_OK;
}

/* The step's first half kick and drift (unless the last step ran it) and the walls' motion;
 * the bound on the spheres' displacement since the last list build. */
static void step_move(adem_world *w, step_run *S)
{
    fill_motion(w, &S->p, &S->mp);
    S->t0 = adem_omp_time();
    S->x0 = bp_reference(w->bp, &w->s);
    double drift, peb2;
    if (w->half_done) { /* run by the last step */
        drift = w->half_drift, peb2 = w->half_peb2;
        w->half_done = 0;
    } else {
        peb2 = motion_first_half(&w->s, world_ws(w), &S->mp, S->x0, &drift);
    }
    /* the free spheres moved at most w->drift since the last build (a sum of this step's
     * largest drifts), the clumps' pebbles peb2 (measured) */
    w->drift += drift;
    double bound2 = w->drift * w->drift;
    if (peb2 > bound2 || isnan(peb2)) bound2 = peb2; /* a NaN means "measure" (and fail) */
    S->bound2 = S->x0 ? bound2 : -1.0;
    S->t1 = adem_omp_time();
    S->travel = fs_move(w->fs, S->p.dt);
    S->t2 = adem_omp_time();
}

/* Whether the lists surely hold after step_move (update_lists has nothing to do). */
static int step_lists_hold(adem_world *w, const step_run *S)
{
    return w->skin > 0 && bp_holds(w->bp, &w->s, w->skin, S->travel + w->wall_disp0, S->bound2);
}

/* The lists (rebuilt if the spheres moved too far) and what the team needs. */
static adem_status step_lists(adem_world *w, step_run *S)
{
    adem_status st;
    if ((st = update_lists(w, S->travel, S->bound2))) {
        w->unstable = st == ADEM_ERR_UNSTABLE;
        return st;
    }
    S->t3 = adem_omp_time();
    ADEM_SET(S->ctx.dt, S->p.dt);
    ADEM_SET(S->ctx.update, 1);
    /* the contacts' stiffness: at every step under density scaling, which reads it, and
     * every WORLD_STIFFNESS_EVERY steps for the critical step estimate
     * (adem_integrator_critical_dt, the integrator's checks and messages): it then sees the
     * contacts of at most that many steps ago (a sum at every step costs 2 % of a step) */
    ADEM_SET(S->ctx.want_stiffness, S->p.density_scaling == ADEM_DENSITY_SCALING_ALL ||
                                         S->p.density_scaling == ADEM_DENSITY_SCALING_RAISE ||
                                         w->steps % WORLD_STIFFNESS_EVERY == 0);
    return ADEM_OK;
}

/* The forces and their completion in one team (no user fixture). */
static adem_status step_team_begin(adem_world *w, step_run *S, step_team_job *job)
{
    adem_status st = motion_finish_begin(&S->fin, &w->s, world_ws(w), &S->mp, 1);
    if (st) return st;
    /* chained: the next step's first half in the same pass (its list check then reads the
     * reference positions of this step's lists, which it would have read anyway) */
    ADEM_SET(S->fin.half, S->chain);
    ADEM_SET(S->fin.x0, S->chain ? bp_reference(w->bp, &w->s) : NULL);
    ADEM_SET(job->w, w);
    ADEM_SET(job->ctx, (const contact_ctx *)&S->ctx);
    ADEM_SET(job->fin, &S->fin);
    job->nth = 1, job->d_pairs = job->d_walls = 0.0;
    return ADEM_OK;
}

/* After the team (or the forces apart): the step's results, timings and counters. t4: the
 * pairs done, t5: the walls, t6: the user fixtures. */
static adem_status step_close(adem_world *w, step_run *S, adem_status st, double t4, double t5,
                              double t6)
{
    adem_split_update(&w->split);
    double t7 = adem_omp_time();
    adem_world_timings *tm = &w->timing;
    tm->integrate += (S->t1 - S->t0) + (t7 - t6);
    tm->fixture += (S->t2 - S->t1) + (t6 - t5);
    tm->neighbour += S->t3 - S->t2;
    tm->pair += t4 - S->t3;
    tm->wall += t5 - t4;
    tm->total += t7 - S->t0;
    tm->steps++;
    w->steps++;
    w->time += S->p.dt;
    w->dt_last = S->p.dt;
    if (st) w->unstable = 1;
    return st;
}

/* What the team left: the counts and the completion's results. */
static adem_status step_team_end(adem_world *w, step_run *S, const step_team_job *job)
{
    /* the other threads' results, in three sets of slots: their lines all at once */
    adem_tslots_prefetch(&w->tred, job->nth);
    adem_tslots_prefetch(&w->ws.red, job->nth);
    adem_tslots_prefetch(&w->split.secs, job->nth);
    size_t nact = 0;
    for (int t = 0; t < job->nth; ++t) nact += (size_t)adem_tslot(&w->tred, t)[0];
    bp_forces_end(w->bp, &w->s, nact);
    fs_reactions(w->fs);
    adem_status st = motion_finish_end(&S->fin, w->steps + 1);
    if (S->chain && !st) {
        w->half_done = 1, w->half_dt = S->p.dt;
        w->half_drift = S->fin.drift;
        w->half_peb2 = S->fin.m;
    }
    /* for the timings: thread 0's pair and wall parts as if they had run first */
    double t4 = S->t3 + job->d_pairs, t5 = t4 + job->d_walls;
    return step_close(w, S, st, t4, t5, t5);
}

adem_status world_step(adem_world *w, const step_params *p, int chain)
{
    adem_status st = step_check(w, p);
    if (st) return st;
    step_run S = {.p = *p, .chain = chain};
    step_move(w, &S);
    if ((st = step_lists(w, &S))) return st;
    if (!fs_has_user(w->fs)) {
        step_team_job job = {0};
        if ((st = step_team_begin(w, &S, &job))) return st;
        adem_omp_run(world_threads(w), step_team, &job);
        return step_team_end(w, &S, &job);
    }
    double t4;
    eval_forces(w, &S.ctx, &w->split, &t4);
    double t5 = adem_omp_time();
    /* a user fixture that asks to stop still lets this step complete, so that positions and
     * velocities belong to the same time; user code runs outside any team */
    int stop = fs_run_user(w->fs, w, w->time + p->dt, p->dt);
    double t6 = adem_omp_time();
    st = motion_finish_forces(&w->s, world_ws(w), &S.mp, 1, w->steps + 1);
    if ((st = step_close(w, &S, st, t4, t5, t6))) return st;
    if (stop)
        return adem_fail(ADEM_ERR_CALLBACK, "a user fixture stopped the run at step %lld",
                         (long long)w->steps);
    return ADEM_OK;
}

/* Several chained steps in one team of threads: between two steps the team waits at a
 * barrier while thread 0 closes the one and opens the next (no fork and join of the team
 * per step); the team ends where the next step must rebuild its lists (or measure how far
 * the spheres moved), which runs outside it with the threads of its own. */
typedef struct chain_job {
    adem_world *w;
    step_run *S;
    step_team_job *job;
    int64_t n, *done; /* steps wanted; steps made */
    ADEM_LINE_PAD(pad_); /* (the fields below are written at every step) */
    adem_status st;
    int leave, moved; /* moved: the next step's first part (step_move) is done */
    adem_flagbar bar;
} chain_job;

static void chain_team(void *arg)
{
    chain_job *cj = arg;
    const int me = adem_omp_thread();
    unsigned round = 0;
    /* the team may have fewer threads than asked for (w->barslot has room for them all) */
    if (me == 0) adem_flagbar_init(&cj->bar, cj->w->barslot, adem_omp_nthreads());
#pragma omp barrier
    for (;;) {
        step_team(cj->job);
        adem_flagbar_wait(&cj->bar, me, &round);
        if (me == 0) {
            adem_world *w = cj->w;
            step_run *S = cj->S;
            adem_status st = step_team_end(w, S, cj->job);
            ++*cj->done;
            int leave = 1, moved = 0;
            if (!st && *cj->done < cj->n) {
                ADEM_SET(S->chain, *cj->done + 1 < cj->n);
                step_move(w, S);
                moved = 1;
                if (step_lists_hold(w, S) && !(st = step_lists(w, S)) &&
                    !(st = step_team_begin(w, S, cj->job)))
                    leave = 0, moved = 0;
            }
            /* (written only where they change: the other threads read leave) */
            ADEM_SET(cj->st, st);
            ADEM_SET(cj->leave, leave);
            ADEM_SET(cj->moved, moved);
        }
        adem_flagbar_wait(&cj->bar, me, &round);
        if (cj->leave) break;
    }
}

adem_status world_step_chained(adem_world *w, const step_params *p, int64_t n)
{
    int64_t done = 0;
    while (done < n) {
        int threads = world_threads(w);
        /* a team kept for a few spheres a thread would spend more time waiting than
         * working (and spin where cores are shared) */
        if (threads <= 1 || fs_has_user(w->fs) || n - done < 2 ||
            w->s.ns < w->chain_min * (size_t)threads) {
            adem_status st = world_step(w, p, done + 1 < n);
            if (st) return st;
            ++done;
            continue;
        }
        adem_status st = step_check(w, p);
        if (st) return st;
        step_run S = {.p = *p, .chain = done + 1 < n};
        step_move(w, &S);
        for (;;) {
            if ((st = step_lists(w, &S))) return st;
            step_team_job job = {0};
            if ((st = step_team_begin(w, &S, &job))) return st;
            chain_job cj = {.w = w, .S = &S, .job = &job, .n = n, .done = &done};
            adem_omp_run(threads, chain_team, &cj);
            if (cj.st) return cj.st;
            if (!cj.moved) break;
            /* the team left for a rebuild: the step it opened goes on from its lists */
        }
    }
    return ADEM_OK;
}

adem_status world_mass_scaling(const adem_world *w, double *added, double *max_factor)
{
    return motion_mass_scaling(&w->s, &w->ws, added, max_factor);
}

double world_critical_dt(adem_world *w)
{
    step_params p = {.dt = 0.0, .safety = 1.0};
    motion_params mp = {0};
    fill_motion(w, &p, &mp);
    return motion_critical_dt(&w->s, &mp);
}
