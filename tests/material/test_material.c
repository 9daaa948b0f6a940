/* Validation of lib/material: the macro Burger's model of the mastic against closed forms,
 * its calibration on synthetic creep data, the creep CSV reader and the macro -> micro
 * conversion. */
#include "testutil.h"

#include <asphaltdem/material.h>

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The parameters of examples/data/mastic_creep_60C.csv (SBS mastic at 60 C). */
static const adem_burgers_params TRUTH = {50e6, 5e9, 12e6, 180e6};
static const double SIGMA0 = 0.07e6, T_RAMP = 0.5;

/* ---- closed forms ---------------------------------------------------------------------- */

/* Creep compliance J(u) = 1/E1 + u/eta1 + (1 - exp(-u/tau))/E2, 0 before the load. */
static double ref_J(const adem_burgers_params *p, double u)
{
    if (u < 0.0) return 0.0;
    return 1.0 / p->E1 + u / p->eta1 - expm1(-p->E2 * u / p->eta2) / p->E2;
}

/* I(u) = integral of J from 0 to u = u/E1 + u^2/(2 eta1) + (u - tau (1 - exp(-u/tau)))/E2:
 * the strain per unit stress rate of a ramp started at u = 0. */
static double ref_I(const adem_burgers_params *p, double u)
{
    if (u <= 0.0) return 0.0;
    const double tau = p->eta2 / p->E2;
    return u / p->E1 + u * u / (2.0 * p->eta1) + (u + tau * expm1(-u / tau)) / p->E2;
}

/* Ramp (rate r = s/tr over [0, tr]) then hold: the ramp is a rate r switched on at 0 and off
 * at tr, so by Boltzmann superposition eps = r [I(t) - I(t - tr)]. */
static double ref_ramp_hold(const adem_burgers_params *p, double s, double tr, double t)
{
    return s / tr * (ref_I(p, t) - ref_I(p, t - tr));
}

/* Creep-recovery: the unloading ramp at tu is the loading ramp with the opposite sign,
 * eps = r [I(t) - I(t - tr) - I(t - tu) + I(t - tu - tr)]. */
static double ref_creep_recovery(const adem_burgers_params *p, double s, double tr, double tu,
                                 double t)
{
    return s / tr *
           (ref_I(p, t) - ref_I(p, t - tr) - ref_I(p, t - tu) + ref_I(p, t - tu - tr));
}

/* Any piecewise linear history: a jump dS at t_k adds dS J(t - t_k), a change of slope dR at
 * t_k adds dR I(t - t_k). Right-continuous at jumps, like the library. */
static double ref_history(const adem_burgers_params *p, const double *kt, const double *ks,
                          size_t nk, double t)
{
    double eps = 0.0, slope = 0.0;
    for (size_t k = 0; k < nk && kt[k] <= t; ++k) {
        double jump = k == 0 ? ks[0] : (kt[k] == kt[k - 1] ? ks[k] - ks[k - 1] : 0.0);
        eps += jump * ref_J(p, t - kt[k]);
        if (k + 1 < nk && kt[k + 1] == kt[k]) continue; /* the jump's second knot sets it */
        double ns = k + 1 < nk ? (ks[k + 1] - ks[k]) / (kt[k + 1] - kt[k]) : 0.0;
        eps += (ns - slope) * ref_I(p, t - kt[k]);
        slope = ns;
    }
    return eps;
}

/* The sampling of the shipped file: t = 0, then log-spaced from 0.05 s to 1800 s. */
static void log_times(double *t, size_t n)
{
    t[0] = 0.0;
    for (size_t i = 1; i < n; ++i)
        t[i] = 0.05 * pow(1800.0 / 0.05, (double)(i - 1) / (double)(n - 2));
}

/* splitmix64 + Box-Muller: a fixed, platform-independent noise sequence. */
static uint64_t sm64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
static double gauss(uint64_t *s)
{
    double u1 = ((double)(sm64(s) >> 11) + 0.5) * 0x1.0p-53;
    double u2 = ((double)(sm64(s) >> 11) + 0.5) * 0x1.0p-53;
    return sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
}

static double max_rel_err(const double *got, const double *want, size_t n, size_t *at)
{
    double m = 0.0;
    for (size_t i = 0; i < n; ++i) {
        if (want[i] == 0.0 && got[i] == 0.0) continue;
        double e = fabs(got[i] - want[i]) / fabs(want[i]);
        if (e > m || isnan(e)) m = e, *at = i;
    }
    return m;
}

/* ---- analytic creep and the CVODES response -------------------------------------------- */

START_TEST(test_analytic_creep)
{
    const double t[3] = {0.0, 15.0, 1800.0};
    double eps[3];
    ADEM_OK_OR_FAIL(adem_burgers_creep_analytic(eps, &TRUTH, SIGMA0, t, 3));
    /* Hand values: 0.07e6/50e6 = 1.4e-3 at t = 0; at t = tau = 15 s add 0.07e6*15/5e9 and
     * (0.07e6/12e6)(1 - 1/e); rounding only, so 1e-14. */
    ADEM_ASSERT_REL(eps[0], 1.4e-3, 1e-14, "elastic strain sigma0/E1");
    ADEM_ASSERT_REL(eps[1], 1.4e-3 + 2.1e-4 + 0.07 / 12.0 * (1.0 - exp(-1.0)), 1e-14,
                    "one retardation time");
    ADEM_ASSERT_REL(eps[2], 1.4e-3 + 0.07e6 * 1800 / 5e9 + 0.07 / 12.0 * -expm1(-120.0), 1e-14,
                    "late creep");
}
END_TEST

START_TEST(test_step_vs_analytic)
{
    /* A single knot at t = 0: a true step, which the history allows. */
    adem_stress_history *h = NULL;
    const double kt[1] = {0.0}, ks[1] = {SIGMA0};
    ADEM_OK_OR_FAIL(adem_stress_history_create(&h, kt, ks, 1));
    enum { N = 120 };
    double t[N], got[N], want[N];
    for (int i = 0; i < N; ++i) t[i] = i == 0 ? 0.0 : 1e-3 * pow(1.8e6, (double)(i - 1) / (N - 2));
    ADEM_OK_OR_FAIL(adem_burgers_response(got, NULL, &TRUTH, h, t, N, NULL));
    ADEM_OK_OR_FAIL(adem_burgers_creep_analytic(want, &TRUTH, SIGMA0, t, N));
    size_t at = 0;
    double e = max_rel_err(got, want, N, &at);
    fprintf(stderr, "material: step vs analytic: max rel error %.2e (t = %g s)\n", e, t[at]);
    /* rtol 1e-10 on the internal strains; 1e-8 leaves room for the accumulated global error
     * over 1800 s. */
    ck_assert_msg(e <= 1e-8, "step: max relative error %.3e at t = %g s exceeds 1e-8", e, t[at]);
    adem_stress_history_destroy(h);
}
END_TEST

START_TEST(test_ramp_hold_closed_form)
{
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, SIGMA0, T_RAMP));
    ck_assert_uint_eq(adem_stress_history_count(h), 2);
    enum { N = 200 };
    double t[N + 3], got[N + 3], want[N + 3];
    log_times(t, N);
    /* Also exactly at the kink and just around it. */
    t[N] = T_RAMP, t[N + 1] = T_RAMP * (1 + 1e-9), t[N + 2] = 2000.0;
    double tmp[N + 3];
    memcpy(tmp, t, sizeof tmp);
    for (size_t i = 1; i < N + 3; ++i) /* insertion sort: the times must be non-decreasing */
        for (size_t j = i; j > 0 && tmp[j] < tmp[j - 1]; --j) {
            double x = tmp[j];
            tmp[j] = tmp[j - 1], tmp[j - 1] = x;
        }
    ADEM_OK_OR_FAIL(adem_burgers_response(got, NULL, &TRUTH, h, tmp, N + 3, NULL));
    for (size_t i = 0; i < N + 3; ++i) want[i] = ref_ramp_hold(&TRUTH, SIGMA0, T_RAMP, tmp[i]);
    size_t at = 0;
    double e = max_rel_err(got, want, N + 3, &at);
    fprintf(stderr, "material: ramp-hold vs closed form: max rel error %.2e (t = %g s)\n", e,
            tmp[at]);
    ck_assert_msg(e <= 1e-8, "ramp-hold: max relative error %.3e at t = %g s exceeds 1e-8 "
                  "(rtol 1e-10 plus global accumulation)", e, tmp[at]);
    adem_stress_history_destroy(h);
}
END_TEST

START_TEST(test_creep_recovery_closed_form)
{
    const double tu = 600.0;
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_creep_recovery(&h, SIGMA0, T_RAMP, tu));
    ck_assert_uint_eq(adem_stress_history_count(h), 4);
    enum { N = 240 };
    double t[N], got[N], want[N];
    for (int i = 0; i < N; ++i) t[i] = 1800.0 * pow((double)i / (N - 1), 2.0);
    ADEM_OK_OR_FAIL(adem_burgers_response(got, NULL, &TRUTH, h, t, N, NULL));
    for (int i = 0; i < N; ++i) want[i] = ref_creep_recovery(&TRUTH, SIGMA0, T_RAMP, tu, t[i]);
    size_t at = 0;
    double e = max_rel_err(got, want, N, &at);
    fprintf(stderr, "material: creep-recovery vs superposition: max rel error %.2e (t = %g s)\n",
            e, t[at]);
    /* After unloading the strain falls to the permanent flow strain (~0.8 %), so relative
     * errors stay meaningful; same 1e-8 budget as the ramp. */
    ck_assert_msg(e <= 1e-8, "creep-recovery: max relative error %.3e at t = %g s exceeds 1e-8",
                  e, t[at]);
    /* The recovered state: after a long rest only the flow strain s (tu)/eta1 is left. */
    const double tl[1] = {1e5};
    double late;
    ADEM_OK_OR_FAIL(adem_burgers_response(&late, NULL, &TRUTH, h, tl, 1, NULL));
    ADEM_ASSERT_REL(late, SIGMA0 * tu / TRUTH.eta1, 1e-8,
                    "permanent strain = sigma0 * (ramp-centred hold time) / eta1");
    adem_stress_history_destroy(h);

    /* Step loading and unloading (two jumps). */
    ADEM_OK_OR_FAIL(adem_stress_history_creep_recovery(&h, SIGMA0, 0.0, tu));
    const double ts[4] = {0.0, 300.0, tu, 900.0};
    double gs[4];
    ADEM_OK_OR_FAIL(adem_burgers_response(gs, NULL, &TRUTH, h, ts, 4, NULL));
    for (int i = 0; i < 4; ++i) {
        double w = SIGMA0 * (ref_J(&TRUTH, ts[i]) - ref_J(&TRUTH, ts[i] - tu));
        ADEM_ASSERT_REL(gs[i], w, 1e-8, "step creep-recovery, right-continuous at the jumps");
    }
    adem_stress_history_destroy(h);
}
END_TEST

START_TEST(test_cyclic_closed_form)
{
    adem_cyclic_load_def def;
    adem_cyclic_load_def_init(&def);
    def.n_cycles = 20;
    def.sigma_peak = 2e5;
    def.sigma_rest = 1e4;
    for (int shape = 0; shape < 3; ++shape) {
        def.shape = shape == 0 ? ADEM_PULSE_HAVERSINE : ADEM_PULSE_SQUARE;
        def.t_edge = shape == 2 ? 0.01 : 0.0;
        adem_stress_history *h = NULL;
        ADEM_OK_OR_FAIL(adem_stress_history_cyclic(&h, &def));
        size_t nk = adem_stress_history_count(h);
        ck_assert_uint_eq(nk, shape == 0 ? 20 * 17 + 1 : 20 * 4 + 1);
        double *kt = malloc(nk * sizeof *kt), *ks = malloc(nk * sizeof *ks);
        ADEM_OK_OR_FAIL(adem_stress_history_knots(kt, ks, nk, h));
        double sig;
        ADEM_OK_OR_FAIL(adem_stress_history_eval(&sig, h, 0.05));
        ADEM_ASSERT_REL(sig, 2e5, 1e-12, "peak in the middle of the first pulse");
        ADEM_OK_OR_FAIL(adem_stress_history_eval(&sig, h, 0.5));
        ADEM_ASSERT_REL(sig, 1e4, 1e-12, "rest stress between pulses");
        enum { N = 400 };
        double t[N], got[N], want[N];
        for (int i = 0; i < N; ++i) t[i] = 21.0 * (double)i / (N - 1);
        ADEM_OK_OR_FAIL(adem_burgers_response(got, NULL, &TRUTH, h, t, N, NULL));
        for (int i = 0; i < N; ++i) want[i] = ref_history(&TRUTH, kt, ks, nk, t[i]);
        size_t at = 0;
        double e = max_rel_err(got, want, N, &at);
        fprintf(stderr, "material: cyclic (%s) vs superposition: max rel error %.2e\n",
                shape == 0 ? "haversine" : shape == 1 ? "square" : "trapezoid", e);
        ck_assert_msg(e <= 1e-8, "cyclic shape %d: max relative error %.3e at t = %g s "
                      "exceeds 1e-8", shape, e, t[at]);
        free(kt);
        free(ks);
        adem_stress_history_destroy(h);
    }
}
END_TEST

START_TEST(test_sensitivities)
{
    adem_stress_history *h = NULL;
    const double kt[1] = {0.0}, ks[1] = {SIGMA0};
    ADEM_OK_OR_FAIL(adem_stress_history_create(&h, kt, ks, 1));
    enum { N = 60 };
    double t[N], eps[N], sens[4 * N];
    for (int i = 0; i < N; ++i) t[i] = 0.01 * pow(1.8e5, (double)i / (N - 1));
    ADEM_OK_OR_FAIL(adem_burgers_response(eps, sens, &TRUTH, h, t, N, NULL));
    const adem_burgers_params p = TRUTH;
    double colmax[4] = {0};
    double want[4 * N];
    for (int i = 0; i < N; ++i) {
        double e = exp(-p.E2 * t[i] / p.eta2);
        /* p d eps / d p of the analytic creep curve. */
        want[4 * i + 0] = -SIGMA0 / p.E1;
        want[4 * i + 1] = -SIGMA0 * t[i] / p.eta1;
        want[4 * i + 2] = SIGMA0 * (-(1.0 - e) / p.E2 + t[i] / p.eta2 * e);
        want[4 * i + 3] = -SIGMA0 * e * t[i] / p.eta2;
        for (int j = 0; j < 4; ++j) colmax[j] = fmax(colmax[j], fabs(want[4 * i + j]));
    }
    double worst = 0.0;
    for (int i = 0; i < 4 * N; ++i) {
        double err = fabs(sens[i] - want[i]) / colmax[i % 4];
        worst = fmax(worst, err);
        /* Sensitivity error control at the state tolerances (rtol 1e-10); 1e-7 of the column's
         * largest value since the eta2 column passes through zero at late times. */
        ck_assert_msg(err <= 1e-7, "sensitivity [%d][%d] = %.10g, expected %.10g (1e-7 of the "
                      "column maximum)", i / 4, i % 4, sens[i], want[i]);
    }
    fprintf(stderr, "material: log-parameter sensitivities: max error %.2e of column max\n",
            worst);
    adem_stress_history_destroy(h);
}
END_TEST

/* ---- calibration ----------------------------------------------------------------------- */

static void report_fit(const char *what, const adem_burgers_fit_result *r)
{
    fprintf(stderr,
            "material: fit %s: %d iterations, converged %d, rms %.3e, R^2 %.8f, cond %.3g\n"
            "  E1 %.6g +- %.3g, eta1 %.6g +- %.3g, E2 %.6g +- %.3g, eta2 %.6g +- %.3g\n"
            "  deviation/SE: %.2f %.2f %.2f %.2f; relative error %.2e %.2e %.2e %.2e\n",
            what, r->iterations, r->converged, r->rms, r->r2, r->condition, r->params.E1,
            r->std_error.E1, r->params.eta1, r->std_error.eta1, r->params.E2, r->std_error.E2,
            r->params.eta2, r->std_error.eta2,
            (r->params.E1 - TRUTH.E1) / r->std_error.E1,
            (r->params.eta1 - TRUTH.eta1) / r->std_error.eta1,
            (r->params.E2 - TRUTH.E2) / r->std_error.E2,
            (r->params.eta2 - TRUTH.eta2) / r->std_error.eta2,
            r->params.E1 / TRUTH.E1 - 1, r->params.eta1 / TRUTH.eta1 - 1,
            r->params.E2 / TRUTH.E2 - 1, r->params.eta2 / TRUTH.eta2 - 1);
}

static void assert_within_3se(const adem_burgers_fit_result *r, const char *what)
{
    const double got[4] = {r->params.E1, r->params.eta1, r->params.E2, r->params.eta2};
    const double se[4] = {r->std_error.E1, r->std_error.eta1, r->std_error.E2,
                          r->std_error.eta2};
    const double want[4] = {TRUTH.E1, TRUTH.eta1, TRUTH.E2, TRUTH.eta2};
    static const char *const name[4] = {"E1", "eta1", "E2", "eta2"};
    for (int j = 0; j < 4; ++j) {
        /* 3 standard errors: each holds with 99.7 % probability for a correct error model. */
        ck_assert_msg(fabs(got[j] - want[j]) <= 3.0 * se[j],
                      "%s: %s = %.6g, truth %.6g, outside 3 standard errors (%.3g)", what,
                      name[j], got[j], want[j], se[j]);
        /* The standard errors must be informative, not huge: below 20 % of the value. */
        ck_assert_msg(se[j] > 0 && se[j] < 0.2 * got[j], "%s: standard error of %s = %.3g",
                      what, name[j], se[j]);
    }
}

START_TEST(test_fit_noise_free)
{
    enum { N = 200 };
    double t[N], eps[N];
    log_times(t, N);
    for (int i = 0; i < N; ++i) eps[i] = ref_ramp_hold(&TRUTH, SIGMA0, T_RAMP, t[i]);
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, SIGMA0, T_RAMP));
    adem_burgers_fit_result r;
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, t, eps, N, NULL));
    report_fit("noise-free", &r);
    ck_assert_int_eq(r.converged, 1);
    /* 0.5 %: the brief's bound; the data are exact, so the fit should be far better. */
    ADEM_ASSERT_REL(r.params.E1, TRUTH.E1, 5e-3, "noise-free data");
    ADEM_ASSERT_REL(r.params.eta1, TRUTH.eta1, 5e-3, "noise-free data");
    ADEM_ASSERT_REL(r.params.E2, TRUTH.E2, 5e-3, "noise-free data");
    ADEM_ASSERT_REL(r.params.eta2, TRUTH.eta2, 5e-3, "noise-free data");
    ck_assert_msg(r.r2 > 1.0 - 1e-12, "R^2 = %.15g of exact data should be 1 to 1e-12", r.r2);

    /* Absolute weighting and a user starting point reach the same answer. */
    adem_burgers_fit_def def;
    adem_burgers_fit_def_init(&def);
    def.weighting = ADEM_FIT_ABSOLUTE;
    def.initial = (adem_burgers_params){20e6, 1e9, 40e6, 40e6};
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, t, eps, N, &def));
    report_fit("noise-free, absolute weights, user start", &r);
    ADEM_ASSERT_REL(r.params.E1, TRUTH.E1, 5e-3, "noise-free data");
    ADEM_ASSERT_REL(r.params.eta1, TRUTH.eta1, 5e-3, "noise-free data");
    ADEM_ASSERT_REL(r.params.E2, TRUTH.E2, 5e-3, "noise-free data");
    ADEM_ASSERT_REL(r.params.eta2, TRUTH.eta2, 5e-3, "noise-free data");
    adem_stress_history_destroy(h);
}
END_TEST

START_TEST(test_fit_noisy)
{
    enum { N = 200 };
    double t[N], eps[N];
    log_times(t, N);
    uint64_t seed = 12345;
    for (int i = 0; i < N; ++i)
        eps[i] = ref_ramp_hold(&TRUTH, SIGMA0, T_RAMP, t[i]) * (1.0 + 0.01 * gauss(&seed));
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, SIGMA0, T_RAMP));
    adem_burgers_fit_result r;
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, t, eps, N, NULL));
    report_fit("1 % noise", &r);
    assert_within_3se(&r, "1 % noise");
    /* Relative weighting: the weighted RMS estimates the 1 % noise (within 20 % for 200
     * points). */
    ADEM_ASSERT_REL(r.rms_weighted, 0.01, 0.2, "weighted RMS ~ noise level");
    adem_stress_history_destroy(h);

    /* Creep-recovery data with noise: the automatic start uses the hold. */
    const double tu = 900.0;
    ADEM_OK_OR_FAIL(adem_stress_history_creep_recovery(&h, SIGMA0, T_RAMP, tu));
    for (int i = 0; i < N; ++i)
        eps[i] = ref_creep_recovery(&TRUTH, SIGMA0, T_RAMP, tu, t[i]) *
                 (1.0 + 0.01 * gauss(&seed));
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, t, eps, N, NULL));
    report_fit("creep-recovery, 1 % noise", &r);
    assert_within_3se(&r, "creep-recovery, 1 % noise");
    adem_stress_history_destroy(h);
}
END_TEST

START_TEST(test_fit_shipped_data)
{
    const char *root = getenv("ADEM_SOURCE_ROOT");
    if (!root || !*root) {
        fprintf(stderr, "material: SKIPPED test_fit_shipped_data: ADEM_SOURCE_ROOT is not set\n");
        return;
    }
    char path[4096];
    snprintf(path, sizeof path, "%s/examples/data/mastic_creep_60C.csv", root);
    adem_creep_csv_def cdef;
    adem_creep_csv_def_init(&cdef);
    cdef.stress_column = 2;
    cdef.stress_unit = ADEM_STRESS_MPA;
    adem_creep_data d;
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, path, &cdef));
    ck_assert_uint_eq(d.n, 200);
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, SIGMA0, T_RAMP));
    for (size_t i = 0; i < d.n; ++i) {
        double s;
        ADEM_OK_OR_FAIL(adem_stress_history_eval(&s, h, d.t[i]));
        /* The file's stress column is written to 6 significant digits. */
        ck_assert_msg(fabs(d.stress[i] - s) <= 1e-6 * SIGMA0, "line for t = %g: stress %g Pa, "
                      "history %g Pa", d.t[i], d.stress[i], s);
    }
    adem_burgers_fit_result r;
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, d.t, d.strain, d.n, NULL));
    report_fit("examples/data/mastic_creep_60C.csv", &r);
    assert_within_3se(&r, "mastic_creep_60C.csv");
    adem_creep_data_free(&d);
    adem_stress_history_destroy(h);
}
END_TEST

START_TEST(test_fit_ill_posed)
{
    enum { N = 100 };
    double t[N], eps[N];
    log_times(t, N);
    for (int i = 0; i < N; ++i) eps[i] = ref_ramp_hold(&TRUTH, SIGMA0, T_RAMP, t[i]);
    adem_stress_history *h = NULL, *zero = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, SIGMA0, T_RAMP));
    adem_burgers_fit_result r;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&r, h, t, eps, 4, NULL), ADEM_ERR_ILL_POSED, "n = 4");
    double tc[6] = {5, 5, 5, 5, 5, 5}, ec[6] = {1, 2, 3, 4, 5, 6};
    ADEM_ASSERT_FAILS(adem_burgers_fit(&r, h, tc, ec, 6, NULL), ADEM_ERR_ILL_POSED,
                      "all 6 data points are at t = 5 s");
    double tk[6] = {1, 2, 3, 4, 5, 6}, ek[6] = {3e-3, 3e-3, 3e-3, 3e-3, 3e-3, 3e-3};
    ADEM_ASSERT_FAILS(adem_burgers_fit(&r, h, tk, ek, 6, NULL), ADEM_ERR_ILL_POSED,
                      "constant");
    const double zt[2] = {0, 1}, zs[2] = {0, 0};
    ADEM_OK_OR_FAIL(adem_stress_history_create(&zero, zt, zs, 2));
    ADEM_ASSERT_FAILS(adem_burgers_fit(&r, zero, t, eps, N, NULL), ADEM_ERR_ILL_POSED,
                      "zero everywhere");
    /* Data long after the delayed (Kelvin) strain has died out, tau = 15 s: the strain is
     * s (1/E1 + 1/E2) + s t/eta1, so E1 and E2 cannot be told apart and eta2 has no effect. */
    double tl[40], el[40];
    for (int i = 0; i < 40; ++i) {
        tl[i] = 600.0 + 30.0 * i;
        el[i] = ref_ramp_hold(&TRUTH, SIGMA0, T_RAMP, tl[i]);
    }
    adem_burgers_fit_def def;
    adem_burgers_fit_def_init(&def);
    def.initial = (adem_burgers_params){40e6, 4e9, 10e6, 100e6};
    adem_clear_error();
    adem_status st = adem_burgers_fit(&r, h, tl, el, 40, &def);
    fprintf(stderr, "material: late-only data: %s: %s\n", adem_status_name(st),
            adem_last_error());
    ck_assert_msg(st == ADEM_ERR_ILL_POSED, "late-only data gave %s (%s), expected "
                  "ADEM_ERR_ILL_POSED", adem_status_name(st), adem_last_error());
    ck_assert_msg(adem_test_contains(adem_last_error(), "cannot determine"), "%s",
                  adem_last_error());
    adem_stress_history_destroy(h);
    adem_stress_history_destroy(zero);
}
END_TEST

START_TEST(test_fit_not_converged)
{
    enum { N = 100 };
    double t[N], eps[N];
    log_times(t, N);
    for (int i = 0; i < N; ++i) eps[i] = ref_ramp_hold(&TRUTH, SIGMA0, T_RAMP, t[i]);
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, SIGMA0, T_RAMP));
    adem_burgers_fit_def def;
    adem_burgers_fit_def_init(&def);
    def.max_iter = 2;
    def.initial = (adem_burgers_params){5e6, 5e10, 100e6, 1e6};
    adem_burgers_fit_result r;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&r, h, t, eps, N, &def), ADEM_ERR_NOT_CONVERGED,
                      "max_iter = 2");
    ck_assert_int_eq(r.converged, 0);
    ck_assert_int_eq(r.iterations, 2);
    ck_assert_msg(r.params.E1 > 0 && r.params.eta2 > 0, "last iterate is reported");
    adem_stress_history_destroy(h);
}
END_TEST

/* ---- CSV reader ------------------------------------------------------------------------ */

static void write_tmp(char path[64], const char *content)
{
    snprintf(path, 64, "/tmp/adem_creep_XXXXXX");
    int fd = mkstemp(path);
    ck_assert_msg(fd >= 0, "mkstemp failed");
    FILE *f = fdopen(fd, "w");
    fputs(content, f);
    fclose(f);
}

/* Largest relative parameter error of a fit against TRUTH. */
static double param_err(const adem_burgers_fit_result *r)
{
    const double g[4] = {r->params.E1, r->params.eta1, r->params.E2, r->params.eta2};
    const double w[4] = {TRUTH.E1, TRUTH.eta1, TRUTH.E2, TRUTH.eta2};
    double m = 0.0;
    for (int j = 0; j < 4; ++j) m = fmax(m, fabs(g[j] / w[j] - 1.0));
    return m;
}

/* A creep test as a laboratory logger records it: the load ramps from rest at t = 0 to
 * SIGMA0 over 1 s, the first record comes at t = 0.1 s (on the ramp), then log-spaced to
 * 1800 s on a 1 ms clock, so that no record falls on the end of the ramp (1.012 s is the
 * first at the hold). Noise-free strains from the closed form, written with 17 digits. The
 * calibration from rest: the ramp read from the records (adem_creep_data_ramp_get) is the
 * true one, and the fit under it returns the true parameters; a history that starts at the
 * first record, as the calibration did before, is biased. */
START_TEST(test_creep_calibration_from_rest)
{
    enum { N = 200 };
    const double tr = 1.0;
    char p[64];
    write_tmp(p, "");
    FILE *f = fopen(p, "w");
    fprintf(f, "time_s,strain,stress_MPa\n");
    double t[N], eps[N];
    for (int i = 0; i < N; ++i) {
        t[i] = round(1000.0 * 0.1 * pow(1800.0 / 0.1, (double)i / (N - 1))) / 1000.0;
        eps[i] = ref_ramp_hold(&TRUTH, SIGMA0, tr, t[i]);
        fprintf(f, "%.17g,%.17g,%.17g\n", t[i], eps[i], SIGMA0 * fmin(t[i] / tr, 1.0) / 1e6);
    }
    fclose(f);
    adem_creep_csv_def cdef;
    adem_creep_csv_def_init(&cdef);
    cdef.stress_column = 2;
    cdef.stress_unit = ADEM_STRESS_MPA;
    adem_creep_data d;
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, &cdef));
    unlink(p);
    ck_assert_uint_eq(d.n, N);
    ck_assert_msg(d.t[0] == 0.1 && d.stress[0] > 0.0, "the first record is on the ramp");
    /* the ramp as the data give it: a line through rest and the ramp's records; the records
     * are the exact ramp to the rounding of 17 digits and of MPa -> Pa, so 1e-12 */
    double ramp = 0.0, s0 = 0.0;
    ADEM_OK_OR_FAIL(adem_creep_data_ramp_get(&ramp, &s0, &d));
    ADEM_ASSERT_REL(ramp, tr, 1e-12, "the ramp read from the records");
    ADEM_ASSERT_REL(s0, SIGMA0, 1e-15, "the hold stress");
    /* the fit under that ramp, from rest: the data are the model's exact strains, so the
     * parameters come back to the solver's accuracy (CVODES rtol 1e-10 on the strain, the
     * fit's xtol 1e-9, a well-conditioned problem: condition 6): 1e-8 (5e-11 measured) */
    adem_stress_history *h = NULL;
    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, s0, ramp));
    adem_burgers_fit_result r;
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, d.t, d.strain, d.n, NULL));
    report_fit("from rest, ramp read from the records", &r);
    const double e_ramp = param_err(&r);
    ck_assert_msg(e_ramp < 1e-8, "from rest under the read ramp: parameter error %.3e", e_ramp);
    adem_stress_history_destroy(h);
    /* the records' own history from rest: right but for the corner of the ramp between the
     * records at 0.996 and 1.012 s (linear between them, not the true corner) */
    ADEM_OK_OR_FAIL(adem_creep_data_history_create(&h, &d));
    double s_at;
    ADEM_OK_OR_FAIL(adem_stress_history_eval(&s_at, h, 0.05));
    ADEM_ASSERT_REL(s_at, 0.05 * SIGMA0 / tr, 1e-12, "from rest: linear from (0, 0)");
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, d.t, d.strain, d.n, NULL));
    report_fit("from rest, the records' history", &r);
    const double e_rec = param_err(&r);
    ck_assert_msg(e_rec < 2e-4, "from rest under the records: parameter error %.3e", e_rec);
    adem_stress_history_destroy(h);
    /* as before: the history starts at the first record (the load jumps to its stress at
     * 0.1 s and the ramp's first 0.1 s is lost) */
    ADEM_OK_OR_FAIL(adem_stress_history_create(&h, d.t, d.stress, d.n));
    ADEM_OK_OR_FAIL(adem_burgers_fit(&r, h, d.t, d.strain, d.n, NULL));
    report_fit("from the first record (the old calibration)", &r);
    const double e_first = param_err(&r);
    fprintf(stderr, "material: calibration from rest: parameter error %.2e (ramp read), %.2e "
                    "(records from rest), %.2e (from the first record)\n",
            e_ramp, e_rec, e_first);
    ck_assert_msg(e_first > 1e-3, "the first-record history should be biased: %.3e", e_first);
    adem_stress_history_destroy(h);
    /* the first record at the hold time of the old ramp reading: 1.012 s */
    size_t k = 0;
    while (d.stress[k] < SIGMA0) ++k;
    ck_assert_msg(d.t[k] > 1.01, "the first record at the hold is at %g s", d.t[k]);
    adem_creep_data_free(&d);

    /* the shipped file: a 0.5 s ramp, stresses written to 6 significant digits (1e-5) */
    const char *root = getenv("ADEM_SOURCE_ROOT");
    if (root && *root) {
        char path[4096];
        snprintf(path, sizeof path, "%s/examples/data/mastic_creep_60C.csv", root);
        ADEM_OK_OR_FAIL(adem_creep_data_read(&d, path, &cdef));
        ADEM_OK_OR_FAIL(adem_creep_data_ramp_get(&ramp, &s0, &d));
        ADEM_ASSERT_REL(ramp, T_RAMP, 1e-5, "the shipped file's ramp");
        ADEM_ASSERT_REL(s0, SIGMA0, 1e-12, "the shipped file's hold");
        adem_creep_data_free(&d);
    }
    /* no record on the ramp: it ends at the first record at the hold; bad input */
    write_tmp(p, "0,0,0\n0.2,1e-3,0.07\n10,2e-3,0.07\n20,3e-3,0.07\n");
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, &cdef));
    ADEM_OK_OR_FAIL(adem_creep_data_ramp_get(&ramp, &s0, &d));
    ADEM_ASSERT_REL(ramp, 0.2, 0, "no record on the ramp");
    ADEM_ASSERT_FAILS(adem_creep_data_ramp_get(NULL, &s0, &d), ADEM_ERR_NULL, "out_ramp_time");
    ADEM_ASSERT_FAILS(adem_creep_data_history_create(NULL, &d), ADEM_ERR_NULL, "out");
    d.t[0] = -1.0;
    ADEM_ASSERT_FAILS(adem_creep_data_history_create(&h, &d), ADEM_ERR_INVALID, "t[0] = -1");
    d.t[0] = 0.0;
    double *keep = d.stress;
    d.stress = NULL;
    ADEM_ASSERT_FAILS(adem_creep_data_ramp_get(&ramp, &s0, &d), ADEM_ERR_INVALID,
                      "no stress column");
    d.stress = keep;
    for (size_t i = 0; i < d.n; ++i) d.stress[i] = 0.0;
    ADEM_ASSERT_FAILS(adem_creep_data_ramp_get(&ramp, &s0, &d), ADEM_ERR_ILL_POSED,
                      "hold stress");
    adem_creep_data_free(&d);
    unlink(p);
}
END_TEST

START_TEST(test_csv_good)
{
    char p[64];
    adem_creep_data d;
    write_tmp(p, "0,0\n1,1e-3\n2.5,2.5e-3\n");
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, NULL));
    ck_assert_uint_eq(d.n, 3);
    ck_assert(d.stress == NULL);
    ADEM_ASSERT_REL(d.t[2], 2.5, 0, "exact decimal parse");
    ADEM_ASSERT_REL(d.strain[1], 1e-3, 0, "exact decimal parse");
    adem_creep_data_free(&d);
    adem_creep_data_free(&d); /* freeing twice is harmless: the struct was zeroed */
    unlink(p);

    /* Comments, blank lines, a header, ';' delimiter, inline comments, CRLF. */
    write_tmp(p, "# creep test, 60 C\n\n  time_s ; strain ; stress_MPa\r\n"
                 "# another comment\n0 ; 0 ; 0\r\n0.5;1.4e-3;0.07 # end of ramp\n"
                 "10;4e-3;0.07\n");
    adem_creep_csv_def def;
    adem_creep_csv_def_init(&def);
    def.stress_column = 2;
    def.stress_unit = ADEM_STRESS_MPA;
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, &def));
    ck_assert_uint_eq(d.n, 3);
    ADEM_ASSERT_REL(d.stress[1], 0.07e6, 1e-15, "MPa -> Pa");
    ADEM_ASSERT_REL(d.strain[2], 4e-3, 0, "exact decimal parse");
    adem_creep_data_free(&d);
    unlink(p);

    /* Whitespace delimited with tabs, strain in the third column, kPa. */
    write_tmp(p, "t\tsigma\teps\n0\t0\t0\n1  70\t2e-3\n");
    adem_creep_csv_def_init(&def);
    def.strain_column = 2;
    def.stress_column = 1;
    def.stress_unit = ADEM_STRESS_KPA;
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, &def));
    ck_assert_uint_eq(d.n, 2);
    ADEM_ASSERT_REL(d.stress[1], 7e4, 1e-15, "kPa -> Pa");
    ADEM_ASSERT_REL(d.strain[1], 2e-3, 0, "exact decimal parse");
    adem_creep_data_free(&d);

    /* The same file into caller buffers; too small a buffer reports the count needed. */
    double bt[2], be[2], bs[2];
    size_t n = 0;
    ADEM_OK_OR_FAIL(adem_creep_data_read_into(&n, bt, be, bs, 2, p, &def));
    ck_assert_uint_eq(n, 2);
    ADEM_ASSERT_REL(be[1], 2e-3, 0, "exact decimal parse");
    ADEM_ASSERT_FAILS(adem_creep_data_read_into(&n, bt, be, bs, 1, p, &def), ADEM_ERR_CAPACITY,
                      "capacity = 1");
    ck_assert_uint_eq(n, 2);
    ADEM_ASSERT_FAILS(adem_creep_data_read_into(&n, bt, be, NULL, 2, p, &def), ADEM_ERR_NULL,
                      "stress");
    unlink(p);
}
END_TEST

START_TEST(test_csv_deformation)
{
    char p[64];
    write_tmp(p, "time_s,deformation_mm\n0,0\n10,0.5\n20,0.75\n");
    adem_creep_csv_def def;
    adem_creep_csv_def_init(&def);
    def.strain_kind = ADEM_CREEP_DEFORMATION_MM;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&(adem_creep_data){0}, p, &def), ADEM_ERR_INVALID,
                      "def->height = 0 m");
    def.height = 0.05; /* 50 mm specimen */
    adem_creep_data d;
    ADEM_OK_OR_FAIL(adem_creep_data_read(&d, p, &def));
    ck_assert_uint_eq(d.n, 3);
    ADEM_ASSERT_REL(d.strain[1], 0.01, 1e-15, "0.5 mm / 50 mm");
    ADEM_ASSERT_REL(d.strain[2], 0.015, 1e-15, "0.75 mm / 50 mm");
    adem_creep_data_free(&d);
    unlink(p);
}
END_TEST

/* A file with a bad line: ADEM_ERR_FORMAT and a message with "file:line:" and `needle`. */
static void expect_bad(const char *content, int line, const char *needle,
                       const adem_creep_csv_def *def)
{
    char p[64], where[96];
    write_tmp(p, content);
    snprintf(where, sizeof where, "%s:%d:", p, line);
    adem_creep_data d = {0};
    adem_clear_error();
    adem_status st = adem_creep_data_read(&d, p, def);
    ck_assert_msg(st == ADEM_ERR_FORMAT, "'%s' gave %s (%s)", content, adem_status_name(st),
                  adem_last_error());
    ck_assert_msg(adem_test_contains(adem_last_error(), where), "message '%s' lacks '%s'",
                  adem_last_error(), where);
    ck_assert_msg(adem_test_contains(adem_last_error(), needle), "message '%s' lacks '%s'",
                  adem_last_error(), needle);
    ck_assert_msg(d.n == 0 && d.t == NULL, "nothing is returned on failure");
    unlink(p);
}

START_TEST(test_csv_bad)
{
    expect_bad("0,0\n1,1e-3\nabc,1\n", 3, "expected 2 numeric columns, got 'abc,1'", NULL);
    expect_bad("abc,1\n", 1, "expected 2 numeric columns, got 'abc,1'", NULL);
    expect_bad("# c\ntime,strain\n0,0\n1\n", 4, "expected 2 numeric columns, got '1'", NULL);
    expect_bad("0,0\n1,1e-3\n1,2e-3\n", 3, "time 1 s is not greater than 1 s on line 2", NULL);
    expect_bad("0,0\n2,1e-3\n1,2e-3\n", 3, "not greater", NULL);
    expect_bad("0,0\n1,nan\n", 2, "'nan' is not a finite number", NULL);
    expect_bad("0,0\n1,1e-3x\n", 2, "'1e-3x'", NULL);
    expect_bad("time,strain\n0,0\ntime,strain\n", 3, "not a finite number", NULL);
    expect_bad("0,0\n1,,2\n", 2, "column 1 '' is not a finite number", NULL);
    adem_creep_csv_def def;
    adem_creep_csv_def_init(&def);
    def.stress_column = 2;
    expect_bad("0,0,0\n1,1e-3\n", 2, "expected 3 numeric columns, got '1,1e-3'", &def);

    char p[64];
    write_tmp(p, "# only comments\ntime,strain\n\n");
    adem_creep_data d;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, p, NULL), ADEM_ERR_FORMAT, "no data lines");
    unlink(p);
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "/nonexistent/creep.csv", NULL), ADEM_ERR_IO,
                      "/nonexistent/creep.csv");
}
END_TEST

/* ---- macro -> micro -------------------------------------------------------------------- */

START_TEST(test_micro)
{
    adem_burgers_micro m, ma;
    /* Balls of R = 1 mm (L = 2 mm), nu = 0.35: shear factor 1/(2 * 1.35) = 1/2.7. */
    ADEM_OK_OR_FAIL(adem_burgers_micro_from_macro(&m, &TRUTH, 2e-3, 0.35));
    ADEM_ASSERT_REL(m.K_mn, 1e5, 1e-15, "E1 L = 50e6 Pa * 2e-3 m");
    ADEM_ASSERT_REL(m.C_mn, 1e7, 1e-15, "eta1 L");
    ADEM_ASSERT_REL(m.K_kn, 2.4e4, 1e-15, "E2 L");
    ADEM_ASSERT_REL(m.C_kn, 3.6e5, 1e-15, "eta2 L");
    ADEM_ASSERT_REL(m.K_ms, 1e5 / 2.7, 1e-15, "K_mn / (2 (1 + nu))");
    ADEM_ASSERT_REL(m.C_ms, 1e7 / 2.7, 1e-15, "C_mn / (2 (1 + nu))");
    ADEM_ASSERT_REL(m.K_ks, 2.4e4 / 2.7, 1e-15, "K_kn / (2 (1 + nu))");
    ADEM_ASSERT_REL(m.C_ks, 3.6e5 / 2.7, 1e-15, "C_kn / (2 (1 + nu))");
    ADEM_OK_OR_FAIL(adem_burgers_micro_mastic_aggregate(&ma, &m, 1e5, INFINITY));
    ADEM_ASSERT_REL(ma.K_mn, 5e4, 1e-15, "two equal springs in series halve");
    ADEM_ASSERT_REL(ma.K_ms, m.K_ms, 0, "rigid aggregate leaves the shear spring");
    ADEM_ASSERT_REL(ma.K_kn, m.K_kn, 0, "Kelvin spring not combined");
    ADEM_ASSERT_REL(ma.C_mn, m.C_mn, 0, "dashpots not combined");
    ADEM_ASSERT_REL(ma.C_ks, m.C_ks, 0, "dashpots not combined");
    ADEM_OK_OR_FAIL(adem_burgers_micro_mastic_aggregate(&ma, &m, 4e5, 3e5));
    ADEM_ASSERT_REL(ma.K_mn, 1.0 / (1.0 / 1e5 + 1.0 / 4e5), 1e-15, "series normal spring");
    ADEM_ASSERT_REL(ma.K_ms, 1.0 / (2.7 / 1e5 + 1.0 / 3e5), 1e-14, "series shear spring");
}
END_TEST

/* ---- bad input ------------------------------------------------------------------------- */

START_TEST(test_bad_input)
{
    const double t[3] = {0, 1, 2};
    double out[12];
    adem_burgers_params bad = TRUTH;
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(NULL, &TRUTH, 1, t, 3), ADEM_ERR_NULL,
                      "out_strain");
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, NULL, 1, t, 3), ADEM_ERR_NULL, "params");
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &TRUTH, 1, NULL, 3), ADEM_ERR_NULL, "'t'");
    bad.E1 = -3;
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &bad, 1, t, 3), ADEM_ERR_INVALID,
                      "adem_burgers_creep_analytic: E1 = -3 Pa must be finite and > 0");
    bad = TRUTH, bad.eta2 = NAN;
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &bad, 1, t, 3), ADEM_ERR_INVALID,
                      "eta2 = nan Pa s");
    bad = TRUTH, bad.eta1 = 0;
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &bad, 1, t, 3), ADEM_ERR_INVALID,
                      "eta1 = 0 Pa s");
    bad = TRUTH, bad.E2 = INFINITY;
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &bad, 1, t, 3), ADEM_ERR_INVALID,
                      "E2 = inf Pa");
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &TRUTH, NAN, t, 3), ADEM_ERR_INVALID,
                      "sigma0 = nan Pa");
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &TRUTH, 1, t, 0), ADEM_ERR_INVALID,
                      "n = 0");
    const double tneg[2] = {0, -1};
    ADEM_ASSERT_FAILS(adem_burgers_creep_analytic(out, &TRUTH, 1, tneg, 2), ADEM_ERR_INVALID,
                      "t[1] = -1 s");

    /* Histories. */
    adem_stress_history *h = (adem_stress_history *)1;
    const double ks[3] = {0, 1, 2};
    ADEM_ASSERT_FAILS(adem_stress_history_create(NULL, t, ks, 3), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_stress_history_create(&h, NULL, ks, 3), ADEM_ERR_NULL, "'t'");
    ck_assert_ptr_null(h);
    ADEM_ASSERT_FAILS(adem_stress_history_create(&h, t, NULL, 3), ADEM_ERR_NULL, "sigma");
    ADEM_ASSERT_FAILS(adem_stress_history_create(&h, t, ks, 0), ADEM_ERR_INVALID, "n = 0");
    const double tdec[3] = {0, 2, 1}, ttri[3] = {1, 1, 1}, snan[3] = {0, NAN, 0};
    ADEM_ASSERT_FAILS(adem_stress_history_create(&h, tdec, ks, 3), ADEM_ERR_INVALID,
                      "t[2] = 1 s is before t[1] = 2 s");
    ADEM_ASSERT_FAILS(adem_stress_history_create(&h, ttri, ks, 3), ADEM_ERR_INVALID,
                      "at most two knots");
    ADEM_ASSERT_FAILS(adem_stress_history_create(&h, t, snan, 3), ADEM_ERR_INVALID,
                      "sigma[1] = nan Pa");
    ADEM_ASSERT_FAILS(adem_stress_history_ramp_hold(&h, 0.0, 1.0), ADEM_ERR_INVALID,
                      "sigma0 = 0 Pa");
    ADEM_ASSERT_FAILS(adem_stress_history_ramp_hold(&h, 1e5, -1.0), ADEM_ERR_INVALID,
                      "t_ramp = -1 s");
    ADEM_ASSERT_FAILS(adem_stress_history_ramp_hold(NULL, 1e5, 1.0), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_stress_history_creep_recovery(&h, 1e5, 1.0, 0.5), ADEM_ERR_INVALID,
                      "t_unload = 0.5 s");
    ADEM_ASSERT_FAILS(adem_stress_history_creep_recovery(&h, NAN, 1.0, 5), ADEM_ERR_INVALID,
                      "sigma0 = nan Pa");
    adem_cyclic_load_def cd = {0};
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, &cd), ADEM_ERR_UNINIT, "def");
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, NULL), ADEM_ERR_NULL, "def");
    adem_cyclic_load_def_init(&cd);
    cd.t_pulse = -0.1;
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, &cd), ADEM_ERR_INVALID,
                      "def->t_pulse = -0.1 s");
    adem_cyclic_load_def_init(&cd);
    cd.n_cycles = 0;
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, &cd), ADEM_ERR_INVALID,
                      "def->n_cycles = 0");
    adem_cyclic_load_def_init(&cd);
    cd.n_segments = 1;
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, &cd), ADEM_ERR_INVALID,
                      "def->n_segments = 1");
    adem_cyclic_load_def_init(&cd);
    cd.shape = ADEM_PULSE_SQUARE, cd.t_edge = 0.06;
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, &cd), ADEM_ERR_INVALID,
                      "def->t_edge = 0.06 s");
    adem_cyclic_load_def_init(&cd);
    cd.sigma_peak = NAN;
    ADEM_ASSERT_FAILS(adem_stress_history_cyclic(&h, &cd), ADEM_ERR_INVALID,
                      "def->sigma_peak = nan Pa");
    adem_stress_history_destroy(NULL);
    ck_assert_uint_eq(adem_stress_history_count(NULL), 0);
    /* The _def_init functions accept NULL. */
    adem_cyclic_load_def_init(NULL);
    adem_burgers_solver_def_init(NULL);
    adem_burgers_fit_def_init(NULL);
    adem_creep_csv_def_init(NULL);

    ADEM_OK_OR_FAIL(adem_stress_history_ramp_hold(&h, 1e5, 1.0));
    double kt[2], sg;
    ADEM_ASSERT_FAILS(adem_stress_history_knots(kt, NULL, 1, h), ADEM_ERR_CAPACITY,
                      "capacity = 1");
    ADEM_ASSERT_FAILS(adem_stress_history_knots(NULL, NULL, 2, h), ADEM_ERR_NULL, "out_t");
    ADEM_ASSERT_FAILS(adem_stress_history_eval(&sg, h, NAN), ADEM_ERR_INVALID, "t = nan s");
    ADEM_ASSERT_FAILS(adem_stress_history_eval(NULL, h, 1), ADEM_ERR_NULL, "out_sigma");
    ADEM_ASSERT_FAILS(adem_stress_history_eval(&sg, NULL, 1), ADEM_ERR_NULL, "history");

    /* Response. */
    adem_burgers_solver_def sd = {0};
    ADEM_ASSERT_FAILS(adem_burgers_response(NULL, NULL, &TRUTH, h, t, 3, NULL), ADEM_ERR_NULL,
                      "out_strain");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, NULL, h, t, 3, NULL), ADEM_ERR_NULL,
                      "params");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, NULL, t, 3, NULL), ADEM_ERR_NULL,
                      "history");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, NULL, 3, NULL), ADEM_ERR_NULL,
                      "'t'");
    bad = TRUTH, bad.E2 = -1;
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &bad, h, t, 3, NULL), ADEM_ERR_INVALID,
                      "adem_burgers_response: E2 = -1 Pa");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, t, 0, NULL), ADEM_ERR_INVALID,
                      "n = 0");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, tdec, 3, NULL),
                      ADEM_ERR_INVALID, "t[2] = 1 s is before t[1] = 2 s");
    const double tnan[2] = {0, NAN}, tearly[2] = {-1, 0};
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, tnan, 2, NULL),
                      ADEM_ERR_INVALID, "t[1] = nan s");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, tearly, 2, NULL),
                      ADEM_ERR_INVALID, "t[0] = -1 s is before the start");
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, t, 3, &sd), ADEM_ERR_UNINIT,
                      "solver def");
    adem_burgers_solver_def_init(&sd);
    sd.rtol = 0.5;
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, t, 3, &sd), ADEM_ERR_INVALID,
                      "rtol = 0.5");
    adem_burgers_solver_def_init(&sd);
    sd.atol = -1;
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, t, 3, &sd), ADEM_ERR_INVALID,
                      "atol = -1");
    adem_burgers_solver_def_init(&sd);
    sd.max_steps = 0;
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, t, 3, &sd), ADEM_ERR_INVALID,
                      "max_steps = 0");
    /* A CVODES failure is reported with its own message, nothing printed. */
    adem_burgers_solver_def_init(&sd);
    sd.max_steps = 2;
    const double tlong[2] = {0, 1e4};
    ADEM_ASSERT_FAILS(adem_burgers_response(out, NULL, &TRUTH, h, tlong, 2, &sd),
                      ADEM_ERR_SOLVER, "CVODES");

    /* Fit. */
    adem_burgers_fit_result fr;
    adem_burgers_fit_def fd = {0};
    double tt[6] = {0, 1, 2, 3, 4, 5}, ee[6] = {0, 1e-3, 2e-3, 3e-3, 4e-3, 5e-3};
    ADEM_ASSERT_FAILS(adem_burgers_fit(NULL, h, tt, ee, 6, NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, NULL, tt, ee, 6, NULL), ADEM_ERR_NULL, "history");
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, NULL, ee, 6, NULL), ADEM_ERR_NULL, "'t'");
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, NULL, 6, NULL), ADEM_ERR_NULL, "strain");
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 0, NULL), ADEM_ERR_ILL_POSED, "n = 0");
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, &fd), ADEM_ERR_UNINIT, "def");
    adem_burgers_fit_def_init(&fd);
    fd.initial.E1 = 1e6;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, &fd), ADEM_ERR_INVALID,
                      "def->initial.eta1 = 0");
    adem_burgers_fit_def_init(&fd);
    fd.max_iter = 0;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, &fd), ADEM_ERR_INVALID,
                      "def->max_iter = 0");
    adem_burgers_fit_def_init(&fd);
    fd.xtol = NAN;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, &fd), ADEM_ERR_INVALID,
                      "def->xtol = nan");
    adem_burgers_fit_def_init(&fd);
    fd.relative_floor = 0;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, &fd), ADEM_ERR_INVALID,
                      "def->relative_floor = 0");
    adem_burgers_fit_def_init(&fd);
    fd.solver.version = 0;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, &fd), ADEM_ERR_UNINIT, "solver def");
    ee[3] = NAN;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, NULL), ADEM_ERR_INVALID,
                      "strain[3] = nan");
    ee[3] = 3e-3;
    tt[4] = 2;
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, NULL), ADEM_ERR_INVALID,
                      "t[4] = 2 s is before t[3] = 3 s");
    tt[4] = 4;
    for (int i = 0; i < 6; ++i) ee[i] = -ee[i];
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, NULL), ADEM_ERR_INVALID,
                      "opposite sign");
    adem_stress_history_destroy(h);

    /* A cyclic history has no hold for the automatic start. */
    adem_cyclic_load_def_init(&cd);
    cd.n_cycles = 3;
    ADEM_OK_OR_FAIL(adem_stress_history_cyclic(&h, &cd));
    for (int i = 0; i < 6; ++i) ee[i] = 1e-3 * (i + 1);
    ADEM_ASSERT_FAILS(adem_burgers_fit(&fr, h, tt, ee, 6, NULL), ADEM_ERR_INVALID,
                      "set def->initial");
    adem_stress_history_destroy(h);

    /* CSV reader. */
    adem_creep_data d;
    adem_creep_csv_def cdef = {0};
    size_t n;
    ADEM_ASSERT_FAILS(adem_creep_data_read(NULL, "x.csv", NULL), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, NULL, NULL), ADEM_ERR_NULL, "path");
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "x.csv", &cdef), ADEM_ERR_UNINIT, "def");
    adem_creep_csv_def_init(&cdef);
    cdef.delimiter = '|';
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "x.csv", &cdef), ADEM_ERR_INVALID,
                      "def->delimiter = '|'");
    adem_creep_csv_def_init(&cdef);
    cdef.strain_column = 0;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "x.csv", &cdef), ADEM_ERR_INVALID,
                      "def->strain_column = 0");
    adem_creep_csv_def_init(&cdef);
    cdef.stress_column = 1;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "x.csv", &cdef), ADEM_ERR_INVALID,
                      "def->stress_column = 1");
    adem_creep_csv_def_init(&cdef);
    cdef.stress_unit = (adem_stress_unit)7;
    ADEM_ASSERT_FAILS(adem_creep_data_read(&d, "x.csv", &cdef), ADEM_ERR_INVALID,
                      "def->stress_unit = 7");
    ADEM_ASSERT_FAILS(adem_creep_data_read_into(NULL, out, out, NULL, 3, "x.csv", NULL),
                      ADEM_ERR_NULL, "out_n");
    ADEM_ASSERT_FAILS(adem_creep_data_read_into(&n, NULL, out, NULL, 3, "x.csv", NULL),
                      ADEM_ERR_NULL, "'t'");
    adem_creep_data_free(NULL);

    /* Micro conversion. */
    adem_burgers_micro m;
    ADEM_ASSERT_FAILS(adem_burgers_micro_from_macro(NULL, &TRUTH, 1e-3, 0.3), ADEM_ERR_NULL,
                      "out");
    ADEM_ASSERT_FAILS(adem_burgers_micro_from_macro(&m, NULL, 1e-3, 0.3), ADEM_ERR_NULL,
                      "macro");
    ADEM_ASSERT_FAILS(adem_burgers_micro_from_macro(&m, &TRUTH, -1e-3, 0.3), ADEM_ERR_INVALID,
                      "L = -0.001 m");
    ADEM_ASSERT_FAILS(adem_burgers_micro_from_macro(&m, &TRUTH, 1e-3, 0.5), ADEM_ERR_INVALID,
                      "nu = 0.5");
    ADEM_ASSERT_FAILS(adem_burgers_micro_from_macro(&m, &TRUTH, 1e-3, NAN), ADEM_ERR_INVALID,
                      "nu = nan");
    bad = TRUTH, bad.eta1 = -5;
    ADEM_ASSERT_FAILS(adem_burgers_micro_from_macro(&m, &bad, 1e-3, 0.3), ADEM_ERR_INVALID,
                      "eta1 = -5 Pa s");
    ADEM_OK_OR_FAIL(adem_burgers_micro_from_macro(&m, &TRUTH, 1e-3, 0.3));
    adem_burgers_micro mm;
    ADEM_ASSERT_FAILS(adem_burgers_micro_mastic_aggregate(NULL, &m, 1, 1), ADEM_ERR_NULL, "out");
    ADEM_ASSERT_FAILS(adem_burgers_micro_mastic_aggregate(&mm, NULL, 1, 1), ADEM_ERR_NULL,
                      "mastic");
    ADEM_ASSERT_FAILS(adem_burgers_micro_mastic_aggregate(&mm, &m, 0, 1), ADEM_ERR_INVALID,
                      "k_n_agg = 0 N/m");
    ADEM_ASSERT_FAILS(adem_burgers_micro_mastic_aggregate(&mm, &m, 1, NAN), ADEM_ERR_INVALID,
                      "k_s_agg = nan N/m");
    m.C_ks = -2;
    ADEM_ASSERT_FAILS(adem_burgers_micro_mastic_aggregate(&mm, &m, 1, 1), ADEM_ERR_INVALID,
                      "mastic->C_ks = -2 N s/m");
}
END_TEST

Suite *material_suite(void); /* called by tests/runner.c through the generated suites.h */

Suite *material_suite(void)
{
    Suite *s = suite_create("material");
    struct {
        const char *name;
        const TTest *test;
    } cases[] = {
        {"analytic_creep", test_analytic_creep},
        {"step_vs_analytic", test_step_vs_analytic},
        {"ramp_hold_closed_form", test_ramp_hold_closed_form},
        {"creep_recovery_closed_form", test_creep_recovery_closed_form},
        {"cyclic_closed_form", test_cyclic_closed_form},
        {"sensitivities", test_sensitivities},
        {"fit_noise_free", test_fit_noise_free},
        {"fit_noisy", test_fit_noisy},
        {"fit_shipped_data", test_fit_shipped_data},
        {"fit_ill_posed", test_fit_ill_posed},
        {"fit_not_converged", test_fit_not_converged},
        {"csv_good", test_csv_good},
        {"csv_deformation", test_csv_deformation},
        {"csv_bad", test_csv_bad},
        {"creep_calibration_from_rest", test_creep_calibration_from_rest},
        {"micro", test_micro},
        {"bad_input", test_bad_input},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        TCase *tc = tcase_create(cases[i].name);
        /* The fits run a few hundred CVODES solves; well under this even with sanitizers. */
        tcase_set_timeout(tc, 120);
        tcase_add_test(tc, cases[i].test);
        suite_add_tcase(s, tc);
    }
    return s;
}
