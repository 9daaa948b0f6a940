#include "world/world_priv.h"

#include <stdio.h>
#include <string.h>

#include "core/omp.h"
#include "core/vec.h"
#include "world/world_link.h"

void adem_world_def_init(adem_world_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->gravity[2] = -9.81;
    def->hi[0] = def->hi[1] = def->hi[2] = 1.0;
}

adem_status adem_world_create(adem_world **out, const adem_world_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    ADEM_CHECK_FINITE3(def->gravity, "m/s^2");
    ADEM_CHECK_COORD3(def->lo);
    ADEM_CHECK_COORD3(def->hi);
    for (int d = 0; d < 3; ++d) {
        if (!(def->hi[d] > def->lo[d]))
            return adem_fail(ADEM_ERR_INVALID, "%s: def->hi[%d] = %g m must be > def->lo[%d] = %g m",
                             __func__, d, def->hi[d], d, def->lo[d]);
        if (def->periodic[d] != 0 && def->periodic[d] != 1)
            return adem_fail(ADEM_ERR_INVALID, "%s: def->periodic[%d] = %d must be 0 or 1",
                             __func__, d, def->periodic[d]);
    }
    if (def->threads < 0 || def->threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->threads = %d must be in 0..%d", __func__,
                         def->threads, ADEM_WORLD_MAX_THREADS);
    ADEM_CHECK_EXTENT(def->skin);
    adem_world *w = adem_calloc(1, sizeof *w);
    if (!w) return ADEM_ERR_NOMEM;
    w->def = *def;
    w->chain_min = 256;
    w->rebuild_min = 4096;
    if (bp_create(&w->bp) || fs_create(&w->fs, w)) {
        adem_world_destroy(w);
        return ADEM_ERR_NOMEM;
    }
    *out = w;
    return ADEM_OK;
}

void adem_world_destroy(adem_world *w)
{
    if (!w) return;
    store_free(&w->s);
    if (w->table)
        for (int32_t k = 0; k < w->capmat * w->capmat; ++k) {
            /* a model may be shared by the (a, b) and (b, a) entries: free once */
            adem_contact_model *m = w->table[k];
            if (!m) continue;
            int32_t a = k / w->capmat, b = k % w->capmat;
            if (b < a) continue;
            adem_contact_model_destroy(m);
        }
    free(w->table);
    world_free_retired(w);
    free(w->retired);
    free(w->mats);
    bp_destroy(w->bp);
    fs_destroy(w->fs);
    motion_ws_free(&w->ws);
    adem_split_free(&w->split);
    adem_tslots_free(&w->tred);
    free(w->barslot);
    free(w);
}

adem_status adem_world_set_threads(adem_world *w, int threads)
{
    ADEM_CHECK_NULL(w);
    if (threads < 0 || threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID, "%s: threads = %d must be in 0..%d", __func__, threads,
                         ADEM_WORLD_MAX_THREADS);
    w->def.threads = threads;
    return ADEM_OK;
}

adem_status adem_world_set_gravity(adem_world *w, const double g[3])
{
    ADEM_CHECK_NULL(w);
    ADEM_CHECK_NULL(g);
    ADEM_CHECK_FINITE3(g, "m/s^2");
    for (int d = 0; d < 3; ++d) w->def.gravity[d] = g[d];
    return ADEM_OK;
}

/* ------------------------------------------------------------- internal links */

fixture_set *world_fixtures(adem_world *w) { return w->fs; }
adem_store *world_store(adem_world *w) { return &w->s; }
int world_threads(const adem_world *w)
{
    return w->def.threads > 0 ? w->def.threads : adem_omp_max();
}
int32_t world_nmat(const adem_world *w) { return w->nmat; }
adem_contact_model *const *world_table(const adem_world *w) { return w->table; }
void world_free_retired(adem_world *w)
{
    for (size_t k = 0; k < w->nretired; ++k) adem_contact_model_destroy(w->retired[k]);
    w->nretired = 0;
}

void world_invalidate(adem_world *w)
{
    bp_invalidate(w->bp);
    w->forces_valid = 0;
    w->revision++;
}
uint64_t world_revision(const adem_world *w) { return w->revision; }
double world_time(const adem_world *w) { return w->time; }
int64_t world_steps(const adem_world *w) { return w->steps; }
int world_forces_valid(const adem_world *w) { return w->forces_valid; }

double world_max_stiffness(const adem_world *w, int32_t mat, double r)
{
    double k = 0.0;
    for (int32_t b = 0; b < w->nmat; ++b) {
        const adem_contact_model *m = w->table[mat * w->capmat + b];
        if (!m) continue;
        double kk = m->ops->stiffness(m->params, r, r);
        double kw = m->ops->stiffness(m->params, 0.0, r);
        if (kk > k) k = kk;
        if (kw > k) k = kw;
    }
    return k;
}

/* ------------------------------------------------------------- materials, models */

void adem_material_def_init(adem_material_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->density = 2650.0;
}

adem_status adem_world_add_material(adem_world *w, const adem_material_def *def,
                                    int32_t *out_id)
{
    ADEM_CHECK_NULL(w);
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    ADEM_CHECK_POS(def->density, "kg/m^3");
    if (w->nmat == w->capmat) {
        int32_t nc = w->capmat ? 2 * w->capmat : 8;
        material_rec *m = adem_realloc(w->mats, nc, sizeof *m);
        if (!m) return ADEM_ERR_NOMEM;
        w->mats = m;
        adem_contact_model **t = adem_calloc((size_t)nc * nc, sizeof *t);
        if (!t) return ADEM_ERR_NOMEM;
        for (int32_t a = 0; a < w->nmat; ++a)
            for (int32_t b = 0; b < w->nmat; ++b) t[a * nc + b] = w->table[a * w->capmat + b];
        free(w->table);
        w->table = t;
        w->capmat = nc;
    }
    material_rec *m = &w->mats[w->nmat];
    m->density = def->density;
    m->name[0] = '\0';
    if (def->name) snprintf(m->name, sizeof m->name, "%s", def->name);
    if (out_id) *out_id = w->nmat;
    w->nmat++;
    return ADEM_OK;
}

int32_t adem_world_material_count(const adem_world *w)
{
    ADEM_NULL_RETURN(w, 0);
    return w->nmat;
}

adem_status adem_world_set_contact_model(adem_world *w, int32_t a, int32_t b,
                                         const adem_contact_model *model)
{
    ADEM_CHECK_NULL(w);
    if (a < 0 || a >= w->nmat || b < 0 || b >= w->nmat)
        return adem_fail(ADEM_ERR_RANGE, "%s: material pair (%d, %d) not defined (%d materials)",
                         __func__, (int)a, (int)b, (int)w->nmat);
    adem_contact_model *copy = NULL;
    if (model) {
        adem_status st = contact_model_clone(model, &copy);
        if (st) return st;
    }
    int32_t lo = a < b ? a : b, hi = a < b ? b : a;
    adem_contact_model *old = w->table[lo * w->capmat + hi];
    if (old) {
        if (adem_grow((void **)&w->retired, &w->capretired, w->nretired + 1,
                      sizeof *w->retired)) {
            adem_contact_model_destroy(copy);
            return ADEM_ERR_NOMEM;
        }
        w->retired[w->nretired++] = old;
    }
    w->table[lo * w->capmat + hi] = copy;
    w->table[hi * w->capmat + lo] = copy;
    world_invalidate(w);
    return ADEM_OK;
}

/* The broadphase and fixtures index the table with nmat columns; keep a packed view. */

/* ------------------------------------------------------------- bodies */

/* Mass of a ball of radius r of material mat, kg. */
static double ball_mass(const adem_world *w, int32_t mat, double r)
{
    return w->mats[mat].density * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
}

static adem_status check_mat(const adem_world *w, int32_t material, const char *fn)
{
    if (material < 0 || material >= w->nmat)
        return adem_fail(ADEM_ERR_RANGE, "%s: material %d is not defined (%d materials)", fn,
                         (int)material, (int)w->nmat);
    return ADEM_OK;
}

static void push_sphere(adem_store *s, const double *x, double r, int32_t mat, int32_t clump,
                        int64_t body, double mass)
{
    size_t i = s->ns++;
    for (int d = 0; d < 3; ++d) {
        s->x[3 * i + d] = x[d];
        s->v[3 * i + d] = s->w[3 * i + d] = s->f[3 * i + d] = s->t[3 * i + d] = 0.0;
    }
    s->r[i] = r;
    s->mat[i] = mat;
    s->clump[i] = clump;
    s->sid[i] = s->next_sid++;
    s->body[i] = body;
    s->kstiff[i] = 0.0;
    s->alt[2 * i] = s->alt[2 * i + 1] = 0.0;
    s->alt_n[i] = 0;
    if (clump < 0) {
        s->m_dyn[i] = mass;
        s->inv_m[i] = 1.0 / mass;
        s->inv_i[i] = 1.0 / (0.4 * mass * r * r);
    } else {
        s->m_dyn[i] = s->inv_m[i] = s->inv_i[i] = 0.0;
    }
    s->inv_mb[i] = 1.0 / mass;
}

/* A sphere of radius r (m) of material mat (`what`[k], no index for k = SIZE_MAX) must have a mass and a moment of inertia that are
 * normal numbers (not 0, subnormal or infinite): 1e-300 m gives a mass of 0 kg, 1e300 m an
 * infinite one, and either breaks the inverse masses of the step. */
static adem_status check_sphere(const adem_world *w, int32_t mat, double r, const char *fn,
                                const char *what, size_t k)
{
    double m = ball_mass(w, mat, r), inertia = 0.4 * m * r * r;
    char idx[32] = "";
    if (k != SIZE_MAX) snprintf(idx, sizeof idx, "[%zu]", k);
    if (!(r <= ADEM_MAX_LENGTH))
        return adem_fail(ADEM_ERR_INVALID, "%s: %s%s = %g m is more than %g m (ADEM_MAX_LENGTH)",
                         fn, what, idx, r, ADEM_MAX_LENGTH);
    if (isnormal(m) && isnormal(inertia)) return ADEM_OK;
    return adem_fail(ADEM_ERR_INVALID,
                     "%s: %s%s = %g m gives a mass of %g kg and a moment of inertia of %g kg "
                     "m^2 (density %g kg/m^3), which must be finite and > 0 (not subnormal): "
                     "the radius is out of range",
                     fn, what, idx, r, m, inertia, w->mats[mat].density);
}

/* Room for n more spheres and bodies (ADEM_WORLD_MAX_SPHERES), checked before any caller
 * array is read. */
static adem_status check_room(const adem_world *w, size_t n, const char *fn, const char *what)
{
    const size_t max = (size_t)ADEM_WORLD_MAX_SPHERES;
    if (n > max || w->s.ns > max - n)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: %s = %zu spheres would take the world (%zu spheres) past its "
                         "limit of ADEM_WORLD_MAX_SPHERES = %zu",
                         fn, what, n, w->s.ns, max);
    return ADEM_OK;
}

static adem_status add_balls(adem_world *w, int32_t material, size_t n, const double *pos,
                             const double *radius, int64_t *out_first_id, const char *fn)
{
    if (!w) return adem_fail(ADEM_ERR_NULL, "%s: argument 'world' is NULL", fn);
    adem_status st = check_mat(w, material, fn);
    if (st) return st;
    const int one = strcmp(fn, "adem_world_add_ball") == 0;
    if (n == 0) return adem_fail(ADEM_ERR_INVALID, "%s: n = 0 balls", fn);
    if ((st = check_room(w, n, fn, "n"))) return st;
    if (!pos) return adem_fail(ADEM_ERR_NULL, "%s: argument 'pos' is NULL", fn);
    if (!radius) return adem_fail(ADEM_ERR_NULL, "%s: argument 'radius' is NULL", fn);
    for (size_t k = 0; k < n; ++k) {
        if (!adem_pos(radius[k])) {
            if (one)
                return adem_fail(ADEM_ERR_INVALID, "%s: radius = %g m must be finite and > 0",
                                 fn, radius[k]);
            return adem_fail(ADEM_ERR_INVALID, "%s: radius[%zu] = %g m must be finite and > 0",
                             fn, k, radius[k]);
        }
        if ((st = check_sphere(w, material, radius[k], fn, "radius", one ? SIZE_MAX : k)))
            return st;
        for (int d = 0; d < 3; ++d)
            if (!(isfinite(pos[3 * k + d]) && fabs(pos[3 * k + d]) <= ADEM_MAX_LENGTH)) {
                if (one)
                    return adem_fail(ADEM_ERR_INVALID,
                                     "%s: pos[%d] = %g m must be finite and within +-%g m "
                                     "(ADEM_MAX_LENGTH)",
                                     fn, d, pos[d], ADEM_MAX_LENGTH);
                return adem_fail(ADEM_ERR_INVALID,
                                 "%s: pos[%zu][%d] = %g m must be finite and within +-%g m "
                                 "(ADEM_MAX_LENGTH)",
                                 fn, k, d, pos[3 * k + d], ADEM_MAX_LENGTH);
            }
    }
    adem_store *s = &w->s;
    if ((st = store_reserve_spheres(s, s->ns + n)) || (st = store_reserve_bodies(s, s->nb + n)))
        return adem_fail_in(st, fn);
    if (out_first_id) *out_first_id = (int64_t)s->nb;
    for (size_t k = 0; k < n; ++k) {
        double r = radius[k];
        double mass = ball_mass(w, material, r);
        size_t b = s->nb++;
        s->bkind[b] = ADEM_BODY_BALL;
        s->bidx[b] = s->ns;
        s->bfixed[b] = 0;
        for (int d = 0; d < 3; ++d) {
            s->bx0[3 * b + d] = pos[3 * k + d];

        }
        if (s->bext) memset(s->bext + 6 * b, 0, 6 * sizeof(double));
        push_sphere(s, pos + 3 * k, r, material, -1, (int64_t)b, mass);
    }
    world_invalidate(w);
    return ADEM_OK;
}

adem_status adem_world_add_balls(adem_world *w, int32_t material, size_t n, const double *pos,
                                 const double *radius, int64_t *out_first_id)
{
    return add_balls(w, material, n, pos, radius, out_first_id, __func__);
}

adem_status adem_world_add_ball(adem_world *w, int32_t material, const double pos[3],
                                double radius, int64_t *out_id)
{
    return add_balls(w, material, 1, pos, &radius, out_id, __func__);
}

void adem_clump_def_init(adem_clump_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->resolution = 128;
}

/* Eigen-decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations; the columns of V
 * are the eigenvectors, ev the eigenvalues in ascending order. */
static void sym_eig3(const double *A, double *ev, double *V)
{
    double a[9];
    memcpy(a, A, sizeof a);
    for (int k = 0; k < 9; ++k) V[k] = (k % 4 == 0) ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 50; ++sweep) {
        double off = fabs(a[1]) + fabs(a[2]) + fabs(a[5]);
        if (off < 1e-300 || off < 1e-15 * (fabs(a[0]) + fabs(a[4]) + fabs(a[8]))) break;
        for (int p = 0; p < 2; ++p)
            for (int q = p + 1; q < 3; ++q) {
                double apq = a[3 * p + q];
                if (apq == 0.0) continue;
                double app = a[3 * p + p], aqq = a[3 * q + q];
                double theta = 0.5 * (aqq - app) / apq;
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                double c = 1.0 / sqrt(t * t + 1.0), sn = t * c;
                for (int k = 0; k < 3; ++k) {
                    double akp = a[3 * k + p], akq = a[3 * k + q];
                    a[3 * k + p] = c * akp - sn * akq;
                    a[3 * k + q] = sn * akp + c * akq;
                }
                for (int k = 0; k < 3; ++k) {
                    double apk = a[3 * p + k], aqk = a[3 * q + k];
                    a[3 * p + k] = c * apk - sn * aqk;
                    a[3 * q + k] = sn * apk + c * aqk;
                }
                for (int k = 0; k < 3; ++k) {
                    double vkp = V[3 * k + p], vkq = V[3 * k + q];
                    V[3 * k + p] = c * vkp - sn * vkq;
                    V[3 * k + q] = sn * vkp + c * vkq;
                }
            }
    }
    ev[0] = a[0], ev[1] = a[4], ev[2] = a[8];
    /* sort ascending, permuting columns */
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2 - i; ++j)
            if (ev[j] > ev[j + 1]) {
                double t = ev[j];
                ev[j] = ev[j + 1], ev[j + 1] = t;
                for (int k = 0; k < 3; ++k) {
                    double u = V[3 * k + j];
                    V[3 * k + j] = V[3 * k + j + 1], V[3 * k + j + 1] = u;
                }
            }
    /* right-handed */
    double c[3] = {V[1] * V[5] - V[2] * V[4], V[2] * V[3] - V[0] * V[5],
                   V[0] * V[4] - V[1] * V[3]};
    if (c[0] * V[6] + c[1] * V[7] + c[2] * V[8] < 0) /* det V = (row0 x row1) . row2 */
        for (int k = 0; k < 3; ++k) V[3 * k + 2] = -V[3 * k + 2];
}

/* The checks of adem_world_add_clump and adem_world_add_clumps (fn) on one def; `which`: the
 * def's index in the array (-1: a single def) for the messages. */
static adem_status check_clump(const adem_world *w, const adem_clump_def *def, const char *fn,
                               long long which)
{
    char name[48];
    if (which < 0) snprintf(name, sizeof name, "def");
    else snprintf(name, sizeof name, "defs[%lld]", which);
    if (def->version != ADEM_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT, "%s: '%s' was not initialised by its _def_init "
                         "(version field 0x%x)", fn, name, (unsigned)def->version);
    adem_status st = check_mat(w, def->material, fn);
    if (st) return st;
    if (def->n_pebbles == 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: %s->n_pebbles = 0 (a clump needs >= 1)", fn,
                         name);
    if (!def->pebble_pos || !def->pebble_radius)
        return adem_fail(ADEM_ERR_NULL, "%s: argument '%s->%s' is NULL", fn, name,
                         def->pebble_pos ? "pebble_radius" : "pebble_pos");
    if (def->resolution < 8 || def->resolution > 4096)
        return adem_fail(ADEM_ERR_INVALID, "%s: %s->resolution = %d must be in [8, 4096]", fn,
                         name, def->resolution);
    const size_t n = def->n_pebbles;
    char what[64];
    snprintf(what, sizeof what, "%s->n_pebbles", name);
    if ((st = check_room(w, n, fn, what))) return st;
    snprintf(what, sizeof what, "%s->pebble_radius", name);
    for (size_t k = 0; k < n; ++k) {
        if (!adem_pos(def->pebble_radius[k]))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: %s->pebble_radius[%zu] = %g m must be finite and > 0", fn,
                             name, k, def->pebble_radius[k]);
        if ((st = check_sphere(w, def->material, def->pebble_radius[k], fn, what, k))) return st;
        for (int d = 0; d < 3; ++d)
            if (!(isfinite(def->pebble_pos[3 * k + d]) &&
                  fabs(def->pebble_pos[3 * k + d]) <= ADEM_MAX_LENGTH))
                return adem_fail(ADEM_ERR_INVALID,
                                 "%s: %s->pebble_pos[%zu][%d] = %g m must be finite and within "
                                 "+-%g m (ADEM_MAX_LENGTH)",
                                 fn, name, k, d, def->pebble_pos[3 * k + d], ADEM_MAX_LENGTH);
    }
    return ADEM_OK;
}

/* The mass properties of one clump: the union's volume, centre and inertia J about it. */
typedef struct clump_props {
    double vol, cen[3], J[9];
} clump_props;

/* The mass properties of a clump of density rho must be finite and normal (pebbles of 1e200 m
 * or far apart give inf or NaN); fn, n for the message. */
static adem_status check_props(const clump_props *cp, double rho, size_t n, const char *fn)
{
    double mass = rho * cp->vol;
    int finite = isnormal(cp->vol) && isnormal(mass);
    for (int k = 0; k < 9; ++k) finite = finite && isfinite(cp->J[k] * rho);
    for (int k = 0; k < 3; ++k) finite = finite && isfinite(cp->cen[k]);
    if (!finite)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: the %zu pebbles give a volume of %g m^3, a mass of %g kg and a "
                         "centre (%g, %g, %g) m that are not finite (the pebbles lie too far "
                         "apart or are too large or small)",
                         fn, n, cp->vol, mass, cp->cen[0], cp->cen[1], cp->cen[2]);
    return ADEM_OK;
}

/* Appends the clump of `def` with its mass properties (the store has room). */
static void insert_clump(adem_world *w, const adem_clump_def *def, const clump_props *cp,
                         int64_t *out_id)
{
    const size_t n = def->n_pebbles;
    double vol = cp->vol, cen[3] = {cp->cen[0], cp->cen[1], cp->cen[2]}, J[9];
    double rho = w->mats[def->material].density;
    double mass = rho * vol, ev[3], V[9];
    for (int k = 0; k < 9; ++k) J[k] = cp->J[k] * rho;
    sym_eig3(J, ev, V);
    for (int k = 0; k < 3; ++k)
        if (!(ev[k] > 0.0)) ev[k] = 1e-300;
    adem_store *s = &w->s;
    size_t c = s->nc++;
    size_t b = s->nb++;
    s->bkind[b] = ADEM_BODY_CLUMP;
    s->bidx[b] = c;
    s->bfixed[b] = 0;
    if (s->bext) memset(s->bext + 6 * b, 0, 6 * sizeof(double));
    mat_to_quat(V, s->cq + 4 * c); /* V maps body (principal) -> world */
    double crad = 0.0;
    for (int d = 0; d < 3; ++d) {
        s->cx[3 * c + d] = cen[d];
        s->bx0[3 * b + d] = cen[d];
        s->cv[3 * c + d] = s->cL[3 * c + d] = s->cw[3 * c + d] = 0.0;
        s->cf[3 * c + d] = s->ct[3 * c + d] = 0.0;
        s->cI[3 * c + d] = ev[d];
    }
    s->cm[c] = mass;
    s->cvol[c] = vol;
    s->cfixed[c] = 0;
    s->cbody[c] = (int64_t)b;
    s->peb_start[c] = s->npeb;
    for (size_t k = 0; k < n; ++k) {
        double a[3] = {def->pebble_pos[3 * k] - cen[0], def->pebble_pos[3 * k + 1] - cen[1],
                       def->pebble_pos[3 * k + 2] - cen[2]};
        double rr = v3_norm(a) + def->pebble_radius[k];
        if (rr > crad) crad = rr;
        size_t p = s->npeb++;
        mat_tvec(V, a, s->peb_b + 3 * p);
        s->peb_idx[p] = s->ns;
        push_sphere(s, def->pebble_pos + 3 * k, def->pebble_radius[k], def->material,
                    (int32_t)c, (int64_t)b, mass);
    }
    s->peb_start[c + 1] = s->npeb;
    s->crad[c] = crad;
    store_clump_update_pebbles(s, c); /* positions from the rigid state (rounding only) */
    if (out_id) *out_id = (int64_t)b;
}

adem_status adem_world_add_clump(adem_world *w, const adem_clump_def *def, int64_t *out_id)
{
    ADEM_CHECK_NULL(w);
    ADEM_CHECK_NULL(def);
    adem_status st = check_clump(w, def, __func__, -1);
    if (st) return st;
    clump_props cp;
    if ((st = clump_mass_props(def->n_pebbles, def->pebble_pos, def->pebble_radius,
                               def->resolution, &cp.vol, cp.cen, cp.J)))
        return adem_fail_in(st, __func__);
    if ((st = check_props(&cp, w->mats[def->material].density, def->n_pebbles, __func__)))
        return st;
    adem_store *s = &w->s;
    if ((st = store_reserve_spheres(s, s->ns + def->n_pebbles)) ||
        (st = store_reserve_bodies(s, s->nb + 1)) ||
        (st = store_reserve_clumps(s, s->nc + 1, s->npeb + def->n_pebbles)))
        return st;
    insert_clump(w, def, &cp, out_id);
    world_invalidate(w);
    return ADEM_OK;
}

adem_status adem_world_add_clumps(int64_t *out_first_id, adem_world *w,
                                  const adem_clump_def *defs, size_t n)
{
    ADEM_CHECK_NULL(w);
    if (n == 0) {
        if (out_first_id) *out_first_id = (int64_t)w->s.nb;
        return ADEM_OK;
    }
    ADEM_CHECK_NULL(defs);
    adem_status st = ADEM_OK;
    size_t npeb = 0;
    for (size_t k = 0; k < n; ++k) {
        if ((st = check_clump(w, defs + k, __func__, (long long)k))) return st;
        npeb += defs[k].n_pebbles;
        if ((st = check_room(w, npeb, __func__, "the defs' n_pebbles together"))) return st;
    }
    clump_props *cp = malloc(n * sizeof *cp);
    if (!cp) return adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %zu clumps", __func__, n);
    /* the mass properties, each clump's alone: on the world's threads */
    int bad = 0;
#pragma omp parallel for num_threads(world_threads(w)) schedule(dynamic, 16) reduction(| : bad)
    for (size_t k = 0; k < n; ++k)
        bad |= clump_mass_props(defs[k].n_pebbles, defs[k].pebble_pos, defs[k].pebble_radius,
                                defs[k].resolution, &cp[k].vol, cp[k].cen, cp[k].J) != ADEM_OK;
    if (bad) {
        /* (again on this thread, in order: the first failure, with its message) */
        for (size_t k = 0; k < n && !st; ++k) {
            clump_props one;
            st = clump_mass_props(defs[k].n_pebbles, defs[k].pebble_pos, defs[k].pebble_radius,
                                  defs[k].resolution, &one.vol, one.cen, one.J);
        }
        free(cp);
        return st ? adem_fail_in(st, __func__)
                  : adem_fail(ADEM_ERR_STATE, "%s: clump mass properties failed", __func__);
    }
    for (size_t k = 0; k < n; ++k)
        if ((st = check_props(cp + k, w->mats[defs[k].material].density, defs[k].n_pebbles,
                              __func__))) {
            free(cp);
            return st;
        }
    adem_store *s = &w->s;
    if ((st = store_reserve_spheres(s, s->ns + npeb)) || (st = store_reserve_bodies(s, s->nb + n)) ||
        (st = store_reserve_clumps(s, s->nc + n, s->npeb + npeb))) {
        free(cp);
        return st;
    }
    if (out_first_id) *out_first_id = (int64_t)s->nb;
    for (size_t k = 0; k < n; ++k) insert_clump(w, defs + k, cp + k, NULL);
    free(cp);
    world_invalidate(w);
    return ADEM_OK;
}

int64_t adem_world_body_count(const adem_world *w)
{
    ADEM_NULL_RETURN(w, 0);
    return (int64_t)w->s.nb;
}

int64_t adem_world_sphere_count(const adem_world *w)
{
    ADEM_NULL_RETURN(w, 0);
    return (int64_t)w->s.ns;
}

static adem_status check_id(const adem_world *w, int64_t id, const char *fn)
{
    if (!w) return adem_fail(ADEM_ERR_NULL, "%s: argument 'world' is NULL", fn);
    if (id < 0 || (uint64_t)id >= w->s.nb)
        return adem_fail(ADEM_ERR_RANGE, "%s: body id %lld out of range (%zu bodies)", fn,
                         (long long)id, w->s.nb);
    return ADEM_OK;
}

adem_status adem_world_body_info(const adem_world *w, int64_t id, adem_body_kind *kind,
                                 int32_t *material, int32_t *n_spheres)
{
    adem_status st = check_id(w, id, __func__);
    if (st) return st;
    const adem_store *s = &w->s;
    size_t k = s->bidx[id];
    int clump = s->bkind[id] == ADEM_BODY_CLUMP;
    if (kind) *kind = clump ? ADEM_BODY_CLUMP : ADEM_BODY_BALL;
    size_t first = clump ? s->peb_idx[s->peb_start[k]] : k;
    if (material) *material = s->mat[first];
    if (n_spheres) *n_spheres = clump ? (int32_t)(s->peb_start[k + 1] - s->peb_start[k]) : 1;
    return ADEM_OK;
}

adem_status adem_world_body_mass_props(const adem_world *w, int64_t id, adem_mass_props *out)
{
    adem_status st = check_id(w, id, __func__);
    if (st) return st;
    ADEM_CHECK_NULL(out);
    const adem_store *s = &w->s;
    size_t k = s->bidx[id];
    memset(out, 0, sizeof *out);
    if (s->bkind[id] == ADEM_BODY_CLUMP) {
        out->mass = s->cm[k];
        out->volume = s->cvol[k];
        for (int d = 0; d < 3; ++d) out->centre[d] = s->cx[3 * k + d], out->inertia[d] = s->cI[3 * k + d];
        for (int d = 0; d < 4; ++d) out->orientation[d] = s->cq[4 * k + d];
    } else {
        double r = s->r[k];
        out->mass = 1.0 / s->inv_mb[k];
        out->volume = 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
        for (int d = 0; d < 3; ++d) out->centre[d] = s->x[3 * k + d];
        out->inertia[0] = out->inertia[1] = out->inertia[2] = 0.4 * out->mass * r * r;
        out->orientation[0] = 1.0;
    }
    return ADEM_OK;
}

int adem_state_width(adem_state_field f)
{
    switch (f) {
    case ADEM_STATE_ORIENTATION: return 4;
    case ADEM_STATE_RADIUS:
    case ADEM_STATE_MASS: return 1;
    case ADEM_STATE_POSITION:
    case ADEM_STATE_VELOCITY:
    case ADEM_STATE_ANGVEL:
    case ADEM_STATE_FORCE:
    case ADEM_STATE_TORQUE:
    case ADEM_STATE_DISPLACEMENT: return 3;
    }
    adem_fail(ADEM_ERR_INVALID, "%s: field = %d is not an adem_state_field", __func__, (int)f);
    return 0;
}

static adem_status check_range(const adem_world *w, adem_state_field field, int64_t first,
                               int64_t count, const char *fn, int *width)
{
    if (!w) return adem_fail(ADEM_ERR_NULL, "%s: argument 'world' is NULL", fn);
    *width = adem_state_width(field);
    if (*width == 0) return adem_fail(ADEM_ERR_INVALID, "%s: unknown state field %d", fn, (int)field);
    uint64_t nb = w->s.nb;
    if (first < 0 || count < 0 || (uint64_t)first > nb || (uint64_t)count > nb - (uint64_t)first)
        return adem_fail(ADEM_ERR_RANGE,
                         "%s: first = %lld, count = %lld out of range (%zu bodies)", fn,
                         (long long)first, (long long)count, w->s.nb);
    return ADEM_OK;
}

/* Periodic axes: positions are kept unwrapped inside; they are reported wrapped. */
static double wrap(const adem_world *w, int d, double x)
{
    if (!w->def.periodic[d]) return x;
    double L = w->def.hi[d] - w->def.lo[d];
    double y = x - floor((x - w->def.lo[d]) / L) * L;
    return y >= w->def.hi[d] ? w->def.lo[d] : y;
}

adem_status adem_world_get_state(const adem_world *w, adem_state_field field, int64_t first,
                                 int64_t count, double *out, size_t cap)
{
    int width = 0;
    adem_status st = check_range(w, field, first, count, __func__, &width);
    if (st) return st;
    if (count == 0) return ADEM_OK;
    ADEM_CHECK_NULL(out);
    if (cap < (size_t)count * width)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu doubles < %lld bodies x %d", __func__,
                         cap, (long long)count, width);
    const adem_store *s = &w->s;
    for (int64_t q = 0; q < count; ++q) {
        size_t b = (size_t)(first + q), k = s->bidx[b];
        int cl = s->bkind[b] == ADEM_BODY_CLUMP;
        double *o = out + (size_t)q * width;
        switch (field) {
        case ADEM_STATE_POSITION:
            for (int d = 0; d < 3; ++d) o[d] = wrap(w, d, cl ? s->cx[3 * k + d] : s->x[3 * k + d]);
            break;
        case ADEM_STATE_DISPLACEMENT:
            for (int d = 0; d < 3; ++d)
                o[d] = (cl ? s->cx[3 * k + d] : s->x[3 * k + d]) - s->bx0[3 * b + d];
            break;
        case ADEM_STATE_VELOCITY:
            for (int d = 0; d < 3; ++d) o[d] = cl ? s->cv[3 * k + d] : s->v[3 * k + d];
            break;
        case ADEM_STATE_ANGVEL:
            for (int d = 0; d < 3; ++d) o[d] = cl ? s->cw[3 * k + d] : s->w[3 * k + d];
            break;
        case ADEM_STATE_FORCE:
            for (int d = 0; d < 3; ++d) o[d] = cl ? s->cf[3 * k + d] : s->f[3 * k + d];
            break;
        case ADEM_STATE_TORQUE:
            for (int d = 0; d < 3; ++d) o[d] = cl ? s->ct[3 * k + d] : s->t[3 * k + d];
            break;
        case ADEM_STATE_ORIENTATION:
            if (cl) for (int d = 0; d < 4; ++d) o[d] = s->cq[4 * k + d];
            else o[0] = 1.0, o[1] = o[2] = o[3] = 0.0;
            break;
        case ADEM_STATE_RADIUS: o[0] = cl ? s->crad[k] : s->r[k]; break;
        case ADEM_STATE_MASS: o[0] = cl ? s->cm[k] : 1.0 / s->inv_mb[k]; break;
        }
    }
    return ADEM_OK;
}

adem_status adem_world_set_state(adem_world *w, adem_state_field field, int64_t first,
                                 int64_t count, const double *in)
{
    int width = 0;
    adem_status st = check_range(w, field, first, count, __func__, &width);
    if (st) return st;
    if (count == 0) return ADEM_OK;
    ADEM_CHECK_NULL(in);
    if (field != ADEM_STATE_POSITION && field != ADEM_STATE_VELOCITY &&
        field != ADEM_STATE_ANGVEL && field != ADEM_STATE_ORIENTATION)
        return adem_fail(ADEM_ERR_INVALID, "%s: state field %d is read-only", __func__, (int)field);
    /* everything is checked before the first body changes */
    for (size_t k = 0; k < (size_t)count * width; ++k) {
        if (!isfinite(in[k]))
            return adem_fail(ADEM_ERR_INVALID, "%s: in[%zu] = %g is not finite (body %lld)",
                             __func__, k, in[k], (long long)(first + (int64_t)(k / width)));
        if (field == ADEM_STATE_POSITION && !(fabs(in[k]) <= ADEM_MAX_LENGTH))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: in[%zu] = %g m is beyond +-%g m (ADEM_MAX_LENGTH; body %lld)",
                             __func__, k, in[k], ADEM_MAX_LENGTH,
                             (long long)(first + (int64_t)(k / width)));
    }
    if (field == ADEM_STATE_ORIENTATION)
        for (int64_t q = 0; q < count; ++q) {
            const double *v = in + (size_t)q * width;
            double nq = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
            if (!(isfinite(nq) && nq > 1e-150))
                return adem_fail(ADEM_ERR_INVALID,
                                 "%s: the quaternion of body %lld has length %g (it must be "
                                 "finite and nonzero)",
                                 __func__, (long long)(first + q), nq);
        }
    adem_store *s = &w->s;
    for (int64_t q = 0; q < count; ++q) {
        const double *v = in + (size_t)q * width;
        size_t b = (size_t)(first + q), k = s->bidx[b];
        if (s->bkind[b] == ADEM_BODY_CLUMP) {
            switch (field) {
            case ADEM_STATE_POSITION: for (int d = 0; d < 3; ++d) s->cx[3 * k + d] = v[d]; break;
            case ADEM_STATE_VELOCITY: for (int d = 0; d < 3; ++d) s->cv[3 * k + d] = v[d]; break;
            case ADEM_STATE_ANGVEL: {
                /* L = R I R^T w */
                double R[9], wb[3];
                quat_to_mat(s->cq + 4 * k, R);
                mat_tvec(R, v, wb);
                for (int d = 0; d < 3; ++d) wb[d] *= s->cI[3 * k + d];
                mat_vec(R, wb, s->cL + 3 * k);
                break;
            }
            case ADEM_STATE_ORIENTATION:
                for (int d = 0; d < 4; ++d) s->cq[4 * k + d] = v[d];
                quat_normalize(s->cq + 4 * k);
                break;
            default: break;
            }
            store_clump_update_omega(s, k);
            store_clump_update_pebbles(s, k);
        } else {
            switch (field) {
            case ADEM_STATE_POSITION: for (int d = 0; d < 3; ++d) s->x[3 * k + d] = v[d]; break;
            case ADEM_STATE_VELOCITY: for (int d = 0; d < 3; ++d) s->v[3 * k + d] = v[d]; break;
            case ADEM_STATE_ANGVEL: for (int d = 0; d < 3; ++d) s->w[3 * k + d] = v[d]; break;
            default: break; /* balls carry no orientation */
            }
        }
    }
    if (field == ADEM_STATE_POSITION || field == ADEM_STATE_ORIENTATION) bp_invalidate(w->bp);
    w->forces_valid = 0;
    w->unstable = 0;
    return ADEM_OK;
}

adem_status adem_world_set_external_force(adem_world *w, int64_t id, const double force[3],
                                          const double torque[3])
{
    adem_status st = check_id(w, id, __func__);
    if (st) return st;
    ADEM_CHECK_NULL(force);
    ADEM_CHECK_FINITE3(force, "N");
    if (torque) ADEM_CHECK_FINITE3(torque, "N m");
    adem_store *s = &w->s;
    if (!s->bext) {
        s->bext = adem_calloc(6 * (s->cap_b ? s->cap_b : 1), sizeof(double));
        if (!s->bext) return ADEM_ERR_NOMEM;
    }
    for (int d = 0; d < 3; ++d) {
        s->bext[6 * id + d] = force[d];
        s->bext[6 * id + 3 + d] = torque ? torque[d] : 0.0;
    }
    return ADEM_OK;
}

adem_status adem_world_set_fixed(adem_world *w, int64_t id, int fixed)
{
    adem_status st = check_id(w, id, __func__);
    if (st) return st;
    if (fixed != 0 && fixed != 1)
        return adem_fail(ADEM_ERR_INVALID, "%s: fixed = %d must be 0 or 1", __func__, fixed);
    adem_store *s = &w->s;
    s->bfixed[id] = (uint8_t)fixed;
    size_t k = s->bidx[id];
    if (s->bkind[id] == ADEM_BODY_CLUMP) {
        s->cfixed[k] = (uint8_t)fixed;
        double inv = fixed ? 0.0 : 1.0 / s->cm[k];
        for (size_t p = s->peb_start[k]; p < s->peb_start[k + 1]; ++p) s->inv_mb[s->peb_idx[p]] = inv;
    } else {
        double r = s->r[k], m = ball_mass(w, s->mat[k], r);
        s->m_dyn[k] = fixed ? 0.0 : m;
        s->inv_m[k] = fixed ? 0.0 : 1.0 / m;
        s->inv_i[k] = fixed ? 0.0 : 1.0 / (0.4 * m * r * r);
        s->inv_mb[k] = fixed ? 0.0 : 1.0 / m;
    }
    world_invalidate(w); /* pair constants (damping) depend on the masses */
    return ADEM_OK;
}

/* ------------------------------------------------------------- stats and hash */

adem_status adem_world_get_timings(const adem_world *w, adem_world_timings *out)
{
    ADEM_CHECK_NULL(w);
    ADEM_CHECK_NULL(out);
    *out = w->timing;
    out->busy = w->split.busy, out->busy_max = w->split.busy_max;
    return ADEM_OK;
}

adem_status adem_world_reset_timings(adem_world *w)
{
    ADEM_CHECK_NULL(w);
    memset(&w->timing, 0, sizeof w->timing);
    w->split.busy = w->split.busy_max = 0.0;
    return ADEM_OK;
}

adem_status adem_world_get_stats(const adem_world *w, adem_world_stats *out)
{
    ADEM_CHECK_NULL(w);
    ADEM_CHECK_NULL(out);
    const adem_store *s = &w->s;
    memset(out, 0, sizeof *out);
    out->steps = w->steps;
    out->time = w->time;
    out->bodies = (int64_t)s->nb;
    out->spheres = (int64_t)s->ns;
    out->contacts = (int64_t)bp_active(w->bp);
    out->wall_contacts = (int64_t)fs_active(w->fs);
    out->neighbour_pairs = (int64_t)bp_pairs(w->bp);
    out->rebuilds = bp_rebuilds(w->bp);
    out->dt_last = w->dt_last;
    const double *g = w->def.gravity;
    for (size_t b = 0; b < s->nb; ++b) {
        size_t k = s->bidx[b];
        if (s->bkind[b] == ADEM_BODY_CLUMP) {
            double m = s->cm[k];
            out->ke_trans += 0.5 * m * v3_dot(s->cv + 3 * k, s->cv + 3 * k);
            out->ke_rot += 0.5 * v3_dot(s->cL + 3 * k, s->cw + 3 * k);
            out->pe_gravity -= m * v3_dot(g, s->cx + 3 * k);
        } else {
            double r = s->r[k];
            double m = ball_mass(w, s->mat[k], r);
            out->ke_trans += 0.5 * m * v3_dot(s->v + 3 * k, s->v + 3 * k);
            out->ke_rot += 0.5 * 0.4 * m * r * r * v3_dot(s->w + 3 * k, s->w + 3 * k);
            out->pe_gravity -= m * v3_dot(g, s->x + 3 * k);
        }
    }
    out->pe_elastic = bp_elastic_energy(w->bp, s) + fs_elastic_energy(w->fs, s);
    return ADEM_OK;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *c = p;
    for (size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 0x100000001B3ull;
    return h;
}

uint64_t adem_world_state_hash(const adem_world *w)
{
    uint64_t h = 0xCBF29CE484222325ull;
    ADEM_NULL_RETURN(w, h);
    const adem_store *s = &w->s;
    for (size_t b = 0; b < s->nb; ++b) {
        size_t k = s->bidx[b];
        if (s->bkind[b] == ADEM_BODY_CLUMP) {
            h = fnv(h, s->cx + 3 * k, 3 * sizeof(double));
            h = fnv(h, s->cv + 3 * k, 3 * sizeof(double));
            h = fnv(h, s->cw + 3 * k, 3 * sizeof(double));
            h = fnv(h, s->cq + 4 * k, 4 * sizeof(double));
        } else {
            h = fnv(h, s->x + 3 * k, 3 * sizeof(double));
            h = fnv(h, s->v + 3 * k, 3 * sizeof(double));
            h = fnv(h, s->w + 3 * k, 3 * sizeof(double));
        }
    }
    return h;
}

typedef struct visit_ctx {
    const adem_world *w;
    adem_contact_info *out;
    size_t cap, n;
} visit_ctx;

static void visit_contact(void *user, size_t i, size_t j, const double *F, double ov,
                          const double *shift, int bond)
{
    visit_ctx *vc = user;
    const adem_store *s = &vc->w->s;
    if (vc->out && vc->n < vc->cap) {
        adem_contact_info *c = &vc->out[vc->n];
        double d[3];
        for (int k = 0; k < 3; ++k)
            d[k] = s->x[3 * j + k] - s->x[3 * i + k] + (shift ? shift[k] : 0.0);
        double dist = v3_norm(d);
        c->body[0] = s->body[i], c->body[1] = s->body[j];
        c->material[0] = s->mat[i], c->material[1] = s->mat[j];
        double a = s->r[i] - 0.5 * ov;
        for (int k = 0; k < 3; ++k) {
            c->normal[k] = d[k] / dist;
            c->point[k] = wrap(vc->w, k, s->x[3 * i + k] + a * c->normal[k]);
            c->force[k] = F[k];
        }
        c->overlap = ov;
        c->bond = bond;
    }
    vc->n++;
}

adem_status adem_world_get_contacts(const adem_world *w, adem_contact_info *out, size_t cap,
                                    size_t *count)
{
    ADEM_CHECK_NULL(w);
    ADEM_CHECK_NULL(count);
    visit_ctx vc = {w, out, cap, 0};
    bp_visit(w->bp, visit_contact, &vc);
    *count = vc.n;
    if (out && vc.n > cap)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu contacts < %zu active", __func__, cap,
                         vc.n);
    return ADEM_OK;
}

/* ------------------------------------------------------------- bonds */

adem_status adem_world_bond_contacts(adem_world *w, int32_t ma, int32_t mb, double gap,
                                     int64_t *out_count)
{
    ADEM_CHECK_NULL(w);
    if (ma < 0 || ma >= w->nmat || mb < 0 || mb >= w->nmat)
        return adem_fail(ADEM_ERR_RANGE, "%s: material pair (%d, %d) not defined (%d materials)",
                         __func__, (int)ma, (int)mb, (int)w->nmat);
    ADEM_CHECK_NONNEG(gap, "m");
    const adem_contact_model *m = w->table[ma * w->capmat + mb];
    if (!m)
        return adem_fail(ADEM_ERR_STATE, "%s: no contact model assigned to materials (%d, %d)",
                         __func__, (int)ma, (int)mb);
    if (!m->ops->bond)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: materials (%d, %d) use the %s law, which has no bonds (use a "
                         "Burger's model)", __func__, (int)ma, (int)mb, m->ops->name);
    /* the neighbour list must exist and reach as far as the gap */
    step_params p = {.dt = w->dt_last > 0 ? w->dt_last : 1e-300, .safety = 1.0};
    adem_status st = world_setup_forces_p(w, &p);
    if (st) return st;
    if (gap > w->skin)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: gap = %g m exceeds the neighbour skin %g m (set adem_world_def.skin "
                         ">= gap)", __func__, gap, w->skin);
    st = bp_bond(w->bp, &w->s, ma, mb, gap, out_count);
    w->forces_valid = 0;
    return st;
}

adem_status adem_world_contact_law_get(adem_contact_law *out, const adem_world *w, int32_t ma,
                                       int32_t mb)
{
    ADEM_CHECK_NULL(out);
    ADEM_CHECK_NULL(w);
    if (ma < 0 || ma >= w->nmat || mb < 0 || mb >= w->nmat)
        return adem_fail(ADEM_ERR_RANGE, "%s: material pair (%d, %d) not defined (%d materials)",
                         __func__, (int)ma, (int)mb, (int)w->nmat);
    const adem_contact_model *m = w->table[ma * w->capmat + mb];
    if (!m)
        return adem_fail(ADEM_ERR_STATE, "%s: no contact model assigned to materials (%d, %d)",
                         __func__, (int)ma, (int)mb);
    *out = m->ops->law;
    return ADEM_OK;
}

adem_status adem_world_bonds_add(int64_t *out_count, adem_world *w, const int64_t *sphere_ids,
                                 size_t n_pairs)
{
    if (out_count) *out_count = 0;
    ADEM_CHECK_NULL(w);
    if (n_pairs == 0) return ADEM_OK;
    ADEM_CHECK_NULL(sphere_ids);
    const adem_store *s = &w->s;
    int64_t *idx = malloc((s->ns + 1) * sizeof *idx), *sid = malloc(2 * n_pairs * sizeof *sid);
    int64_t *tag = malloc(n_pairs * sizeof *tag);
    adem_status st = ADEM_OK;
    if (!idx || !sid || !tag) {
        st = adem_fail(ADEM_ERR_NOMEM, "%s: out of memory for %zu pairs", __func__, n_pairs);
        goto done;
    }
    for (size_t i = 0; i < s->ns; ++i) idx[s->sid[i]] = (int64_t)i;
    /* check every pair before bonding any */
    for (size_t q = 0; q < n_pairs; ++q) {
        int64_t a = sphere_ids[2 * q], b = sphere_ids[2 * q + 1];
        for (int e = 0; e < 2; ++e) {
            int64_t id = e ? b : a;
            if (id < 0 || id >= (int64_t)s->ns) {
                st = adem_fail(ADEM_ERR_RANGE,
                               "%s: sphere_ids[%zu] = %lld is not a sphere id (the world has "
                               "%zu spheres)",
                               __func__, 2 * q + e, (long long)id, s->ns);
                goto done;
            }
        }
        size_t i = (size_t)idx[a], j = (size_t)idx[b];
        if (a == b || (s->clump[i] >= 0 && s->clump[i] == s->clump[j])) {
            st = adem_fail(ADEM_ERR_INVALID,
                           "%s: pair %zu (spheres %lld, %lld) %s", __func__, q, (long long)a,
                           (long long)b, a == b ? "is one sphere" : "are pebbles of one clump");
            goto done;
        }
        const adem_contact_model *m = w->table[s->mat[i] * w->capmat + s->mat[j]];
        if (!m || !m->ops->bond) {
            st = adem_fail(ADEM_ERR_INVALID,
                           "%s: pair %zu (spheres %lld, %lld): materials (%d, %d) %s%s%s", __func__,
                           q, (long long)a, (long long)b, (int)s->mat[i], (int)s->mat[j],
                           m ? "use the " : "have no contact model",
                           m ? m->ops->name : "", m ? " law, which has no bonds (use a Burger's "
                                                      "model)" : "");
            goto done;
        }
        /* the lower stable id first; the nearest periodic image */
        int64_t lo = a < b ? a : b, hi = a < b ? b : a;
        size_t il = (size_t)idx[lo], ih = (size_t)idx[hi];
        int T[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k)
            if (w->def.periodic[k]) {
                double L = w->def.hi[k] - w->def.lo[k];
                T[k] = -(int)nearbyint((s->x[3 * ih + k] - s->x[3 * il + k]) / L);
            }
        sid[2 * q] = lo, sid[2 * q + 1] = hi, tag[q] = bp_tag_pack(T);
    }
    /* a list to be built anyway (bodies added since the last): its build makes the bonds;
     * else the pairs it holds are bonded at once, the others (apart by more than the skin)
     * by one more build */
    step_params p = {.dt = w->dt_last > 0 ? w->dt_last : 1e-300, .safety = 1.0};
    int64_t now = 0;
    if (!bp_valid(w->bp)) {
        if ((st = bp_queue_bonds(w->bp, sid, tag, n_pairs))) goto done;
        if ((st = world_setup_forces_p(w, &p))) goto done;
        now = bp_bonds_added(w->bp);
    } else {
        if ((st = world_setup_forces_p(w, &p))) goto done;
        size_t waiting = 0;
        if ((st = bp_bond_pairs(w->bp, s, sid, tag, n_pairs, &now, &waiting))) goto done;
        if (waiting) {
            if ((st = world_setup_forces_p(w, &p))) goto done;
            now += bp_bonds_added(w->bp);
        }
    }
    w->forces_valid = 0;
    if (out_count) *out_count = now;
done:
    free(idx), free(sid), free(tag);
    return st;
}

adem_status adem_world_bond_counts(const adem_world *w, int64_t *out_intact, int64_t *out_broken)
{
    ADEM_CHECK_NULL(w);
    int64_t a, b;
    bp_bond_counts(w->bp, &a, &b);
    if (out_intact) *out_intact = a;
    if (out_broken) *out_broken = b;
    return ADEM_OK;
}

adem_status adem_world_spheres_get(double *pos, double *radius, double *velocity, int64_t *body,
                                   int32_t *material, size_t cap, size_t *count,
                                   const adem_world *w)
{
    ADEM_CHECK_NULL(count);
    *count = 0;
    ADEM_CHECK_NULL(w);
    const adem_store *s = &w->s;
    *count = s->ns;
    if ((pos || radius || velocity || body || material) && cap < s->ns)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: cap = %zu spheres < %zu", __func__, cap, s->ns);
    /* stable sphere ids are 0, 1, ... in order of creation (spheres are never removed) */
    for (size_t i = 0; i < s->ns; ++i) {
        size_t q = (size_t)s->sid[i];
        if (q >= s->ns)
            return adem_fail(ADEM_ERR_STATE, "%s: sphere id %lld out of range", __func__,
                             (long long)s->sid[i]);
    }
    for (size_t i = 0; i < s->ns; ++i) {
        size_t q = (size_t)s->sid[i];
        for (int d = 0; d < 3; ++d) {
            if (pos) pos[3 * q + d] = s->x[3 * i + d];
            if (velocity) velocity[3 * q + d] = s->v[3 * i + d];
        }
        if (radius) radius[q] = s->r[i];
        if (body) body[q] = s->body[i];
        if (material) material[q] = s->mat[i];
    }
    return ADEM_OK;
}
