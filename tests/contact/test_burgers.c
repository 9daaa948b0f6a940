/* lib/contact/burgers.c: the Burger's contact law against closed-form viscoelastic responses
 * (creep, creep and recovery, relaxation, the documented limits), its tension and bond rules,
 * the engine path (a wall contact, a bonded sphere pair, bonds that outlive the Verlet skin),
 * and the validation of its inputs.
 *
 * Reference solutions. The law takes the force linear in time over each step; a force or a
 * displacement imposed "at t = 0" therefore enters as a ramp over the first step. The
 * references below are the exact responses of the Burger's model to that ramp-then-hold
 * history (they tend to the step responses as dt -> 0); against the step formulas themselves
 * the discrete response is the step response delayed by dt / 2, a first-order difference that
 * test_creep_normal measures and states. ADEM_TEST_VERBOSE=1 prints the measured errors. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "contact/burgers.h"
#include "contact/law.h"

Suite *burgers_suite(void);

static int verbose(void)
{
    const char *e = getenv("ADEM_TEST_VERBOSE");
    return e && *e && *e != '0';
}
#define REPORT(...)                                                                                \
    do {                                                                                           \
        if (verbose()) fprintf(stderr, __VA_ARGS__);                                               \
    } while (0)

/* ------------------------------------------------------------ closed-form references */

/* One branch of the model in public units (INFINITY allowed where the header allows it). */
typedef struct bg_ref {
    double km, cm, kk, ck;
} bg_ref;

static double inv_or0(double x) { return isinf(x) ? 0.0 : 1.0 / x; }

static bg_ref ref_normal(const adem_burgers_def *d)
{
    return (bg_ref){d->K_mn, d->C_mn, d->K_kn, d->C_kn};
}

static bg_ref ref_shear(const adem_burgers_def *d)
{
    return (bg_ref){d->K_ms, d->C_ms, d->K_ks, d->C_ks};
}

/* Creep under a constant force F0 applied as a step at t = 0 (DESIGN.md section 5). */
static double creep_step(const bg_ref *p, double F0, double t)
{
    double ik = inv_or0(p->kk), tau = isinf(p->kk) ? 0.0 : p->ck / p->kk;
    double kel = tau > 0.0 ? -expm1(-t / tau) : 1.0;
    return F0 * (inv_or0(p->km) + t * inv_or0(p->cm) + ik * kel);
}

/* Displacement under a force ramped from 0 to F0 over [0, T] and then held: the integral
 * (F0 / T) int_{max(0, t-T)}^{t} J(s) ds of the creep compliance J, written without the
 * cancellations of a difference of integrals. */
static double creep_rh(const bg_ref *p, double F0, double T, double t)
{
    if (t <= 0.0) return 0.0;
    double im = inv_or0(p->km), idm = inv_or0(p->cm), ik = inv_or0(p->kk);
    double tau = isinf(p->kk) ? 0.0 : p->ck / p->kk;
    double u;
    if (t >= T) {
        /* Kelvin: 1 - (tau/T) e^{-t/tau} (e^{T/tau} - 1) */
        double kel = tau > 0.0 ? 1.0 - (tau / T) * exp((T - t) / tau) * -expm1(-T / tau) : 1.0;
        u = im + (2.0 * t - T) * 0.5 * idm + ik * kel;
    } else {
        double kel = tau > 0.0 ? t + tau * expm1(-t / tau) : t;
        u = (t * im + 0.5 * t * t * idm + ik * kel) / T;
    }
    return F0 * u;
}

/* Creep F0 on [0, t1], zero after, each change a ramp over one step dt (superposition). */
static double creep_recovery_ref(const bg_ref *p, double F0, double dt, double t1, double t)
{
    return creep_rh(p, F0, dt, t) - creep_rh(p, F0, dt, t - t1);
}

/* Under a prescribed displacement u(t) the model is the linear system x' = M x + b u' in
 * x = (F, u_k):  F' = -K_m (1/C_m + 1/C_k) F + (K_m K_k / C_k) u_k + K_m u',
 *                u_k' = F / C_k - (K_k / C_k) u_k.
 * Functions of the 2 x 2 matrix M come from its two real eigenvalues (the discriminant is
 * (a - d)^2 + 4 b c with b c > 0, so they are distinct): f(M) = (f(l1)(M - l2) - f(l2)(M - l1))
 * / (l1 - l2). This needs finite K_k and C_k > 0 (C_m may be INFINITY). */
typedef struct m2 {
    double a, b, c, d;
} m2;

static m2 ref_matrix(const bg_ref *p, double *l1, double *l2)
{
    double ick = 1.0 / p->ck, icm = inv_or0(p->cm);
    m2 M = {-p->km * (icm + ick), p->km * p->kk * ick, ick, -p->kk * ick};
    double tr = M.a + M.d, det = M.a * M.d - M.b * M.c;
    double disc = (M.a - M.d) * (M.a - M.d) + 4.0 * M.b * M.c;
    ck_assert_msg(disc > 0.0, "reference: eigenvalues of the Burger's matrix must be distinct");
    *l1 = 0.5 * (tr - sqrt(disc)); /* the larger magnitude (tr < 0) */
    *l2 = det / *l1;               /* without cancellation; 0 when C_m = INFINITY */
    return M;
}

/* y = f(M) x for eigenvalue values f1 = f(l1), f2 = f(l2). */
static void m2_apply(const m2 *M, double l1, double l2, double f1, double f2, const double *x,
                     double *y)
{
    double s = 1.0 / (l1 - l2);
    double y0 = f1 * ((M->a - l2) * x[0] + M->b * x[1]) - f2 * ((M->a - l1) * x[0] + M->b * x[1]);
    double y1 = f1 * (M->c * x[0] + (M->d - l2) * x[1]) - f2 * (M->c * x[0] + (M->d - l1) * x[1]);
    y[0] = y0 * s, y[1] = y1 * s;
}

static double g_expm1(double l, double s) { return l == 0.0 ? s : expm1(l * s) / l; }

/* Force under the displacement u = rate * min(t, t1) (ramp, then hold): x(s) = g(M) b rate
 * with g(l) = (e^{l s} - 1) / l for s = min(t, t1), then x(t) = e^{M (t - t1)} x(t1). */
static double relax_rh(const bg_ref *p, double rate, double t1, double t)
{
    if (t <= 0.0) return 0.0;
    double l1, l2;
    m2 M = ref_matrix(p, &l1, &l2);
    double s = t < t1 ? t : t1;
    double b[2] = {p->km * rate, 0.0}, x[2], y[2];
    m2_apply(&M, l1, l2, g_expm1(l1, s), g_expm1(l2, s), b, x);
    if (t <= t1) return x[0];
    m2_apply(&M, l1, l2, exp(l1 * (t - t1)), exp(l2 * (t - t1)), x, y);
    return y[0];
}

/* Force after a step displacement u0 at t = 0 (the relaxation modulus times u0). */
static double relax_step(const bg_ref *p, double u0, double t)
{
    double l1, l2;
    m2 M = ref_matrix(p, &l1, &l2);
    double x0[2] = {p->km * u0, 0.0}, y[2];
    m2_apply(&M, l1, l2, exp(l1 * t), exp(l2 * t), x0, y);
    return y[0];
}

/* ------------------------------------------------------------ the law driver */

enum { ST_MAX = 32 };
enum { DISP = 0, FORCE = 1 };

/* One contact, side 1 below, n = +z; side 2 is displaced along +x for shear. */
typedef struct drv {
    adem_contact_model *m;
    adem_burgers_def def;
    double st[ST_MAX];
    double dt;
    double delta;  /* overlap, m */
    double us;     /* accumulated shear displacement of side 2 along x, m */
    double fn, fs; /* last reported normal force (+ = compression) and shear force, N */
    double fy;     /* the y component of the force (must stay 0) */
    double fscale; /* force scale of the loading, N (sizes the probes of the solve) */
} drv;

static void drv_open(drv *d, const adem_burgers_def *def, double dt, double fscale)
{
    memset(d, 0, sizeof *d);
    d->def = *def;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&d->m, def));
    ck_assert_int_eq(adem_contact_model_law(d->m), ADEM_LAW_BURGERS);
    ck_assert_ptr_eq(d->m->ops, &adem_burgers_ops);
    ck_assert_uint_le(adem_burgers_ops.state_size, ST_MAX);
    d->dt = dt;
    d->fscale = fscale;
}

static void drv_close(drv *d)
{
    adem_contact_model_destroy(d->m);
    d->m = NULL;
}

/* Makes the (fresh) contact a bond at the present overlap. */
static void drv_bond(drv *d) { adem_burgers_ops.bond(d->m->params, d->st, d->delta); }
static int drv_bond_state(const drv *d) { return adem_burgers_ops.bond_state(d->st); }

/* Advances state `st` by one step with overlap increment dn and shear increment ds. */
static void law_eval(const drv *d, double *st, double dn, double ds, double *fn, double *fs,
                     double *fy)
{
    contact_geom g;
    memset(&g, 0, sizeof g);
    g.n[2] = 1.0;
    g.delta = d->delta + dn;
    g.vr[0] = ds / d->dt;
    g.vr[2] = -dn / d->dt; /* the overlap grows when side 2 moves towards side 1 */
    g.r1 = g.r2 = 1e-3;
    g.inv_m1 = g.inv_m2 = 1.0;
    g.pc = NAN; /* no kept pair constant */
    contact_ctx ctx = {.dt = d->dt, .update = 1};
    contact_out o;
    adem_burgers_ops.single(d->m->params, &g, st, &ctx, &o);
    *fn = o.force[2];  /* force on side 2 along n: > 0 pushes the sides apart */
    *fs = -o.force[0]; /* the shear force resists the displacement of side 2 */
    if (fy) *fy = o.force[1];
}

static void drv_step(drv *d, double dn, double ds)
{
    law_eval(d, d->st, dn, ds, &d->fn, &d->fs, &d->fy);
    d->delta += dn;
    d->us += ds;
}

static double probe(const drv *d, double k) { return isinf(k) ? 1e-6 : d->fscale / k; }

/* One step in which each direction is either displacement-driven (DISP: x = increment) or
 * force-driven (FORCE: x = the force wanted at the end of the step). The update is affine in
 * each increment, so two evaluations on copies of the state give the increment that hits the
 * force exactly: first the normal one, then, with it, the shear one (the Coulomb cap of the
 * shear probe depends on the normal force of the step). The real step then checks it. */
static double solve_inc(const drv *d, int shear, double target, double bn, double bs, double h)
{
    double tmp[ST_MAX], an, as, pn, ps;
    memcpy(tmp, d->st, sizeof tmp);
    law_eval(d, tmp, bn, bs, &an, &as, NULL);
    memcpy(tmp, d->st, sizeof tmp);
    law_eval(d, tmp, bn + (shear ? 0.0 : h), bs + (shear ? h : 0.0), &pn, &ps, NULL);
    double a = shear ? as : an, p = shear ? ps : pn;
    return h * (target - a) / (p - a);
}

static void drv_mixed(drv *d, int mn, double xn, int ms, double xs)
{
    double dn = mn == DISP ? xn : 0.0, ds = ms == DISP ? xs : 0.0;
    if (mn == FORCE) dn += solve_inc(d, 0, xn, dn, ds, probe(d, d->def.K_mn));
    if (ms == FORCE) ds += solve_inc(d, 1, xs, dn, ds, probe(d, d->def.K_ms));
    drv_step(d, dn, ds);
    /* 1e-9 of the force scale: the solve is exact up to rounding of the two evaluations; a
     * miss means the update was not affine (a clip or cap was active) */
    if (mn == FORCE)
        ck_assert_msg(fabs(d->fn - xn) <= 1e-9 * d->fscale, "normal force %.15g missed %.15g",
                      d->fn, xn);
    if (ms == FORCE)
        ck_assert_msg(fabs(d->fs - xs) <= 1e-9 * d->fscale, "shear force %.15g missed %.15g", d->fs,
                      xs);
}

/* Parameters of the law tests: time scales of 1-2 s, so that 4 s of creep is a few thousand
 * steps at the fine step. */
static void law_def(adem_burgers_def *d, adem_kelvin_update ku)
{
    adem_burgers_def_init(d);
    d->K_mn = 1e5, d->C_mn = 2e5, d->K_kn = 5e4, d->C_kn = 5e4; /* tau_m 2 s, tau_k 1 s */
    d->K_ms = 4e4, d->C_ms = 1e5, d->K_ks = 2e4, d->C_ks = 3e4; /* tau_m 2.5 s, tau_k 1.5 s */
    d->kelvin_update = ku;
}

static double ratio_order(double coarse, double fine) { return log2(coarse / fine); }

/* ------------------------------------------------------------ 1a. normal creep */

typedef struct creep_res {
    double err;      /* max over steps of |u - u_ref| / u_ref, ramp-then-hold reference */
    double err_step; /* |u - u_step| / u_step at the end, step reference */
    double shift;    /* |u - u_step(t - dt/2)| / u at the end */
} creep_res;

/* Normal creep of an unbonded contact held at F0 (compression), or shear creep (shear = 1)
 * of a bond (bonded = 1) or of an unbonded contact held in compression at Fn0 with
 * F0 = Fn0 / 5 < mu Fn0 = Fn0 / 2. */
static creep_res run_creep(const adem_burgers_def *def, double dt, double tend, int shear,
                           int bonded)
{
    const double F0 = 1.0;
    drv d;
    drv_open(&d, def, dt, F0);
    if (bonded) drv_bond(&d);
    bg_ref p = shear ? ref_shear(def) : ref_normal(def);
    long n = lround(tend / dt);
    creep_res r = {0, 0, 0};
    for (long k = 1; k <= n; ++k) {
        if (!shear)
            drv_mixed(&d, FORCE, F0, DISP, 0.0);
        else if (bonded)
            drv_mixed(&d, DISP, 0.0, FORCE, F0);
        else
            drv_mixed(&d, FORCE, 5.0 * F0, FORCE, F0);
        double t = k * dt, u = shear ? d.us : d.delta;
        double want = creep_rh(&p, F0, dt, t);
        double e = fabs(u - want) / want;
        if (e > r.err) r.err = e;
        if (k == n) {
            double us = creep_step(&p, F0, t);
            r.err_step = fabs(u - us) / us;
            r.shift = fabs(u - creep_step(&p, F0, t - 0.5 * dt)) / u;
        }
        ck_assert(d.fy == 0.0);
    }
    if (bonded) ck_assert_int_eq(drv_bond_state(&d), 1);
    drv_close(&d);
    return r;
}

START_TEST(test_creep_normal)
{
    adem_burgers_def def;
    const double tend = 4.0;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    creep_res c[3];
    for (int q = 0; q < 3; ++q)
        c[q] = run_creep(&def, 0.04 / (1 << q), tend, 0, 0);
    double o1 = ratio_order(c[0].err, c[1].err), o2 = ratio_order(c[1].err, c[2].err);
    creep_res fine = run_creep(&def, 1e-3, tend, 0, 0);
    REPORT("creep normal trapezoid: err %.3e %.3e %.3e (dt 0.04/0.02/0.01) orders %.3f %.3f, "
           "fine dt 1e-3 %.3e; vs step formula %.3e %.3e %.3e (first order), vs step(t - dt/2) "
           "%.3e\n",
           c[0].err, c[1].err, c[2].err, o1, o2, fine.err, c[0].err_step, c[1].err_step,
           c[2].err_step, c[2].shift);
    /* trapezoidal rule: second order; 0.1 around 2 allows the higher-order terms at dt/tau
     * = 0.04 */
    ck_assert_msg(fabs(o1 - 2.0) < 0.1 && fabs(o2 - 2.0) < 0.1, "orders %g %g", o1, o2);
    /* the accuracy target at a fine step (dt / tau_k = 1e-3) */
    ck_assert_msg(fine.err < 1e-6, "fine-step creep error %g", fine.err);
    /* against the step formula the discrete creep is late by dt/2: first order in dt (the
     * ratio of successive errors is 2 within 5 %), and second order once shifted */
    double s1 = c[0].err_step / c[1].err_step, s2 = c[1].err_step / c[2].err_step;
    ck_assert_msg(fabs(s1 - 2.0) < 0.1 && fabs(s2 - 2.0) < 0.1, "step-formula ratios %g %g", s1,
                  s2);
    ck_assert_msg(c[2].shift < 0.05 * c[2].err_step, "shifted %g vs %g", c[2].shift, c[2].err_step);

    /* exponential Kelvin update: the Maxwell trapezoid is exact for a force linear over each
     * step and the exponential Kelvin update too, so the whole response is exact: what is
     * left is the rounding of 100 to 4000 steps (1e-11 leaves room for 1e5 ulps) */
    law_def(&def, ADEM_KELVIN_EXPONENTIAL);
    for (int q = 0; q < 3; ++q) {
        double dt = q == 2 ? 1e-3 : 0.04 / (1 << q);
        creep_res e = run_creep(&def, dt, tend, 0, 0);
        REPORT("creep normal exponential dt %g: err %.3e\n", dt, e.err);
        ck_assert_msg(e.err < 1e-11, "exponential creep error %g at dt %g", e.err, dt);
    }
}
END_TEST

/* ------------------------------------------------------------ 1b. shear creep */

START_TEST(test_creep_shear)
{
    adem_burgers_def def;
    const double tend = 4.0;
    for (int bonded = 1; bonded >= 0; --bonded) {
        law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
        creep_res c[3];
        for (int q = 0; q < 3; ++q)
            c[q] = run_creep(&def, 0.04 / (1 << q), tend, 1, bonded);
        double o1 = ratio_order(c[0].err, c[1].err), o2 = ratio_order(c[1].err, c[2].err);
        creep_res fine = run_creep(&def, 1e-3, tend, 1, bonded);
        law_def(&def, ADEM_KELVIN_EXPONENTIAL);
        creep_res ex = run_creep(&def, 0.04, tend, 1, bonded);
        REPORT("creep shear (%s): err %.3e %.3e %.3e orders %.3f %.3f fine %.3e exp %.3e\n",
               bonded ? "bond" : "compression", c[0].err, c[1].err, c[2].err, o1, o2, fine.err,
               ex.err);
        /* same tolerances and reasons as test_creep_normal */
        ck_assert_msg(fabs(o1 - 2.0) < 0.1 && fabs(o2 - 2.0) < 0.1, "orders %g %g", o1, o2);
        ck_assert_msg(fine.err < 1e-6, "fine-step shear creep error %g", fine.err);
        ck_assert_msg(ex.err < 1e-11, "exponential shear creep error %g", ex.err);
    }
}
END_TEST

/* ------------------------------------------------------------ 1c. creep and recovery */

static void run_recovery(const adem_burgers_def *def, double dt, double *err_u, double *err_rec)
{
    const double F0 = 1.0, t1 = 2.0, tend = 6.0;
    drv d;
    drv_open(&d, def, dt, F0);
    bg_ref p = ref_normal(def);
    long n1 = lround(t1 / dt), n = lround(tend / dt);
    double u1 = 0.0;
    *err_u = *err_rec = 0.0;
    for (long k = 1; k <= n; ++k) {
        drv_mixed(&d, FORCE, k <= n1 ? F0 : 0.0, DISP, 0.0);
        double t = k * dt, want = creep_recovery_ref(&p, F0, dt, t1, t);
        double e = fabs(d.delta - want) / want;
        if (e > *err_u) *err_u = e;
        if (k == n1) u1 = d.delta;
        if (k > n1) {
            double rec = u1 - d.delta, rec_want = creep_recovery_ref(&p, F0, dt, t1, t1) - want;
            double er = fabs(rec - rec_want) / rec_want;
            if (er > *err_rec) *err_rec = er;
        }
    }
    /* what stays is the Maxwell dashpot's set F0 t1 / C_m plus what the Kelvin element has not
     * yet recovered, (F0 / K_k)(1 - e^{-t1/tau_k}) e^{-(tend - t1)/tau_k} = 3 % of the set */
    double set = F0 * t1 / def->C_mn;
    ck_assert_msg(d.delta > set && d.delta < 1.05 * set, "left %g, permanent set %g", d.delta, set);
    drv_close(&d);
}

START_TEST(test_creep_recovery)
{
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    double eu[3], er[3], fu, fr;
    for (int q = 0; q < 3; ++q)
        run_recovery(&def, 0.04 / (1 << q), &eu[q], &er[q]);
    run_recovery(&def, 1e-3, &fu, &fr);
    double o1 = ratio_order(er[0], er[1]), o2 = ratio_order(er[1], er[2]);
    REPORT("recovery trapezoid: recovered-displacement err %.3e %.3e %.3e orders %.3f %.3f, "
           "displacement err %.3e %.3e %.3e; fine %.3e / %.3e\n",
           er[0], er[1], er[2], o1, o2, eu[0], eu[1], eu[2], fr, fu);
    ck_assert_msg(fabs(o1 - 2.0) < 0.1 && fabs(o2 - 2.0) < 0.1, "orders %g %g", o1, o2);
    ck_assert_msg(fu < 1e-6 && fr < 1e-6, "fine-step recovery errors %g %g", fu, fr);
    law_def(&def, ADEM_KELVIN_EXPONENTIAL);
    run_recovery(&def, 0.04, &fu, &fr);
    REPORT("recovery exponential dt 0.04: %.3e / %.3e\n", fr, fu);
    /* exact for piecewise-linear force; rounding only. The recovered displacement is a
     * difference of displacements of similar size, hence 1e-10 */
    ck_assert_msg(fu < 1e-11 && fr < 1e-10, "exponential recovery errors %g %g", fu, fr);
}
END_TEST

/* ------------------------------------------------------------ 1d. relaxation */

static void run_relax(const adem_burgers_def *def, double dt, int bonded, double *err,
                      double *err_step)
{
    const double u0 = 1e-5, tend = 4.0;
    drv d;
    drv_open(&d, def, dt, def->K_mn * u0);
    if (bonded) drv_bond(&d);
    bg_ref p = ref_normal(def);
    long n = lround(tend / dt);
    *err = 0.0;
    for (long k = 1; k <= n; ++k) {
        drv_step(&d, bonded ? -(k == 1) * u0 : (k == 1) * u0, 0.0);
        double t = k * dt, want = relax_rh(&p, u0 / dt, dt, t);
        double f = bonded ? -d.fn : d.fn; /* a bond pulled apart carries tension */
        double e = fabs(f - want) / want;
        if (e > *err) *err = e;
        if (k == n) *err_step = fabs(f - relax_step(&p, u0, t)) / f;
    }
    drv_close(&d);
}

START_TEST(test_relaxation)
{
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    /* sanity of the reference: F(0+) = K_m u0, and the ramp reference tends to it */
    bg_ref p = ref_normal(&def);
    ADEM_ASSERT_REL(relax_step(&p, 1e-5, 0.0), def.K_mn * 1e-5, 1e-14, "F(0+) = K_m u0");
    ADEM_ASSERT_REL(relax_rh(&p, 1e-5 / 1e-7, 1e-7, 2.0), relax_step(&p, 1e-5, 2.0), 1e-6,
                    "a ramp over 1e-7 s is a step within O(dt/tau)");
    for (int bonded = 0; bonded <= 1; ++bonded) {
        for (int ku = 0; ku <= 1; ++ku) {
            law_def(&def, ku ? ADEM_KELVIN_EXPONENTIAL : ADEM_KELVIN_TRAPEZOIDAL);
            double e[3], es[3], fine, fs;
            for (int q = 0; q < 3; ++q)
                run_relax(&def, 0.04 / (1 << q), bonded, &e[q], &es[q]);
            run_relax(&def, 1e-3, bonded, &fine, &fs);
            double o1 = ratio_order(e[0], e[1]), o2 = ratio_order(e[1], e[2]);
            REPORT("relaxation %s %s: err %.3e %.3e %.3e orders %.3f %.3f fine %.3e; vs step "
                   "solution %.3e %.3e %.3e fine %.3e\n",
                   bonded ? "bond (tension)" : "compression", ku ? "exponential" : "trapezoid",
                   e[0], e[1], e[2], o1, o2, fine, es[0], es[1], es[2], fs);
            /* displacement-driven: the force is not linear in time over a step, so neither
             * option is exact; both are second order */
            ck_assert_msg(fabs(o1 - 2.0) < 0.1 && fabs(o2 - 2.0) < 0.1, "orders %g %g", o1, o2);
            ck_assert_msg(fine < 1e-6, "fine-step relaxation error %g", fine);
        }
    }
}
END_TEST

/* ------------------------------------------------------------ 1e. limits */

static double creep_limit_err(const adem_burgers_def *def, double dt, double tend, double *umax)
{
    const double F0 = 1.0;
    drv d;
    drv_open(&d, def, dt, F0);
    bg_ref p = ref_normal(def);
    long n = lround(tend / dt);
    double err = 0.0;
    *umax = 0.0;
    for (long k = 1; k <= n; ++k) {
        drv_mixed(&d, FORCE, F0, DISP, 0.0);
        double want = creep_rh(&p, F0, dt, k * dt);
        double e = fabs(d.delta - want) / want;
        if (e > err) err = e;
        if (d.delta > *umax) *umax = d.delta;
    }
    drv_close(&d);
    return err;
}

START_TEST(test_limits)
{
    adem_burgers_def def;
    double umax, e;
    const double dt = 0.01, F0 = 1.0;
    for (int ku = 0; ku <= 1; ++ku) {
        adem_kelvin_update kv = ku ? ADEM_KELVIN_EXPONENTIAL : ADEM_KELVIN_TRAPEZOIDAL;
        const char *kn = ku ? "exponential" : "trapezoid";

        /* C_k = 0: the Kelvin element is a plain spring; springs and the Maxwell trapezoid are
         * exact for a force linear over each step: rounding only (1e-12) */
        law_def(&def, kv);
        def.C_kn = 0.0;
        e = creep_limit_err(&def, dt, 4.0, &umax);
        REPORT("limit C_k = 0 (%s): err %.3e\n", kn, e);
        ck_assert_msg(e < 1e-12, "C_k = 0 creep error %g", e);
        {
            /* instantaneous compliance 1/K_m + 1/K_k (+ the dashpot's dt/(2 C_m) of the ramp) */
            drv d;
            drv_open(&d, &def, dt, F0);
            drv_mixed(&d, FORCE, F0, DISP, 0.0);
            ADEM_ASSERT_REL(d.delta, F0 * (1 / def.K_mn + 1 / def.K_kn + 0.5 * dt / def.C_mn),
                            1e-14, "C_k = 0: springs in series and half a step of flow");
            drv_close(&d);
        }
        /* C_k -> 0 is continuous: C_k = 1e-9 K_k dt differs from C_k = 0 by O(C_k / (K_k dt)) */
        {
            law_def(&def, kv);
            def.C_kn = 1e-9 * def.K_kn * dt;
            drv a, b;
            drv_open(&a, &def, dt, F0);
            def.C_kn = 0.0;
            drv_open(&b, &def, dt, F0);
            double worst = 0.0;
            for (int k = 0; k < 400; ++k) {
                drv_mixed(&a, FORCE, F0, DISP, 0.0);
                drv_mixed(&b, FORCE, F0, DISP, 0.0);
                double r = fabs(a.delta - b.delta) / b.delta;
                if (r > worst) worst = r;
            }
            REPORT("limit C_k -> 0 (%s): |u(1e-9) - u(0)| / u = %.3e\n", kn, worst);
            ck_assert_msg(worst < 1e-8, "C_k -> 0 is not continuous: %g", worst);
            drv_close(&a), drv_close(&b);
        }

        /* K_k = INFINITY: Maxwell alone, u = F0/K_m + F0 (t - dt/2)/C_m exactly */
        law_def(&def, kv);
        def.K_kn = INFINITY;
        e = creep_limit_err(&def, dt, 4.0, &umax);
        REPORT("limit K_k = inf (%s): err %.3e\n", kn, e);
        ck_assert_msg(e < 1e-12, "Maxwell creep error %g", e);

        /* C_m = INFINITY: standard linear solid; u -> F0 (1/K_m + 1/K_k) from below */
        law_def(&def, kv);
        def.C_mn = INFINITY;
        e = creep_limit_err(&def, 1e-3, 12.0, &umax);
        double uinf = F0 * (1 / def.K_mn + 1 / def.K_kn);
        REPORT("limit C_m = inf (%s): err %.3e, u_max / u_inf - 1 = %.3e\n", kn, e,
               umax / uinf - 1);
        /* trapezoid: the fine-step accuracy target; exponential: exact (rounding) */
        ck_assert_msg(e < (ku ? 1e-11 : 1e-6), "standard linear solid creep error %g", e);
        ck_assert_msg(umax <= uinf * (1 + 1e-12), "SLS creep overshoots its asymptote");
        /* 12 tau_k: e^-12 = 6e-6 of the Kelvin part is left */
        ck_assert_msg(umax >= uinf * (1 - 1e-5), "SLS creep %g far from %g", umax, uinf);

        /* elastic: C_m = K_k = INFINITY: F = K_m u for any history (rounding, 1e-13) */
        law_def(&def, kv);
        def.C_mn = INFINITY, def.K_kn = INFINITY, def.C_ms = INFINITY, def.K_ks = INFINITY;
        {
            drv d;
            drv_open(&d, &def, dt, 1.0);
            drv_bond(&d); /* shear is then uncapped */
            uint32_t s = 12345u;
            for (int k = 0; k < 500; ++k) {
                s = s * 1664525u + 1013904223u;
                double r1 = (double)(s >> 8) / 16777216.0 - 0.5;
                s = s * 1664525u + 1013904223u;
                double r2 = (double)(s >> 8) / 16777216.0 - 0.5;
                drv_step(&d, 1e-6 * r1 + (d.delta < 1e-6 ? 1e-6 : 0.0), 1e-6 * r2);
                ADEM_ASSERT_REL(d.fn, def.K_mn * d.delta, 1e-12, "elastic normal limit");
                ADEM_ASSERT_REL(d.fs, def.K_ms * d.us, 1e-9, "elastic shear limit");
            }
            drv_close(&d);
        }
    }
}
END_TEST

/* C_k = 0 must stay a plain spring after a Coulomb slip: a slip caps F_s and leaves u_ks,
 * and the trapezoidal Kelvin update with C_k = 0 (E = -1) would carry that mismatch forever
 * as a force alternating from step to step. Here the shear branch is two springs in series
 * (C_ms = INFINITY, C_ks = 0), the normal branch elastic, so after the slip the force must be
 * constant while the displacement is held. With K_ks > K_ms the trapezoidal mismatch changes
 * sign every step and pulls the force below the cap. */
START_TEST(test_plain_kelvin_after_slip)
{
    for (int ku = 0; ku <= 1; ++ku) {
        adem_burgers_def def;
        law_def(&def, ku ? ADEM_KELVIN_EXPONENTIAL : ADEM_KELVIN_TRAPEZOIDAL);
        def.C_mn = INFINITY, def.K_kn = INFINITY;
        def.C_ms = INFINITY, def.C_ks = 0.0, def.K_ks = 2.5 * def.K_ms;
        def.friction = 0.5;
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        drv_step(&d, 1e-5, 0.0); /* F_n = 1 N, cap 0.5 N */
        double ks = 1.0 / (1.0 / def.K_ms + 1.0 / def.K_ks);
        for (int k = 0; k < 10; ++k)
            drv_step(&d, 0.0, 0.2 / ks); /* slides past 0.5 N */
        ADEM_ASSERT_REL(d.fs, 0.5, 1e-14, "sliding at the Coulomb cap");
        double f0 = 0.0, worst = 0.0;
        for (int k = 0; k < 20; ++k) {
            drv_step(&d, 0.0, 0.0);
            if (k == 0) f0 = d.fs;
            double r = fabs(d.fs - f0);
            if (r > worst) worst = r;
        }
        REPORT("plain Kelvin spring after a slip (%s): F_s %.6g, max step-to-step change %.3e\n",
               ku ? "exponential" : "trapezoid", f0, worst);
        /* elastic springs held still: the force may not change (rounding, 1e-12 N) */
        ck_assert_msg(worst < 1e-12, "held force changes by %g N after a slip", worst);
        ck_assert_msg(d.fs <= 0.5 * (1 + 1e-14), "cap exceeded");
        drv_close(&d);
    }
}
END_TEST

/* ------------------------------------------------------------ 1f. tension rules */

START_TEST(test_unbonded_compression_only)
{
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    drv d, fresh;
    drv_open(&d, &def, 0.01, 1.0);
    /* compress, then pull back quickly while still overlapping: the viscous memory makes the
     * internal normal force negative; the reported force must be clipped at 0, and the shear
     * force with it */
    for (int k = 0; k < 50; ++k)
        drv_step(&d, 2e-7, 1e-7);
    ck_assert(d.fn > 0.0 && d.fs > 0.0);
    int clipped = 0;
    for (int k = 0; k < 50 && d.delta > 2e-7; ++k) {
        drv_step(&d, -1.5e-7, 0.0);
        ck_assert_msg(d.fn >= 0.0, "an unbonded contact pulls: F_n = %g", d.fn);
        if (d.fn == 0.0) {
            ++clipped;
            ck_assert_msg(d.fs == 0.0, "shear force %g with no normal force", d.fs);
        }
        ck_assert_msg(fabs(d.fs) <= def.friction * d.fn * (1 + 1e-14), "Coulomb cap");
    }
    ck_assert_msg(clipped > 0, "the unloading never reached tension: the test proves nothing");
    ck_assert(d.delta > 0.0);
    /* apart: no force, and the contact is forgotten: a new touch behaves as a fresh one */
    drv_step(&d, -d.delta - 1e-7, 0.0);
    ck_assert(d.fn == 0.0 && d.fs == 0.0 && d.fy == 0.0);
    drv_step(&d, 1e-7 + 3e-7, 1e-7);
    drv_open(&fresh, &def, 0.01, 1.0);
    drv_step(&fresh, d.delta, 1e-7); /* the same overlap, bit for bit */
    ck_assert_msg(d.fn == fresh.fn && d.fs == fresh.fs,
                  "re-contact F = (%g, %g), fresh contact (%g, %g): history survived separation",
                  d.fn, d.fs, fresh.fn, fresh.fs);
    ck_assert_int_eq(drv_bond_state(&d), 0);
    drv_close(&d), drv_close(&fresh);
}
END_TEST

START_TEST(test_bond_tension_and_strength)
{
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    /* a bond carries tension: by linearity pulling mirrors pushing exactly (sign only) */
    {
        drv a, b;
        drv_open(&a, &def, 0.01, 1.0);
        drv_open(&b, &def, 0.01, 1.0);
        drv_bond(&a), drv_bond(&b);
        for (int k = 0; k < 100; ++k) {
            drv_step(&a, 1e-7, 3e-8);
            drv_step(&b, -1e-7, -3e-8);
            ck_assert_msg(b.fn == -a.fn && b.fs == -a.fs, "bond tension %g vs compression %g", b.fn,
                          a.fn);
        }
        ck_assert(b.fn < 0.0 && b.delta < 0.0);
        ck_assert_int_eq(drv_bond_state(&b), 1);
        drv_close(&a), drv_close(&b);
    }
    /* tensile strength: intact while the tension is at most S; the first step above S breaks
     * the bond and reports no force; then compression only */
    {
        const double S = 0.3;
        def.tensile_strength = S;
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        drv_bond(&d);
        int broke = 0;
        double max_t = 0.0;
        for (int k = 0; k < 1000 && !broke; ++k) {
            drv_step(&d, -2e-8, 0.0);
            if (drv_bond_state(&d) == 2) {
                broke = 1;
                ck_assert_msg(d.fn == 0.0, "a bond broken in tension still pulls %g", d.fn);
            } else {
                ck_assert_int_eq(drv_bond_state(&d), 1);
                if (-d.fn > max_t) max_t = -d.fn;
            }
        }
        ck_assert_msg(broke, "a tension above the strength did not break the bond");
        /* the last intact step was within one increment (K_m 2e-8 = 2e-3 N) of S */
        ck_assert_msg(max_t <= S && max_t > S - 3e-3, "largest intact tension %g", max_t);
        drv_step(&d, -1e-7, 0.0);
        ck_assert(d.fn == 0.0);
        ck_assert_int_eq(drv_bond_state(&d), 2);
        /* pushed back into contact: compression works, tension does not */
        drv_step(&d, -d.delta + 2e-7, 0.0);
        ck_assert_msg(d.fn > 0.0, "a broken bond does not act in compression");
        drv_step(&d, -1.9e-7, 0.0);
        ck_assert(d.fn >= 0.0);
        drv_close(&d);
        def.tensile_strength = 0.0;
    }
    /* shear strength: breaks on |F_s| > S_s; then the Coulomb cap of an unbonded contact */
    {
        const double Ss = 0.2;
        def.shear_strength = Ss;
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        drv_bond(&d);
        drv_step(&d, 2e-6, 0.0); /* F_n ~ 0.2 N: cap mu F_n ~ 0.1 N < S_s */
        int k = 0;
        while (drv_bond_state(&d) == 1 && k++ < 1000) {
            ck_assert(d.fs <= Ss);
            drv_step(&d, 0.0, 1e-7);
        }
        ck_assert_int_eq(drv_bond_state(&d), 2);
        ck_assert_msg(d.fs <= def.friction * d.fn * (1 + 1e-14),
                      "after a shear break F_s = %g > mu F_n = %g", d.fs, def.friction * d.fn);
        drv_step(&d, 0.0, 1e-7);
        ADEM_ASSERT_REL(d.fs, def.friction * d.fn, 1e-14, "sliding at mu F_n after the break");
        drv_close(&d);
        def.shear_strength = 0.0;
    }
}
END_TEST

START_TEST(test_tension_modes)
{
    adem_burgers_def def;
    /* ALL: a contact that has touched pulls when its spheres separate */
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    def.tension_mode = ADEM_TENSION_ALL;
    {
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        drv_step(&d, 1e-6, 0.0);
        ck_assert(d.fn > 0.0);
        drv_step(&d, -3e-6, 0.0);
        ck_assert_msg(d.fn < 0.0, "ALL: a separated contact should pull, F_n = %g", d.fn);
        ck_assert_int_eq(drv_bond_state(&d), 0);
        drv_close(&d);
    }
    /* ALL: a pair that never touched (a neighbour at a gap) is no contact: no force */
    {
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        d.delta = -1e-6; /* in the list at a gap of 1 um */
        drv_step(&d, 0.0, 0.0);
        ck_assert_msg(d.fn == 0.0, "ALL: a pair that never touched pulls with %g N", d.fn);
        drv_step(&d, 0.5e-6, 0.0);
        ck_assert_msg(d.fn == 0.0, "ALL: a pair that never touched pulls with %g N", d.fn);
        drv_step(&d, 1e-6, 0.0); /* now 0.5 um overlap: a fresh contact */
        drv fresh;
        drv_open(&fresh, &def, 0.01, 1.0);
        drv_step(&fresh, d.delta, 0.0);
        ck_assert_msg(d.fn == fresh.fn, "ALL: first touch F %g, fresh contact %g", d.fn, fresh.fn);
        drv_close(&d), drv_close(&fresh);
    }
    /* NONE: even a bond acts in compression only */
    def.tension_mode = ADEM_TENSION_NONE;
    {
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        drv_bond(&d);
        drv_step(&d, -1e-6, 0.0);
        ck_assert_msg(d.fn == 0.0 && d.fs == 0.0, "NONE: a bond pulls %g", d.fn);
        ck_assert_int_eq(drv_bond_state(&d), 1);
        drv_step(&d, 3e-6, 0.0);
        ck_assert(d.fn > 0.0);
        drv_close(&d);
    }
    /* BONDED (default): the same unbonded history gives no tension */
    def.tension_mode = ADEM_TENSION_BONDED;
    {
        drv d;
        drv_open(&d, &def, 0.01, 1.0);
        drv_step(&d, 1e-6, 0.0);
        drv_step(&d, -3e-6, 0.0);
        ck_assert(d.fn == 0.0);
        drv_close(&d);
    }
}
END_TEST

START_TEST(test_coulomb_cap)
{
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    def.friction = 0.3;
    drv d;
    drv_open(&d, &def, 0.01, 1.0);
    int slid = 0;
    for (int k = 0; k < 300; ++k) {
        drv_step(&d, k == 0 ? 1e-5 : 0.0, 2e-7);
        /* the cap is mu F_n of this step (1e-14: one rounding of the scaling) */
        ck_assert_msg(d.fs <= def.friction * d.fn * (1 + 1e-14), "|F_s| %g > mu F_n %g", d.fs,
                      def.friction * d.fn);
        slid += d.fs >= def.friction * d.fn * (1 - 1e-14);
    }
    ck_assert_msg(slid > 100, "the contact never slid: the cap was not tested");
    /* a bond is not capped */
    drv b;
    drv_open(&b, &def, 0.01, 1.0);
    drv_bond(&b);
    for (int k = 0; k < 300; ++k)
        drv_step(&b, k == 0 ? 1e-5 : 0.0, 2e-7);
    ck_assert_msg(b.fs > 2.0 * def.friction * b.fn, "bond shear %g capped at %g", b.fs,
                  def.friction * b.fn);
    drv_close(&d), drv_close(&b);
}
END_TEST

/* ------------------------------------------------------------ 2. engine level */

static adem_world *mk_world(double skin)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[0] = wd.gravity[1] = wd.gravity[2] = 0.0;
    wd.skin = skin;
    wd.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    return w;
}

static int32_t mk_material(adem_world *w, double density)
{
    adem_material_def md;
    adem_material_def_init(&md);
    md.density = density;
    int32_t id = -1;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &id));
    return id;
}

static adem_integrator *mk_integrator(adem_world *w, double dt)
{
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = dt;
    adem_integrator *it = NULL;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    return it;
}

static void set_model(adem_world *w, int32_t a, int32_t b, const adem_burgers_def *def)
{
    adem_contact_model *m = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&m, def));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, a, b, m));
    adem_contact_model_destroy(m); /* the world keeps a copy */
}

/* 2a. a plane wall pressed into a fixed ball at v for t1, then held */
typedef struct wall_run {
    adem_fixture *fx;
    bg_ref p;
    double v, dt;
    int64_t n1;
    double err;
    int64_t steps_in_contact;
} wall_run;

static int wall_cb(adem_world *w, int64_t step, double time, void *user)
{
    (void)w, (void)time;
    wall_run *r = user;
    double f[3];
    ADEM_OK_OR_FAIL(adem_fixture_wall_force(r->fx, 0, f));
    double t = step * r->dt, want = relax_rh(&r->p, r->v, r->n1 * r->dt, t);
    double e = fabs(-f[2] - want) / want; /* the ball pushes the wall down */
    if (e > r->err) r->err = e;
    r->steps_in_contact += -f[2] > 0.0;
    if (step == r->n1) {
        const double zero[3] = {0, 0, 0};
        ADEM_OK_OR_FAIL(adem_fixture_set_velocity(r->fx, zero));
    }
    return 0;
}

static double run_wall(const adem_burgers_def *def, double dt)
{
    const double R = 1e-3, v = 1e-5, t1 = 1.0, tend = 3.0;
    adem_world *w = mk_world(0.0);
    int32_t mb = mk_material(w, 2650.0), mw = mk_material(w, 2650.0);
    set_model(w, mb, mw, def);
    int64_t id = -1;
    const double pos[3] = {0.5, 0.5, R};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, mb, pos, R, &id));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, id, 1));
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.point[0] = 0.5, pd.point[1] = 0.5, pd.point[2] = 0.0; /* touching at t = 0 */
    pd.velocity[2] = v;
    pd.material = mw;
    wall_run r = {.v = v, .dt = dt, .n1 = lround(t1 / dt), .p = ref_normal(def)};
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&r.fx, w, &pd));
    adem_integrator *it = mk_integrator(w, dt);
    int64_t n = lround(tend / dt);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, n, wall_cb, &r));
    ck_assert_int_eq(r.steps_in_contact, n);
    double x[3];
    ADEM_OK_OR_FAIL(adem_fixture_position(r.fx, 0, x));
    ADEM_ASSERT_REL(x[2], v * t1, 1e-12, "the wall stopped after t1 (rounding of the sum)");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    return r.err;
}

START_TEST(test_engine_wall_ramp_hold)
{
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    double e[3];
    for (int q = 0; q < 3; ++q)
        e[q] = run_wall(&def, 4e-3 / (1 << q));
    double fine = run_wall(&def, 2.5e-4);
    double o1 = ratio_order(e[0], e[1]), o2 = ratio_order(e[1], e[2]);
    law_def(&def, ADEM_KELVIN_EXPONENTIAL);
    double ex[2] = {run_wall(&def, 4e-3), run_wall(&def, 2e-3)};
    REPORT("engine wall ramp-hold trapezoid: err %.3e %.3e %.3e (dt 4e-3/2e-3/1e-3) orders "
           "%.3f %.3f, fine dt 2.5e-4 %.3e; exponential %.3e %.3e order %.3f\n",
           e[0], e[1], e[2], o1, o2, fine, ex[0], ex[1], ratio_order(ex[0], ex[1]));
    /* the displacement is exact, so only the law's second-order time discretisation is left */
    ck_assert_msg(fabs(o1 - 2.0) < 0.1 && fabs(o2 - 2.0) < 0.1, "orders %g %g", o1, o2);
    ck_assert_msg(fine < 1e-6, "fine-step wall force error %g", fine);
    ck_assert_msg(fabs(ratio_order(ex[0], ex[1]) - 2.0) < 0.15, "exponential order");
}
END_TEST

/* 2b. two bonded balls, one fixed, the other pulled by a force ramped to F0 over T_r */
typedef struct pull_run {
    int64_t id1, id2;
    double F0, Tr;
    adem_fixture *fx;
} pull_run;

static double ramp_force(const pull_run *r, double t)
{
    return r->F0 * (t < r->Tr ? t / r->Tr : 1.0);
}

static int pull_fn(adem_fixture *f, adem_world *w, double time, double dt, void *user)
{
    (void)f, (void)dt;
    const pull_run *r = user;
    const double F[3] = {ramp_force(r, time), 0, 0}; /* at the end of this step */
    return adem_world_set_external_force(w, r->id2, F, NULL) != ADEM_OK;
}

/* The exact dynamics of the ball on the bond: y = (u, u', F, u_k) with
 * m u'' = F_ext(t) - F and the Burger's element driven by u (RK4, a linear ODE). */
static void dyn_rhs(const bg_ref *p, double m, double fext, const double *y, double *dy)
{
    double uk_dot = (y[2] - p->kk * y[3]) / p->ck;
    dy[0] = y[1];
    dy[1] = (fext - y[2]) / m;
    dy[2] = p->km * (y[1] - y[2] * inv_or0(p->cm) - uk_dot);
    dy[3] = uk_dot;
}

static void dyn_step(const bg_ref *p, double m, const pull_run *r, double t, double h, double *y)
{
    double k1[4], k2[4], k3[4], k4[4], z[4];
    dyn_rhs(p, m, ramp_force(r, t), y, k1);
    for (int i = 0; i < 4; ++i)
        z[i] = y[i] + 0.5 * h * k1[i];
    dyn_rhs(p, m, ramp_force(r, t + 0.5 * h), z, k2);
    for (int i = 0; i < 4; ++i)
        z[i] = y[i] + 0.5 * h * k2[i];
    dyn_rhs(p, m, ramp_force(r, t + 0.5 * h), z, k3);
    for (int i = 0; i < 4; ++i)
        z[i] = y[i] + h * k3[i];
    dyn_rhs(p, m, ramp_force(r, t + h), z, k4);
    for (int i = 0; i < 4; ++i)
        y[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* Two balls along x at a gap gap0, the first fixed, bonded (the bond gap reaches gap0). */
static adem_world *pair_world(const adem_burgers_def *def, double R, double gap0, double skin,
                              int64_t *id1, int64_t *id2)
{
    adem_world *w = mk_world(skin);
    int32_t m = mk_material(w, 2650.0);
    set_model(w, m, m, def);
    const double p1[3] = {0.5, 0.5, 0.5}, p2[3] = {0.5 + 2 * R + gap0, 0.5, 0.5};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p1, R, id1));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p2, R, id2));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, *id1, 1));
    int64_t nb = 0;
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, m, m, 1.5 * gap0 + 1e-9, &nb));
    ck_assert_int_eq(nb, 1);
    int64_t a = -1, b = -1;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
    ck_assert_int_eq(a, 1);
    ck_assert_int_eq(b, 0);
    return w;
}

static double get_x(adem_world *w, int64_t id, adem_state_field f)
{
    double x[3];
    ADEM_OK_OR_FAIL(adem_world_get_state(w, f, id, 1, x, 3));
    return x[0];
}

START_TEST(test_engine_bond_creep)
{
    const double R = 1e-3, dt = 1e-6, tend = 0.04, tjudge = 0.02;
    adem_burgers_def def;
    adem_burgers_def_init(&def);
    /* light ball (m = 1.1e-5 kg, sqrt(m / K_m) = 1e-5 s) on slow dashpots (tau_m = 0.02 s,
     * tau_k = 0.01 s): the quasi-static inertial error m u'' / F0 ~ m / (K_k tau_k^2) ~ 1e-6.
     * The ramp over T_r = 5 ms (~75 periods) leaves an elastic oscillation of ~ 2 / (omega T_r)
     * = 4e-3 of F0 / K_m, damped at ~ K_m / (2 C_k) = 500 / s: gone by t = 20 ms. */
    def.K_mn = 1e5, def.C_mn = 2e3, def.K_kn = 1e4, def.C_kn = 100;
    def.tensile_strength = 2.0;
    pull_run r = {.F0 = 1.0, .Tr = 5e-3};
    adem_world *w = pair_world(&def, R, 0.0, 0.0, &r.id1, &r.id2);
    ADEM_OK_OR_FAIL(adem_fixture_user_create(&r.fx, w, pull_fn, &r));
    adem_integrator *it = mk_integrator(w, dt);
    double m = get_x(w, r.id2, ADEM_STATE_MASS), x0 = get_x(w, r.id2, ADEM_STATE_POSITION);
    bg_ref p = ref_normal(&def);
    double y[4] = {0, 0, 0, 0};
    const int sub = 4;
    double worst_qs = 0.0, worst_dyn = 0.0, worst_inertia = 0.0, worst_force = 0.0;
    int64_t n = lround(tend / dt);
    for (int64_t k = 1; k <= n; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
        for (int s = 0; s < sub; ++s)
            dyn_step(&p, m, &r, ((k - 1) * sub + s) * dt / sub, dt / sub, y);
        double t = k * dt;
        if (t < tjudge) continue;
        double u = get_x(w, r.id2, ADEM_STATE_POSITION) - x0;
        double uqs = creep_rh(&p, r.F0, r.Tr, t);
        double fb = get_x(w, r.id1, ADEM_STATE_FORCE); /* the bond pulls the fixed ball */
        double e_qs = fabs(u - uqs) / uqs, e_dyn = fabs(u - y[0]) / uqs;
        double e_in = fabs(y[0] - uqs) / uqs, e_f = fabs(fb - r.F0) / r.F0;
        if (e_qs > worst_qs) worst_qs = e_qs;
        if (e_dyn > worst_dyn) worst_dyn = e_dyn;
        if (e_in > worst_inertia) worst_inertia = e_in;
        if (e_f > worst_force) worst_force = e_f;
    }
    REPORT("engine bond creep (t >= %g s): |u - u_creep| / u %.3e; inertia (exact dynamics vs "
           "creep curve) %.3e; engine vs exact dynamics %.3e; |F_bond - F0| / F0 %.3e\n",
           tjudge, worst_qs, worst_inertia, worst_dyn, worst_force);
    /* the inertial error, from the exact dynamics of the ball on the bond, is of the size
     * estimated above (1e-5 allows the factor of the Kelvin compliance ratio) */
    ck_assert_msg(worst_inertia < 1e-5, "the inertial error %g is not small", worst_inertia);
    /* the engine's only other errors are the law's and Verlet's, O((dt / tau)^2) = 1e-8 for
     * the creep and (omega dt)^2 ~ 1e-2 of what is left of the oscillation: 1e-6 */
    ck_assert_msg(worst_dyn < 1e-6, "engine %g from the exact dynamics", worst_dyn);
    ck_assert_msg(worst_qs <= worst_inertia + 1e-6,
                  "engine %g from the creep curve, inertia explains %g", worst_qs, worst_inertia);
    int64_t a, b;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
    ck_assert_int_eq(a, 1);
    ck_assert_int_eq(b, 0);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

START_TEST(test_engine_bond_breaks)
{
    const double R = 1e-3, dt = 1e-6;
    adem_burgers_def def;
    adem_burgers_def_init(&def);
    def.K_mn = 1e5, def.C_mn = 2e3, def.K_kn = 5e4, def.C_kn = 500;
    def.tensile_strength = 0.5;
    pull_run r = {.F0 = 1.0, .Tr = 2e-3};
    adem_world *w = pair_world(&def, R, 0.0, 0.0, &r.id1, &r.id2);
    ADEM_OK_OR_FAIL(adem_fixture_user_create(&r.fx, w, pull_fn, &r));
    adem_integrator *it = mk_integrator(w, dt);
    int64_t broke_at = -1;
    double fmax = 0.0;
    for (int64_t k = 1; k <= 4000; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
        double fb = get_x(w, r.id1, ADEM_STATE_FORCE);
        int64_t a, b;
        ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
        if (broke_at < 0 && b == 1) broke_at = k;
        if (broke_at < 0) {
            ck_assert_int_eq(a, 1);
            if (fb > fmax) fmax = fb;
        } else {
            /* once broken it stays broken, counted, and the spheres are apart: no force */
            ck_assert_msg(a == 0 && b == 1, "step %lld: bonds intact %lld broken %lld",
                          (long long)k, (long long)a, (long long)b);
            ck_assert_msg(fb == 0.0, "step %lld: a broken bond pulls %g N", (long long)k, fb);
        }
    }
    ck_assert_msg(broke_at > 0, "the bond never broke");
    /* it held up to the strength: within the force increment of one step (F0 dt/T_r) */
    ck_assert_msg(fmax <= 0.5 && fmax > 0.5 - 2e-3, "largest bond force %g", fmax);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* Pulls bonded sphere id2 away from id1 along +x at v (kinematically: a fixed ball keeps its
 * velocity) for 1 s: the bond force follows the ramp response at every step, across the
 * rebuilds, until the gap exceeds min_gap. The spheres start at rest and unloaded. */
static void pull_apart(adem_world *w, int64_t id1, int64_t id2, const adem_burgers_def *def,
                       double gap0, double skin, double min_gap, const char *what)
{
    const double v = 5e-4, dt = 1e-3, tend = 1.0;
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, id1, 1));
    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, id2, 1));
    {
        /* at rest, a bond made at a gap carries nothing */
        adem_integrator *it0 = mk_integrator(w, dt);
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it0, 2, NULL, NULL));
        ck_assert_msg(get_x(w, id1, ADEM_STATE_FORCE) == 0.0, "%s: a bond made at a gap starts "
                      "loaded: %g N", what, get_x(w, id1, ADEM_STATE_FORCE));
        adem_integrator_destroy(it0);
    }
    const double x2 = get_x(w, id2, ADEM_STATE_POSITION);
    const double vel[3] = {v, 0, 0};
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, id2, 1, vel));
    adem_integrator *it = mk_integrator(w, dt);
    bg_ref p = ref_normal(def);
    adem_world_stats ws;
    ADEM_OK_OR_FAIL(adem_world_get_stats(w, &ws));
    int64_t rebuilds0 = ws.rebuilds, nreb = 0;
    double worst = 0.0, worst_reb = 0.0, f_prev = 0.0, df_prev = 0.0, jump = 0.0;
    int64_t n = lround(tend / dt);
    for (int64_t k = 1; k <= n; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
        ADEM_OK_OR_FAIL(adem_world_get_stats(w, &ws));
        /* (the pull is along +x from id1 to id2: the bond pulls id1 towards +x) */
        double f = get_x(w, id1, ADEM_STATE_FORCE), want = relax_rh(&p, v, INFINITY, k * dt);
        double e = fabs(f - want) / want;
        if (e > worst) worst = e;
        double df = f - f_prev;
        if (ws.rebuilds != rebuilds0) {
            rebuilds0 = ws.rebuilds;
            if (k == 1) { /* the rebuild that set_state asked for */
                f_prev = f, df_prev = df;
                continue;
            }
            ++nreb;
            if (e > worst_reb) worst_reb = e;
            /* the increment across the rebuild against the previous one (smooth: O(dt)) */
            double j = fabs(df - df_prev) / fabs(df_prev);
            if (j > jump) jump = j;
        }
        f_prev = f, df_prev = df;
    }
    double gap = gap0 + get_x(w, id2, ADEM_STATE_POSITION) - x2;
    int64_t a, b;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
    REPORT("%s: gap %.3g skins, %lld rebuilds, force err %.3e (at rebuilds %.3e), relative "
           "change of the increment across rebuilds %.3e, pairs %lld\n",
           what, gap / skin, (long long)nreb, worst, worst_reb, jump,
           (long long)ws.neighbour_pairs);
    ck_assert_msg(gap > min_gap, "%s: the test did not go far enough (gap %g)", what, gap);
    ck_assert_msg(nreb >= 3, "%s: only %lld rebuilds", what, (long long)nreb);
    ck_assert_int_eq(ws.neighbour_pairs, 1);
    ck_assert_int_eq(a, 1);
    ck_assert_int_eq(b, 0);
    /* dt / tau = 1e-3: trapezoidal error ~1e-7; the force keeps to the closed form at every
     * step, so nothing was lost or reset at a rebuild */
    ck_assert_msg(worst < 1e-5, "%s: bond force error %g", what, worst);
    /* the force increment changes by O(dt/tau) = 1e-3 from step to step; 1e-2 across a
     * rebuild would be a jump */
    ck_assert_msg(jump < 1e-2, "%s: force increment jumps by %g across a rebuild", what, jump);
    adem_integrator_destroy(it);
}

/* 2c. a bond outlives the Verlet skin: made at a gap of half a skin (it starts unloaded
 * there), the spheres are pulled apart to 3 skins. */
START_TEST(test_engine_bond_beyond_skin)
{
    const double R = 1e-3, skin = 2e-4;
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    int64_t id1, id2;
    adem_world *w = pair_world(&def, R, 0.5 * skin, skin, &id1, &id2);
    pull_apart(w, id1, id2, &def, 0.5 * skin, skin, 2.9 * skin, "bond beyond skin");
    adem_world_destroy(w);
}
END_TEST

/* 2c'. adem_world_bonds_add bonds a pair already farther apart than the skin (3 skins: no
 * neighbour list holds it) at its distance, unloaded; pulled apart, it carries the ramp
 * response like any bond. And across a periodic boundary: the nearest image is bonded. Both
 * on a fresh world (the list's first build makes the bond) and on a world whose list is
 * built (the bond joins it at one more build). */
START_TEST(test_engine_bonds_add_far)
{
    const double R = 1e-3, skin = 2e-4, gap0 = 3 * skin;
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    for (int run = 0; run < 4; ++run) {
        const int periodic = run % 2, built = run / 2;
        adem_world_def wd;
        adem_world_def_init(&wd);
        wd.gravity[0] = wd.gravity[1] = wd.gravity[2] = 0.0;
        wd.skin = skin, wd.threads = 1;
        wd.periodic[0] = periodic;
        adem_world *w = NULL;
        ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
        int32_t m = mk_material(w, 2650.0);
        set_model(w, m, m, &def);
        /* periodic: id2 sits at the low end of x, id1 near the high end (domain 0 .. 1 m) */
        const double p1[3] = {periodic ? 1.0 - R - 0.5 * gap0 : 0.5, 0.5, 0.5};
        const double p2[3] = {periodic ? R + 0.5 * gap0 : 0.5 + 2 * R + gap0, 0.5, 0.5};
        int64_t id1, id2;
        ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p1, R, &id1));
        ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p2, R, &id2));
        if (built) {
            adem_integrator *it = mk_integrator(w, 1e-3);
            ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 1, NULL, NULL));
            adem_integrator_destroy(it);
        }
        const int64_t pair[2] = {1, 0}; /* sphere ids, either order */
        int64_t nb = -1;
        ADEM_OK_OR_FAIL(adem_world_bonds_add(&nb, w, pair, 1));
        ck_assert_int_eq(nb, 1);
        ADEM_OK_OR_FAIL(adem_world_bonds_add(&nb, w, pair, 1)); /* bonded already */
        ck_assert_int_eq(nb, 0);
        int64_t a = -1, b = -1;
        ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
        ck_assert_int_eq(a, 1);
        char what[96];
        snprintf(what, sizeof what, "bonds_add %s, %s", periodic ? "across a period" : "beyond "
                 "the skin", built ? "list built" : "fresh world");
        pull_apart(w, id1, id2, &def, gap0, skin, 5.4 * skin, what);
        adem_world_destroy(w);
    }
}
END_TEST

/* The bad-input worlds: materials m (a Burger's model with itself), lin and none (no
 * model), and a default linear model for (lin_a ? lin : m, lin_b ? lin : m). */
static adem_world *bad_input_world(int lin_a, int lin_b, int32_t *m, int32_t *lin, int32_t *none)
{
    adem_world *w = mk_world(2e-4);
    *m = mk_material(w, 2650.0), *lin = mk_material(w, 2650.0);
    *none = mk_material(w, 2650.0);
    adem_burgers_def def;
    adem_burgers_def_init(&def);
    set_model(w, *m, *m, &def);
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_contact_model *lm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lm, &ld));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, lin_a ? *lin : *m, lin_b ? *lin : *m, lm));
    adem_contact_model_destroy(lm);
    return w;
}

START_TEST(test_bad_bonds_add_input)
{
    int32_t m, lin, none;
    adem_world *w = bad_input_world(0, 1, &m, &lin, &none);
    const double p[4][3] = {{0.5, 0.5, 0.5}, {0.503, 0.5, 0.5}, {0.2, 0.2, 0.2}, {0.3, 0.3, 0.3}};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p[0], 1e-3, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p[1], 1e-3, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, lin, p[2], 1e-3, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, none, p[3], 1e-3, NULL));
    const double pp[6] = {0.1, 0.1, 0.1, 0.1015, 0.1, 0.1}, pr[2] = {1e-3, 1e-3};
    adem_clump_def cd;
    adem_clump_def_init(&cd);
    cd.material = m, cd.n_pebbles = 2, cd.pebble_pos = pp, cd.pebble_radius = pr;
    ADEM_OK_OR_FAIL(adem_world_add_clump(w, &cd, NULL)); /* spheres 4 and 5 */
    int64_t cnt = 99;
    const int64_t good[4] = {0, 1, 1, 4}, bad_id[4] = {0, 1, 2, 6}, self[2] = {1, 1};
    const int64_t lin_pair[2] = {0, 2}, none_pair[2] = {3, 0}, clump[2] = {5, 4};
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, w, bad_id, 2), ADEM_ERR_RANGE,
                      "sphere_ids[3] = 6");
    ck_assert_int_eq(cnt, 0);
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, w, self, 1), ADEM_ERR_INVALID, "one sphere");
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, w, clump, 1), ADEM_ERR_INVALID, "one clump");
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, w, lin_pair, 1), ADEM_ERR_INVALID,
                      "materials (0, 1) use the linear law");
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, w, none_pair, 1), ADEM_ERR_INVALID,
                      "materials (2, 0) have no contact model");
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, NULL, good, 2), ADEM_ERR_NULL, "w");
    ADEM_ASSERT_FAILS(adem_world_bonds_add(&cnt, w, NULL, 2), ADEM_ERR_NULL, "sphere_ids");
    int64_t a = -1, b = -1;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
    ck_assert_msg(a == 0 && b == 0, "failed calls bonded something: %lld %lld", (long long)a,
                  (long long)b);
    ADEM_OK_OR_FAIL(adem_world_bonds_add(&cnt, w, NULL, 0));
    ck_assert_int_eq(cnt, 0);
    /* the good pairs: one within the skin (1 um gap), one 0.4 m apart (ball 1, a pebble) */
    ADEM_OK_OR_FAIL(adem_world_bonds_add(&cnt, w, good, 2));
    ck_assert_int_eq(cnt, 2);
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
    ck_assert_int_eq(a, 2);
    adem_world_destroy(w);
}
END_TEST

/* 2d. ALL mode in the engine: two free balls at a gap inside the skin never touched: no force */
START_TEST(test_engine_tension_all_gap)
{
    const double R = 1e-3;
    adem_burgers_def def;
    law_def(&def, ADEM_KELVIN_TRAPEZOIDAL);
    def.tension_mode = ADEM_TENSION_ALL;
    adem_world *w = mk_world(2e-4);
    int32_t m = mk_material(w, 2650.0);
    set_model(w, m, m, &def);
    const double p1[3] = {0.5, 0.5, 0.5}, p2[3] = {0.5 + 2 * R + 1e-5, 0.5, 0.5};
    int64_t i1, i2;
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p1, R, &i1));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p2, R, &i2));
    adem_integrator *it = mk_integrator(w, 1e-6);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 3, NULL, NULL));
    adem_world_stats ws;
    ADEM_OK_OR_FAIL(adem_world_get_stats(w, &ws));
    ck_assert_int_eq(ws.neighbour_pairs, 1); /* the pair is in the list: the case is tested */
    double f1 = get_x(w, i1, ADEM_STATE_FORCE);
    ck_assert_msg(f1 == 0.0, "ALL: spheres 10 um apart that never touched attract with %g N", f1);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ------------------------------------------------------------ 3. bad input */

START_TEST(test_bad_model_input)
{
    adem_burgers_def def;
    adem_contact_model *m = (adem_contact_model *)&def; /* must come back NULL */
#define BAD(field, value, needle)                                                                  \
    do {                                                                                           \
        adem_burgers_def_init(&def);                                                               \
        def.field = value;                                                                         \
        m = (adem_contact_model *)&def;                                                            \
        ADEM_ASSERT_FAILS(adem_contact_model_burgers_create(&m, &def), ADEM_ERR_INVALID, needle);  \
        ck_assert_ptr_null(m);                                                                     \
    } while (0)
    BAD(K_mn, -1.0, "K_mn = -1");
    BAD(K_mn, 0.0, "K_mn = 0");
    BAD(K_mn, NAN, "K_mn = nan");
    BAD(C_mn, -2.0, "C_mn = -2");
    BAD(C_mn, NAN, "C_mn = nan");
    BAD(K_kn, -3.0, "K_kn = -3");
    BAD(K_kn, NAN, "K_kn = nan");
    BAD(C_kn, -4.0, "C_kn = -4");
    BAD(C_kn, NAN, "C_kn = nan");
    BAD(K_ms, -5.0, "K_ms = -5");
    BAD(C_ms, -6.0, "C_ms = -6");
    BAD(K_ks, NAN, "K_ks = nan");
    BAD(C_ks, -7.0, "C_ks = -7");
    BAD(friction, -0.5, "friction = -0.5");
    BAD(friction, NAN, "friction = nan");
    BAD(tensile_strength, -1.0, "tensile_strength = -1");
    BAD(shear_strength, -2.0, "shear_strength = -2");
    BAD(tension_mode, (adem_tension_mode)7, "tension_mode 7");
    BAD(kelvin_update, (adem_kelvin_update)5, "kelvin_update 5");
#undef BAD
    /* a rigid branch (nothing can deform) */
    adem_burgers_def_init(&def);
    def.K_mn = def.C_mn = def.K_kn = INFINITY;
    ADEM_ASSERT_FAILS(adem_contact_model_burgers_create(&m, &def), ADEM_ERR_INVALID, "rigid");
    /* uninitialised def */
    memset(&def, 0, sizeof def);
    m = (adem_contact_model *)&def;
    ADEM_ASSERT_FAILS(adem_contact_model_burgers_create(&m, &def), ADEM_ERR_UNINIT, "def");
    ck_assert_ptr_null(m);
    ADEM_ASSERT_FAILS(adem_contact_model_burgers_create(&m, NULL), ADEM_ERR_NULL, "def");
    ADEM_ASSERT_FAILS(adem_contact_model_burgers_create(NULL, &def), ADEM_ERR_NULL, "out");
    /* the documented limits are accepted */
    adem_burgers_def_init(&def);
    def.C_mn = INFINITY, def.K_kn = INFINITY, def.C_ks = 0.0, def.K_ms = INFINITY;
    ADEM_OK_OR_FAIL(adem_contact_model_burgers_create(&m, &def));
    adem_contact_model_destroy(m);
    adem_contact_model_destroy(NULL);
}
END_TEST

START_TEST(test_bad_bond_input)
{
    const double R = 1e-3;
    int32_t m, lin, none;
    adem_world *w = bad_input_world(1, 1, &m, &lin, &none);
    const double p[4][3] = {
        {0.5, 0.5, 0.5}, {0.5 + 2 * R, 0.5, 0.5}, {0.2, 0.2, 0.2}, {0.2 + 2 * R, 0.2, 0.2}};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p[0], R, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, p[1], R, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, lin, p[2], R, NULL));
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, lin, p[3], R, NULL));
    int64_t cnt = 99;
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, lin, lin, 1e-9, &cnt), ADEM_ERR_INVALID,
                      "linear");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, none, none, 1e-9, &cnt), ADEM_ERR_STATE,
                      "no contact model");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, 7, m, 1e-9, &cnt), ADEM_ERR_RANGE, "(7, 0)");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, m, -1, 1e-9, &cnt), ADEM_ERR_RANGE, "(0, -1)");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, m, m, -1e-3, &cnt), ADEM_ERR_INVALID,
                      "gap = -0.001");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, m, m, NAN, &cnt), ADEM_ERR_INVALID, "gap = nan");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, m, m, 5e-4, &cnt), ADEM_ERR_INVALID,
                      "exceeds the neighbour skin");
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(NULL, m, m, 0.0, &cnt), ADEM_ERR_NULL, "w");
    int64_t a = -1, b = -1;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(w, &a, &b));
    ck_assert_msg(a == 0 && b == 0, "failed calls bonded something: %lld %lld", (long long)a,
                  (long long)b);
    /* a good call, and a second one that finds the bond already made */
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, m, m, 1e-9, &cnt));
    ck_assert_int_eq(cnt, 1);
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, m, m, 1e-9, NULL));
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, m, m, 1e-9, &cnt));
    ck_assert_int_eq(cnt, 0);
    ADEM_ASSERT_FAILS(adem_world_bond_counts(NULL, &a, &b), ADEM_ERR_NULL, "w");
    adem_world_destroy(w);
}
END_TEST

/* The law must be a Burger's one even when no pair lies within the gap. */
START_TEST(test_bond_linear_without_pairs)
{
    adem_world *w = mk_world(2e-4);
    int32_t lin = mk_material(w, 2650.0);
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    adem_contact_model *lm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lm, &ld));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, lin, lin, lm));
    adem_contact_model_destroy(lm);
    const double p[3] = {0.5, 0.5, 0.5};
    ADEM_OK_OR_FAIL(adem_world_add_ball(w, lin, p, 1e-3, NULL));
    int64_t cnt = 99;
    ADEM_ASSERT_FAILS(adem_world_bond_contacts(w, lin, lin, 0.0, &cnt), ADEM_ERR_INVALID, "linear");
    adem_world_destroy(w);
}
END_TEST

/* ------------------------------------------------------------ 3. contact histories */

/* The creep of test_engine_bond_creep moved into a fresh world at t1: positions and
 * velocities by adem_world_set_state, the bond's history by adem_world_contact_states_set.
 * The moved run must go on as the original (same arithmetic: the forces of the moved state
 * are those the history holds) and so follow the creep curve; without the history (a fresh
 * bond at the crept distance) it would spring back. */
START_TEST(test_contact_state_transplant)
{
    const double R = 1e-3, dt = 1e-6, t1 = 0.02, t2 = 0.03;
    adem_burgers_def def;
    adem_burgers_def_init(&def);
    def.K_mn = 1e5, def.C_mn = 2e3, def.K_kn = 1e4, def.C_kn = 100;
    pull_run ra = {.F0 = 1.0, .Tr = 5e-3}, rb = {.F0 = 1.0, .Tr = 0.0}, rc = rb;
    adem_world *wa = pair_world(&def, R, 0.0, 0.0, &ra.id1, &ra.id2);
    ADEM_OK_OR_FAIL(adem_fixture_user_create(&ra.fx, wa, pull_fn, &ra));
    adem_integrator *ia = mk_integrator(wa, dt);
    const double x0 = get_x(wa, ra.id2, ADEM_STATE_POSITION);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, lround(t1 / dt), NULL, NULL));
    adem_contact_state cs[4];
    size_t n = 99;
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(NULL, 0, &n, wa));
    ck_assert_uint_eq(n, 1);
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 4, &n, wa));
    ck_assert_uint_eq(n, 1);
    ck_assert_int_eq(cs[0].law, ADEM_LAW_BURGERS);
    ck_assert_int_eq(cs[0].width, 10);
    ck_assert(cs[0].sphere[0] == 0 && cs[0].sphere[1] == 1);
    ck_assert(cs[0].image[0] == 0 && cs[0].image[1] == 0 && cs[0].image[2] == 0);
    ck_assert(cs[0].state[0] == 1.0); /* bonded, intact */
    /* the history is the creep's: F_n = -F0 (tension), u_kn on the Kelvin curve */
    const bg_ref p = ref_normal(&def);
    const double tau_k = def.C_kn / def.K_kn;
    ck_assert_msg(fabs(cs[0].state[2] + ra.F0) < 1e-4 * ra.F0, "F_n %g", cs[0].state[2]);
    double ukn_ref = -creep_rh(&(bg_ref){INFINITY, INFINITY, p.kk, p.ck}, ra.F0, ra.Tr, t1);
    ck_assert_msg(fabs(cs[0].state[3] - ukn_ref) < 1e-4 * fabs(ukn_ref), "u_kn %g, creep %g",
                  cs[0].state[3], ukn_ref);
    double xa[3], va[3];
    ADEM_OK_OR_FAIL(adem_world_get_state(wa, ADEM_STATE_POSITION, ra.id2, 1, xa, 3));
    ADEM_OK_OR_FAIL(adem_world_get_state(wa, ADEM_STATE_VELOCITY, ra.id2, 1, va, 3));
    /* B: the state moved over; C: the bodies only */
    adem_world *wb = pair_world(&def, R, 0.0, 0.0, &rb.id1, &rb.id2);
    adem_world *wc = pair_world(&def, R, 0.0, 0.0, &rc.id1, &rc.id2);
    adem_world *both[2] = {wb, wc};
    for (int k = 0; k < 2; ++k) {
        ADEM_OK_OR_FAIL(adem_world_set_state(both[k], ADEM_STATE_POSITION, 1, 1, xa));
        ADEM_OK_OR_FAIL(adem_world_set_state(both[k], ADEM_STATE_VELOCITY, 1, 1, va));
    }
    size_t matched = 99;
    ADEM_OK_OR_FAIL(adem_world_contact_states_set(&matched, wb, cs, 1));
    ck_assert_uint_eq(matched, 1);
    ADEM_OK_OR_FAIL(adem_fixture_user_create(&rb.fx, wb, pull_fn, &rb));
    ADEM_OK_OR_FAIL(adem_fixture_user_create(&rc.fx, wc, pull_fn, &rc));
    adem_integrator *ib = mk_integrator(wb, dt), *ic = mk_integrator(wc, dt);
    const int64_t n2 = lround((t2 - t1) / dt);
    double worst = 0.0, worst_c = 0.0, worst_qs = 0.0;
    for (int64_t k = 1; k <= n2; ++k) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, 1, NULL, NULL));
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(ib, 1, NULL, NULL));
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(ic, 1, NULL, NULL));
        double ua = get_x(wa, ra.id2, ADEM_STATE_POSITION) - x0;
        double ub = get_x(wb, rb.id2, ADEM_STATE_POSITION) - x0;
        double uc = get_x(wc, rc.id2, ADEM_STATE_POSITION) - x0;
        double uqs = creep_rh(&p, ra.F0, ra.Tr, t1 + k * dt);
        worst = fmax(worst, fabs(ub - ua) / ua);
        worst_c = fmax(worst_c, fabs(uc - ua) / ua);
        worst_qs = fmax(worst_qs, fabs(ub - uqs) / uqs);
    }
    REPORT("contact-state transplant at t1 = %g s over %g s: moved run vs original %.3e, vs "
           "creep curve %.3e; bodies only %.3e (tau_k %g s)\n",
           t1, t2 - t1, worst, worst_qs, worst_c, tau_k);
    /* the same steps on the same numbers: equal to rounding (they are in fact equal) */
    ck_assert_msg(worst < 1e-12, "moved run %g from the original", worst);
    /* the creep curve to the engine's accuracy (test_engine_bond_creep: 1e-5) */
    ck_assert_msg(worst_qs < 1e-5, "moved run %g from the creep curve", worst_qs);
    /* without its history the bond starts unloaded at the crept distance: the ball is
     * pulled on from there, so its displacement is off by the whole elastic and Kelvin parts
     * (F0 / K_m + u_kn ~ 0.2 of u at t1) */
    ck_assert_msg(worst_c > 0.05, "bodies only %g: the history made no difference", worst_c);
    adem_integrator_destroy(ia), adem_integrator_destroy(ib), adem_integrator_destroy(ic);
    adem_world_destroy(wa), adem_world_destroy(wb), adem_world_destroy(wc);
}
END_TEST

/* A periodic ring of bonded balls along x: the bond across the boundary carries its image. */
START_TEST(test_contact_state_periodic)
{
    const double R = 1e-3, h = 1.98 * R;
    const int nb = 6;
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = 0.0;
    wd.threads = 1;
    wd.hi[0] = nb * h;
    wd.periodic[0] = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    int32_t m = mk_material(w, 2650.0);
    adem_burgers_def def;
    adem_burgers_def_init(&def);
    set_model(w, m, m, &def);
    for (int i = 0; i < nb; ++i) {
        const double x[3] = {(i + 0.5) * h, 0.5, 0.5}, v[3] = {0, 0, 1e-3 * (i % 2)};
        int64_t id = -1;
        ADEM_OK_OR_FAIL(adem_world_add_ball(w, m, x, R, &id));
        ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, id, 1, v));
    }
    int64_t bonds = 0;
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, m, m, 0.0, &bonds));
    ck_assert_int_eq(bonds, nb);
    adem_integrator *it = mk_integrator(w, 2e-7);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 100, NULL, NULL));
    adem_contact_state cs[8];
    size_t n = 0, matched = 0;
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 8, &n, w));
    ck_assert_uint_eq(n, (size_t)nb);
    size_t across = n;
    for (size_t q = 0; q < n; ++q) {
        int img = cs[q].image[0] != 0 || cs[q].image[1] != 0 || cs[q].image[2] != 0;
        if (img) {
            ck_assert_uint_eq(across, n); /* one bond crosses */
            across = q;
        }
    }
    ck_assert_msg(across < n, "no bond across the periodic boundary");
    ck_assert(cs[across].sphere[0] == 0 && cs[across].sphere[1] == nb - 1);
    ck_assert(abs(cs[across].image[0]) == 1 && cs[across].image[1] == 0 &&
              cs[across].image[2] == 0);
    ADEM_OK_OR_FAIL(adem_world_contact_states_set(&matched, w, cs, n));
    ck_assert_uint_eq(matched, n);
    cs[across].image[0] = 0; /* the pair without its image is not listed */
    ADEM_OK_OR_FAIL(adem_world_contact_states_set(&matched, w, cs, n));
    ck_assert_uint_eq(matched, n - 1);
    cs[across].image[0] = 1024;
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, w, cs, n), ADEM_ERR_RANGE,
                      "image[0] = 1024");
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* A small bonded cluster (Burger's bonds) on a plane under gravity, with a lid of fixed balls
 * sliding across it (linear contacts with the cluster and the plane). */
static adem_world *cluster_world_ex(adem_integrator **it, double viscosity_factor, int law);

static adem_world *cluster_world(adem_integrator **it)
{
    return cluster_world_ex(it, 1.0, 1);
}

/* viscosity_factor scales the Burger's dashpots; law 0 puts a linear model on the mastic. */
static adem_world *cluster_world_ex(adem_integrator **it, double viscosity_factor, int law)
{
    adem_world_def wd;
    adem_world_def_init(&wd);
    wd.gravity[2] = -9.81;
    wd.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wd));
    /* m: bonded mastic (Burger's); top: a linear top layer (with m too); the plane linear */
    int32_t m = mk_material(w, 2650.0), top = mk_material(w, 2650.0), wall = mk_material(w, 1);
    adem_burgers_def def;
    adem_burgers_def_init(&def);
    def.C_mn *= viscosity_factor, def.C_kn *= viscosity_factor;
    def.C_ms *= viscosity_factor, def.C_ks *= viscosity_factor;
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.damping = 0.3;
    if (law) {
        set_model(w, m, m, &def);
    } else {
        adem_contact_model *lm0 = NULL;
        ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lm0, &ld));
        ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, m, m, lm0));
        adem_contact_model_destroy(lm0);
    }
    adem_contact_model *lm = NULL;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&lm, &ld));
    const int32_t lin[][2] = {{m, top}, {top, top}, {m, wall}, {top, wall}};
    for (int q = 0; q < 4; ++q)
        ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, lin[q][0], lin[q][1], lm));
    adem_contact_model_destroy(lm);
    const double R = 1e-3;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 3; ++k) {
                double x[3] = {0.5 + 1.98 * R * i, 0.5 + 1.98 * R * j + 0.2 * R * (k % 2),
                               0.5 + R + 1.98 * R * k};
                int64_t id = -1;
                ADEM_OK_OR_FAIL(adem_world_add_ball(w, k == 2 ? top : m, x, R, &id));
                if (k == 2) { /* a lid slid across the cluster: its linear springs load */
                    const double v[3] = {1e-3, 0, 0};
                    ADEM_OK_OR_FAIL(adem_world_set_fixed(w, id, 1));
                    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, id, 1, v));
                }
            }
    if (law) ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, m, m, 0.0, NULL));
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    pd.material = wall;
    pd.point[0] = pd.point[1] = pd.point[2] = 0.5;
    pd.normal[0] = pd.normal[1] = 0.0, pd.normal[2] = 1.0;
    adem_fixture *pl = NULL;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&pl, w, &pd));
    *it = mk_integrator(w, 2e-7);
    return w;
}

START_TEST(test_contact_state_round_trip)
{
    adem_integrator *ia, *ib;
    adem_world *wa = cluster_world(&ia), *wb = cluster_world(&ib);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, 300, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ib, 300, NULL, NULL));
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(NULL, 0, &n, wa));
    int64_t bonds = 0, broken = 0;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(wa, &bonds, &broken));
    ck_assert_msg(n >= (size_t)bonds && bonds > 30, "%zu histories, %lld bonds", n,
                  (long long)bonds);
    adem_contact_state *cs = malloc((2 * n + 1) * sizeof *cs);
    size_t m = 0;
    ADEM_ASSERT_FAILS(adem_world_contact_states_get(cs, n - 1, &m, wa), ADEM_ERR_CAPACITY,
                      "cap");
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 2 * n, &m, wa));
    ck_assert_uint_eq(m, n);
    for (size_t q = 1; q < n; ++q) /* sorted by pair */
        ck_assert(cs[q - 1].sphere[0] < cs[q].sphere[0] ||
                  (cs[q - 1].sphere[0] == cs[q].sphere[0] &&
                   cs[q - 1].sphere[1] < cs[q].sphere[1]));
    /* given back unchanged: the run goes on bit-identically to its twin */
    size_t matched = 0;
    ADEM_OK_OR_FAIL(adem_world_contact_states_set(&matched, wa, cs, n));
    ck_assert_uint_eq(matched, n);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, 300, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ib, 300, NULL, NULL));
    ck_assert_msg(adem_world_state_hash(wa) == adem_world_state_hash(wb),
                  "a world given back its own histories left its twin's path");
    /* a changed history is read back as written and changes the run */
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 2 * n, &m, wa));
    adem_contact_state one = cs[n / 2];
    one.state[2] += 1e-3; /* F_n */
    ADEM_OK_OR_FAIL(adem_world_contact_states_set(&matched, wa, &one, 1));
    ck_assert_uint_eq(matched, 1);
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 2 * n, &m, wa));
    ck_assert(memcmp(cs[n / 2].state, one.state, sizeof one.state) == 0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, 1, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ib, 1, NULL, NULL));
    ck_assert(adem_world_state_hash(wa) != adem_world_state_hash(wb));
    /* a record whose pair is not listed is skipped and counted out */
    adem_contact_state far = cs[0];
    far.sphere[0] = 0, far.sphere[1] = 47; /* opposite corners of the cluster */
    ADEM_OK_OR_FAIL(adem_world_contact_states_set(&matched, wa, &far, 1));
    ck_assert_uint_eq(matched, 0);
    int laws[2] = {0, 0};
    for (size_t q = 0; q < n; ++q) laws[cs[q].law == ADEM_LAW_BURGERS]++;
    ck_assert_msg(laws[0] > 0 && laws[1] > 0, "%d linear and %d Burger's histories", laws[0],
                  laws[1]);
    /* bad input: nothing is written */
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 2 * n, &m, wa));
    adem_contact_state *before = malloc((2 * n + 1) * sizeof *before);
    memcpy(before, cs, m * sizeof *cs);
    int ib1 = 0; /* a Burger's record, for the law's own check */
    while (cs[ib1].law != ADEM_LAW_BURGERS) ++ib1;
    adem_contact_state bad[2] = {cs[0], cs[1]};
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, NULL, bad, 1), ADEM_ERR_NULL,
                      "world");
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, NULL, 1), ADEM_ERR_NULL, "in");
    ADEM_ASSERT_FAILS(adem_world_contact_states_get(cs, n, NULL, wa), ADEM_ERR_NULL, "count");
    bad[1].sphere[1] = 48;
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_RANGE,
                      "in[1].sphere[1] = 48");
    bad[1] = cs[1], bad[1].sphere[0] = bad[1].sphere[1];
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_RANGE,
                      "lower id");
    bad[1] = cs[1], bad[1].state[3] = NAN;
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_INVALID,
                      "in[1].state[3] = nan");
    bad[1] = cs[1], bad[1].state[12] = 1.0;
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_INVALID,
                      "beyond its width");
    bad[1] = cs[ib1], bad[1].law = ADEM_LAW_LINEAR, bad[1].width = 3;
    memset(bad[1].state + 3, 0, 7 * sizeof(double));
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_INVALID,
                      "burgers law");
    bad[1] = cs[ib1], bad[1].state[0] = 9.0;
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_INVALID,
                      "cannot have");
    bad[1] = cs[0];
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_INVALID,
                      "in[0] and in[1]");
    bad[1] = cs[1], bad[1].width = 40;
    ADEM_ASSERT_FAILS(adem_world_contact_states_set(&matched, wa, bad, 2), ADEM_ERR_INVALID,
                      "width = 40");
    /* the failed calls changed nothing */
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cs, 2 * n, &m, wa));
    ck_assert(memcmp(cs, before, m * sizeof *cs) == 0);
    free(cs), free(before);
    adem_integrator_destroy(ia), adem_integrator_destroy(ib);
    adem_world_destroy(wa), adem_world_destroy(wb);
}
END_TEST

/* adem_world_state_copy: the same models go on bit-identically; other dashpots (a time
 * scaling) take the histories and the scaled velocities; other make-ups are refused. */
START_TEST(test_world_state_copy)
{
    adem_integrator *ia, *ib, *ic, *id;
    adem_world *wa = cluster_world(&ia), *wb = cluster_world(&ib);
    adem_world *wc = cluster_world_ex(&ic, 2.0, 1), *wd = cluster_world_ex(&id, 1.0, 0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, 400, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_world_state_copy(wb, wa, 1.0));
    ck_assert(adem_world_state_hash(wa) == adem_world_state_hash(wb));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ia, 300, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ib, 300, NULL, NULL));
    ck_assert_msg(adem_world_state_hash(wa) == adem_world_state_hash(wb),
                  "the copy did not go on bit-identically");
    adem_world_stats sa, sc;
    ADEM_OK_OR_FAIL(adem_world_get_stats(wa, &sa));
    /* twice the dashpots at half the speed */
    ADEM_OK_OR_FAIL(adem_world_state_copy(wc, wa, 0.5));
    ADEM_OK_OR_FAIL(adem_world_get_stats(wc, &sc));
    ck_assert(sc.steps == sa.steps && sc.time == sa.time);
    const int64_t nb = adem_world_body_count(wa);
    double *va = malloc(3 * (size_t)nb * sizeof *va), *vc = malloc(3 * (size_t)nb * sizeof *vc);
    ADEM_OK_OR_FAIL(adem_world_get_state(wa, ADEM_STATE_VELOCITY, 0, nb, va, 3 * (size_t)nb));
    ADEM_OK_OR_FAIL(adem_world_get_state(wc, ADEM_STATE_VELOCITY, 0, nb, vc, 3 * (size_t)nb));
    for (int64_t q = 0; q < 3 * nb; ++q) ck_assert(vc[q] == 0.5 * va[q]);
    size_t na = 0, nc = 0;
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(NULL, 0, &na, wa));
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(NULL, 0, &nc, wc));
    ck_assert_uint_eq(na, nc);
    adem_contact_state *ca = malloc((na + 1) * sizeof *ca), *cc = malloc((na + 1) * sizeof *cc);
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(ca, na, &na, wa));
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(cc, na, &nc, wc));
    ck_assert(memcmp(ca, cc, na * sizeof *ca) == 0);
    /* it steps on with its own models (the lists rebuilt, the histories kept) */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(ic, 10, NULL, NULL));
    int64_t bonds_a = 0, bonds_c = 0, br = 0;
    ADEM_OK_OR_FAIL(adem_world_bond_counts(wa, &bonds_a, &br));
    ADEM_OK_OR_FAIL(adem_world_bond_counts(wc, &bonds_c, &br));
    ck_assert_int_eq(bonds_a, bonds_c);
    /* refused, dst unchanged */
    uint64_t hd = adem_world_state_hash(wd);
    ADEM_ASSERT_FAILS(adem_world_state_copy(wd, wa, 1.0), ADEM_ERR_STATE, "law");
    ck_assert(adem_world_state_hash(wd) == hd);
    ADEM_ASSERT_FAILS(adem_world_state_copy(wa, wa, 1.0), ADEM_ERR_INVALID, "same world");
    ADEM_ASSERT_FAILS(adem_world_state_copy(wb, wa, 0.0), ADEM_ERR_INVALID, "velocity_factor");
    ADEM_ASSERT_FAILS(adem_world_state_copy(wb, wa, NAN), ADEM_ERR_INVALID, "velocity_factor");
    ADEM_ASSERT_FAILS(adem_world_state_copy(NULL, wa, 1.0), ADEM_ERR_NULL, "dst");
    ADEM_ASSERT_FAILS(adem_world_state_copy(wb, NULL, 1.0), ADEM_ERR_NULL, "src");
    const double p[3] = {0.7, 0.7, 0.7};
    ADEM_OK_OR_FAIL(adem_world_add_ball(wd, 0, p, 1e-3, NULL));
    ADEM_ASSERT_FAILS(adem_world_state_copy(wd, wa, 1.0), ADEM_ERR_STATE, "bodies");
    /* the clock */
    ADEM_OK_OR_FAIL(adem_world_time_set(wb, 1.5));
    adem_world_stats sb;
    ADEM_OK_OR_FAIL(adem_world_get_stats(wb, &sb));
    ck_assert(sb.time == 1.5);
    ADEM_ASSERT_FAILS(adem_world_time_set(wb, -1.0), ADEM_ERR_INVALID, "time = -1");
    ADEM_ASSERT_FAILS(adem_world_time_set(wb, INFINITY), ADEM_ERR_INVALID, "time = inf");
    ADEM_ASSERT_FAILS(adem_world_time_set(NULL, 0.0), ADEM_ERR_NULL, "world");
    free(va), free(vc), free(ca), free(cc);
    adem_integrator *its[] = {ia, ib, ic, id};
    adem_world *ws[] = {wa, wb, wc, wd};
    for (int k = 0; k < 4; ++k) adem_integrator_destroy(its[k]), adem_world_destroy(ws[k]);
}
END_TEST

Suite *burgers_suite(void)
{
    Suite *s = suite_create("burgers");
    struct {
        const char *name;
        const TTest *test;
    } cases[] = {
        {"creep_normal", test_creep_normal},
        {"creep_shear", test_creep_shear},
        {"creep_recovery", test_creep_recovery},
        {"relaxation", test_relaxation},
        {"limits", test_limits},
        {"plain_kelvin_after_slip", test_plain_kelvin_after_slip},
        {"unbonded_compression_only", test_unbonded_compression_only},
        {"bond_tension_and_strength", test_bond_tension_and_strength},
        {"tension_modes", test_tension_modes},
        {"coulomb_cap", test_coulomb_cap},
        {"engine_wall_ramp_hold", test_engine_wall_ramp_hold},
        {"engine_bond_creep", test_engine_bond_creep},
        {"engine_bond_breaks", test_engine_bond_breaks},
        {"engine_bond_beyond_skin", test_engine_bond_beyond_skin},
        {"engine_bonds_add_far", test_engine_bonds_add_far},
        {"bad_bonds_add_input", test_bad_bonds_add_input},
        {"engine_tension_all_gap", test_engine_tension_all_gap},
        {"bad_model_input", test_bad_model_input},
        {"bad_bond_input", test_bad_bond_input},
        {"bond_linear_without_pairs", test_bond_linear_without_pairs},
        {"contact_state_transplant", test_contact_state_transplant},
        {"contact_state_round_trip", test_contact_state_round_trip},
        {"contact_state_periodic", test_contact_state_periodic},
        {"world_state_copy", test_world_state_copy},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        TCase *tc = tcase_create(cases[i].name);
        tcase_set_timeout(tc, 120);
        tcase_add_test(tc, cases[i].test);
        suite_add_tcase(s, tc);
    }
    return s;
}
