#include "specimen/specimen_impl.h"

#include <asphaltdem/contact.h>
#include <asphaltdem/fixture.h>
#include <asphaltdem/integrator.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "specimen/geom.h"

void adem_compact_def_init(adem_compact_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->gravity = 9.81;
    def->kn = 2e5;
    def->ks_ratio = 2.5;
    def->friction = 0.1;
    def->wall_friction = 0.0;
    def->local_damping = 0.7;
    def->platen_speed = 0.2;
    def->max_steps = 200000;
    def->settle_steps = 1000;
    def->settle_speed = 0.01;
    def->density_scaling = 1;
    def->dt = 0;
    def->threads = 0;
}

typedef struct compact_run {
    adem_fixture *platen;
    double z_target; /* platen height at rest, m */
    int settling;
    int64_t settle_from; /* step at which the platen stopped */
    int64_t steps;
    int64_t settle_steps;
    double settle_speed;
    int64_t first, count;
    double *vel;
    double best_rms, final_rms;
    int stale;
    int done;
    adem_status st;
} compact_run;

static int compact_step(adem_world *w, int64_t step, double time, void *user)
{
    (void)time;
    compact_run *c = user;
    c->steps = step + 1;
    if (!c->settling) {
        double p[3];
        if (adem_fixture_position(c->platen, 0, p)) return c->st = ADEM_ERR_STATE, 1;
        if (p[2] <= c->z_target) {
            const double zero[3] = {0, 0, 0}, dx[3] = {0, 0, c->z_target - p[2]};
            if (adem_fixture_set_velocity(c->platen, zero) || adem_fixture_translate(c->platen, dx))
                return c->st = ADEM_ERR_STATE, 1;
            c->settling = 1;
            c->settle_from = step;
        }
        return 0;
    }
    if (step - c->settle_from < c->settle_steps || step % 100 != 0) return 0;
    if (adem_world_get_state(w, ADEM_STATE_VELOCITY, c->first, c->count, c->vel,
                             (size_t)(3 * c->count)))
        return c->st = ADEM_ERR_STATE, 1;
    double v2 = 0;
    for (int64_t i = 0; i < c->count; ++i) {
        const double *v = c->vel + 3 * i;
        v2 += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }
    double rms = sqrt(v2 / (double)c->count);
    /* Settled: slow enough, or no longer slowing down (rattlers in their cages keep a floor
     * of motion under density scaling): no 5 % drop of the RMS speed in 5 checks. */
    if (rms < 0.95 * c->best_rms)
        c->best_rms = rms, c->stale = 0;
    else
        ++c->stale;
    c->final_rms = rms;
    if (rms < c->settle_speed || c->stale >= 5) {
        c->done = 1;
        return 1;
    }
    return 0;
}

static void quat_matrix(const double q[4], double R[9])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

/* x <- c1 + D (x - c0) with D = R1 R0^T. */
static void move_point(double *x, const double c0[3], const double c1[3], const double D[9])
{
    double d[3] = {x[0] - c0[0], x[1] - c0[1], x[2] - c0[2]};
    for (int i = 0; i < 3; ++i)
        x[i] = c1[i] + D[3 * i] * d[0] + D[3 * i + 1] * d[1] + D[3 * i + 2] * d[2];
}

static adem_status add_plane(adem_world *w, int32_t mat, const double p[3], const double n[3],
                             adem_fixture **out)
{
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    memcpy(pd.point, p, sizeof pd.point);
    memcpy(pd.normal, n, sizeof pd.normal);
    pd.material = mat;
    adem_fixture *f = NULL;
    adem_status st = adem_fixture_plane_create(&f, w, &pd);
    if (out) *out = f;
    return st;
}

adem_status adem_specimen_compact(adem_specimen *spec, const adem_compact_def *def)
{
    ADEM_CHECK_NULL(spec);
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    const char *fn = __func__;
    if (!adem_nonneg(def->gravity))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->gravity = %g m/s^2 must be finite and >= 0",
                         fn, def->gravity);
    ADEM_CHECK_POS(def->kn, "N/m");
    ADEM_CHECK_POS(def->ks_ratio, "");
    ADEM_CHECK_NONNEG(def->friction, "");
    ADEM_CHECK_NONNEG(def->wall_friction, "");
    if (!isfinite(def->local_damping) || def->local_damping < 0 || def->local_damping >= 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->local_damping = %g must be in [0, 1)", fn,
                         def->local_damping);
    ADEM_CHECK_POS(def->platen_speed, "m/s");
    ADEM_CHECK_POS(def->settle_speed, "m/s");
    ADEM_CHECK_NONNEG(def->dt, "s");
    if (def->density_scaling != 0 && def->density_scaling != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->density_scaling = %d must be 0 or 1", fn,
                         def->density_scaling);
    if (def->max_steps < 1 || def->settle_steps < 0 || def->threads < 0 ||
        def->threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->max_steps = %lld must be >= 1, "
                         "settle_steps = %lld >= 0 and threads = %d in 0..%d",
                         fn, (long long)def->max_steps, (long long)def->settle_steps, def->threads,
                         ADEM_WORLD_MAX_THREADS);
    if (spec->is_section) return adem_fail(ADEM_ERR_STATE, "%s: a section cannot be compacted", fn);

    const adem_spc_design *ds = &spec->design;
    const int64_t na = spec->n_agg;
    const double z_target = spec->lo[2] + ds->mould_size[2];
    adem_status st = ADEM_OK;
    adem_world *w = NULL;
    adem_integrator *it = NULL;
    adem_contact_model *m_agg = NULL, *m_wall = NULL;
    double *c0 = NULL, *q0 = NULL, *c1 = NULL, *q1 = NULL, *vel = NULL;
    int64_t steps = 0;
    if (na > 0) {
        adem_world_def wd;
        adem_world_def_init(&wd);
        wd.gravity[0] = wd.gravity[1] = 0;
        wd.gravity[2] = -def->gravity;
        for (int k = 0; k < 3; ++k) {
            double m = 0.05 * (spec->hi[k] - spec->lo[k]);
            wd.lo[k] = spec->lo[k] - m;
            wd.hi[k] = spec->hi[k] + m;
        }
        wd.threads = def->threads;
        /* A platen moving every step makes the neighbour lists expire after half a skin of
         * travel: a skin of one smallest pebble radius keeps rebuilds some 20 steps apart. */
        double rmin = 1e300;
        for (int64_t q = 0; q < spec->n_peb; ++q)
            rmin = fmin(rmin, spec->peb_rad[q]);
        wd.skin = rmin;
        if ((st = adem_world_create(&w, &wd))) goto done;
        adem_material_def md;
        adem_material_def_init(&md);
        md.density = spec->def.aggregate_density;
        md.name = "aggregate";
        int32_t mat_agg = -1, mat_wall = -1;
        if ((st = adem_world_add_material(w, &md, &mat_agg))) goto done;
        md.name = "mould";
        if ((st = adem_world_add_material(w, &md, &mat_wall))) goto done;
        adem_linear_def ld;
        adem_linear_def_init(&ld);
        ld.stiffness_mode = ADEM_STIFFNESS_CONTACT;
        ld.kn = def->kn;
        ld.ks = def->kn / def->ks_ratio;
        ld.friction = def->friction;
        ld.damping_mode = ADEM_DAMPING_RATIO;
        ld.damping = 0.2;
        if ((st = adem_contact_model_linear_create(&m_agg, &ld))) goto done;
        ld.friction = def->wall_friction;
        if ((st = adem_contact_model_linear_create(&m_wall, &ld))) goto done;
        if ((st = adem_world_set_contact_model(w, mat_agg, mat_agg, m_agg)) ||
            (st = adem_world_set_contact_model(w, mat_agg, mat_wall, m_wall)))
            goto done;
        int64_t first = -1;
        for (int64_t a = 0; a < na; ++a) {
            adem_clump_def cd;
            adem_clump_def_init(&cd);
            cd.material = mat_agg;
            cd.n_pebbles = (size_t)(spec->peb_off[a + 1] - spec->peb_off[a]);
            cd.pebble_pos = spec->peb_pos + 3 * spec->peb_off[a];
            cd.pebble_radius = spec->peb_rad + spec->peb_off[a];
            cd.resolution = spec->def.clump_resolution;
            int64_t id;
            if ((st = adem_world_add_clump(w, &cd, &id))) goto done;
            if (a == 0) first = id;
            if (id != first + a) {
                st = adem_fail(ADEM_ERR_STATE, "%s: world ids are not consecutive", fn);
                goto done;
            }
        }
        c0 = malloc((size_t)na * 3 * sizeof *c0);
        q0 = malloc((size_t)na * 4 * sizeof *q0);
        c1 = malloc((size_t)na * 3 * sizeof *c1);
        q1 = malloc((size_t)na * 4 * sizeof *q1);
        vel = malloc((size_t)na * 3 * sizeof *vel);
        if (!c0 || !q0 || !c1 || !q1 || !vel) {
            st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory", fn);
            goto done;
        }
        if ((st = adem_world_get_state(w, ADEM_STATE_POSITION, first, na, c0, (size_t)(3 * na))) ||
            (st = adem_world_get_state(w, ADEM_STATE_ORIENTATION, first, na, q0, (size_t)(4 * na))))
            goto done;
        /* The mould: bottom and walls (a cylinder as 48 planes inscribed in its circle, so that
         * what stays inside the polygon is inside the cylinder), and the platen on top. */
        const double *lo = spec->lo, *hi = spec->hi;
        double p[3], n[3];
        p[0] = lo[0], p[1] = lo[1], p[2] = lo[2];
        n[0] = 0, n[1] = 0, n[2] = 1;
        if ((st = add_plane(w, mat_wall, p, n, NULL))) goto done;
        if (ds->cylinder) {
            const int N = 48;
            double R = 0.5 * (hi[0] - lo[0]), cx = lo[0] + R, cy = lo[1] + 0.5 * (hi[1] - lo[1]);
            double Rin = R * cos(ADEM_SPC_PI / N);
            for (int i = 0; i < N; ++i) {
                double ang = 2 * ADEM_SPC_PI * (i + 0.5) / N;
                n[0] = -cos(ang), n[1] = -sin(ang), n[2] = 0;
                p[0] = cx - Rin * n[0], p[1] = cy - Rin * n[1], p[2] = lo[2];
                if ((st = add_plane(w, mat_wall, p, n, NULL))) goto done;
            }
        } else {
            for (int k = 0; k < 2; ++k)
                for (int side = 0; side < 2; ++side) {
                    memcpy(p, side ? hi : lo, sizeof p);
                    n[0] = n[1] = n[2] = 0;
                    n[k] = side ? -1 : 1;
                    if ((st = add_plane(w, mat_wall, p, n, NULL))) goto done;
                }
        }
        adem_fixture *platen = NULL;
        p[0] = lo[0], p[1] = lo[1], p[2] = hi[2];
        n[0] = 0, n[1] = 0, n[2] = -1;
        if ((st = add_plane(w, mat_wall, p, n, &platen))) goto done;
        compact_run run = {
            platen, z_target, 0, 0, 0,      def->settle_steps, def->settle_speed, first, na, vel,
            1e300,  0,        0, 0, ADEM_OK};
        if (hi[2] > z_target) {
            const double v[3] = {0, 0, -def->platen_speed};
            if ((st = adem_fixture_set_velocity(platen, v))) goto done;
        } else {
            run.settling = 1;
        }
        adem_integrator_def id;
        adem_integrator_def_init(&id);
        id.local_damping = def->local_damping;
        id.dt = def->dt;
        if (def->density_scaling) {
            id.density_scaling = 1;
            if (id.dt == 0) id.dt = 0.02 * rmin / def->platen_speed;
        }
        if ((st = adem_integrator_create(&it, w, &id))) goto done;
        st = adem_integrator_run_steps(it, def->max_steps, compact_step, &run);
        steps = run.steps;
        if (st == ADEM_ERR_CALLBACK && run.done)
            st = ADEM_OK;
        else if (st == ADEM_ERR_CALLBACK) {
            st = adem_fail(run.st ? run.st : ADEM_ERR_STATE,
                           "%s: the platen could not be "
                           "driven (fixture call failed at step %lld)",
                           fn, (long long)steps);
            goto done;
        } else if (st == ADEM_OK) {
            st = adem_fail(ADEM_ERR_NOT_CONVERGED,
                           "%s: not settled after def->max_steps = %lld "
                           "steps (platen %s)",
                           fn, (long long)def->max_steps,
                           run.settling ? "at the mould height" : "still moving down");
            goto done;
        } else
            goto done;
        if ((st = adem_world_get_state(w, ADEM_STATE_POSITION, first, na, c1, (size_t)(3 * na))) ||
            (st = adem_world_get_state(w, ADEM_STATE_ORIENTATION, first, na, q1, (size_t)(4 * na))))
            goto done;
        /* Move every aggregate's geometry with its clump. */
        for (int64_t a = 0; a < na; ++a) {
            double R0[9], R1[9], D[9];
            quat_matrix(q0 + 4 * a, R0);
            quat_matrix(q1 + 4 * a, R1);
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    D[3 * i + j] = R1[3 * i] * R0[3 * j] + R1[3 * i + 1] * R0[3 * j + 1] +
                                   R1[3 * i + 2] * R0[3 * j + 2];
            for (int64_t q = spec->peb_off[a]; q < spec->peb_off[a + 1]; ++q)
                move_point(spec->peb_pos + 3 * q, c0 + 3 * a, c1 + 3 * a, D);
            for (int64_t v = spec->vert_off[a]; v < spec->vert_off[a + 1]; ++v)
                move_point(spec->vert + 3 * v, c0 + 3 * a, c1 + 3 * a, D);
            move_point(spec->agg_centroid + 3 * a, c0 + 3 * a, c1 + 3 * a, D);
        }
    }
    spec->hi[2] = z_target;
    spec->loose = 0;
    spec->compaction_steps = steps;
    spec->in_world = 0;
    if (spec->def.fill_mastic)
        st = adem_spc_fill_mastic(spec);
    else
        adem_spc_free_mastic(spec);
done:
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    adem_contact_model_destroy(m_agg);
    adem_contact_model_destroy(m_wall);
    free(c0);
    free(q0);
    free(c1);
    free(q1);
    free(vel);
    return st;
}
