/* Virtual uniaxial creep test of the mastic and the correction of its contact parameters,
 * built on the public API (world, contact, fixture, integrator, material, servo). */
#include <asphaltdem/experiment.h>

#include <asphaltdem/contact.h>
#include <asphaltdem/integrator.h>

#include <string.h>
#include <time.h>

#include "analysis/lattice.h"
#include "core/core.h"

#define PI 3.14159265358979323846

void adem_creep_test_def_init(adem_creep_test_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_CREEP_TEST_DEF_VERSION;
    def->diameter = 0.1;
    def->height = 0.15;
    def->ball_radius = 1e-3;
    def->density = 2300.0;
    def->macro = (adem_burgers_params){50e6, 5e9, 12e6, 180e6};
    def->nu = 0.35;
    def->wall_model = ADEM_CREEP_WALL_BURGERS;
    def->stress = 0.07e6;
    def->ramp_time = 0.5;
    def->duration = 1800.0;
    def->lambda = 1000.0;
    def->safety = 0.8;
    def->local_damping = 0.7;
    def->n_output = 40;
    def->error_from = 5.0;
    def->correction = ADEM_CREEP_CORRECT_FIT;
    def->fit_iterations = 1;
}

void adem_creep_result_free(adem_creep_result *r)
{
    if (!r) return;
    free(r->t), free(r->strain), free(r->strain_macro), free(r->stress);
    memset(r, 0, sizeof *r);
}

void adem_creep_calibration_free(adem_creep_calibration *cal)
{
    if (!cal) return;
    adem_creep_result_free(&cal->before);
    adem_creep_result_free(&cal->after);
    memset(cal, 0, sizeof *cal);
}

static double wall_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int micro_is_zero(const adem_burgers_micro *m)
{
    return m->K_mn == 0 && m->C_mn == 0 && m->K_kn == 0 && m->C_kn == 0 && m->K_ms == 0 &&
           m->C_ms == 0 && m->K_ks == 0 && m->C_ks == 0;
}

/* `what` names the parameters in the message: "def->micro" or the argument's name */
static adem_status check_micro(const adem_burgers_micro *m, const char *fn, const char *what)
{
    const double v[8] = {m->K_mn, m->C_mn, m->K_kn, m->C_kn, m->K_ms, m->C_ms, m->K_ks, m->C_ks};
    static const char *name[8] = {"K_mn", "C_mn", "K_kn", "C_kn", "K_ms", "C_ms", "K_ks", "C_ks"};
    for (int k = 0; k < 8; ++k) {
        int is_kelvin_dashpot = k == 3 || k == 7;
        int may_be_inf = k != 0 && k != 4 && !is_kelvin_dashpot; /* C_m and K_k */
        int ok = is_kelvin_dashpot ? (isfinite(v[k]) && v[k] >= 0.0)
                                   : (v[k] > 0.0 && !isnan(v[k]) && (may_be_inf || isfinite(v[k])));
        if (!ok)
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: %s.%s = %g is out of range (springs "
                             "> 0, K_k may be INFINITY; C_m > 0 or INFINITY; C_k >= 0)",
                             fn, what, name[k], v[k]);
    }
    return ADEM_OK;
}

static adem_status check_def(const adem_creep_test_def *def, const char *fn)
{
    if (def->version != ADEM_CREEP_TEST_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: 'def' was not initialised by adem_creep_test_def_init (version "
                         "field 0x%x, expected 0x%x)",
                         fn, (unsigned)def->version, (unsigned)ADEM_CREEP_TEST_DEF_VERSION);
#define POS(x, unit)                                                                               \
    do {                                                                                           \
        if (!adem_pos(def->x))                                                                     \
            return adem_fail(ADEM_ERR_INVALID, "%s: def->" #x " = %g %s must be finite and > 0",   \
                             fn, def->x, unit);                                                    \
    } while (0)
    POS(ball_radius, "m");
    POS(diameter, "m");
    POS(height, "m");
    POS(density, "kg/m^3");
    POS(stress, "Pa");
    POS(duration, "s");
    POS(macro.E1, "Pa");
    POS(macro.eta1, "Pa s");
    POS(macro.E2, "Pa");
    POS(macro.eta2, "Pa s");
#undef POS
    double r = def->ball_radius;
    if (def->diameter < 4.0 * r || def->height < 4.0 * r)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: the cylinder %g x %g m is too small for balls of "
                         "radius %g m (diameter and height must be >= 4 r)",
                         fn, def->diameter, def->height, r);
    /* the lattice's ball count, estimated before it is built: a cylinder 1e6 m high or balls
     * of 1e-6 m would otherwise loop for minutes before running out of memory */
    double balls = 0.7405 * 0.75 * (0.5 * def->diameter) * (0.5 * def->diameter) *
                   (def->height / r) / (r * r);
    if (!(balls <= ADEM_CREEP_TEST_MAX_BALLS))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: the cylinder %g x %g m holds about %.3g balls of radius %g m, "
                         "more than ADEM_CREEP_TEST_MAX_BALLS = %d",
                         fn, def->diameter, def->height, balls, r, ADEM_CREEP_TEST_MAX_BALLS);
    if (!(isfinite(def->nu) && def->nu > -1.0 && def->nu < 0.5))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->nu = %g must be in (-1, 0.5)", fn, def->nu);
    if (!micro_is_zero(&def->micro)) {
        adem_status st = check_micro(&def->micro, fn, "def->micro");
        if (st) return st;
    }
    if (def->wall_model != ADEM_CREEP_WALL_BURGERS && def->wall_model != ADEM_CREEP_WALL_LINEAR)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->wall_model = %d is not a known model", fn,
                         (int)def->wall_model);
    if (!(isfinite(def->ramp_time) && def->ramp_time >= 0.0 && def->ramp_time < def->duration))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->ramp_time = %g s must be >= 0 and below the "
                         "duration %g s",
                         fn, def->ramp_time, def->duration);
    if (!(isfinite(def->lambda) && def->lambda >= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->lambda = %g must be finite and >= 1", fn,
                         def->lambda);
    if (!adem_nonneg(def->dt))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->dt = %g s must be finite and >= 0", fn,
                         def->dt);
    if (!(isfinite(def->safety) && def->safety > 0.0 && def->safety <= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->safety = %g must be in (0, 1]", fn,
                         def->safety);
    if (!(isfinite(def->local_damping) && def->local_damping >= 0.0 && def->local_damping < 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->local_damping = %g must be in [0, 1)", fn,
                         def->local_damping);
    if (!adem_nonneg(def->bond_gap) || def->bond_gap > 0.1 * r)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->bond_gap = %g m must be in [0, 0.1 r = %g]",
                         fn, def->bond_gap, 0.1 * r);
    if (def->n_output > ADEM_CREEP_TEST_MAX_OUTPUT)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->n_output = %zu is more than ADEM_CREEP_TEST_MAX_OUTPUT = %d",
                         fn, def->n_output, ADEM_CREEP_TEST_MAX_OUTPUT);
    if (def->output_times) {
        if (def->n_output < 1)
            return adem_fail(ADEM_ERR_INVALID, "%s: def->n_output = %zu must be >= 1", fn,
                             def->n_output);
        for (size_t i = 0; i < def->n_output; ++i) {
            double t = def->output_times[i];
            if (!(isfinite(t) && t > 0.0 && t <= def->duration) ||
                (i > 0 && !(t > def->output_times[i - 1])))
                return adem_fail(ADEM_ERR_INVALID,
                                 "%s: def->output_times[%zu] = %g s must be in "
                                 "(0, duration = %g] and increasing",
                                 fn, i, t, def->duration);
        }
    } else if (def->n_output < 2) {
        return adem_fail(ADEM_ERR_INVALID, "%s: def->n_output = %zu must be >= 2", fn,
                         def->n_output);
    }
    double t_last = def->output_times ? def->output_times[def->n_output - 1] : def->duration;
    if (!(adem_nonneg(def->error_from) && def->error_from < t_last))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->error_from = %g s must be >= 0 and before "
                         "the last output time %g s",
                         fn, def->error_from, t_last);
    if (def->threads < 0 || def->threads > ADEM_WORLD_MAX_THREADS)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->threads = %d must be in 0..%d", fn,
                         def->threads, ADEM_WORLD_MAX_THREADS);
    if (def->correction != ADEM_CREEP_CORRECT_ELASTIC && def->correction != ADEM_CREEP_CORRECT_FIT)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->correction = %d is not a known method", fn,
                         (int)def->correction);
    if (def->fit_iterations < 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->fit_iterations = %d must be >= 0", fn,
                         def->fit_iterations);
    return ADEM_OK;
}

static adem_status initial_micro(const adem_creep_test_def *def, adem_burgers_micro *out)
{
    if (!micro_is_zero(&def->micro)) {
        *out = def->micro;
        return ADEM_OK;
    }
    return adem_burgers_micro_from_macro(out, &def->macro, 2.0 * def->ball_radius, def->nu);
}

/* ------------------------------------------------------------------ the specimen */

/* FCC sites of touching balls: the simple cubic lattice of spacing h = sqrt(2) r with an even
 * sum of indices, kept inside the cylinder. Returns the count; pos may be NULL to count. */
static size_t lattice(const adem_creep_test_def *def, double *pos, double *ztop)
{
    const double r = def->ball_radius, h = sqrt(2.0) * r;
    const double R = 0.5 * def->diameter - r, H = def->height;
    const double tol = 1e-9 * r;
    long ni = (long)floor(R / h) + 1, nk = (long)floor((H - 2.0 * r + tol) / h);
    size_t n = 0;
    *ztop = 0.0;
    for (long k = 0; k <= nk; ++k)
        for (long j = -ni; j <= ni; ++j)
            for (long i = -ni; i <= ni; ++i) {
                if (((i + j + k) % 2 + 2) % 2) continue;
                double x = (double)i * h, y = (double)j * h, z = r + (double)k * h;
                if (x * x + y * y > R * R + tol * R) continue;
                if (pos) pos[3 * n] = x, pos[3 * n + 1] = y, pos[3 * n + 2] = z;
                if (z > *ztop) *ztop = z;
                ++n;
            }
    return n;
}

typedef struct run_spec {
    adem_burgers_micro micro; /* physical parameters */
    int elastic;              /* 1: Maxwell springs only, run until steady */
    adem_creep_stage stage;
    int run;
    adem_creep_elastic_result *el; /* elastic run: its pieces (may be NULL) */
} run_spec;

typedef struct run_ctx {
    const adem_creep_test_def *def;
    const run_spec *spec;
    adem_fixture *servo;
    double height, lambda, t0_wall, duration;
    int64_t every, steps0;
    adem_creep_progress_fn progress;
    void *user;
} run_ctx;

static void progress_now(const run_ctx *c, adem_world *w, double t_dem, adem_creep_progress *out)
{
    adem_creep_progress p;
    memset(&p, 0, sizeof p);
    p.stage = c->spec->stage;
    p.run = c->spec->run;
    p.time = t_dem * c->lambda;
    p.duration = c->duration;
    double d = 0.0, s = 0.0;
    adem_fixture_servo_displacement(c->servo, &d);
    adem_fixture_servo_stress(c->servo, &s);
    p.strain = d / c->height;
    p.stress = s;
    adem_world_stats ws;
    adem_world_get_stats(w, &ws);
    p.steps = ws.steps - c->steps0;
    p.wall_seconds = wall_clock() - c->t0_wall;
    *out = p;
}

static int report(run_ctx *c, adem_world *w, double t_dem)
{
    if (!c->progress) return 0;
    adem_creep_progress p;
    progress_now(c, w, t_dem, &p);
    return c->progress(&p, c->user);
}

static int on_step(adem_world *w, int64_t step, double time, void *user)
{
    run_ctx *c = user;
    if (c->every > 0 && (step - c->steps0) % c->every == 0) return report(c, w, time);
    return 0;
}

static adem_status make_burgers(adem_contact_model **out, const adem_burgers_micro *m,
                                double lambda, double friction)
{
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    bd.K_mn = m->K_mn, bd.K_ms = m->K_ms, bd.K_kn = m->K_kn, bd.K_ks = m->K_ks;
    bd.C_mn = m->C_mn / lambda, bd.C_ms = m->C_ms / lambda;
    bd.C_kn = m->C_kn / lambda, bd.C_ks = m->C_ks / lambda;
    bd.friction = friction;
    bd.tension_mode = ADEM_TENSION_BONDED;
    return adem_contact_model_burgers_create(out, &bd);
}

/* E1 / the modulus along a cube axis of the unbounded FCC lattice of bonds k_n = K_mn,
 * k_s = K_ms of length 2r (experiment.h, adem_creep_test_elastic_run). */
static double bulk_factor(const adem_creep_test_def *def, const adem_burgers_micro *m)
{
    const double d = 2.0 * def->ball_radius, b = m->K_ms / m->K_mn;
    return def->macro.E1 * d / (m->K_mn * adem_fcc_modulus_factor(b));
}

/* Is the lattice site at (x, y) outside the cylinder of ball centres (lattice())? */
static int site_outside(const adem_creep_test_def *def, double x, double y)
{
    const double r = def->ball_radius, R = 0.5 * def->diameter - r, tol = 1e-9 * r;
    return x * x + y * y > R * R + tol * R;
}

/* The pieces of the elastic factor from the steady state of the elastic run (world `w`, its
 * nb balls from `first`, created at `pos`): per-layer mean displacements, the lattice's
 * cross-section, the end and surface counts. */
static adem_status elastic_pieces(const adem_creep_test_def *def, const adem_burgers_micro *m,
                                  adem_world *w, int64_t first, const double *pos, size_t nb,
                                  double eps, double height, adem_creep_elastic_result *el)
{
    const double r = def->ball_radius, h = sqrt(2.0) * r, R = 0.5 * def->diameter;
    long nk = 0;
    for (size_t i = 0; i < nb; ++i) {
        long k = lround((pos[3 * i + 2] - r) / h);
        if (k > nk) nk = k;
    }
    if (nk < 2)
        return adem_fail(ADEM_ERR_INVALID, "the cylinder %g x %g m has %ld layers of balls of "
                                           "radius %g m (the gauge needs at least 3)",
                         def->diameter, def->height, nk + 1, r);
    double *x = malloc(3 * nb * sizeof *x), *uz = calloc((size_t)nk + 1, sizeof *uz);
    int64_t *cnt = calloc((size_t)nk + 1, sizeof *cnt);
    adem_status st = ADEM_OK;
    if (!x || !uz || !cnt) {
        st = adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu balls", nb);
        goto done;
    }
    if ((st = adem_world_get_state(w, ADEM_STATE_POSITION, first, (int64_t)nb, x, 3 * nb)))
        goto done;
    int64_t surface = 0;
    /* the 12 nearest neighbours of a site, in lattice steps h: (+-1, +-1, 0) and its turns */
    static const int nbr[12][3] = {{1, 1, 0},  {1, -1, 0},  {-1, 1, 0},  {-1, -1, 0},
                                   {1, 0, 1},  {1, 0, -1},  {-1, 0, 1},  {-1, 0, -1},
                                   {0, 1, 1},  {0, 1, -1},  {0, -1, 1},  {0, -1, -1}};
    for (size_t i = 0; i < nb; ++i) {
        long k = lround((pos[3 * i + 2] - r) / h);
        uz[k] += x[3 * i + 2] - pos[3 * i + 2];
        cnt[k]++;
        for (int q = 0; q < 12; ++q)
            if (site_outside(def, pos[3 * i] + nbr[q][0] * h, pos[3 * i + 1] + nbr[q][1] * h)) {
                ++surface;
                break;
            }
    }
    const long k1 = nk / 4, k2 = nk - k1;
    const double eg = -(uz[k2] / (double)cnt[k2] - uz[k1] / (double)cnt[k1]) / ((double)(k2 - k1) * h);
    el->strain = eps;
    el->factor = def->macro.E1 * eps / def->stress;
    el->gauge_strain = eg;
    el->gauge_layer[0] = k1, el->gauge_layer[1] = k2;
    el->bulk_factor = bulk_factor(def, m);
    el->size_factor = el->factor / el->bulk_factor;
    el->area = PI * R * R;
    el->lattice_area = (double)nb / (double)(nk + 1) * 4.0 * r * r;
    el->area_ratio = el->area / el->lattice_area;
    el->surface_factor = def->macro.E1 * eg / def->stress / (el->bulk_factor * el->area_ratio);
    el->end_factor = eps / eg;
    el->height = height;
    el->balls = (int64_t)nb;
    el->layers = nk + 1;
    el->end_balls[0] = cnt[0], el->end_balls[1] = cnt[nk];
    el->surface_balls = surface;
done:
    free(x), free(uz), free(cnt);
    return st;
}

#define TRY(call)                                                                                  \
    do {                                                                                           \
        if ((st = (call)) != ADEM_OK) goto done;                                                   \
    } while (0)

/* One DEM run. Creep: records strain and stress at the output times into `out` (arrays
 * allocated by the caller, out->n set). Elastic: returns the steady strain in *elastic. */
static adem_status run_dem(const adem_creep_test_def *def, const run_spec *spec,
                           const double *t_out, size_t n_out, adem_creep_result *out,
                           double *elastic_strain, adem_creep_progress_fn progress, void *user)
{
    adem_status st = ADEM_OK;
    const double r = def->ball_radius, R = 0.5 * def->diameter;
    double ztop;
    size_t nb = lattice(def, NULL, &ztop);
    if (nb < 2)
        return adem_fail(ADEM_ERR_INVALID, "the cylinder %g x %g m holds %zu balls of radius %g m",
                         def->diameter, def->height, nb, r);
    double *pos = malloc(3 * nb * sizeof *pos), *rad = malloc(nb * sizeof *rad);
    adem_world *w = NULL;
    adem_contact_model *mm = NULL, *mw = NULL;
    adem_fixture *bottom = NULL, *servo = NULL;
    adem_integrator *it = NULL;
    if (!pos || !rad) {
        st = adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu balls", nb);
        goto done;
    }
    lattice(def, pos, &ztop);
    for (size_t i = 0; i < nb; ++i)
        rad[i] = r;
    const double height = ztop + r, area = PI * R * R;
    const double lambda = spec->elastic ? 1.0 : def->lambda;

    adem_world_def wd;
    adem_world_def_init(&wd);
    for (int d = 0; d < 2; ++d)
        wd.lo[d] = -R - 4 * r, wd.hi[d] = R + 4 * r;
    wd.lo[2] = -4 * r, wd.hi[2] = def->height + 4 * r;
    wd.gravity[0] = wd.gravity[1] = wd.gravity[2] = 0.0;
    wd.threads = def->threads;
    TRY(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = def->density;
    md.name = "mastic";
    int32_t mastic, platen;
    TRY(adem_world_add_material(w, &md, &mastic));
    md.name = "platen";
    TRY(adem_world_add_material(w, &md, &platen));

    adem_burgers_micro m = spec->micro;
    if (spec->elastic) m.C_mn = m.C_ms = INFINITY, m.K_kn = m.K_ks = INFINITY;
    TRY(make_burgers(&mm, &m, lambda, 0.5));
    TRY(adem_world_set_contact_model(w, mastic, mastic, mm));
    if (def->wall_model == ADEM_CREEP_WALL_BURGERS) {
        TRY(make_burgers(&mw, &m, lambda, 0.0));
    } else {
        adem_linear_def ld;
        adem_linear_def_init(&ld);
        ld.kn = m.K_mn, ld.ks = 0.0, ld.friction = 0.0;
        TRY(adem_contact_model_linear_create(&mw, &ld));
    }
    TRY(adem_world_set_contact_model(w, mastic, platen, mw));
    int64_t first;
    TRY(adem_world_add_balls(w, mastic, nb, pos, rad, &first));
    int64_t nbond = 0;
    double gap = def->bond_gap > 0.0 ? def->bond_gap : 1e-3 * r;
    TRY(adem_world_bond_contacts(w, mastic, mastic, gap, &nbond));

    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = platen;
    TRY(adem_fixture_plane_create(&bottom, w, &pd));
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.mode = ADEM_SERVO_STRESS;
    sd.target = def->stress;
    sd.area = area;
    sd.contact_stiffness = m.K_mn;
    sd.point[2] = height;
    sd.material = platen;

    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = def->dt;
    id.safety = def->safety;
    id.local_damping = def->local_damping;
    TRY(adem_integrator_create(&it, w, &id));
    double dt = def->dt;
    if (dt == 0.0) {
        double dc;
        TRY(adem_integrator_critical_dt(it, &dc));
        dt = def->safety * dc;
        TRY(adem_integrator_set_dt(it, dt));
    }
    /* axial wave period of the specimen, bounded with the Maxwell spring alone */
    double t_wave = 4.0 * height * sqrt(0.74 * def->density * 2.0 * r / m.K_mn);
    double ramp = spec->elastic ? 2.0 * t_wave : def->ramp_time / lambda;
    sd.ramp_time = ramp;
    /* PI servo: the integral time spans two axial wave periods of the specimen */
    sd.integral_time = 2.0 * t_wave;
    if (out) out->ramp_time = ramp * lambda, out->wave_period = t_wave;
    TRY(adem_fixture_servo_create(&servo, w, &sd));

    run_ctx c = {.def = def,
                 .spec = spec,
                 .servo = servo,
                 .height = height,
                 .lambda = lambda,
                 .t0_wall = wall_clock(),
                 .progress = progress,
                 .user = user};
    if (spec->elastic) {
        /* hold until the strain changes by less than 1e-5 relative over a wave period */
        c.duration = 200.0 * t_wave;
        c.every = (int64_t)(c.duration / dt / 50.0) + 1;
        double prev = 0.0, eps = 0.0;
        int steady = 0;
        for (int k = 1; k <= 200 && !steady; ++k) {
            TRY(adem_integrator_run_until(it, k * t_wave, on_step, &c));
            double d;
            TRY(adem_fixture_servo_displacement(servo, &d));
            eps = d / height;
            steady = k * t_wave > ramp + 4.0 * t_wave && fabs(eps - prev) <= 1e-5 * fabs(eps);
            prev = eps;
        }
        if (!steady) {
            st = adem_fail(ADEM_ERR_NOT_CONVERGED,
                           "the elastic run did not reach a steady "
                           "strain in %g s (last strain %g)",
                           200.0 * t_wave, eps);
            goto done;
        }
        *elastic_strain = eps;
        if (spec->el) TRY(elastic_pieces(def, &m, w, first, pos, nb, eps, height, spec->el));
    } else {
        c.duration = def->duration;
        c.every = (int64_t)(def->duration / lambda / dt / 50.0) + 1;
        for (size_t i = 0; i < n_out; ++i) {
            /* (run_until makes whole steps: the state of the last step at or before the
             * output time, less than one step earlier, stands for it) */
            TRY(adem_integrator_run_until(it, t_out[i] / lambda, on_step, &c));
            double d, s;
            TRY(adem_fixture_servo_displacement(servo, &d));
            TRY(adem_fixture_servo_stress(servo, &s));
            out->t[i] = t_out[i];
            out->strain[i] = d / height;
            out->stress[i] = s;
            if (report(&c, w, t_out[i] / lambda)) {
                st = adem_fail(ADEM_ERR_CALLBACK,
                               "the progress callback stopped the creep test "
                               "at t = %g s",
                               t_out[i]);
                goto done;
            }
            if (def->on_output) {
                adem_creep_progress p;
                progress_now(&c, w, t_out[i] / lambda, &p);
                if (def->on_output(w, t_out[i], i, &p, def->output_user)) {
                    st = adem_fail(ADEM_ERR_CALLBACK,
                                   "def->on_output stopped the creep test at output %zu, "
                                   "t = %g s",
                                   i, t_out[i]);
                    goto done;
                }
            }
        }
    }
    if (spec->el) {
        adem_world_stats ws;
        adem_world_get_stats(w, &ws);
        spec->el->bonds = nbond;
        spec->el->steps = ws.steps;
        spec->el->wall_seconds = wall_clock() - c.t0_wall;
    }
    if (out) {
        adem_world_stats ws;
        adem_world_get_stats(w, &ws);
        out->micro = spec->micro;
        out->balls = (int64_t)nb;
        out->bonds = nbond;
        out->steps = ws.steps;
        out->dt = dt;
        out->height = height;
        out->area = area;
        out->wall_seconds = wall_clock() - c.t0_wall;
    }
done:
    adem_fixture_servo_destroy(servo);
    adem_integrator_destroy(it);
    adem_contact_model_destroy(mm);
    adem_contact_model_destroy(mw);
    adem_world_destroy(w);
    free(pos), free(rad);
    (void)bottom; /* destroyed with the world */
    return st;
}

/* Output times of a def (allocated). */
static adem_status output_times(const adem_creep_test_def *def, double **out, size_t *n)
{
    size_t k = def->n_output;
    double *t = malloc(k * sizeof *t);
    if (!t) return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu output times", k);
    if (def->output_times) {
        memcpy(t, def->output_times, k * sizeof *t);
    } else {
        double a = log(def->duration / 1000.0), b = log(def->duration);
        for (size_t i = 0; i < k; ++i)
            t[i] = exp(a + (b - a) * (double)i / (double)(k - 1));
        t[k - 1] = def->duration;
    }
    *out = t;
    *n = k;
    return ADEM_OK;
}

static adem_status macro_strain(const adem_creep_test_def *def, const adem_burgers_params *p,
                                double ramp, const double *t, size_t n, double *out)
{
    adem_stress_history *h = NULL;
    adem_status st = adem_stress_history_ramp_hold(&h, def->stress, ramp);
    if (st) return st;
    st = adem_burgers_response(out, NULL, p, h, t, n, NULL);
    adem_stress_history_destroy(h);
    return st;
}

static void error_stats(const adem_creep_test_def *def, adem_creep_result *r)
{
    double mx = 0.0, ss = 0.0, se = 0.0;
    size_t m = 0;
    for (size_t i = 0; i < r->n; ++i) {
        if (r->t[i] < def->error_from) continue;
        double e = fabs(r->strain[i] - r->strain_macro[i]) / fabs(r->strain_macro[i]);
        if (e > mx) mx = e;
        ss += e * e;
        se += fabs(r->stress[i] - def->stress) / def->stress;
        ++m;
    }
    r->max_rel_error = mx;
    r->rms_rel_error = m ? sqrt(ss / (double)m) : 0.0;
    r->mean_stress_error = m ? se / (double)m : 0.0;
}

static adem_status creep_run(const adem_creep_test_def *def, const run_spec *spec,
                             adem_creep_result *out, adem_creep_progress_fn progress, void *user)
{
    memset(out, 0, sizeof *out);
    double *t = NULL;
    size_t n = 0;
    adem_status st = output_times(def, &t, &n);
    if (st) return st;
    out->n = n;
    out->t = t;
    out->strain = calloc(n, sizeof(double));
    out->strain_macro = calloc(n, sizeof(double));
    out->stress = calloc(n, sizeof(double));
    if (!out->strain || !out->strain_macro || !out->stress) {
        adem_creep_result_free(out);
        return adem_fail(ADEM_ERR_NOMEM, "out of memory for %zu outputs", n);
    }
    if ((st = run_dem(def, spec, t, n, out, NULL, progress, user)) ||
        (st = macro_strain(def, &def->macro, out->ramp_time, t, n, out->strain_macro))) {
        adem_creep_result_free(out);
        return st;
    }
    error_stats(def, out);
    return ADEM_OK;
}

adem_status adem_creep_test_run(adem_creep_result *out, const adem_creep_test_def *def,
                                adem_creep_progress_fn progress, void *user)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(def);
    adem_status st = check_def(def, __func__);
    if (st) return st;
    run_spec spec = {.stage = ADEM_CREEP_STAGE_CREEP, .run = 0};
    if ((st = initial_micro(def, &spec.micro))) return adem_fail_in(st, __func__);
    return adem_fail_in(creep_run(def, &spec, out, progress, user), __func__);
}

/* Scales the eight contact parameters by the element factors f = (Maxwell spring, Maxwell
 * dashpot, Kelvin spring, Kelvin dashpot). */
static adem_burgers_micro scaled(const adem_burgers_micro *m, const double f[4])
{
    adem_burgers_micro s = *m;
    s.K_mn *= f[0], s.K_ms *= f[0];
    s.C_mn *= f[1], s.C_ms *= f[1];
    s.K_kn *= f[2], s.K_ks *= f[2];
    s.C_kn *= f[3], s.C_ks *= f[3];
    return s;
}

/* Fits a macro Burger's model to the DEM curve over the output times t >= error_from. */
static adem_status fit_curve(const adem_creep_test_def *def, const adem_creep_result *r,
                             adem_burgers_fit_result *out)
{
    memset(out, 0, sizeof *out);
    size_t i0 = 0;
    while (i0 < r->n && r->t[i0] < def->error_from)
        ++i0;
    adem_stress_history *h = NULL;
    adem_status st = adem_stress_history_ramp_hold(&h, def->stress, r->ramp_time);
    if (st) return st;
    adem_burgers_fit_def fd;
    adem_burgers_fit_def_init(&fd);
    fd.initial = def->macro; /* the DEM curve is the macro curve up to tens of % */
    st = adem_burgers_fit(out, h, r->t + i0, r->strain + i0, r->n - i0, &fd);
    adem_stress_history_destroy(h);
    return st;
}

/* New element factors from a fit of the run made with factors `f`: f target / fitted, taken
 * for all four elements at once, and only where the fit determines all four parameters
 * (converged, relative standard errors <= 20 %) and every factor stays within a factor 3 of
 * the elastic one: E1 and E2 trade off against each other when the data start late, so a
 * partial update would mix an undetermined split with a determined sum. */
static int rescale(const adem_creep_test_def *def, const adem_burgers_fit_result *fr,
                   adem_status fit_st, double f_el, double f[4])
{
    const double target[4] = {def->macro.E1, def->macro.eta1, def->macro.E2, def->macro.eta2};
    const double got[4] = {fr->params.E1, fr->params.eta1, fr->params.E2, fr->params.eta2};
    const double se[4] = {fr->std_error.E1, fr->std_error.eta1, fr->std_error.E2,
                          fr->std_error.eta2};
    double g[4];
    if (fit_st != ADEM_OK) return 0;
    for (int k = 0; k < 4; ++k) {
        g[k] = f[k] * target[k] / got[k];
        if (!(got[k] > 0.0 && isfinite(g[k]) && se[k] <= 0.2 * got[k] && g[k] <= 3.0 * f_el &&
              g[k] >= f_el / 3.0))
            return 0;
    }
    for (int k = 0; k < 4; ++k)
        f[k] = g[k];
    return 1;
}

adem_status adem_creep_test_calibrate(adem_creep_calibration *out, const adem_creep_test_def *def,
                                      adem_creep_progress_fn progress, void *user)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(def);
    adem_status st = check_def(def, __func__);
    if (st) return st;
    adem_burgers_micro m0;
    if ((st = initial_micro(def, &m0))) return adem_fail_in(st, __func__);
    out->micro_initial = m0;
    int run = 0;
    run_spec spec = {.micro = m0, .stage = ADEM_CREEP_STAGE_CREEP, .run = run++};
    if ((st = creep_run(def, &spec, &out->before, progress, user))) goto fail;
    adem_burgers_fit_result fr;
    adem_status fit_st = fit_curve(def, &out->before, &fr);
    if (fit_st == ADEM_OK) out->fit_before = fr.params;

    /* elastic run: the specimen's Maxwell compliance per macro compliance 1/E1 */
    run_spec es = {.micro = m0, .elastic = 1, .stage = ADEM_CREEP_STAGE_ELASTIC, .run = run++};
    double eps_el = 0.0;
    if ((st = run_dem(def, &es, NULL, 0, NULL, &eps_el, progress, user))) goto fail;
    out->elastic_strain = eps_el;
    const double f_el = eps_el * def->macro.E1 / def->stress;
    out->elastic_factor = f_el;

    double f[4] = {f_el, f_el, f_el, f_el};
    if (def->correction == ADEM_CREEP_CORRECT_FIT && def->fit_iterations > 0) {
        /* the first iteration uses the fit of the run before the correction (factors 1) */
        double g[4] = {1.0, 1.0, 1.0, 1.0};
        if (rescale(def, &fr, fit_st, f_el, g)) {
            for (int k = 0; k < 4; ++k)
                f[k] = g[k];
            out->fit_used = 1;
            out->iterations = 1;
            for (int i = 1; i < def->fit_iterations; ++i) {
                adem_creep_result tmp;
                spec.micro = scaled(&m0, f);
                spec.stage = ADEM_CREEP_STAGE_FIT;
                spec.run = run++;
                if ((st = creep_run(def, &spec, &tmp, progress, user))) goto fail;
                fit_st = fit_curve(def, &tmp, &fr);
                adem_creep_result_free(&tmp);
                if (!rescale(def, &fr, fit_st, f_el, f)) break;
                out->iterations++;
            }
        }
    }
    for (int k = 0; k < 4; ++k)
        out->scale[k] = f[k];
    out->micro_corrected = scaled(&m0, f);
    out->size_factor = f_el / bulk_factor(def, &m0);
    const double gb[4] = {1.0 / out->size_factor, 1.0 / out->size_factor, 1.0 / out->size_factor,
                          1.0 / out->size_factor};
    out->micro_bulk = scaled(&out->micro_corrected, gb);
    out->ball_radius = def->ball_radius;
    out->lambda = def->lambda;
    spec.micro = out->micro_corrected;
    spec.stage = ADEM_CREEP_STAGE_CREEP;
    spec.run = run++;
    if ((st = creep_run(def, &spec, &out->after, progress, user))) goto fail;
    if (fit_curve(def, &out->after, &fr) == ADEM_OK) out->fit_after = fr.params;
    out->height = out->after.height;
    return ADEM_OK;
fail:
    adem_creep_calibration_free(out);
    return adem_fail_in(st, __func__);
}

adem_status adem_creep_test_elastic_run(adem_creep_elastic_result *out,
                                        const adem_creep_test_def *def,
                                        adem_creep_progress_fn progress, void *user)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(def);
    adem_status st = check_def(def, __func__);
    if (st) return st;
    run_spec es = {.elastic = 1, .stage = ADEM_CREEP_STAGE_ELASTIC, .run = 0, .el = out};
    if ((st = initial_micro(def, &es.micro))) return adem_fail_in(st, __func__);
    double eps = 0.0;
    st = run_dem(def, &es, NULL, 0, NULL, &eps, progress, user);
    if (st) memset(out, 0, sizeof *out);
    return adem_fail_in(st, __func__);
}

adem_status adem_creep_test_micro_predict(adem_burgers_micro *out, double *lambda,
                                          double *size_factor, const adem_creep_test_def *def,
                                          const adem_creep_calibration *cal,
                                          adem_creep_progress_fn progress, void *user)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    if (lambda) *lambda = NAN;
    if (size_factor) *size_factor = NAN;
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_NULL(cal);
    adem_status st = check_def(def, __func__);
    if (st) return st;
    if ((st = check_micro(&cal->micro_bulk, __func__, "cal->micro_bulk"))) return st;
    if (!adem_pos(cal->ball_radius) || !adem_pos(cal->height))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: cal->ball_radius = %g m and cal->height = %g m must be finite and "
                         "> 0",
                         __func__, cal->ball_radius, cal->height);
    if (!(isfinite(cal->lambda) && cal->lambda >= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: cal->lambda = %g must be finite and >= 1",
                         __func__, cal->lambda);
    /* the conversion's length: the same moduli on balls of def's radius */
    const double L = def->ball_radius / cal->ball_radius, lf[4] = {L, L, L, L};
    adem_burgers_micro m = scaled(&cal->micro_bulk, lf);
    if ((st = check_micro(&m, __func__, "cal->micro_bulk x def->ball_radius / cal->ball_radius")))
        return st;
    adem_creep_elastic_result el;
    memset(&el, 0, sizeof el);
    run_spec es = {.micro = m, .elastic = 1, .stage = ADEM_CREEP_STAGE_ELASTIC, .el = &el};
    double eps = 0.0;
    if ((st = run_dem(def, &es, NULL, 0, NULL, &eps, progress, user)))
        return adem_fail_in(st, __func__);
    const double g[4] = {el.size_factor, el.size_factor, el.size_factor, el.size_factor};
    *out = scaled(&m, g);
    if (lambda) *lambda = fmax(1.0, cal->lambda * cal->height / el.height);
    if (size_factor) *size_factor = el.size_factor;
    return ADEM_OK;
}
