#include "material/history.h"

#include "core/core.h"

#include <math.h>
#include <string.h>

double adem_history_segment_sigma(const adem_stress_history *h, size_t k, double t)
{
    if (k + 1 >= h->n) return h->sigma[h->n - 1];
    double t0 = h->t[k], t1 = h->t[k + 1];
    if (t1 <= t0) return h->sigma[k + 1];
    double w = (t - t0) / (t1 - t0);
    return h->sigma[k] + w * (h->sigma[k + 1] - h->sigma[k]);
}

double adem_history_max_abs(const adem_stress_history *h)
{
    double m = 0.0;
    for (size_t k = 0; k < h->n; ++k) m = fmax(m, fabs(h->sigma[k]));
    return m;
}

/* Takes ownership of nothing: allocates a history of n knots, contents zeroed. */
static adem_stress_history *history_alloc(size_t n)
{
    adem_stress_history *h = adem_calloc(1, sizeof *h);
    if (!h) return NULL;
    h->t = adem_calloc(n, sizeof *h->t);
    h->sigma = adem_calloc(n, sizeof *h->sigma);
    if (!h->t || !h->sigma) {
        adem_stress_history_destroy(h);
        return NULL;
    }
    h->n = n;
    return h;
}

static adem_status history_validate(const char *fn, const double *t, const double *sigma,
                                    size_t n)
{
    if (n == 0) return adem_fail(ADEM_ERR_INVALID, "%s: n = 0 knots, need at least 1", fn);
    size_t bytes;
    adem_status st = adem_size_mul(&bytes, n, sizeof(double), fn, "n x sizeof(double)");
    if (st) return st;
    for (size_t k = 0; k < n; ++k) {
        if (!isfinite(t[k]))
            return adem_fail(ADEM_ERR_INVALID, "%s: t[%zu] = %g s must be finite", fn, k, t[k]);
        if (!isfinite(sigma[k]))
            return adem_fail(ADEM_ERR_INVALID, "%s: sigma[%zu] = %g Pa must be finite", fn, k,
                             sigma[k]);
        if (k > 0 && t[k] < t[k - 1])
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: t[%zu] = %g s is before t[%zu] = %g s (times must be "
                             "non-decreasing)", fn, k, t[k], k - 1, t[k - 1]);
        if (k > 1 && t[k] == t[k - 1] && t[k] == t[k - 2])
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: t[%zu] = t[%zu] = t[%zu] = %g s (at most two knots at one "
                             "time, a jump)", fn, k - 2, k - 1, k, t[k]);
    }
    return ADEM_OK;
}

adem_status adem_stress_history_create(adem_stress_history **out, const double *t,
                                       const double *sigma, size_t n)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(t);
    ADEM_CHECK_NULL(sigma);
    adem_status st = history_validate(__func__, t, sigma, n);
    if (st != ADEM_OK) return st;
    adem_stress_history *h = history_alloc(n);
    if (!h) return ADEM_ERR_NOMEM;
    memcpy(h->t, t, n * sizeof *t);
    memcpy(h->sigma, sigma, n * sizeof *sigma);
    *out = h;
    return ADEM_OK;
}

static adem_status check_sigma0(const char *fn, double sigma0)
{
    if (!isfinite(sigma0) || sigma0 == 0.0)
        return adem_fail(ADEM_ERR_INVALID, "%s: sigma0 = %g Pa must be finite and != 0", fn,
                         sigma0);
    return ADEM_OK;
}

adem_status adem_stress_history_ramp_hold(adem_stress_history **out, double sigma0,
                                          double t_ramp)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    adem_status st = check_sigma0(__func__, sigma0);
    if (st != ADEM_OK) return st;
    ADEM_CHECK_NONNEG(t_ramp, "s");
    const double t[2] = {0.0, t_ramp}, s[2] = {0.0, sigma0};
    return adem_stress_history_create(out, t, s, 2);
}

adem_status adem_stress_history_creep_recovery(adem_stress_history **out, double sigma0,
                                               double t_ramp, double t_unload)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    adem_status st = check_sigma0(__func__, sigma0);
    if (st != ADEM_OK) return st;
    ADEM_CHECK_NONNEG(t_ramp, "s");
    if (!isfinite(t_unload) || t_unload < t_ramp || (t_ramp == 0.0 && t_unload == 0.0))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: t_unload = %g s must be finite, >= t_ramp = %g s and > 0",
                         __func__, t_unload, t_ramp);
    /* With t_unload == t_ramp the hold has zero length: knots 1 and 2 coincide in time and
     * value, which is a legal (degenerate) jump of zero height. */
    const double t[4] = {0.0, t_ramp, t_unload, t_unload + t_ramp};
    const double s[4] = {0.0, sigma0, sigma0, 0.0};
    return adem_stress_history_create(out, t, s, 4);
}

void adem_cyclic_load_def_init(adem_cyclic_load_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->shape = ADEM_PULSE_HAVERSINE;
    def->sigma_peak = 1e5;
    def->sigma_rest = 0.0;
    def->t_pulse = 0.1;
    def->t_rest = 0.9;
    def->n_cycles = 1;
    def->n_segments = 16;
    def->t_edge = 0.0;
}

/* Appends a knot, dropping an exact repeat of the previous one (t_rest = 0 would otherwise
 * give three knots at one time). */
static void push_knot(adem_stress_history *h, double t, double s)
{
    if (h->n > 0 && h->t[h->n - 1] == t && h->sigma[h->n - 1] == s) return;
    h->t[h->n] = t;
    h->sigma[h->n] = s;
    h->n++;
}

adem_status adem_stress_history_cyclic(adem_stress_history **out,
                                       const adem_cyclic_load_def *def)
{
    ADEM_CHECK_NULL(out);
    *out = NULL;
    ADEM_CHECK_NULL(def);
    ADEM_CHECK_DEF(def);
    if (def->shape != ADEM_PULSE_HAVERSINE && def->shape != ADEM_PULSE_SQUARE)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->shape = %d is not an adem_pulse_shape",
                         __func__, (int)def->shape);
    if (!isfinite(def->sigma_peak))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->sigma_peak = %g Pa must be finite",
                         __func__, def->sigma_peak);
    if (!isfinite(def->sigma_rest))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->sigma_rest = %g Pa must be finite",
                         __func__, def->sigma_rest);
    ADEM_CHECK_POS(def->t_pulse, "s");
    ADEM_CHECK_NONNEG(def->t_rest, "s");
    if (def->n_cycles == 0 || def->n_cycles > 100000000u)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->n_cycles = %zu must be in 1..1e8",
                         __func__, def->n_cycles);
    if (def->shape == ADEM_PULSE_HAVERSINE &&
        (def->n_segments < 2 || def->n_segments > 100000u))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->n_segments = %zu must be in 2..100000",
                         __func__, def->n_segments);
    if (def->shape == ADEM_PULSE_SQUARE &&
        (!isfinite(def->t_edge) || def->t_edge < 0.0 || def->t_edge > 0.5 * def->t_pulse))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->t_edge = %g s must be in [0, t_pulse/2 = %g s]", __func__,
                         def->t_edge, 0.5 * def->t_pulse);

    size_t per = def->shape == ADEM_PULSE_HAVERSINE ? def->n_segments + 1 : 4;
    if ((double)def->n_cycles * (double)per > 1e8)
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->n_cycles = %zu pulses of %zu knots make more than 1e8 knots",
                         __func__, def->n_cycles, per);
    if (!isfinite((double)def->n_cycles * (def->t_pulse + def->t_rest)))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: def->n_cycles = %zu pulses of t_pulse + t_rest = %g s end at a "
                         "time that overflows",
                         __func__, def->n_cycles, def->t_pulse + def->t_rest);
    adem_stress_history *h = history_alloc(def->n_cycles * per + 1);
    if (!h) return adem_fail_in(ADEM_ERR_NOMEM, __func__);
    h->n = 0;
    const double period = def->t_pulse + def->t_rest;
    const double amp = def->sigma_peak - def->sigma_rest;
    const double pi = 3.14159265358979323846;
    for (size_t c = 0; c < def->n_cycles; ++c) {
        const double t0 = (double)c * period;
        if (def->shape == ADEM_PULSE_HAVERSINE) {
            for (size_t j = 0; j <= def->n_segments; ++j) {
                double x = (double)j / (double)def->n_segments;
                double s = sin(pi * x);
                /* Exact rest value at both ends of the pulse (sin(pi) is not 0 in floating
                 * point). */
                if (j == 0 || j == def->n_segments) s = 0.0;
                push_knot(h, t0 + x * def->t_pulse, def->sigma_rest + amp * s * s);
            }
        } else {
            push_knot(h, t0, def->sigma_rest);
            push_knot(h, t0 + def->t_edge, def->sigma_peak);
            push_knot(h, t0 + def->t_pulse - def->t_edge, def->sigma_peak);
            push_knot(h, t0 + def->t_pulse, def->sigma_rest);
        }
    }
    push_knot(h, (double)def->n_cycles * period, def->sigma_rest);
    *out = h;
    return ADEM_OK;
}

void adem_stress_history_destroy(adem_stress_history *history)
{
    if (!history) return;
    free(history->t);
    free(history->sigma);
    free(history);
}

size_t adem_stress_history_count(const adem_stress_history *history)
{
    ADEM_NULL_RETURN(history, 0);
    return history->n;
}

adem_status adem_stress_history_knots(double *out_t, double *out_sigma, size_t capacity,
                                      const adem_stress_history *history)
{
    ADEM_CHECK_NULL(out_t);
    ADEM_CHECK_NULL(history);
    if (capacity < history->n)
        return adem_fail(ADEM_ERR_CAPACITY, "%s: capacity = %zu is less than the %zu knots",
                         __func__, capacity, history->n);
    memcpy(out_t, history->t, history->n * sizeof *out_t);
    if (out_sigma) memcpy(out_sigma, history->sigma, history->n * sizeof *out_sigma);
    return ADEM_OK;
}

adem_status adem_stress_history_eval(double *out_sigma, const adem_stress_history *history,
                                     double t)
{
    ADEM_CHECK_NULL(out_sigma);
    ADEM_CHECK_NULL(history);
    if (!isfinite(t))
        return adem_fail(ADEM_ERR_INVALID, "%s: t = %g s must be finite", __func__, t);
    const adem_stress_history *h = history;
    if (t < h->t[0]) {
        *out_sigma = h->sigma[0];
        return ADEM_OK;
    }
    /* Last knot with t_k <= t (right-continuous at jumps). */
    size_t lo = 0, hi = h->n;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (h->t[mid] <= t) lo = mid;
        else hi = mid;
    }
    *out_sigma = adem_history_segment_sigma(h, lo, t);
    return ADEM_OK;
}
