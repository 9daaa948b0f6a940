/* Validation of the stress servo (lib/fixture/servo.c) and the virtual creep test
 * (lib/analysis/creep_test.c): the servo against exact statics, the elastic limit of the creep
 * test against an independent static solution of the same bonded lattice (conjugate
 * gradients on the spring network), the correction of the contact parameters, the error of
 * the time scaling, and bad input to every new public function. */
#include "testutil.h"

#include <asphaltdem/experiment.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

/* The SBS mastic of examples/data/mastic_creep_60C.csv. */
static const adem_burgers_params MASTIC = {50e6, 5e9, 12e6, 180e6};

/* ---- an independent model of the specimen: lattice and static solution ------------------ */

/* The FCC cylinder of adem_creep_test_def, rebuilt here from its documentation: sites of the
 * cubic lattice of spacing sqrt(2) r with an even index sum, centre within D/2 - r of the
 * axis, r <= z <= H - r. */
typedef struct lattice {
    size_t n;
    double *x;
    double r, ztop;
    size_t nb;
    size_t *bi, *bj;
    double *bn; /* unit normal of each bond, i -> j */
} lattice;

static void lattice_make(lattice *L, double D, double H, double r)
{
    memset(L, 0, sizeof *L);
    const double h = sqrt(2.0) * r, R = 0.5 * D - r;
    long ni = (long)floor(R / h) + 1, nk = (long)floor((H - 2.0 * r + 1e-9 * r) / h);
    size_t cap = (size_t)((2 * ni + 1) * (2 * ni + 1) * (nk + 1));
    L->x = malloc(3 * cap * sizeof(double));
    L->r = r;
    for (long k = 0; k <= nk; ++k)
        for (long j = -ni; j <= ni; ++j)
            for (long i = -ni; i <= ni; ++i) {
                if ((labs(i + j + k)) % 2) continue;
                double x = (double)i * h, y = (double)j * h, z = r + (double)k * h;
                if (x * x + y * y > R * R * (1.0 + 1e-9)) continue;
                double *p = L->x + 3 * L->n++;
                p[0] = x, p[1] = y, p[2] = z;
                if (z > L->ztop) L->ztop = z;
            }
    /* bonds: pairs at 2r (touching) */
    size_t capb = 8 * L->n;
    L->bi = malloc(capb * sizeof(size_t));
    L->bj = malloc(capb * sizeof(size_t));
    L->bn = malloc(3 * capb * sizeof(double));
    for (size_t a = 0; a < L->n; ++a)
        for (size_t b = a + 1; b < L->n; ++b) {
            double d[3], dd = 0.0;
            for (int q = 0; q < 3; ++q)
                d[q] = L->x[3 * b + q] - L->x[3 * a + q], dd += d[q] * d[q];
            if (fabs(sqrt(dd) - 2.0 * r) > 1e-6 * r) continue;
            if (L->nb == capb) {
                capb *= 2;
                L->bi = realloc(L->bi, capb * sizeof(size_t));
                L->bj = realloc(L->bj, capb * sizeof(size_t));
                L->bn = realloc(L->bn, 3 * capb * sizeof(double));
            }
            L->bi[L->nb] = a, L->bj[L->nb] = b;
            for (int q = 0; q < 3; ++q)
                L->bn[3 * L->nb + q] = d[q] / sqrt(dd);
            L->nb++;
        }
}

static void lattice_free(lattice *L)
{
    free(L->x), free(L->bi), free(L->bj), free(L->bn);
    memset(L, 0, sizeof *L);
}

/* y = K x for the linear spring network: per bond a normal spring kn and a shear spring ks
 * on the relative displacement of the contact point, Delta = u_j - u_i + r n x (th_i + th_j);
 * a frictionless normal spring kw from each bottom ball to the wall z = 0 and from each top
 * ball to the platen, whose downward displacement d is the last unknown. Unknowns: (u, th)
 * per ball, then d. */
static void lattice_apply(const lattice *L, double kn, double ks, double kw, const double *x,
                          double *y)
{
    size_t N = 6 * L->n + 1;
    memset(y, 0, N * sizeof(double));
    const double r = L->r;
    for (size_t b = 0; b < L->nb; ++b) {
        size_t i = L->bi[b], j = L->bj[b];
        const double *n = L->bn + 3 * b, *ui = x + 6 * i, *uj = x + 6 * j;
        double th[3] = {ui[3] + uj[3], ui[4] + uj[4], ui[5] + uj[5]};
        double D[3] = {uj[0] - ui[0] + r * (n[1] * th[2] - n[2] * th[1]),
                       uj[1] - ui[1] + r * (n[2] * th[0] - n[0] * th[2]),
                       uj[2] - ui[2] + r * (n[0] * th[1] - n[1] * th[0])};
        double dn = D[0] * n[0] + D[1] * n[1] + D[2] * n[2];
        double g[3];
        for (int q = 0; q < 3; ++q)
            g[q] = kn * dn * n[q] + ks * (D[q] - dn * n[q]);
        double ng[3] = {n[1] * g[2] - n[2] * g[1], n[2] * g[0] - n[0] * g[2],
                        n[0] * g[1] - n[1] * g[0]};
        for (int q = 0; q < 3; ++q) {
            y[6 * j + q] += g[q];
            y[6 * i + q] -= g[q];
            y[6 * i + 3 + q] -= r * ng[q];
            y[6 * j + 3 + q] -= r * ng[q];
        }
    }
    const double tol = 1e-9 * r;
    double d = x[6 * L->n];
    for (size_t i = 0; i < L->n; ++i) {
        double z = L->x[3 * i + 2], uz = x[6 * i + 2];
        if (fabs(z - r) < tol) y[6 * i + 2] += kw * uz;
        if (fabs(z - L->ztop) < tol) {
            y[6 * i + 2] += kw * (uz + d);
            y[6 * L->n] += kw * (uz + d);
        }
    }
}

/* Static platen displacement (m) under the platen force F (N), by conjugate gradients (the
 * system is positive semi-definite; its null space, rigid motions in the plane and the twist
 * of balls with one bond, is orthogonal to the load). */
static double lattice_static(const lattice *L, double kn, double ks, double kw, double F)
{
    size_t N = 6 * L->n + 1;
    double *x = calloc(N, sizeof(double)), *r = calloc(N, sizeof(double));
    double *p = calloc(N, sizeof(double)), *q = calloc(N, sizeof(double));
    r[N - 1] = F;
    p[N - 1] = F;
    double rr = F * F, rr0 = rr;
    for (size_t it = 0; it < 20 * N && rr > 1e-26 * rr0; ++it) {
        lattice_apply(L, kn, ks, kw, p, q);
        double pq = 0.0;
        for (size_t k = 0; k < N; ++k)
            pq += p[k] * q[k];
        double a = rr / pq, rn = 0.0;
        for (size_t k = 0; k < N; ++k)
            x[k] += a * p[k], r[k] -= a * q[k], rn += r[k] * r[k];
        for (size_t k = 0; k < N; ++k)
            p[k] = r[k] + (rn / rr) * p[k];
        rr = rn;
    }
    double d = x[N - 1];
    free(x), free(r), free(p), free(q);
    return d;
}

/* ---- helpers ------------------------------------------------------------------------------ */

static int quiet_progress(const adem_creep_progress *p, void *user)
{
    (void)p, (void)user;
    return 0;
}

static int stop_progress(const adem_creep_progress *p, void *user)
{
    (void)p, (void)user;
    return 1;
}

/* What the creep test's output callback saw, call by call. */
#define LOG_MAX 64
typedef struct out_log {
    size_t calls, stop_at; /* stop_at: return 1 at that call (0: never) */
    double t[LOG_MAX], strain[LOG_MAX], world_time[LOG_MAX];
    size_t index[LOG_MAX];
    int run[LOG_MAX];
    adem_creep_stage stage[LOG_MAX];
    int64_t spheres[LOG_MAX];
} out_log;

static int log_output(const adem_world *w, double time, size_t index, const adem_creep_progress *p,
                      void *user)
{
    out_log *L = user;
    size_t k = L->calls++;
    if (k >= LOG_MAX) return 1;
    adem_world_stats ws;
    if (adem_world_get_stats(w, &ws)) return 1;
    L->t[k] = time, L->index[k] = index, L->run[k] = p->run, L->stage[k] = p->stage;
    L->strain[k] = p->strain, L->spheres[k] = ws.spheres, L->world_time[k] = ws.time;
    return L->stop_at && L->calls == L->stop_at;
}

/* Elastic contact parameters: the Burger's model reduced to its Maxwell springs. */
static adem_burgers_micro elastic_micro(double kn, double ks)
{
    adem_burgers_micro m = {kn, INFINITY, INFINITY, 0.0, ks, INFINITY, INFINITY, 0.0};
    return m;
}

/* ---- the servo -------------------------------------------------------------------------- */

/* One ball of radius r at z = r between a fixed wall (z = 0) and a servo platen starting at
 * z = 2r, linear frictionless contacts of stiffness k, no gravity. */
typedef struct one_ball {
    adem_world *w;
    adem_fixture *servo;
    adem_integrator *it;
} one_ball;

static void one_ball_make(one_ball *o, const adem_servo_def *sd_in, double r, double k)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = 0.0;
    wd.lo[0] = wd.lo[1] = -0.01, wd.hi[0] = wd.hi[1] = 0.01;
    wd.lo[2] = -0.01, wd.hi[2] = 0.01;
    wd.threads = 1;
    ADEM_OK_OR_FAIL(adem_world_create(&o->w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t ball, wall;
    ADEM_OK_OR_FAIL(adem_world_add_material(o->w, &md, &ball));
    ADEM_OK_OR_FAIL(adem_world_add_material(o->w, &md, &wall));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = k, ld.ks = 0.0, ld.friction = 0.0;
    adem_contact_model *lin;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lin, &ld));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(o->w, ball, wall, lin));
    adem_contact_model_destroy(lin);
    const double pos[3] = {0, 0, r};
    ADEM_OK_OR_FAIL(adem_world_add_ball(o->w, ball, pos, r, NULL));
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = wall;
    adem_fixture *bottom;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&bottom, o->w, &pd));
    adem_servo_def sd = *sd_in;
    sd.point[2] = 2.0 * r;
    sd.material = wall;
    ADEM_OK_OR_FAIL(adem_fixture_servo_create(&o->servo, o->w, &sd));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.local_damping = 0.7;
    ADEM_OK_OR_FAIL(adem_integrator_create(&o->it, o->w, &id));
}

static void one_ball_free(one_ball *o)
{
    adem_integrator_destroy(o->it);
    adem_fixture_servo_destroy(o->servo);
    adem_world_destroy(o->w);
}

START_TEST(test_servo_single_ball)
{
    /* In equilibrium each contact carries F, so the platen moves by 2 F / k. */
    const double r = 1e-3, k = 1e5, F = 1.0;
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.mode = ADEM_SERVO_FORCE;
    sd.target = F;
    sd.contact_stiffness = k; /* a step load (no ramp), automatic dt */
    one_ball o;
    one_ball_make(&o, &sd, r, k);
    ADEM_OK_OR_FAIL(adem_integrator_run_until(o.it, 2e-2, NULL, NULL));
    double f, d, tgt, p[3];
    ADEM_OK_OR_FAIL(adem_fixture_servo_force(o.servo, &f));
    ADEM_OK_OR_FAIL(adem_fixture_servo_displacement(o.servo, &d));
    ADEM_OK_OR_FAIL(adem_fixture_servo_target(o.servo, &tgt));
    ADEM_OK_OR_FAIL(adem_fixture_servo_position(o.servo, p));
    fprintf(stderr,
            "analysis: servo, one ball: force %.12g N (target %g), platen %.12g m "
            "(exact %.12g)\n",
            f, F, d, 2.0 * F / k);
    /* a damped linear system at rest: the residual is the decay of the last oscillation,
     * far below 1e-9 after ~1000 periods */
    ADEM_ASSERT_REL(f, F, 1e-9, "equilibrium force of a static servo");
    ADEM_ASSERT_REL(d, 2.0 * F / k, 1e-9, "two contacts of stiffness k in series");
    ADEM_ASSERT_REL(p[2], 2.0 * r - d, 1e-12, "position = start - displacement along n");
    ck_assert(tgt == F);
    adem_fixture *wall_fx = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_servo_wall(o.servo, &wall_fx));
    int64_t nc = 0;
    ADEM_OK_OR_FAIL(adem_fixture_contact_count(wall_fx, 0, &nc));
    ck_assert_int_eq(nc, 1);
    /* a new target is followed */
    ADEM_OK_OR_FAIL(adem_fixture_servo_set_target(o.servo, 2.0 * F));
    ADEM_OK_OR_FAIL(adem_integrator_run_until(o.it, 4e-2, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_fixture_servo_force(o.servo, &f));
    ADEM_ASSERT_REL(f, 2.0 * F, 1e-9, "equilibrium at the new target");
    one_ball_free(&o);
}
END_TEST

typedef struct speed_probe {
    adem_fixture *servo;
    double last, max_speed, dt;
} speed_probe;

static int probe_speed(adem_world *w, int64_t step, double time, void *user)
{
    (void)w, (void)step, (void)time;
    speed_probe *p = user;
    double d;
    adem_fixture_servo_displacement(p->servo, &d);
    double v = fabs(d - p->last) / p->dt;
    if (v > p->max_speed) p->max_speed = v;
    p->last = d;
    return 0;
}

START_TEST(test_servo_interval_speed_limit)
{
    /* Velocity updated every 5 steps, speed capped at 0.05 m/s, PI law: the platen never moves
     * faster than the cap and still settles at the target; a stress target with an area. */
    const double r = 1e-3, k = 1e5, area = 1e-6, sigma = 1e6; /* 1 N */
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.target = sigma, sd.area = area;
    sd.contact_stiffness = k;
    sd.interval = 5;
    sd.max_velocity = 0.05;
    sd.integral_time = 2e-3;
    one_ball o;
    one_ball_make(&o, &sd, r, k);
    double dt;
    ADEM_OK_OR_FAIL(adem_integrator_critical_dt(o.it, &dt));
    dt *= 0.2;
    ADEM_OK_OR_FAIL(adem_integrator_set_dt(o.it, dt));
    speed_probe p = {.servo = o.servo, .dt = dt};
    ADEM_OK_OR_FAIL(adem_integrator_run_until(o.it, 4e-2, probe_speed, &p));
    double s, d;
    ADEM_OK_OR_FAIL(adem_fixture_servo_stress(o.servo, &s));
    ADEM_OK_OR_FAIL(adem_fixture_servo_displacement(o.servo, &d));
    fprintf(stderr,
            "analysis: servo, interval 5, cap 0.05 m/s, PI: stress %.10g Pa, fastest "
            "platen %.4g m/s\n",
            s, p.max_speed);
    ck_assert_msg(p.max_speed <= 0.05 * (1 + 1e-9), "platen speed %.6g m/s above the cap",
                  p.max_speed);
    ADEM_ASSERT_REL(s, sigma, 1e-8, "settled stress with the PI law");
    ADEM_ASSERT_REL(d, 2.0 * sigma * area / k, 1e-8, "two contacts in series");
    one_ball_free(&o);
}
END_TEST

START_TEST(test_servo_lattice)
{
    /* A bonded elastic FCC cylinder (Burger's law reduced to its Maxwell springs) under the
     * stress servo: after settling the stress is the target and the platen displacement is
     * the static response of the spring network. */
    const double r = 1e-3, D = 0.01, H = 0.015, kn = 1e5, ks = kn / 2.7, sigma = 0.07e6;
    lattice L;
    lattice_make(&L, D, H, r);
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = 0.0;
    wd.lo[0] = wd.lo[1] = -D, wd.hi[0] = wd.hi[1] = D;
    wd.lo[2] = -r, wd.hi[2] = H + r;
    wd.threads = 1;
    adem_world *w;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = 2300;
    int32_t mastic, wall;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &mastic));
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &wall));
    adem_burgers_def bd;
    adem_burgers_def_init(&bd);
    bd.K_mn = kn, bd.K_ms = ks;
    bd.C_mn = bd.C_ms = INFINITY, bd.K_kn = bd.K_ks = INFINITY, bd.C_kn = bd.C_ks = 0.0;
    adem_contact_model *bm;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&bm, &bd));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, mastic, mastic, bm));
    adem_contact_model_destroy(bm);
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = kn, ld.ks = 0.0, ld.friction = 0.0;
    adem_contact_model *lin;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lin, &ld));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, mastic, wall, lin));
    adem_contact_model_destroy(lin);
    double *rad = malloc(L.n * sizeof(double));
    for (size_t i = 0; i < L.n; ++i)
        rad[i] = r;
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, mastic, L.n, L.x, rad, NULL));
    free(rad);
    int64_t nbond = 0;
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, mastic, mastic, 1e-3 * r, &nbond));
    ck_assert_int_eq(nbond, (int64_t)L.nb);
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = wall;
    adem_fixture *bottom;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&bottom, w, &pd));
    const double area = PI * 0.25 * D * D, height = L.ztop + r;
    adem_servo_def sd;
    adem_servo_def_init(&sd);
    sd.target = sigma;
    sd.area = area;
    sd.contact_stiffness = kn;
    sd.point[2] = height;
    sd.material = wall;
    sd.ramp_time = 1e-3;
    adem_fixture *servo;
    ADEM_OK_OR_FAIL(adem_fixture_servo_create(&servo, w, &sd));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.local_damping = 0.7;
    id.safety = 0.5;
    adem_integrator *it;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_run_until(it, 1.5e-2, NULL, NULL));
    double s, d;
    ADEM_OK_OR_FAIL(adem_fixture_servo_stress(servo, &s));
    ADEM_OK_OR_FAIL(adem_fixture_servo_displacement(servo, &d));
    double d_static = lattice_static(&L, kn, ks, kn, sigma * area);
    fprintf(stderr,
            "analysis: servo, lattice of %zu balls: stress %.8g Pa (target %g, error "
            "%.2e), platen %.8g m, static %.8g m (error %.2e)\n",
            L.n, s, sigma, fabs(s / sigma - 1), d, d_static, fabs(d / d_static - 1));
    /* after ~35 axial wave periods with local damping the residual motion is < 1e-6 */
    ADEM_ASSERT_REL(s, sigma, 1e-5, "servo at rest on an elastic specimen");
    /* the DEM updates the contact frames (geometric nonlinearity of order the strain, 1e-3)
     * and the static solution does not */
    ADEM_ASSERT_REL(d, d_static, 3e-3, "static response of the bonded spring network");
    adem_integrator_destroy(it);
    adem_fixture_servo_destroy(servo);
    adem_world_destroy(w);
    lattice_free(&L);
}
END_TEST

/* ---- the virtual creep test ---------------------------------------------------------- */

START_TEST(test_creep_elastic_limit)
{
    /* C_m = K_k = INFINITY: the creep test of a purely elastic specimen; its strain must be
     * constant after loading and equal to the static response of the lattice. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.012, d.height = 0.018;
    d.micro = elastic_micro(1e5, 1e5 / 2.7);
    /* lambda only sets the DEM time here (no dashpots): 500 puts t = 2 s at 12 axial wave
     * periods, after the loading transient */
    d.duration = 20.0, d.lambda = 500.0, d.n_output = 12, d.error_from = 2.0;
    d.threads = 1;
    adem_creep_result res;
    ADEM_OK_OR_FAIL(adem_creep_test_run(&res, &d, quiet_progress, NULL));
    lattice L;
    lattice_make(&L, d.diameter, d.height, d.ball_radius);
    ck_assert_int_eq(res.balls, (int64_t)L.n);
    ck_assert_int_eq(res.bonds, (int64_t)L.nb);
    ADEM_ASSERT_REL(res.height, L.ztop + d.ball_radius, 1e-12, "top of the highest balls");
    /* wall model: the Burger's model in its elastic limit, a normal spring K_mn */
    double eps_static = lattice_static(&L, 1e5, 1e5 / 2.7, 1e5, d.stress * res.area) / res.height;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < res.n; ++i)
        if (res.t[i] >= d.error_from) {
            if (res.strain[i] < lo) lo = res.strain[i];
            if (res.strain[i] > hi) hi = res.strain[i];
        }
    fprintf(stderr,
            "analysis: elastic creep test, %lld balls: strain %.8e .. %.8e, static "
            "%.8e (error %.2e); Maxwell modulus of the lattice %.4g E1\n",
            (long long)res.balls, lo, hi, eps_static, fabs(hi / eps_static - 1),
            d.stress / (1e5 / 2e-3) / hi);
    /* constant: the servo holds the stress and nothing creeps; after the loading transient the
     * residual oscillation is < 1e-5 of the strain */
    ck_assert_msg((hi - lo) <= 1e-4 * hi, "elastic strain varies by %.3e relative (> 1e-4)",
                  (hi - lo) / hi);
    ADEM_ASSERT_REL(hi, eps_static, 3e-3, "static response (geometric nonlinearity ~ strain)");
    adem_creep_result_free(&res);
    lattice_free(&L);
}
END_TEST

START_TEST(test_creep_correction)
{
    /* The real mastic on a 10 x 15 mm specimen (125 balls): the Liu/Dai/You parameters miss
     * the macro curve (surface effects of a thin specimen and the lattice's modulus), the
     * fit-and-rescale correction brings it within 2 %. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.010, d.height = 0.015;
    d.macro = MASTIC;
    d.duration = 600.0, d.lambda = 4000.0, d.safety = 0.8;
    d.n_output = 24, d.error_from = 5.0;
    d.threads = 1;
    adem_creep_calibration cal;
    ADEM_OK_OR_FAIL(adem_creep_test_calibrate(&cal, &d, quiet_progress, NULL));
    fprintf(stderr,
            "analysis: creep correction, %lld balls, lambda %g: error before max %.4f rms "
            "%.4f; after max %.4f rms %.4f; elastic factor %.4f; factors %.4f %.4f %.4f %.4f "
            "(fit used %d); DEM runs %.1f + %.1f s\n",
            (long long)cal.before.balls, d.lambda, cal.before.max_rel_error,
            cal.before.rms_rel_error, cal.after.max_rel_error, cal.after.rms_rel_error,
            cal.elastic_factor, cal.scale[0], cal.scale[1], cal.scale[2], cal.scale[3],
            cal.fit_used, cal.before.wall_seconds, cal.after.wall_seconds);
    /* the conversion alone is off by far more than the correction's target */
    ck_assert_msg(cal.before.max_rel_error > 0.05, "before: %.4f", cal.before.max_rel_error);
    /* the target */
    ck_assert_msg(cal.after.max_rel_error <= 0.02,
                  "after correction: max relative error %.4f "
                  "exceeds 2 %%",
                  cal.after.max_rel_error);
    ck_assert_msg(cal.after.mean_stress_error <= 2e-3, "servo: mean stress error %.2e",
                  cal.after.mean_stress_error);
    adem_creep_calibration_free(&cal);
}
END_TEST

START_TEST(test_creep_elastic_correction)
{
    /* ADEM_CREEP_CORRECT_ELASTIC: one factor from the elastic run for all eight parameters.
     * By the correspondence principle it is the whole correction of the quasi-static
     * response, so the late curve (inertia gone: t >> lambda x wave period) matches. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.010, d.height = 0.015;
    d.macro = MASTIC;
    d.duration = 100.0, d.lambda = 4000.0;
    d.n_output = 12, d.error_from = 5.0;
    d.correction = ADEM_CREEP_CORRECT_ELASTIC;
    d.threads = 1;
    out_log L;
    memset(&L, 0, sizeof L);
    d.on_output = log_output, d.output_user = &L;
    adem_creep_calibration cal;
    ADEM_OK_OR_FAIL(adem_creep_test_calibrate(&cal, &d, NULL, NULL));
    /* the output callback: every output of the runs before (run 0) and after (run 2) the
     * correction, none of the elastic run (run 1) */
    ck_assert_uint_eq(L.calls, 2 * d.n_output);
    for (size_t i = 0; i < L.calls; ++i) {
        size_t j = i % d.n_output;
        const adem_creep_result *r = i < d.n_output ? &cal.before : &cal.after;
        ck_assert(L.run[i] == (i < d.n_output ? 0 : 2) && L.stage[i] == ADEM_CREEP_STAGE_CREEP);
        ck_assert(L.index[i] == j && L.t[i] == r->t[j] && L.strain[i] == r->strain[j]);
    }
    ck_assert_int_eq(cal.fit_used, 0);
    ck_assert_int_eq(cal.iterations, 0);
    for (int k = 0; k < 4; ++k)
        ck_assert(cal.scale[k] == cal.elastic_factor);
    ADEM_ASSERT_REL(cal.micro_corrected.C_kn, cal.micro_initial.C_kn * cal.elastic_factor, 1e-15,
                    "every parameter times the factor");
    double late = 0.0;
    for (size_t i = 0; i < cal.after.n; ++i)
        if (cal.after.t[i] >= 50.0) {
            double e = fabs(cal.after.strain[i] / cal.after.strain_macro[i] - 1.0);
            if (e > late) late = e;
        }
    fprintf(stderr,
            "analysis: elastic correction: factor %.4f, error before max %.4f, after max "
            "%.4f (t >= 5 s), %.4f (t >= 50 s)\n",
            cal.elastic_factor, cal.before.max_rel_error, cal.after.max_rel_error, late);
    /* lambda x wave period = 1.4 s: at t >= 50 s the inertial lag is < 0.5 % */
    ck_assert_msg(late <= 0.01, "elastic correction, t >= 50 s: %.4f > 1 %%", late);
    adem_creep_calibration_free(&cal);
}
END_TEST

START_TEST(test_time_scaling)
{
    /* A fast mastic (viscosities / 1000: retardation time 15 ms) so that lambda = 1 is
     * affordable; the DEM curves at lambda = 4 and 16 against the lambda = 1 curve. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.010, d.height = 0.015;
    d.macro = (adem_burgers_params){50e6, 5e6, 12e6, 180e3};
    d.duration = 0.2, d.ramp_time = 2e-3, d.safety = 0.8;
    d.n_output = 16, d.error_from = 0.01;
    d.threads = 1;
    const double lambdas[3] = {1.0, 4.0, 16.0};
    adem_creep_result res[3];
    for (int k = 0; k < 3; ++k) {
        d.lambda = lambdas[k];
        ADEM_OK_OR_FAIL(adem_creep_test_run(&res[k], &d, NULL, NULL));
    }
    double err[3] = {0, 0, 0};
    for (int k = 1; k < 3; ++k)
        for (size_t i = 0; i < res[0].n; ++i) {
            if (res[0].t[i] < d.error_from) continue;
            double e = fabs(res[k].strain[i] / res[0].strain[i] - 1.0);
            if (e > err[k]) err[k] = e;
        }
    fprintf(stderr,
            "analysis: time scaling, max relative error against lambda = 1 over t >= %g "
            "s: lambda 4: %.4f, lambda 16: %.4f (steps %lld, %lld, %lld; run %.1f, %.1f, %.1f s)\n",
            d.error_from, err[1], err[2], (long long)res[0].steps, (long long)res[1].steps,
            (long long)res[2].steps, res[0].wall_seconds, res[1].wall_seconds, res[2].wall_seconds);
    /* lambda x the axial wave period: 1.4 ms and 5.4 ms against a 15 ms retardation time */
    ck_assert_msg(err[1] < 0.02, "lambda 4: %.4f >= 2 %%", err[1]);
    ck_assert_msg(err[2] > err[1], "the error must grow with lambda (%.4f <= %.4f)", err[2],
                  err[1]);
    ck_assert_msg(err[2] < 0.10, "lambda 16: %.4f >= 10 %%", err[2]);
    for (int k = 0; k < 3; ++k)
        adem_creep_result_free(&res[k]);
}
END_TEST

START_TEST(test_creep_threads_identical)
{
    /* The engine's promise carries through the servo and the creep test: the same strains,
     * bit for bit, on 1 and 2 threads. */
    adem_creep_result r[2];
    for (int k = 0; k < 2; ++k) {
        adem_creep_test_def d;
        adem_creep_test_def_init(&d);
        d.diameter = 0.010, d.height = 0.015, d.duration = 20.0, d.lambda = 4000.0;
        d.n_output = 5, d.threads = k + 1;
        ADEM_OK_OR_FAIL(adem_creep_test_run(&r[k], &d, NULL, NULL));
    }
    ck_assert_msg(memcmp(r[0].strain, r[1].strain, r[0].n * sizeof(double)) == 0 &&
                      memcmp(r[0].stress, r[1].stress, r[0].n * sizeof(double)) == 0,
                  "1 and 2 threads differ: %.17g vs %.17g", r[0].strain[r[0].n - 1],
                  r[1].strain[r[1].n - 1]);
    for (int k = 0; k < 2; ++k)
        adem_creep_result_free(&r[k]);
}
END_TEST

START_TEST(test_creep_output_callback)
{
    /* def->on_output: once per output time, in order, with the test's own world (its ball
     * count, its time at the output: the last whole step at or before it) and the strain
     * the result records there; a nonzero return stops the test. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    ck_assert_uint_eq(d.version, ADEM_CREEP_TEST_DEF_VERSION);
    ck_assert_ptr_null(d.on_output);
    ck_assert_ptr_null(d.output_user);
    d.diameter = 0.010, d.height = 0.015, d.duration = 20.0, d.lambda = 4000.0;
    d.n_output = 7, d.threads = 1;
    out_log L;
    memset(&L, 0, sizeof L);
    d.on_output = log_output, d.output_user = &L;
    adem_creep_result res;
    ADEM_OK_OR_FAIL(adem_creep_test_run(&res, &d, NULL, NULL));
    ck_assert_uint_eq(L.calls, d.n_output);
    ck_assert_uint_eq(res.n, d.n_output);
    for (size_t i = 0; i < L.calls; ++i) {
        ck_assert_uint_eq(L.index[i], i);
        ck_assert(L.t[i] == res.t[i]); /* the output times themselves */
        ck_assert(i == 0 || L.t[i] > L.t[i - 1]);
        ck_assert_int_eq(L.spheres[i], res.balls);
        ck_assert_int_eq(L.run[i], 0);
        ck_assert_int_eq(L.stage[i], ADEM_CREEP_STAGE_CREEP);
        ck_assert_msg(L.strain[i] == res.strain[i], "output %zu: strain %.17g, result %.17g", i,
                      L.strain[i], res.strain[i]);
        /* the world stands at the output: DEM time = t / lambda, to less than one step */
        double t_dem = res.t[i] / d.lambda;
        ck_assert_msg(L.world_time[i] <= t_dem * (1 + 1e-12) && L.world_time[i] > t_dem - res.dt,
                      "output %zu: world time %.17g s, output %.17g s, step %.3g s", i,
                      L.world_time[i], t_dem, res.dt);
    }
    adem_creep_result_free(&res);
    /* stopped at the third output */
    memset(&L, 0, sizeof L);
    L.stop_at = 3;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &d, NULL, NULL), ADEM_ERR_CALLBACK,
                      "on_output stopped the creep test at output 2");
    ck_assert_uint_eq(L.calls, 3);
    ck_assert_ptr_null(res.t);
}
END_TEST

/* ---- the size effect and the prediction of other specimens ------------------------------ */

/* The closed form of adem_creep_test_elastic_run's bulk factor, checked on the lattice itself:
 * a block of the creep test's FCC lattice (cube axes along x, y, z, bond length d = 2r),
 * every ball held and moved along the affine field of uniaxial stress along z (eps_zz =
 * -1e-4, eps_xx = eps_yy = nu 1e-4 with nu = (1 - b) / (3 + b)) over 100 steps, normal and
 * shear springs k_n, k_s = b k_n. Then an interior ball is in equilibrium, a top-layer ball
 * carries sigma_zz 4 r^2 (a (001) layer holds a site per 4 r^2) with sigma_zz = E eps_zz and
 * E = 2 sqrt(2) k_n (1 + 3b) / ((3 + b) d), and a ball of an x face carries no x force
 * (sigma_xx = 0: that is what fixes nu). Tolerance 1e-3: the bonds turn by O(eps) and the
 * incremental shear springs see the geometry change at O(eps) of the force. */
START_TEST(test_fcc_bulk_modulus)
{
    const double r = 5e-4, h = sqrt(2.0) * r, kn = 1e5, b = 1.0 / 2.7, ks = b * kn;
    const int N = 10; /* sites (i, j, k) in [0, N)^3 with i + j + k even */
    const double E = 2.0 * sqrt(2.0) * kn * (1.0 + 3.0 * b) / ((3.0 + b) * 2.0 * r);
    const double nu = (1.0 - b) / (3.0 + b);
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = 0.0, wd.threads = 1;
    for (int q = 0; q < 3; ++q)
        wd.lo[q] = -0.005, wd.hi[q] = 0.015;
    adem_world *w;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    const int32_t mat = adem_test_elastic_material(w, kn, ks);
    int idx[N * N * N][3];
    double x[3 * N * N * N], rad[N * N * N];
    int n = 0;
    for (int k = 0; k < N; ++k)
        for (int j = 0; j < N; ++j)
            for (int i = 0; i < N; ++i) {
                if ((i + j + k) % 2) continue;
                idx[n][0] = i, idx[n][1] = j, idx[n][2] = k;
                x[3 * n] = i * h, x[3 * n + 1] = j * h, x[3 * n + 2] = k * h, rad[n] = r;
                ++n;
            }
    int64_t first, nb = 0;
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, mat, (size_t)n, x, rad, &first));
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, mat, mat, 1e-9, &nb));
    const double ezz = -1e-4, exx = -nu * ezz, T = 1e-3;
    const int steps = 100;
    double *v = calloc(3 * (size_t)n, sizeof *v), *f = calloc(3 * (size_t)n, sizeof *f);
    ck_assert_ptr_nonnull(v);
    ck_assert_ptr_nonnull(f);
    for (int q = 0; q < n; ++q) {
        v[3 * q] = exx / T * x[3 * q], v[3 * q + 1] = exx / T * x[3 * q + 1];
        v[3 * q + 2] = ezz / T * x[3 * q + 2];
        ADEM_OK_OR_FAIL(adem_world_set_fixed(w, first + q, 1));
    }
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, first, n, v));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = T / steps;
    adem_integrator *it;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, steps, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_FORCE, first, n, f, 3 * (size_t)n));
    const double want = -E * ezz * 4.0 * r * r;
    double worst_top = 0.0, worst_side = 0.0, worst_inside = 0.0;
    int tops = 0;
    for (int q = 0; q < n; ++q) {
        int inner_xy = idx[q][0] >= 2 && idx[q][0] < N - 2 && idx[q][1] >= 2 && idx[q][1] < N - 2;
        int inner_z = idx[q][2] >= 2 && idx[q][2] < N - 2;
        if (idx[q][2] == N - 1 && inner_xy) {
            worst_top = fmax(worst_top, fabs(f[3 * q + 2] / want - 1.0));
            worst_side = fmax(worst_side, hypot(f[3 * q], f[3 * q + 1]) / want);
            ++tops;
        }
        if (idx[q][0] == N - 1 && inner_z && idx[q][1] >= 2 && idx[q][1] < N - 2)
            worst_side = fmax(worst_side, fabs(f[3 * q]) / want);
        if (inner_xy && inner_z)
            worst_inside = fmax(worst_inside, hypot(hypot(f[3 * q], f[3 * q + 1]), f[3 * q + 2]) /
                                                  want);
    }
    fprintf(stderr,
            "analysis: FCC bulk modulus: %d balls, %lld bonds; top-layer traction within %.2e "
            "of sigma_zz 4 r^2 (%d balls), side / interior forces %.2e / %.2e of it\n",
            n, (long long)nb, worst_top, tops, worst_side, worst_inside);
    ck_assert_int_gt(tops, 10);
    ck_assert_msg(worst_top < 1e-3, "top-layer traction off by %.3e relative", worst_top);
    ck_assert_msg(worst_side < 1e-3, "side / lateral traction %.3e of the axial one", worst_side);
    ck_assert_msg(worst_inside < 1e-3, "interior force %.3e of the axial traction", worst_inside);
    /* the creep test's bulk factor is E1 / E for its contacts */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.008, d.height = 0.008, d.ball_radius = r, d.threads = 1;
    d.micro = elastic_micro(kn, ks);
    adem_creep_elastic_result el;
    ADEM_OK_OR_FAIL(adem_creep_test_elastic_run(&el, &d, NULL, NULL));
    ADEM_ASSERT_REL(el.bulk_factor, d.macro.E1 / E, 1e-12, "the closed form");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    free(v), free(f);
}
END_TEST

START_TEST(test_creep_size_factor)
{
    /* The elastic run's pieces: their product is the elastic factor; the counts are those of
     * the independent lattice (lattice_make); the factor is that of the calibration's
     * elastic run; the geometry in units of r is all that matters: radius 2.5 mm instead of
     * 1 mm at the same D / d, H / d gives the same factors to the 1e-5 steady-state test of
     * the run (masses and stiffnesses change, the statics do not); every spring times 4
     * leaves the size factor alone and quarters the strain (to the geometric nonlinearity). The size factor of this 10 x 15
     * mm cylinder (D / d = 5; tests/bench/README.md, "Creep calibration": 2.53, falling to
     * 1.19 at D / d = 28) lies far above 1 and above that of a larger one. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.010, d.height = 0.015, d.threads = 1;
    adem_creep_elastic_result a, b, c, e;
    ADEM_OK_OR_FAIL(adem_creep_test_elastic_run(&a, &d, NULL, NULL));
    lattice L;
    lattice_make(&L, d.diameter, d.height, d.ball_radius);
    ck_assert_int_eq(a.balls, (int64_t)L.n);
    ck_assert_int_eq(a.bonds, (int64_t)L.nb);
    lattice_free(&L);
    ADEM_ASSERT_REL(a.bulk_factor * a.area_ratio * a.surface_factor * a.end_factor, a.factor,
                    1e-12, "the pieces multiply to the factor");
    ADEM_ASSERT_REL(a.size_factor * a.bulk_factor, a.factor, 1e-12, "size factor");
    ADEM_ASSERT_REL(a.bulk_factor, (3.0 + 1.0 / 2.7) / (2.0 * sqrt(2.0) * (1.0 + 3.0 / 2.7)),
                    1e-12, "Liu/Dai/You at nu = 0.35");
    ADEM_ASSERT_REL(a.area, PI * 0.005 * 0.005, 1e-12, "nominal area");
    ADEM_ASSERT_REL(a.lattice_area * (double)a.layers, (double)a.balls * 4e-6, 1e-12,
                    "4 r^2 a site of a layer");
    ck_assert_int_eq(a.end_balls[0] + a.end_balls[1] > 0, 1);
    ck_assert(a.surface_balls > 0 && a.surface_balls < a.balls);
    ck_assert(a.gauge_layer[0] > 0 && a.gauge_layer[1] < a.layers - 1);
    ck_assert(a.surface_factor > 1.0 && a.end_factor > 1.0);
    adem_creep_calibration cal;
    adem_creep_test_def q = d;
    q.duration = 10.0, q.n_output = 4, q.error_from = 1.0, q.lambda = 4000.0;
    q.correction = ADEM_CREEP_CORRECT_ELASTIC;
    ADEM_OK_OR_FAIL(adem_creep_test_calibrate(&cal, &q, NULL, NULL));
    ck_assert(cal.elastic_factor == a.factor && cal.elastic_strain == a.strain);
    ck_assert(cal.size_factor == a.size_factor);
    ck_assert(cal.ball_radius == q.ball_radius && cal.lambda == q.lambda);
    ck_assert(cal.height == cal.after.height && cal.height == a.height);
    ADEM_ASSERT_REL(cal.micro_bulk.C_kn * cal.size_factor, cal.micro_corrected.C_kn, 1e-14,
                    "micro_bulk = micro_corrected / size factor");
    adem_creep_calibration_free(&cal);
    adem_creep_test_def d2 = d;
    d2.ball_radius = 2.5e-3, d2.diameter = 0.025, d2.height = 0.0375;
    ADEM_OK_OR_FAIL(adem_creep_test_elastic_run(&b, &d2, NULL, NULL));
    ck_assert_int_eq(b.balls, a.balls);
    ADEM_ASSERT_REL(b.factor, a.factor, 1e-4, "scale invariance");
    ADEM_ASSERT_REL(b.surface_factor, a.surface_factor, 1e-4, "scale invariance");
    ADEM_ASSERT_REL(b.end_factor, a.end_factor, 1e-4, "scale invariance");
    adem_creep_test_def d3 = d;
    d3.micro = elastic_micro(4e5, 4e5 / 2.7); /* 4 x the Liu/Dai/You springs */
    ADEM_OK_OR_FAIL(adem_creep_test_elastic_run(&c, &d3, NULL, NULL));
    /* to the geometric nonlinearity, O(strain): 1.9e-3 against 4.7e-4 here */
    ADEM_ASSERT_REL(c.size_factor, a.size_factor, 2e-3, "independent of the magnitude");
    ADEM_ASSERT_REL(c.strain, 0.25 * a.strain, 2e-3, "linear");
    adem_creep_test_def d4 = d;
    d4.diameter = 0.016, d4.height = 0.024;
    ADEM_OK_OR_FAIL(adem_creep_test_elastic_run(&e, &d4, NULL, NULL));
    fprintf(stderr,
            "analysis: size factor, D/d 5: %.4f (area %.4f surface %.4f ends %.4f), radius x "
            "2.5: %.6f / %.6f; D/d 8: %.4f; bulk factor %.4f\n",
            a.size_factor, a.area_ratio, a.surface_factor, a.end_factor, b.factor, a.factor,
            e.size_factor, a.bulk_factor);
    ck_assert(a.size_factor > 2.0 && e.size_factor < a.size_factor && e.size_factor > 1.0);
}
END_TEST

START_TEST(test_creep_size_prediction)
{
    /* The calibration on one cylinder predicts others (issue 14 item 4, on a short test): fit
     * and rescale on 10 x 15 mm (D / d = 5), then adem_creep_test_micro_predict from its bulk
     * parameters for a cylinder of twice its volume and for balls of 0.75 mm in the same
     * cylinder (D / d = 6.7), each run at the predicted lambda (the calibration's x its
     * height / the specimen's); each must follow the macro curve within 3 % over t >= 5 s. The
     * corrected parameters carried over unchanged (times the radius ratio: the conversion's
     * length) miss by far more: this is what the size factor is for. The long test (1800 s,
     * 2 and 4 times the volume of the creep example's cylinder) is bench-creep-transfer. */
    adem_creep_test_def d;
    adem_creep_test_def_init(&d);
    d.diameter = 0.010, d.height = 0.015;
    d.macro = MASTIC;
    d.duration = 60.0, d.lambda = 4000.0, d.n_output = 16, d.error_from = 5.0;
    d.threads = 1;
    adem_creep_calibration cal;
    ADEM_OK_OR_FAIL(adem_creep_test_calibrate(&cal, &d, NULL, NULL));
    ck_assert_msg(cal.after.max_rel_error <= 0.02, "in sample: %.4f", cal.after.max_rel_error);
    for (int c = 0; c < 2; ++c) {
        adem_creep_test_def e = d;
        if (c == 0)
            e.diameter *= cbrt(2.0), e.height *= cbrt(2.0);
        else
            e.ball_radius = 0.75e-3;
        const double L = e.ball_radius / d.ball_radius;
        e.micro = cal.micro_corrected;
        double *v = &e.micro.K_mn;
        for (int k = 0; k < 8; ++k)
            v[k] *= L;
        adem_creep_result same, pred;
        ADEM_OK_OR_FAIL(adem_creep_test_run(&same, &e, NULL, NULL));
        double g = 0.0, lambda = 0.0;
        ADEM_OK_OR_FAIL(adem_creep_test_micro_predict(&e.micro, &lambda, &g, &e, &cal, NULL,
                                                      NULL));
        ADEM_ASSERT_REL(e.micro.K_mn, cal.micro_bulk.K_mn * L * g, 1e-14, "bulk x L x size");
        ADEM_ASSERT_REL(lambda, d.lambda * cal.height / same.height, 1e-14, "lambda x H");
        e.lambda = lambda;
        ADEM_OK_OR_FAIL(adem_creep_test_run(&pred, &e, NULL, NULL));
        fprintf(stderr,
                "analysis: size prediction, %s (%lld balls, size factor %.4f against %.4f): "
                "max error %.4f predicted, %.4f with the calibration's parameters\n",
                c == 0 ? "2 x volume" : "r = 0.75 mm", (long long)pred.balls, g,
                cal.size_factor, pred.max_rel_error, same.max_rel_error);
        ck_assert_msg(pred.max_rel_error <= 0.03, "predicted: max error %.4f > 3 %%",
                      pred.max_rel_error);
        ck_assert_msg(same.max_rel_error > 0.05, "carried over: %.4f", same.max_rel_error);
        adem_creep_result_free(&same);
        adem_creep_result_free(&pred);
    }
    adem_creep_calibration_free(&cal);
}
END_TEST

/* ---- bad input --------------------------------------------------------------------------- */

START_TEST(test_servo_bad_input)
{
    adem_servo_def_init(NULL);
    adem_fixture_servo_destroy(NULL);
    adem_world_def wd;
    adem_world_def_init(&wd);
    adem_world *w;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t m;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &m));
    adem_servo_def sd, bad;
    adem_servo_def_init(&sd);
    sd.area = 1e-4, sd.contact_stiffness = 1e5;
    adem_fixture *fx = (adem_fixture *)&sd;
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(NULL, w, &sd), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(&fx, NULL, &sd), ADEM_ERR_NULL, "world");
    ck_assert_ptr_null(fx);
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(&fx, w, NULL), ADEM_ERR_NULL, "def");
    bad = sd, bad.version = 0;
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(&fx, w, &bad), ADEM_ERR_UNINIT, "_def_init");
#define BAD(field, value, needle)                                                                  \
    do {                                                                                           \
        bad = sd;                                                                                  \
        bad.field = value;                                                                         \
        ADEM_ASSERT_FAILS(adem_fixture_servo_create(&fx, w, &bad), ADEM_ERR_INVALID, needle);      \
        ck_assert_ptr_null(fx);                                                                    \
    } while (0)
    BAD(mode, (adem_servo_mode)7, "mode = 7");
    BAD(target, NAN, "target = nan");
    BAD(area, 0.0, "area = 0");
    BAD(area, -1.0, "area = -1");
    BAD(gain, -1.0, "gain = -1");
    BAD(contact_stiffness, 0.0, "contact_stiffness = 0");
    BAD(relax, 0.0, "relax = 0");
    BAD(relax, 1.5, "relax = 1.5");
    BAD(max_velocity, -1.0, "max_velocity = -1");
    BAD(integral_time, -1.0, "integral_time = -1");
    BAD(interval, 0, "interval = 0");
    BAD(ramp_time, INFINITY, "ramp_time = inf");
    BAD(point[1], NAN, "point[1] = nan");
    BAD(normal[2], 0.0, "zero vector");
    BAD(half_extent[0], -1.0, "half_extent[0] = -1");
#undef BAD
    bad = sd, bad.material = 5;
    ADEM_ASSERT_FAILS(adem_fixture_servo_create(&fx, w, &bad), ADEM_ERR_RANGE, "material 5");
    /* force mode needs no area; the gain given needs no stiffness */
    bad = sd, bad.mode = ADEM_SERVO_FORCE, bad.area = 0.0, bad.gain = 1e-3,
    bad.contact_stiffness = 0.0;
    adem_fixture *servo;
    ADEM_OK_OR_FAIL(adem_fixture_servo_create(&servo, w, &bad));
    double v, p3[3];
    ADEM_ASSERT_FAILS(adem_fixture_servo_stress(servo, &v), ADEM_ERR_STATE, "no stress");
    adem_fixture *plane;
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&plane, w, &pd));
    ADEM_ASSERT_FAILS(adem_fixture_servo_stress(NULL, &v), ADEM_ERR_NULL, "servo");
    ADEM_ASSERT_FAILS(adem_fixture_servo_stress(plane, &v), ADEM_ERR_INVALID, "not a servo");
    ADEM_ASSERT_FAILS(adem_fixture_servo_force(servo, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_fixture_servo_force(plane, &v), ADEM_ERR_INVALID, "not a servo");
    ADEM_ASSERT_FAILS(adem_fixture_servo_target(NULL, &v), ADEM_ERR_NULL, "servo");
    ADEM_ASSERT_FAILS(adem_fixture_servo_target(servo, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_fixture_servo_set_target(servo, INFINITY), ADEM_ERR_INVALID,
                      "target = inf");
    ADEM_ASSERT_FAILS(adem_fixture_servo_set_target(plane, 1.0), ADEM_ERR_INVALID, "not a servo");
    ADEM_ASSERT_FAILS(adem_fixture_servo_position(servo, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_fixture_servo_position(plane, p3), ADEM_ERR_INVALID, "not a servo");
    ADEM_ASSERT_FAILS(adem_fixture_servo_displacement(servo, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_fixture_servo_displacement(NULL, &v), ADEM_ERR_NULL, "servo");
    adem_fixture *wf = plane;
    ADEM_ASSERT_FAILS(adem_fixture_servo_wall(servo, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_fixture_servo_wall(plane, &wf), ADEM_ERR_INVALID, "not a servo");
    ck_assert_ptr_null(wf);
    ADEM_OK_OR_FAIL(adem_fixture_servo_target(servo, &v));
    ck_assert(v == bad.target);
    adem_fixture_servo_destroy(plane); /* not a servo: ignored */
    adem_fixture_servo_destroy(servo);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_creep_bad_input)
{
    adem_creep_test_def_init(NULL);
    adem_creep_result_free(NULL);
    adem_creep_calibration_free(NULL);
    adem_creep_test_def d, bad;
    adem_creep_test_def_init(&d);
    adem_creep_result res;
    adem_creep_calibration cal;
    ADEM_ASSERT_FAILS(adem_creep_test_run(NULL, &d, NULL, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, NULL, NULL, NULL), ADEM_ERR_NULL, "def");
    ck_assert_ptr_null(res.t);
    ADEM_ASSERT_FAILS(adem_creep_test_calibrate(NULL, &d, NULL, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_creep_test_calibrate(&cal, NULL, NULL, NULL), ADEM_ERR_NULL, "def");
    bad = d, bad.version = 1;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, NULL, NULL), ADEM_ERR_UNINIT, "_def_init");
    ADEM_ASSERT_FAILS(adem_creep_test_calibrate(&cal, &bad, NULL, NULL), ADEM_ERR_UNINIT,
                      "_def_init");
    /* a def of the layout before on_output (the shared version tag) */
    bad = d, bad.version = ADEM_DEF_VERSION;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, NULL, NULL), ADEM_ERR_UNINIT,
                      "version field 0x41440001, expected 0x43540002");
    static const double times_bad[3] = {1.0, 0.5, 2.0};
    static const double times_late[2] = {1.0, 4000.0};
#define BAD(field, value, needle)                                                                  \
    do {                                                                                           \
        bad = d;                                                                                   \
        bad.field = value;                                                                         \
        ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, NULL, NULL), ADEM_ERR_INVALID, needle);  \
        ADEM_ASSERT_FAILS(adem_creep_test_calibrate(&cal, &bad, NULL, NULL), ADEM_ERR_INVALID,     \
                          needle);                                                                 \
    } while (0)
    BAD(ball_radius, 0.0, "ball_radius = 0");
    BAD(diameter, -1.0, "diameter = -1");
    BAD(height, NAN, "height = nan");
    BAD(height, 3e-3, "too small");
    BAD(density, 0.0, "density = 0");
    BAD(stress, -1.0, "stress = -1");
    BAD(duration, 0.0, "duration = 0");
    BAD(macro.E1, 0.0, "macro.E1 = 0");
    BAD(macro.eta2, INFINITY, "macro.eta2 = inf");
    BAD(nu, 0.5, "nu = 0.5");
    BAD(micro.K_mn, 1.0, "micro.C_mn = 0"); /* a partly filled micro set */
    BAD(wall_model, (adem_creep_wall_model)9, "wall_model = 9");
    BAD(ramp_time, 1800.0, "ramp_time = 1800");
    BAD(lambda, 0.5, "lambda = 0.5");
    BAD(dt, -1.0, "dt = -1");
    BAD(safety, 0.0, "safety = 0");
    BAD(local_damping, 1.0, "local_damping = 1");
    BAD(bond_gap, 1e-3, "bond_gap = 0.001");
    BAD(n_output, 1, "n_output = 1");
    BAD(error_from, -1.0, "error_from = -1");
    BAD(threads, -2, "threads = -2");
    BAD(correction, (adem_creep_correction)4, "correction = 4");
    BAD(fit_iterations, -1, "fit_iterations = -1");
#undef BAD
    bad = d, bad.output_times = times_bad, bad.n_output = 3;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, NULL, NULL), ADEM_ERR_INVALID,
                      "output_times[1] = 0.5");
    bad = d, bad.output_times = times_late, bad.n_output = 2;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, NULL, NULL), ADEM_ERR_INVALID,
                      "output_times[1] = 4000");
    bad = d, bad.output_times = times_late, bad.n_output = 0;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, NULL, NULL), ADEM_ERR_INVALID,
                      "n_output = 0");
    /* a callback that stops the run */
    bad = d;
    bad.diameter = 0.006, bad.height = 0.006, bad.duration = 1.0, bad.lambda = 1e4;
    bad.error_from = 0.0;
    bad.threads = 1;
    ADEM_ASSERT_FAILS(adem_creep_test_run(&res, &bad, stop_progress, NULL), ADEM_ERR_CALLBACK,
                      "stopped");
    ck_assert_ptr_null(res.t);
}
END_TEST

Suite *analysis_suite(void); /* called by tests/runner.c through the generated suites.h */

Suite *analysis_suite(void)
{
    Suite *s = suite_create("analysis");
    struct {
        const char *name;
        const TTest *test;
        int timeout;
    } cases[] = {
        {"servo_single_ball", test_servo_single_ball, 60},
        {"servo_interval_speed_limit", test_servo_interval_speed_limit, 60},
        {"servo_lattice", test_servo_lattice, 120},
        {"creep_elastic_limit", test_creep_elastic_limit, 120},
        {"creep_correction", test_creep_correction, 300},
        {"creep_elastic_correction", test_creep_elastic_correction, 120},
        {"time_scaling", test_time_scaling, 300},
        {"creep_threads_identical", test_creep_threads_identical, 300},
        {"creep_output_callback", test_creep_output_callback, 120},
        {"fcc_bulk_modulus", test_fcc_bulk_modulus, 60},
        {"creep_size_factor", test_creep_size_factor, 120},
        {"creep_size_prediction", test_creep_size_prediction, 120},
        {"servo_bad_input", test_servo_bad_input, 30},
        {"creep_bad_input", test_creep_bad_input, 60},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        TCase *tc = tcase_create(cases[i].name);
        tcase_set_timeout(tc, cases[i].timeout);
        tcase_add_test(tc, cases[i].test);
        suite_add_tcase(s, tc);
    }
    return s;
}
