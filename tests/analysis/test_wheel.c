/* The loaded rolling wheel and the virtual wheel tracking test: the drive law against its
 * closed form, rolling without slip, the load servo, pass counting and reversal on a rigid bed
 * of fixed balls, DS from d45/d60, a small section whose rut grows over a few passes and is
 * bit-identical on 1 and 2 threads, and bad input. */
#include "testutil.h"

#include "analysis/rubber.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

Suite *wheel_suite(void);

static const double PI_ = 3.14159265358979323846;

/* ---- the drive law ---------------------------------------------------------------------- */

START_TEST(test_drive_law)
{
    adem_wheel_def d;
    adem_wheel_def_init(&d);
    const double T = d.pass_time, L = d.travel, sd = d.start_delay, a = d.reversal_fraction;
    double u;
    int64_t pass;
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u, &pass, &d, 0.0));
    ck_assert_int_eq(pass, 0);
    ck_assert_msg(u == -0.5 * L, "at rest at the start of the travel before pass 1: u = %g", u);
    /* the half-cosine reversals are symmetric: the centre is crossed at half the pass (to the
     * rounding of the closed form, 1e-15 of the travel) */
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u, &pass, &d, sd + 0.5 * T));
    ck_assert_int_eq(pass, 1);
    ck_assert_msg(fabs(u) < 1e-15 * L * 10, "centre crossed at half pass 1: u = %g", u);
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u, &pass, &d, sd + 1.5 * T));
    ck_assert_int_eq(pass, 2);
    ck_assert_msg(fabs(u) < 1e-14 * L, "centre crossed at half pass 2: u = %g", u);
    /* the end of pass 1 and the start of pass 2 are the far end of the travel */
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u, &pass, &d, sd + T * (1.0 - 1e-12)));
    ADEM_ASSERT_REL(u, 0.5 * L, 1e-9, "pass 1 ends at +travel/2 (to the speed x 1e-12 T)");
    /* constant speed V = L / (T (1 - a)) in the middle of a pass (central difference of a
     * linear function: exact to rounding, 1e-9 for h = 1e-6 T) */
    double h = 1e-6 * T, u1, u2, V = L / (T * (1.0 - a));
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u1, &pass, &d, sd + 0.3 * T - h));
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u2, &pass, &d, sd + 0.3 * T + h));
    ADEM_ASSERT_REL((u2 - u1) / (2 * h), V, 1e-7, "the constant speed of the mid-pass");
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u1, &pass, &d, sd + 1.3 * T - h));
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u2, &pass, &d, sd + 1.3 * T + h));
    ADEM_ASSERT_REL((u2 - u1) / (2 * h), -V, 1e-7, "pass 2 comes back at the same speed");
    /* smooth reversal: the speed grows as V (pi t / (a T))^2 / 4 from rest, so a step of
     * h = 1e-4 a T moves u by V h^3 pi^2 / (12 (aT)^2) ~ 1e-9 V h: take 1e-6 as the bound */
    h = 1e-4 * a * T;
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u1, &pass, &d, sd));
    ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u2, &pass, &d, sd + h));
    ck_assert_msg(fabs(u2 - u1) < 1e-6 * V * h, "starts from rest: moved %g in %g s", u2 - u1, h);
    /* the crank: u = -(L/2) cos(pi t / T) */
    d.drive = ADEM_WHEEL_DRIVE_CRANK;
    for (int k = 1; k < 8; ++k) {
        double c = sd + 0.37 * T * k;
        ADEM_OK_OR_FAIL(adem_wheel_drive_eval(&u, &pass, &d, c));
        double want = -0.5 * L * cos(PI_ * (c - sd) / T);
        ck_assert_msg(fabs(u - want) <= 1e-15 * L * 10, "crank at %g: %g vs %g", c, u, want);
        ck_assert_int_eq(pass, (int64_t)floor((c - sd) / T) + 1);
    }
}
END_TEST

/* ---- a wheel on a rigid bed of fixed balls ----------------------------------------------- */

typedef struct bed {
    adem_world *w;
    adem_integrator *it;
    adem_fixture *wheel;
    adem_wheel_def wd;
    double max_slip; /* largest |omega R - v| / |v| over the steps */
    int64_t steps_checked;
} bed;

static const double BED_R = 1e-3, BED_K = 1e4;

/* A row of 61 fixed balls (r = 1 mm, 2 mm apart, touching) along x on z = r; a wheel of
 * radius 20 mm, 10 mm wide, 10 N, 40 mm travel, 20 ms a pass; rubber k = 1e4 N/m (10 N press
 * it ~1 mm: some 6 balls carry the load); dt = 1e-6 s (the wheel's servo is the only dynamics:
 * the balls are fixed). */
static void bed_make(bed *b, int rolling)
{
    memset(b, 0, sizeof *b);
    adem_world_def wdf;
    adem_world_def_init(&wdf);
    wdf.gravity[2] = 0.0;
    wdf.lo[0] = -0.08, wdf.lo[1] = -0.02, wdf.lo[2] = -0.01;
    wdf.hi[0] = 0.08, wdf.hi[1] = 0.02, wdf.hi[2] = 0.06;
    wdf.threads = 1;
    ADEM_OK_OR_FAIL(adem_world_create(&b->w, &wdf));
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t ball, rubber;
    ADEM_OK_OR_FAIL(adem_world_add_material(b->w, &md, &ball));
    ADEM_OK_OR_FAIL(adem_world_add_material(b->w, &md, &rubber));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = BED_K, ld.ks = BED_K * 2.0 / 7.0, ld.friction = 0.5;
    adem_contact_model *m;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&m, &ld));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(b->w, ball, rubber, m));
    adem_contact_model_destroy(m);
    double x[61 * 3], r[61];
    for (int k = 0; k < 61; ++k)
        x[3 * k] = -0.06 + 2e-3 * k, x[3 * k + 1] = 0, x[3 * k + 2] = BED_R, r[k] = BED_R;
    int64_t first;
    ADEM_OK_OR_FAIL(adem_world_add_balls(b->w, ball, 61, x, r, &first));
    for (int k = 0; k < 61; ++k)
        ADEM_OK_OR_FAIL(adem_world_set_fixed(b->w, first + k, 1));
    adem_wheel_def_init(&b->wd);
    b->wd.radius = 0.02, b->wd.width = 0.01, b->wd.travel = 0.04, b->wd.pass_time = 0.02;
    b->wd.load = 10.0, b->wd.load_ramp_time = 0.002, b->wd.start_delay = 0.004;
    b->wd.centre[0] = 0, b->wd.centre[1] = 0, b->wd.centre[2] = 2 * BED_R + 0.02;
    b->wd.contact_stiffness = BED_K;
    b->wd.rolling = rolling;
    b->wd.material = rubber;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_create(&b->wheel, b->w, &b->wd));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-6;
    ADEM_OK_OR_FAIL(adem_integrator_create(&b->it, b->w, &id));
}

static void bed_free(bed *b)
{
    adem_integrator_destroy(b->it);
    adem_world_destroy(b->w);
}

static int check_rolling(adem_world *w, int64_t step, double time, void *user)
{
    (void)w, (void)step, (void)time;
    bed *b = user;
    adem_wheel_state s;
    if (adem_fixture_wheel_state_get(&s, b->wheel)) return 1;
    double v = s.velocity[0], om = s.angular_velocity[1];
    if (fabs(v) > 1e-3) {
        double slip = fabs(om * b->wd.radius - v) / fabs(v);
        if (slip > b->max_slip) b->max_slip = slip;
        b->steps_checked++;
    }
    return 0;
}

START_TEST(test_wheel_on_bed)
{
    bed b;
    bed_make(&b, 1);
    /* start delay (4000 steps) and three passes of 20000 steps */
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, 4000 + 3 * 20000, check_rolling, &b));
    /* rolling without slip: omega = v / R, so omega R = v to rounding (1e-9 as the issue asks) */
    ck_assert_msg(b.steps_checked > 50000, "%lld moving steps checked", (long long)b.steps_checked);
    ck_assert_msg(b.max_slip < 1e-9, "omega R differs from v by %g relative", b.max_slip);
    adem_wheel_state s;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&s, b.wheel));
    ck_assert_int_eq(s.passes_done, 3);
    ck_assert_int_eq(s.crossings, 3);
    /* pass 3 ended at the far end: the wheel stands at u = +travel/2 (drive law exact to the
     * rounding of the step times, 1e-9 of the travel) */
    ADEM_ASSERT_REL(s.position[0], 0.02, 1e-9, "the end of an odd pass is +travel/2");
    adem_wheel_pass P;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_pass_get(&P, b.wheel));
    ck_assert_int_eq(P.pass, 3);
    ck_assert_int_eq(P.steps, 20000);
    /* the load servo: the bed's bumps (the wheel rides over balls 2 mm apart, ~1 mm rubber
     * deflection over ~6 balls) move the axle by micrometres at 2.2 m/s; the proportional servo
     * with relax 0.5 then lags by v_z / G, about 0.1 % of the load: the mean over a pass within
     * 0.5 % and the load at the crossing within 0.2 % (the targets) */
    ck_assert_msg(fabs(P.load_mean / 10.0 - 1.0) < 5e-3, "mean load %g N", P.load_mean);
    ck_assert_msg(fabs(P.crossing_load / 10.0 - 1.0) < 2e-3, "crossing load %g N", P.crossing_load);
    ck_assert_msg(P.load_rms_error < 5e-3, "RMS load error %g", P.load_rms_error);
    /* a rigid bed: every crossing at the same height, within the servo's deflection noise
     * (0.2 % of the 1 mm rubber deflection = 2 um) */
    double h3 = P.crossing_height;
    ck_assert_msg(fabs(h3 - (2 * BED_R + 0.02 + BED_R)) < 1.5e-3, "axle height %g m", h3);
    bed_free(&b);

    /* sliding: omega stays 0 */
    bed_make(&b, 0);
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, 4000 + 10000, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&s, b.wheel));
    ck_assert_msg(s.angular_velocity[1] == 0.0 && fabs(s.velocity[0]) > 0.1,
                  "sliding wheel: omega %g, v %g", s.angular_velocity[1], s.velocity[0]);
    bed_free(&b);
}
END_TEST

START_TEST(test_wheel_pass_records)
{
    bed b;
    bed_make(&b, 1);
    ADEM_ASSERT_FAILS(adem_fixture_wheel_pass_get(&(adem_wheel_pass){0}, b.wheel), ADEM_ERR_STATE,
                      "not completed a pass");
    for (int p = 1; p <= 4; ++p) {
        ADEM_OK_OR_FAIL(adem_integrator_run_steps(b.it, (p == 1 ? 4000 : 0) + 20000, NULL, NULL));
        adem_wheel_pass P;
        ADEM_OK_OR_FAIL(adem_fixture_wheel_pass_get(&P, b.wheel));
        ck_assert_int_eq(P.pass, p);
        adem_wheel_state s;
        ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&s, b.wheel));
        /* the wheel stands at the end of pass p: +travel/2 after odd passes, -travel/2 after
         * even ones (reversal) */
        double want = p % 2 ? 0.02 : -0.02;
        ADEM_ASSERT_REL(s.position[0], want, 1e-9, "reversal at the travel's ends");
        ck_assert_int_eq(s.crossings, p);
        /* pass p lasts from start_delay + (p-1) T to start_delay + p T */
        ADEM_ASSERT_REL(P.t_end, 0.004 + 0.02 * p, 1e-9, "pass end time");
    }
    /* state set/get round trip: what a restart or a cycle-jump driver writes */
    adem_wheel_state s, s2;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&s, b.wheel));
    s.passes_done = 100, s.crossings = 100, s.position[2] += 1e-4;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_set(b.wheel, &s));
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&s2, b.wheel));
    ck_assert_int_eq(s2.passes_done, 100);
    ck_assert_int_eq(s2.crossings, 100);
    ck_assert_msg(fabs(s2.position[2] - s.position[2]) < 1e-15, "position set");
    s.clock = NAN;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_state_set(b.wheel, &s), ADEM_ERR_INVALID, "clock");
    bed_free(&b);
}
END_TEST

/* ---- dynamic stability ------------------------------------------------------------------- */

START_TEST(test_ds)
{
    double ds;
    /* DS = 15 N / (d60 - d45) with d in mm: 15 x 42 / 0.2 = 3150 passes/mm */
    ADEM_OK_OR_FAIL(adem_wheel_tracking_ds_compute(&ds, 1.0e-3, 1.2e-3, 42.0));
    ADEM_ASSERT_REL(ds, 3150.0, 1e-12, "DS closed form");
    ADEM_ASSERT_FAILS(adem_wheel_tracking_ds_compute(&ds, 1.2e-3, 1.2e-3, 42.0), ADEM_ERR_ILL_POSED,
                      "d60");
    ck_assert_msg(isinf(ds), "DS of a rut that stopped is infinite");
    ADEM_ASSERT_FAILS(adem_wheel_tracking_ds_compute(&ds, NAN, 1e-3, 42.0), ADEM_ERR_INVALID,
                      "d45");
    ADEM_ASSERT_FAILS(adem_wheel_tracking_ds_compute(&ds, 0, 1e-3, -1.0), ADEM_ERR_INVALID,
                      "passes_per_minute");
}
END_TEST

/* ---- a small section --------------------------------------------------------------------- */

static adem_specimen *small_box(void)
{
    adem_specimen_def sd;
    adem_specimen_def_init(&sd);
    sd.mould = ADEM_MOULD_BOX;
    sd.mould_size[0] = 0.1, sd.mould_size[1] = 0.04, sd.mould_size[2] = 0.03;
    sd.fill_mastic = 0;
    sd.seed = 7;
    sd.threads = 1;
    adem_specimen *s = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_generate(&s, &sd));
    return s;
}

/* 100 x 30 mm section, wheel travel 50 mm, lambda 1000 (a pass is 1.4 ms of DEM time), four
 * passes */
static void small_def(adem_wheel_tracking_def *d, const adem_specimen *src, int threads)
{
    adem_wheel_tracking_def_init(d);
    d->source = src;
    d->wheel.travel = 0.05;
    d->lambda = 1000.0;
    d->passes = 4;
    d->threads = threads;
}

static int count_pass(adem_wheel_tracking *wt, const adem_wheel_tracking_pass *p, void *user)
{
    (void)wt, (void)p;
    ++*(int *)user;
    return 0;
}

START_TEST(test_small_section)
{
    adem_specimen *src = small_box();
    uint64_t hash[2];
    adem_wheel_tracking_pass P[2][4];
    for (int t = 0; t < 2; ++t) {
        adem_wheel_tracking_def d;
        small_def(&d, src, t + 1);
        adem_wheel_tracking *wt;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
        adem_wheel_tracking_info I;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I, wt));
        ck_assert_int_eq(I.passes_planned, 4);
        ck_assert_int_eq(I.plane_mode, 1);
        ck_assert_msg(I.bonds > 0 && I.aggregates > 0 && I.mastic_balls > 0, "a bonded section");
        /* the rubber is tuned on the frozen surface to the 22 mm patch (to its staircase: one
         * contact more or less at one of the 51 positions moves the mean by ~0.04 mm), so the
         * nominal pressure is the standard's 0.7 MPa within its +-0.05 */
        ck_assert_msg(fabs(I.rubber_patch_mean - 0.022) < 1e-4, "rubber patch %g mm",
                      1e3 * I.rubber_patch_mean);
        ck_assert_msg(fabs(I.rubber_pressure - 0.7e6) < 0.05e6, "rubber pressure %g MPa",
                      1e-6 * I.rubber_pressure);
        /* the lattice factor maps the mastic's plane-strain modulus E / (1 - nu^2) onto the
         * hexagonal monolayer's E_2D / k_n = 2 sqrt(3) (1 + b) / (3 + b) (test_hex_lattice_modulus
         * checks that closed form against the DEM) */
        double bb = I.micro.K_ms / I.micro.K_mn;
        ADEM_ASSERT_REL(I.lattice_factor,
                        1.0 / (1.0 - 0.35 * 0.35) / (2.0 * sqrt(3.0) * (1.0 + bb) / (3.0 + bb)),
                        1e-12, "the section's lattice factor");
        ck_assert_msg(I.rubber_patch_sd > 0.0 && I.rubber_deflection > 0.0 &&
                          I.wheel_stiffness > 0.0,
                      "patch sd %g, deflection %g, k %g", I.rubber_patch_sd,
                      I.rubber_deflection, I.wheel_stiffness);
        int calls = 0;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_run(wt, 0, count_pass, &calls));
        ck_assert_int_eq(calls, 4);
        size_t n = 0;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(P[t], 4, &n, wt));
        ck_assert_int_eq(n, 4);
        adem_world *w;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&w, NULL, NULL, wt));
        hash[t] = adem_world_state_hash(w);
        /* the micromechanics answer for every aggregate and contact type */
        size_t na = 0;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_aggregates_get(NULL, 0, &na, wt));
        ck_assert_int_eq((int64_t)na, I.aggregates);
        adem_wheel_tracking_aggregate *A = malloc(na * sizeof *A);
        ADEM_OK_OR_FAIL(adem_wheel_tracking_aggregates_get(A, na, &na, wt));
        double moved = 0.0;
        for (size_t k = 0; k < na; ++k) {
            /* plane mode: no motion along y, rotation about y only */
            /* plane mode keeps y exactly; the rotation about y is exact up to the rounding of
             * the quaternion products (1e-12 rad over these few thousand steps) */
            ck_assert_msg(A[k].dx[1] == 0.0 && fabs(A[k].rotation[0]) < 1e-12 &&
                              fabs(A[k].rotation[2]) < 1e-12,
                          "aggregate %zu left the plane: dy %g, rotation (%g, %g, %g)", k,
                          A[k].dx[1], A[k].rotation[0], A[k].rotation[1], A[k].rotation[2]);
            moved += fabs(A[k].dx[2]);
        }
        ck_assert_msg(moved > 0.0, "the aggregates moved");
        free(A);
        adem_wheel_tracking_contacts C[2 * ADEM_WT_CONTACT_TYPES];
        int64_t broken = -1;
        double coord = -1;
        ADEM_OK_OR_FAIL(
            adem_wheel_tracking_contacts_get(C, 2 * ADEM_WT_CONTACT_TYPES, &broken, &coord, wt));
        ck_assert_msg(C[2 * ADEM_WT_CONTACT_MASTIC_MASTIC + 1].count > 0, "mastic bonds counted");
        ck_assert_msg(C[2 * ADEM_WT_CONTACT_WHEEL].count > 0, "wheel contacts counted");
        ck_assert_msg(C[2 * ADEM_WT_CONTACT_MOULD].count > 0, "mould contacts counted");
        ck_assert_msg(broken >= 0 && coord >= 0.0, "broken bonds and coordination reported");
        adem_wheel_tracking_destroy(wt);
    }
    /* bit-identical on 1 and 2 threads */
    ck_assert_msg(hash[0] == hash[1], "state hash %016llx (1 thread) vs %016llx (2 threads)",
                  (unsigned long long)hash[0], (unsigned long long)hash[1]);
    for (int k = 0; k < 4; ++k)
        ck_assert_msg(P[0][k].rut == P[1][k].rut, "pass %d rut differs between thread counts",
                      k + 1);
    /* the rut grows: pass 1 is the reference (0), the last crossing sits lower than the
     * second (the gauge samples one point: which stone is under it decides single passes, so
     * pass 2 alone may sit a few um above pass 1); the mean surface settlement is positive and
     * grows */
    ck_assert_msg(P[0][0].rut == 0.0, "rut of pass 1 is the reference");
    ck_assert_msg(P[0][3].rut > P[0][1].rut && P[0][3].rut > 0.0, "rut %g, %g, %g mm",
                  1e3 * P[0][1].rut, 1e3 * P[0][2].rut, 1e3 * P[0][3].rut);
    ck_assert_msg(P[0][3].settlement > P[0][0].settlement && P[0][0].settlement > 0.0,
                  "settlement %g -> %g mm", 1e3 * P[0][0].settlement, 1e3 * P[0][3].settlement);
    for (int k = 0; k < 4; ++k)
        ck_assert_msg(P[0][k].patch > 0.0 && P[0][k].pressure > 0.0, "patch and pressure measured");
    adem_specimen_destroy(src);
}
END_TEST

/* ---- the 3-D option ------------------------------------------------------------------------ */

/* Runs the test's one pass: it settles and holds the mean load within 0.5 %. */
static adem_wheel_tracking_pass one_pass_settles(adem_wheel_tracking *wt, const char *what)
{
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(wt, 0, NULL, NULL));
    adem_wheel_tracking_pass P[1];
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(P, 1, &n, wt));
    ck_assert_int_eq(n, 1);
    ck_assert_msg(P[0].settlement > 0.0, "%s settles: %g m", what, P[0].settlement);
    ck_assert_msg(fabs(P[0].load_error_mean) < 5e-3, "%s: mean load error %g", what,
                  P[0].load_error_mean);
    return P[0];
}

/* No body's centre leaves lo - margin < y < hi + margin. */
static void bodies_inside_y(adem_wheel_tracking *wt, double lo, double hi, double margin)
{
    adem_world *w;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&w, NULL, NULL, wt));
    int64_t nb = adem_world_body_count(w);
    double *x = malloc(3 * (size_t)nb * sizeof *x);
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_POSITION, 0, nb, x, 3 * (size_t)nb));
    for (int64_t k = 0; k < nb; ++k)
        ck_assert_msg(x[3 * k + 1] > lo - margin && x[3 * k + 1] < hi + margin,
                      "body %lld left the y range: y = %g", (long long)k, x[3 * k + 1]);
    free(x);
}

START_TEST(test_slab_mode)
{
    /* the same small box with its 3-D mastic, run as a slab in its mould (bottom, ends, sides):
     * it builds, bonds, runs a pass with the wheel loaded as given (not per thickness), and
     * no body leaves the mould's y range by more than a ball radius */
    adem_specimen_def sd;
    adem_specimen_def_init(&sd);
    sd.mould = ADEM_MOULD_BOX;
    sd.mould_size[0] = 0.1, sd.mould_size[1] = 0.03, sd.mould_size[2] = 0.03;
    sd.seed = 7;
    sd.threads = 1;
    adem_specimen *src = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_generate(&src, &sd));
    adem_wheel_tracking_def d;
    small_def(&d, src, 2);
    d.specimen = ADEM_WHEEL_TRACKING_SLAB;
    d.passes = 1;
    adem_wheel_tracking *wt;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
    adem_wheel_tracking_info I;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I, wt));
    ck_assert_int_eq(I.plane_mode, 0);
    ck_assert_msg(I.wheel_load == d.wheel.load, "slab: the full load (%g N)", I.wheel_load);
    ck_assert_msg(I.bonds > 0, "slab bonded");
    one_pass_settles(wt, "slab");
    bodies_inside_y(wt, I.lo[1], I.hi[1], 1e-3);
    adem_wheel_tracking_destroy(wt);
    adem_specimen_destroy(src);
}
END_TEST

START_TEST(test_rubber_fit_centre)
{
    /* the rubber tuned within half a patch of the centre (where the gauge reads) instead of
     * over the travel: the fit's own patch is the target there to a fraction of the surface
     * spacing (a staircase over 23 positions), and the stiffness is another one */
    adem_specimen *src = small_box();
    double k[2], patch[2], sd[2];
    for (int m = 0; m < 2; ++m) {
        adem_wheel_tracking_def d;
        small_def(&d, src, 1);
        d.rubber_fit = m ? ADEM_RUBBER_FIT_CENTRE : ADEM_RUBBER_FIT_PATH;
        adem_wheel_tracking *wt;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
        adem_wheel_tracking_info I;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I, wt));
        k[m] = I.wheel_stiffness, patch[m] = I.rubber_patch_mean, sd[m] = I.rubber_patch_sd;
        ck_assert_msg(fabs(I.rubber_patch_mean - d.patch_length) <= 0.25 * I.surface_spacing,
                      "fit %d: patch %g m against %g (spacing %g)", m, I.rubber_patch_mean,
                      d.patch_length, I.surface_spacing);
        adem_wheel_tracking_destroy(wt);
    }
    printf("rubber fit: path k %.1f N/m (patch %.2f +- %.2f mm), centre k %.1f N/m (%.2f +- "
           "%.2f mm)\n",
           k[0], 1e3 * patch[0], 1e3 * sd[0], k[1], 1e3 * patch[1], 1e3 * sd[1]);
    ck_assert_msg(k[0] != k[1], "the centre's fit is its own");
    adem_wheel_tracking_def d;
    small_def(&d, src, 1);
    d.rubber_fit = (adem_rubber_fit)7;
    adem_wheel_tracking *bad = NULL;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&bad, &d), ADEM_ERR_INVALID, "def->rubber_fit");
    adem_specimen_destroy(src);
}
END_TEST

START_TEST(test_micro_basis)
{
    /* micro_basis = ADEM_MICRO_BULK: parameters of the bulk FCC lattice (a creep calibration's
     * micro_bulk) mapped onto the run's lattice. Given Liu/Dai/You's parameters over the FCC
     * factor (the bulk lattice's own, exactly), the section must get what it makes by itself
     * from the macro model (LDY x its monolayer's factor) and the slice the given ones (what
     * it makes by itself too); as given, the section would run the FCC ones unchanged. */
    adem_specimen *src = small_box();
    adem_wheel_tracking_def d;
    small_def(&d, src, 1);
    adem_wheel_tracking *wt;
    adem_wheel_tracking_info I0, I1, I2;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I0, wt));
    adem_wheel_tracking_destroy(wt);
    double b = I0.micro.K_ms / I0.micro.K_mn, f_fcc = (3.0 + b) / (2.0 * sqrt(2.0) * (1.0 + 3.0 * b));
    adem_burgers_micro bulk = I0.micro;
    double *v = &bulk.K_mn;
    for (int k = 0; k < 8; ++k)
        v[k] *= f_fcc / I0.lattice_factor;
    d.micro = bulk;
    d.micro_basis = ADEM_MICRO_BULK;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I1, wt));
    adem_wheel_tracking_destroy(wt);
    ADEM_ASSERT_REL(I1.lattice_factor, I0.lattice_factor / f_fcc, 1e-12, "section: f_hex / f_fcc");
    ADEM_ASSERT_REL(I1.lattice_factor, 0.8091 / 0.5644, 1e-3, "1.43 at b = 1/2.7, nu = 0.35");
    const double *a = &I0.micro.K_mn, *c = &I1.micro.K_mn;
    for (int k = 0; k < 8; ++k)
        ADEM_ASSERT_REL(c[k], a[k], 1e-12, "section: the bulk parameters mapped");
    d.specimen = ADEM_WHEEL_TRACKING_SLICE;
    d.slice_thickness = 0.008;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I2, wt));
    adem_wheel_tracking_destroy(wt);
    ck_assert_msg(I2.lattice_factor == 1.0, "3-D: the bulk parameters as they are");
    c = &I2.micro.K_mn;
    for (int k = 0; k < 8; ++k)
        ADEM_ASSERT_REL(c[k], v[k], 1e-15, "slice: the bulk parameters");
    d.micro_basis = (adem_micro_basis)7;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &d), ADEM_ERR_INVALID, "def->micro_basis");
    adem_specimen_destroy(src);
}
END_TEST

START_TEST(test_slice_mode)
{
    /* the small box cut into an 8 mm slice between frictionless side walls: the load per
     * thickness, no plane mode, the side walls push only along y (their reactions have no x or
     * z part: normal springs without friction), the slab settles under the wheel, no body leaves
     * the slice, and 1 and 2 threads give the same state bit for bit */
    adem_specimen *src = small_box();
    uint64_t hash[2] = {0, 0};
    for (int run = 0; run < 2; ++run) {
        adem_wheel_tracking_def d;
        small_def(&d, src, run + 1);
        d.specimen = ADEM_WHEEL_TRACKING_SLICE;
        d.slice_thickness = 0.008;
        d.passes = 1;
        adem_wheel_tracking *wt;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&wt, &d));
        adem_wheel_tracking_info I;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&I, wt));
        ck_assert_int_eq(I.plane_mode, 0);
        ADEM_ASSERT_REL(I.thickness, 0.008, 1e-12, "slice thickness");
        ADEM_ASSERT_REL(I.wheel_load, d.wheel.load * 0.008 / d.wheel.width, 1e-12,
                        "load per thickness");
        /* 3-D mastic: the bulk FCC lattice's factor (E d / k_n = 2 sqrt 2 (1 + 3b) / (3 + b),
         * checked against the DEM by test_fcc_bulk_modulus) */
        double bb = I.micro.K_ms / I.micro.K_mn;
        ADEM_ASSERT_REL(I.lattice_factor, (3.0 + bb) / (2.0 * sqrt(2.0) * (1.0 + 3.0 * bb)),
                        1e-12, "the slice's lattice factor");
        ADEM_ASSERT_REL(I.lattice_factor, 0.5644, 1e-3, "0.564 at b = 1 / 2.7");
        adem_fixture *m[5];
        size_t nm = 0;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_mould_get(m, 5, &nm, wt));
        ck_assert_int_eq(nm, 5);
        adem_wheel_tracking_pass P = one_pass_settles(wt, "slice");
        double Fs = 0.0;
        for (int k = 3; k < 5; ++k) {
            double F[3];
            ADEM_OK_OR_FAIL(adem_fixture_wall_force(m[k], 0, F));
            ck_assert_msg(fabs(F[0]) + fabs(F[2]) <= 1e-12 * (fabs(F[1]) + 1e-30),
                          "side wall %d: tangential reaction (%g, %g) against %g N normal", k,
                          F[0], F[2], F[1]);
            Fs += fabs(F[1]);
        }
        ck_assert_msg(Fs > 0.0, "the side walls hold the slice (%g N)", Fs);
        bodies_inside_y(wt, I.lo[1], I.hi[1], 0.0);
        adem_world *w;
        ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&w, NULL, NULL, wt));
        hash[run] = adem_world_state_hash(w);
        if (run == 0)
            printf("slice mode: %lld bodies, %lld spheres, %lld bonds, settlement %.4f mm after a "
                   "pass, side walls %.3f N\n",
                   (long long)I.bodies, (long long)I.spheres, (long long)I.bonds,
                   1e3 * P.settlement, Fs);
        adem_wheel_tracking_destroy(wt);
    }
    ck_assert_msg(hash[0] == hash[1], "1 and 2 threads differ: %016llx %016llx",
                  (unsigned long long)hash[0], (unsigned long long)hash[1]);
    adem_specimen_destroy(src);
}
END_TEST

/* ---- checkpoint and restart ---------------------------------------------------------------- */

START_TEST(test_checkpoint_restart)
{
    /* 4 passes in one go against 2 passes, a checkpoint, a new test of the same definition
     * restored from it, and 2 more passes: bit-identical (state hash, every pass record but its
     * wall time), on 1 thread and restored onto 2 */
    adem_specimen *src = small_box();
    const char *path = "wheel_ckpt_test.h5";
    adem_wheel_tracking_def d;
    small_def(&d, src, 1);
    adem_wheel_tracking *a, *b;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&a, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(a, 4, NULL, NULL));
    adem_world *wa, *wb;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&wa, NULL, NULL, a));
    uint64_t ha = adem_world_state_hash(wa);
    adem_wheel_tracking_pass Pa[4], Pb[4];
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(Pa, 4, &n, a));
    for (int threads = 1; threads <= 2; ++threads) {
        small_def(&d, src, 1);
        ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&b, &d));
        ADEM_OK_OR_FAIL(adem_wheel_tracking_run(b, 2, NULL, NULL));
        ADEM_OK_OR_FAIL(adem_wheel_tracking_checkpoint_write(b, path));
        adem_wheel_tracking_destroy(b);
        small_def(&d, src, threads);
        ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&b, &d));
        ADEM_OK_OR_FAIL(adem_wheel_tracking_checkpoint_restore(b, path));
        ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(NULL, 0, &n, b));
        ck_assert_int_eq(n, 2);
        ADEM_OK_OR_FAIL(adem_wheel_tracking_run(b, 4, NULL, NULL));
        ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&wb, NULL, NULL, b));
        ck_assert_msg(adem_world_state_hash(wb) == ha,
                      "restored onto %d threads: hash %016llx vs %016llx uninterrupted", threads,
                      (unsigned long long)adem_world_state_hash(wb), (unsigned long long)ha);
        ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(Pb, 4, &n, b));
        for (int k = 0; k < 4; ++k)
            ck_assert_msg(Pa[k].rut == Pb[k].rut && Pa[k].settlement == Pb[k].settlement &&
                              Pa[k].load_mean == Pb[k].load_mean && Pa[k].patch == Pb[k].patch &&
                              Pa[k].steps == Pb[k].steps,
                          "pass %d differs after the restart", k + 1);
        /* a test that has run refuses a restore */
        ADEM_ASSERT_FAILS(adem_wheel_tracking_checkpoint_restore(b, path), ADEM_ERR_STATE,
                          "restore into a new one");
        adem_wheel_tracking_destroy(b);
    }
    /* another lambda: another model, refused by the checkpoint's make-up check */
    small_def(&d, src, 1);
    d.lambda = 500.0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&b, &d));
    adem_status st = adem_wheel_tracking_checkpoint_restore(b, path);
    ck_assert_msg(st != ADEM_OK, "a checkpoint of lambda 1000 restored into lambda 500");
    adem_wheel_tracking_destroy(b);
    adem_wheel_tracking_destroy(a);
    remove(path);
    adem_specimen_destroy(src);
}
END_TEST

static double pass_rut(adem_wheel_tracking *wt, int k)
{
    adem_wheel_tracking_pass P[8];
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(P, 8, &n, wt));
    ck_assert_msg(k < (int)n, "pass %d of %zu", k + 1, n);
    return P[k].rut;
}

START_TEST(test_state_transfer)
{
    /* A: 4 passes at lambda 1000. B: 2 passes, its state moved into C (lambda 1000) and D
     * (lambda 500), which run passes 3 and 4. */
    adem_specimen *src = small_box();
    adem_wheel_tracking_def d;
    adem_wheel_tracking *a, *b, *c, *dd;
    small_def(&d, src, 1);
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&a, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(a, 4, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&b, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&c, &d));
    ADEM_ASSERT_FAILS(adem_wheel_tracking_state_transfer(c, b), ADEM_ERR_STATE,
                      "not completed a pass");
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(b, 2, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_state_transfer(c, b));
    d.lambda = 500.0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&dd, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_state_transfer(dd, b));
    /* what moved: velocities times 500 / 1000 (exactly: one product), the wheel on D's
     * schedule, the pass records */
    adem_world *wb, *wd;
    adem_fixture *fb, *fd;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&wb, &fb, NULL, b));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&wd, &fd, NULL, dd));
    const int64_t nb = adem_world_body_count(wb);
    double *vb = malloc(3 * (size_t)nb * sizeof *vb), *vd = malloc(3 * (size_t)nb * sizeof *vd);
    ADEM_OK_OR_FAIL(adem_world_get_state(wb, ADEM_STATE_VELOCITY, 0, nb, vb, 3 * (size_t)nb));
    ADEM_OK_OR_FAIL(adem_world_get_state(wd, ADEM_STATE_VELOCITY, 0, nb, vd, 3 * (size_t)nb));
    for (int64_t q = 0; q < 3 * nb; ++q)
        ck_assert_msg(vd[q] == vb[q] * 0.5, "velocity %lld: %g vs %g", (long long)q, vd[q],
                      vb[q]);
    ADEM_OK_OR_FAIL(adem_world_get_state(wb, ADEM_STATE_POSITION, 0, nb, vb, 3 * (size_t)nb));
    ADEM_OK_OR_FAIL(adem_world_get_state(wd, ADEM_STATE_POSITION, 0, nb, vd, 3 * (size_t)nb));
    ck_assert(memcmp(vb, vd, 3 * (size_t)nb * sizeof *vb) == 0);
    free(vb), free(vd);
    size_t hb = 0, hd = 0;
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(NULL, 0, &hb, wb));
    ADEM_OK_OR_FAIL(adem_world_contact_states_get(NULL, 0, &hd, wd));
    ck_assert_msg(hb == hd && hb > 0, "%zu histories moved into %zu", hb, hd);
    adem_wheel_state sb, sd;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&sb, fb));
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&sd, fd));
    adem_wheel_tracking_info Ib, Id;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&Ib, b));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_info_get(&Id, dd));
    /* (twice B's clock but for the start delays, each rounded up to whole steps) */
    ck_assert_msg(fabs(sd.clock - 2.0 * sb.clock) <= 2.0 * (Id.dt + Ib.dt), "clock %g vs %g",
                  sd.clock, sb.clock);
    ck_assert(sd.passes_done == 2 && sd.crossings == sb.crossings);
    ck_assert(sd.servo_integral == 0.5 * sb.servo_integral);
    ck_assert(memcmp(sd.position, sb.position, sizeof sd.position) == 0);
    ck_assert(pass_rut(dd, 1) == pass_rut(b, 1));
    /* on from there: passes 3 and 4 */
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(c, 4, NULL, NULL));
    const char *ck = "wheel_transfer_test.h5";
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(dd, 3, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_checkpoint_write(dd, ck));
    /* G: D's state after pass 3 back at lambda 1000 for pass 4 */
    adem_wheel_tracking *g;
    small_def(&d, src, 1);
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&g, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_state_transfer(g, dd));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(g, 4, NULL, NULL));
    d.lambda = 500.0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(dd, 4, NULL, NULL));
    adem_wheel_tracking_pass P[4];
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_passes_get(P, 4, &n, dd));
    ck_assert_int_eq(n, 4);
    ck_assert(P[2].pass == 3 && P[3].pass == 4);
    /* D's passes take its own steps */
    ck_assert_int_eq(P[3].steps - P[2].steps, Id.steps_per_pass);
    double ra[2] = {pass_rut(a, 2) - pass_rut(a, 1), pass_rut(a, 3) - pass_rut(a, 2)};
    double rc[2] = {pass_rut(c, 2) - pass_rut(c, 1), pass_rut(c, 3) - pass_rut(c, 2)};
    double rd[2] = {P[2].rut - P[1].rut, P[3].rut - P[2].rut};
    fprintf(stderr, "state transfer after pass 2: rut increments of passes 3, 4: uninterrupted "
            "%.4f %.4f mm, moved at lambda 1000 %.4f %.4f, at lambda 500 %.4f %.4f; rut at 4: "
            "%.4f / %.4f / %.4f mm\n", 1e3 * ra[0], 1e3 * ra[1], 1e3 * rc[0], 1e3 * rc[1],
            1e3 * rd[0], 1e3 * rd[1], 1e3 * pass_rut(a, 3), 1e3 * pass_rut(c, 3),
            1e3 * P[3].rut);
    /* the same definition: on bit-identically */
    adem_world *wa, *wc;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&wa, NULL, NULL, a));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&wc, NULL, NULL, c));
    ck_assert_msg(adem_world_state_hash(wa) == adem_world_state_hash(wc),
                  "moved at the same lambda: not bit-identical to the uninterrupted run");
    const double rut4 = pass_rut(a, 3);
    ck_assert(pass_rut(c, 3) == rut4);
    /* the slower run ruts on from B's state (its first pass reads the deeper dent of the
     * slower wheel as rut: the gauge's zero is B's, wheel_tracking.h) */
    ck_assert_msg(P[2].rut > P[1].rut && P[3].rut > P[2].rut,
                  "lambda 500 from B: rut %g, %g, %g at passes 2-4", P[1].rut, P[2].rut,
                  P[3].rut);
    /* and the dent is the acceleration's, not the state's: back at lambda 1000 the gauge
     * reads about A's rut again (measured: 0.1208 against 0.1113 mm after a pass at lambda
     * 500 that read 0.091 mm more than A's pass 3) */
    const double jump = P[2].rut - pass_rut(a, 2), back = pass_rut(g, 3) - pass_rut(a, 3);
    fprintf(stderr, "state transfer: lambda 500 reads %.4f mm more than lambda 1000 at pass 3; "
            "back at lambda 1000, pass 4 reads %.4f mm more\n", 1e3 * jump, 1e3 * back);
    ck_assert_msg(jump > 0.0 && fabs(back) < 0.25 * jump, "dent %g m, back %g m", jump, back);
    adem_wheel_tracking_destroy(g);
    /* a checkpoint of the moved run restores with its schedule */
    adem_wheel_tracking *e;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&e, &d));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_checkpoint_restore(e, ck));
    ADEM_OK_OR_FAIL(adem_wheel_tracking_run(e, 4, NULL, NULL));
    adem_world *we;
    ADEM_OK_OR_FAIL(adem_wheel_tracking_parts_get(&we, NULL, NULL, e));
    ck_assert_msg(adem_world_state_hash(we) == adem_world_state_hash(wd),
                  "the moved run's checkpoint did not go on bit-identically");
    remove(ck);
    /* refused: a test that has run, NULL, another specimen */
    ADEM_ASSERT_FAILS(adem_wheel_tracking_state_transfer(c, b), ADEM_ERR_STATE, "dst has run");
    ADEM_ASSERT_FAILS(adem_wheel_tracking_state_transfer(NULL, b), ADEM_ERR_NULL, "dst");
    ADEM_ASSERT_FAILS(adem_wheel_tracking_state_transfer(c, NULL), ADEM_ERR_NULL, "src");
    adem_specimen_def sdf;
    adem_specimen_def_init(&sdf);
    sdf.mould = ADEM_MOULD_BOX;
    sdf.mould_size[0] = 0.1, sdf.mould_size[1] = 0.04, sdf.mould_size[2] = 0.03;
    sdf.fill_mastic = 0, sdf.seed = 8, sdf.threads = 1;
    adem_specimen *other = NULL;
    ADEM_OK_OR_FAIL(adem_specimen_generate(&other, &sdf));
    adem_wheel_tracking *f;
    small_def(&d, other, 1);
    ADEM_OK_OR_FAIL(adem_wheel_tracking_create(&f, &d));
    ADEM_ASSERT_FAILS(adem_wheel_tracking_state_transfer(f, b), ADEM_ERR_STATE, "specimen");
    adem_wheel_tracking_destroy(f);
    adem_specimen_destroy(other);
    adem_wheel_tracking_destroy(e);
    adem_wheel_tracking_destroy(a), adem_wheel_tracking_destroy(b);
    adem_wheel_tracking_destroy(c), adem_wheel_tracking_destroy(dd);
    adem_specimen_destroy(src);
}
END_TEST

/* ---- bad input --------------------------------------------------------------------------- */

START_TEST(test_bad_input)
{
    adem_world_def wdf;
    adem_world_def_init(&wdf);
    adem_world *w;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wdf));
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t m0;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &m0));
    adem_fixture *f = NULL;
    adem_wheel_def d;
    adem_wheel_def_init(&d);
    d.load = -765;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_INVALID, "def->load");
    ck_assert_ptr_null(f);
    adem_wheel_def_init(&d);
    d.radius = 0;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_INVALID, "def->radius");
    adem_wheel_def_init(&d);
    d.centre[2] = NAN;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_INVALID, "def->centre");
    adem_wheel_def_init(&d);
    d.direction[0] = 0, d.direction[1] = 1;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_INVALID, "perpendicular");
    adem_wheel_def_init(&d);
    d.start_delay = 0.01;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_INVALID, "def->start_delay");
    adem_wheel_def_init(&d);
    d.material = 5;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_RANGE, "def->material");
    d.version = 0;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, w, &d), ADEM_ERR_UNINIT, "adem_wheel_def_init");
    ADEM_ASSERT_FAILS(adem_fixture_wheel_create(&f, NULL, &d), ADEM_ERR_NULL, "world");
    /* not a wheel */
    adem_plane_def pd;
    adem_plane_def_init(&pd);
    adem_fixture *plane;
    ADEM_OK_OR_FAIL(adem_fixture_plane_create(&plane, w, &pd));
    adem_wheel_state s;
    ADEM_ASSERT_FAILS(adem_fixture_wheel_state_get(&s, plane), ADEM_ERR_INVALID, "not a wheel");
    adem_fixture_wheel_destroy(plane); /* a no-op on another fixture */
    adem_fixture_wheel_destroy(NULL);
    adem_world_destroy(w);

    adem_wheel_tracking *wt = NULL;
    adem_wheel_tracking_def td;
    adem_wheel_tracking_def_init(&td);
    td.lambda = 0.5;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_INVALID, "def->lambda");
    ck_assert_ptr_null(wt);
    adem_wheel_tracking_def_init(&td);
    td.micro_lambda = 500;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_INVALID, "micro_lambda");
    adem_wheel_tracking_def_init(&td);
    td.wheel.load = NAN;
    /* the wheel's own check runs when the wheel is made; the test's first */
    td.minutes = -1;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_INVALID, "def->minutes");
    adem_wheel_tracking_def_init(&td);
    td.wheel.load = -765.0; /* the wheel's fields are checked with the test's */
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_INVALID, "def->wheel.load");
    adem_wheel_tracking_def_init(&td);
    td.wheel.version = 0;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_UNINIT, "'def->wheel'");
    adem_wheel_tracking_def_init(&td);
    td.micro.K_mn = 1e5;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_INVALID, "all eight");
    td.version = 1;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_UNINIT,
                      "adem_wheel_tracking_def_init");
    /* a travel longer than the specimen */
    adem_specimen *src = small_box();
    small_def(&td, src, 1);
    td.wheel.travel = 0.3;
    ADEM_ASSERT_FAILS(adem_wheel_tracking_create(&wt, &td), ADEM_ERR_INVALID, "def->wheel.travel");
    ck_assert_ptr_null(wt);
    adem_specimen_destroy(src);
    adem_wheel_tracking_destroy(NULL);
}
END_TEST

/* ---- the rubber's tuning (lib/analysis/rubber.c) ------------------------------------------ */

/* A one-thread world without gravity over the box lo..hi. */
static adem_world *gravity_free_world(const double lo[3], const double hi[3])
{
    adem_world_def wdf;
    adem_world_def_init(&wdf);
    wdf.gravity[2] = 0.0;
    for (int k = 0; k < 3; ++k)
        wdf.lo[k] = lo[k], wdf.hi[k] = hi[k];
    wdf.threads = 1;
    adem_world *w = NULL;
    ADEM_OK_OR_FAIL(adem_world_create(&w, &wdf));
    return w;
}

/* A flat row of equal spheres (radius r, spacing s, centres on z = 0) under a wheel of radius
 * R: in the limit s -> 0 the sum of overlaps at a sinking e is the integral
 * (1/s) int_{-a}^{a} [(R + r) - sqrt(x^2 + c^2)] dx = (a (R + r) - c^2 asinh(a / c)) / s, with
 * c = R + r - e and a^2 = (R + r)^2 - c^2, and the contacts' extent (their points on the lines
 * to the centres, at R from the axle as delta -> 0 at the edge) is 2 a R / (R + r). So the
 * stiffness that makes a patch P under the load F is k = F s / (a (R + r) - c^2 asinh(a / c))
 * with a = P (R + r) / (2 R). s = 20 um: the outermost contact lies within s of a (0.2 % of a,
 * 0.6 % of k ~ a^-3) and the midpoint sum errs by O(s^2): 1 % tolerance. */
START_TEST(test_rubber_fit_closed_form)
{
    const double R = 0.1, r = 1e-5, sp = 2e-5, F = 30.6, P = 0.022;
    const size_t n = 10001;
    double *x = calloc(3 * n, sizeof *x), *rad = malloc(n * sizeof *rad);
    ck_assert_ptr_nonnull(x);
    ck_assert_ptr_nonnull(rad);
    for (size_t i = 0; i < n; ++i)
        x[3 * i] = -0.1 + sp * (double)i, rad[i] = r;
    rubber_surface rs = {.x = x, .r = rad, .n = n, .y_centre = 0.0, .half_width = 1e-3,
                         .x_from = 0.0, .x_to = 0.0, .samples = 1, .radius = R, .load = F};
    rubber_fit fit;
    ADEM_OK_OR_FAIL(rubber_fit_compute(&fit, &rs, P));
    double a = P * (R + r) / (2.0 * R), c = sqrt((R + r) * (R + r) - a * a);
    double k = F * sp / (a * (R + r) - c * c * asinh(a / c));
    ADEM_ASSERT_REL(fit.stiffness, k, 1e-2, "rubber stiffness against the closed form");
    ADEM_ASSERT_REL(fit.patch_mean, P, 2.0 * sp / P, "the fitted patch");
    ADEM_ASSERT_REL(fit.sink_mean, R + r - c, 1e-2, "the rubber's deflection");
    ck_assert_int_eq(fit.positions, 1);
    /* the patch falls as the rubber stiffens; no sphere under the path is ILL_POSED */
    rubber_fit stiff;
    ADEM_OK_OR_FAIL(rubber_patch_at(&stiff, &rs, 2.0 * fit.stiffness));
    ck_assert_msg(stiff.patch_mean < fit.patch_mean, "patch %g at 2k", stiff.patch_mean);
    rs.y_centre = 1.0;
    ck_assert_int_eq(rubber_fit_compute(&fit, &rs, P), ADEM_ERR_ILL_POSED);
    free(x), free(rad);
}
END_TEST

/* The fit's geometry is the DEM's: a wheel standing with the load on a row of fixed balls
 * (r = 0.5 mm, 1 mm apart) with the stiffness the fit gives for a 22 mm patch comes to rest at
 * the axle height and with the patch that the fit predicts. The servo holds the load to 0.2 %,
 * which moves the axle by 0.2 % of the ~0.9 mm deflection (2 um: tolerance 5 um); the patch
 * matches to one ball spacing a side (a threshold contact may or may not be in). */
START_TEST(test_rubber_fit_dem)
{
    const double R = 0.1, r = 5e-4, F = 30.6;
    const size_t n = 201;
    double x[3 * 201] = {0}, rad[201];
    for (size_t i = 0; i < n; ++i)
        x[3 * i] = -0.1 + 1e-3 * (double)i, x[3 * i + 2] = r, rad[i] = r;
    const double xw = -0.005; /* the wheel stands at the start of a 10 mm travel about 0 */
    rubber_surface rs = {.x = x, .r = rad, .n = n, .y_centre = 0.0, .half_width = 1e-3,
                         .x_from = xw, .x_to = xw, .samples = 1, .radius = R, .load = F};
    rubber_fit fit;
    ADEM_OK_OR_FAIL(rubber_fit_compute(&fit, &rs, 0.022));
    const double box_lo[3] = {-0.12, -0.02, -0.01}, box_hi[3] = {0.12, 0.02, 0.25};
    adem_world *w = gravity_free_world(box_lo, box_hi);
    adem_material_def md;
    adem_material_def_init(&md);
    int32_t ball, rubber;
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &ball));
    ADEM_OK_OR_FAIL(adem_world_add_material(w, &md, &rubber));
    adem_linear_def ld;
    adem_linear_def_init(&ld);
    ld.kn = fit.stiffness, ld.ks = fit.stiffness * 2.0 / 7.0, ld.friction = 0.5;
    adem_contact_model *m;
    ADEM_OK_OR_FAIL(adem_contact_model_linear_create(&m, &ld));
    ADEM_OK_OR_FAIL(adem_world_set_contact_model(w, ball, rubber, m));
    adem_contact_model_destroy(m);
    int64_t first;
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, ball, n, x, rad, &first));
    for (size_t k = 0; k < n; ++k)
        ADEM_OK_OR_FAIL(adem_world_set_fixed(w, first + (int64_t)k, 1));
    adem_wheel_def wd;
    adem_wheel_def_init(&wd);
    wd.radius = R, wd.width = 2e-3, wd.travel = 0.01, wd.pass_time = 0.1;
    wd.load = F, wd.load_ramp_time = 0.004, wd.start_delay = 1.0;
    wd.centre[0] = 0.0, wd.centre[1] = 0.0, wd.centre[2] = R + 2.0 * r + 1e-4;
    wd.contact_stiffness = fit.stiffness, wd.max_velocity = 0.5, wd.material = rubber;
    adem_fixture *wheel, *cyl;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_create(&wheel, w, &wd));
    ADEM_OK_OR_FAIL(adem_fixture_wheel_cylinder_get(&cyl, wheel));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = 1e-6;
    adem_integrator *it;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, 20000, NULL, NULL));
    adem_wheel_state s;
    ADEM_OK_OR_FAIL(adem_fixture_wheel_state_get(&s, wheel));
    ADEM_ASSERT_REL(s.load, F, 2e-3, "the standing wheel's load");
    ck_assert_msg(fabs(s.position[0] - xw) < 1e-12, "the wheel stands at %g", s.position[0]);
    double z_fit = R + 2.0 * r - fit.sink_mean;
    ck_assert_msg(fabs(s.position[2] - z_fit) < 5e-6, "axle at %.7f m, the fit says %.7f m",
                  s.position[2], z_fit);
    /* the contacts: the same set and points as the fit's model at the DEM's axle height (each
     * point on the line from the axle to the centre, delta / 2 inside the wheel's surface) */
    adem_wall_contact_info ci[64];
    size_t nc = 0;
    ADEM_OK_OR_FAIL(adem_fixture_contacts_get(ci, 64, &nc, cyl));
    ck_assert_msg(nc > 10 && nc < 64, "%zu wheel contacts", nc);
    double lo = INFINITY, hi = -INFINITY, elo = INFINITY, ehi = -INFINITY, sum = 0.0;
    size_t ne = 0;
    for (size_t k = 0; k < nc; ++k)
        lo = fmin(lo, ci[k].point[0]), hi = fmax(hi, ci[k].point[0]), sum += ci[k].overlap;
    for (size_t i = 0; i < n; ++i) {
        double dx = x[3 * i] - s.position[0], dz = x[3 * i + 2] - s.position[2];
        double d = sqrt(dx * dx + dz * dz), delta = R + r - d;
        if (delta <= 0.0) continue;
        double xp = s.position[0] + dx * (R - 0.5 * delta) / d;
        elo = fmin(elo, xp), ehi = fmax(ehi, xp), ++ne;
    }
    ck_assert_int_eq(nc, ne);
    ck_assert_msg(fabs(lo - elo) < 1e-9 && fabs(hi - ehi) < 1e-9,
                  "DEM patch %.9f .. %.9f m, the model's %.9f .. %.9f m", lo, hi, elo, ehi);
    ADEM_ASSERT_REL(fit.stiffness * sum, F, 2e-3, "k x the sum of overlaps is the load");
    /* and the fit's patch is the model's at its own height: within one spacing a side of the
     * DEM's (here the outermost pair sits at the threshold: 0.3 um deeper brings it in) */
    ck_assert_msg(fabs((hi - lo) - fit.patch_mean) <= 2e-3 + 1e-9, "DEM patch %g mm, fit %g mm",
                  1e3 * (hi - lo), 1e3 * fit.patch_mean);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
}
END_TEST

/* ---- the section's mastic lattice: the hexagonal monolayer's modulus ---------------------- */

/* A triangular (hexagonal close-packed) monolayer of balls of diameter d joined by springs k_n
 * and k_s = b k_n, strained uniformly by eps, carries the 2-D stress
 *   sigma = (2 / sqrt 3) [ (3/8)(k_n - k_s) tr(eps) I + (3/4)(k_n + k_s) eps ]
 * (the sum over its three bond directions, 60 degrees apart, of d n (x) f per cell area
 * sqrt(3) d^2 / 2), so its in-plane Young's modulus is E_2D = 2 sqrt(3) k_n (1 + b) / (3 + b)
 * and its Poisson ratio nu_2D = (1 - b) / (3 + b): the closed form the wheel tracking's
 * lattice factor divides by. The DEM check: a 24 x 21 patch of bonded Burger's contacts (rigid
 * Kelvin element, no Maxwell dashpot: the spring K_m alone) in plane mode, every ball driven
 * along the affine field of uniaxial stress (eps_zz = -1e-4, eps_xx = nu_2D 1e-4) over 100
 * steps; the contact forces then give, on the top row's middle balls, the traction
 * sigma_zz d = E_2D eps_zz d per ball and none along x, and nothing on the interior balls.
 * Tolerance 1e-3: the bonds rotate by O(eps) and the incremental shear springs see the
 * geometry change at O(eps) of the force. */
START_TEST(test_hex_lattice_modulus)
{
    const double r = 5e-4, dd = 2.0 * r, kn = 1e5, b = 0.4, ks = b * kn;
    const int NX = 24, NZ = 21;
    const double E2 = 2.0 * sqrt(3.0) * kn * (1.0 + b) / (3.0 + b), nu2 = (1.0 - b) / (3.0 + b);
    const double lo[3] = {-0.01, -0.005, -0.01}, hi[3] = {0.04, 0.005, 0.04};
    adem_world *w = gravity_free_world(lo, hi);
    const int32_t mat = adem_test_elastic_material(w, kn, ks);
    const int n = NX * NZ;
    double *x = calloc(3 * (size_t)n, sizeof *x), *rad = malloc((size_t)n * sizeof *rad);
    double *v = calloc(3 * (size_t)n, sizeof *v), *f = calloc(3 * (size_t)n, sizeof *f);
    ck_assert_ptr_nonnull(x);
    ck_assert_ptr_nonnull(rad);
    ck_assert_ptr_nonnull(v);
    ck_assert_ptr_nonnull(f);
    for (int j = 0; j < NZ; ++j)
        for (int i = 0; i < NX; ++i) {
            int k = j * NX + i;
            x[3 * k] = (i + 0.5 * (j % 2)) * dd, x[3 * k + 2] = j * dd * sqrt(3.0) / 2.0;
            rad[k] = r;
        }
    int64_t first;
    ADEM_OK_OR_FAIL(adem_world_add_balls(w, mat, (size_t)n, x, rad, &first));
    int64_t nb = 0;
    ADEM_OK_OR_FAIL(adem_world_bond_contacts(w, mat, mat, 1e-9, &nb));
    /* bonds: 3 per ball less the boundary's */
    /* NZ rows of NX - 1 horizontal bonds, NZ - 1 gaps of 2 NX - 1 diagonal ones */
    ck_assert_int_eq(nb, (int64_t)(NZ * (NX - 1) + (NZ - 1) * (2 * NX - 1)));
    const double ezz = -1e-4, exx = nu2 * 1e-4, T = 1e-3;
    const int steps = 100;
    for (int k = 0; k < n; ++k) {
        v[3 * k] = exx / T * x[3 * k], v[3 * k + 2] = ezz / T * x[3 * k + 2];
        ADEM_OK_OR_FAIL(adem_world_set_fixed(w, first + k, 1));
    }
    ADEM_OK_OR_FAIL(adem_world_set_state(w, ADEM_STATE_VELOCITY, first, n, v));
    adem_integrator_def id;
    adem_integrator_def_init(&id);
    id.dt = T / steps, id.plane_axis = 1;
    adem_integrator *it;
    ADEM_OK_OR_FAIL(adem_integrator_create(&it, w, &id));
    ADEM_OK_OR_FAIL(adem_integrator_run_steps(it, steps, NULL, NULL));
    ADEM_OK_OR_FAIL(adem_world_get_state(w, ADEM_STATE_FORCE, first, n, f, 3 * (size_t)n));
    /* the top row's middle half: each ball carries sigma_zz d (pulled up by the compressed
     * lattice below: the contact force on it is +|sigma_zz| d along z) */
    const double want = -E2 * ezz * dd;
    for (int i = NX / 4; i < 3 * NX / 4; ++i) {
        int k = (NZ - 1) * NX + i;
        ADEM_ASSERT_REL(f[3 * k + 2], want, 1e-3, "top-row traction = E_2D eps_zz d");
        ck_assert_msg(fabs(f[3 * k]) < 1e-3 * want, "top ball %d: shear traction %g N", i,
                      f[3 * k]);
    }
    /* uniaxial stress: no net traction on a side (the zigzag edge's balls alternate: summed
     * over pairs of rows), equilibrium inside */
    double worst_side = 0.0, worst_inside = 0.0;
    for (int j = 2; j < NZ - 2; ++j) {
        if (j % 2 == 0) {
            double fx = f[3 * (j * NX)] + f[3 * ((j + 1) * NX)];
            worst_side = fmax(worst_side, fabs(fx));
        }
        for (int i = 2; i < NX - 2; ++i) {
            int k = j * NX + i;
            worst_inside = fmax(worst_inside, hypot(f[3 * k], f[3 * k + 2]));
        }
    }
    ck_assert_msg(worst_side < 1e-3 * want, "side traction %g N against %g", worst_side, want);
    ck_assert_msg(worst_inside < 1e-3 * want, "interior force %g N against %g", worst_inside, want);
    adem_integrator_destroy(it);
    adem_world_destroy(w);
    free(x), free(rad), free(v), free(f);
}
END_TEST

Suite *wheel_suite(void)
{
    Suite *s = suite_create("wheel");
    struct {
        const char *name;
        const TTest *test;
    } cases[] = {{"drive_law", test_drive_law},
                 {"wheel_on_bed", test_wheel_on_bed},
                 {"wheel_pass_records", test_wheel_pass_records},
                 {"ds", test_ds},
                 {"small_section", test_small_section},
                 {"slab_mode", test_slab_mode},
                 {"slice_mode", test_slice_mode},
                 {"rubber_fit_centre", test_rubber_fit_centre},
                 {"micro_basis", test_micro_basis},
                 {"checkpoint_restart", test_checkpoint_restart},
        {"state_transfer", test_state_transfer},
                 {"bad_input", test_bad_input},
                 {"rubber_fit_closed_form", test_rubber_fit_closed_form},
                 {"rubber_fit_dem", test_rubber_fit_dem},
                 {"hex_lattice_modulus", test_hex_lattice_modulus}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        TCase *tc = tcase_create(cases[i].name);
        tcase_set_timeout(tc, 300);
        tcase_add_test(tc, cases[i].test);
        suite_add_tcase(s, tc);
    }
    return s;
}
