#include "material/burgers.h"

#include "core/core.h"

#include <math.h>
#include <string.h>

adem_status adem_burgers_check_params(const char *fn, const adem_burgers_params *p)
{
    if (!p) return adem_fail(ADEM_ERR_NULL, "%s: argument 'params' is NULL", fn);
    const double v[4] = {p->E1, p->eta1, p->E2, p->eta2};
    static const char *const name[4] = {"E1", "eta1", "E2", "eta2"};
    static const char *const unit[4] = {"Pa", "Pa s", "Pa", "Pa s"};
    for (int j = 0; j < 4; ++j)
        if (!adem_pos(v[j]))
            return adem_fail(ADEM_ERR_INVALID, "%s: %s = %g %s must be finite and > 0", fn,
                             name[j], v[j], unit[j]);
    return ADEM_OK;
}

adem_status adem_burgers_creep_analytic(double *out_strain, const adem_burgers_params *params,
                                        double sigma0, const double *t, size_t n)
{
    ADEM_CHECK_NULL(out_strain);
    adem_status st = adem_burgers_check_params(__func__, params);
    if (st != ADEM_OK) return st;
    ADEM_CHECK_NULL(t);
    if (!isfinite(sigma0))
        return adem_fail(ADEM_ERR_INVALID, "%s: sigma0 = %g Pa must be finite", __func__,
                         sigma0);
    if (n == 0) return adem_fail(ADEM_ERR_INVALID, "%s: n = 0 times, need at least 1", __func__);
    ADEM_CHECK_ARRAY(n, 1, sizeof(double));
    for (size_t i = 0; i < n; ++i)
        if (!adem_nonneg(t[i]))
            return adem_fail(ADEM_ERR_INVALID, "%s: t[%zu] = %g s must be finite and >= 0",
                             __func__, i, t[i]);
    const adem_burgers_params p = *params;
    for (size_t i = 0; i < n; ++i) {
        out_strain[i] = sigma0 * (1.0 / p.E1 + t[i] / p.eta1 -
                                  expm1(-p.E2 * t[i] / p.eta2) / p.E2);
        if (!isfinite(out_strain[i]))
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: the strain at t[%zu] = %g s overflows (sigma0 = %g Pa, E1 = "
                             "%g Pa, eta1 = %g Pa s, E2 = %g Pa)",
                             __func__, i, t[i], sigma0, p.E1, p.eta1, p.E2);
    }
    return ADEM_OK;
}

adem_status adem_burgers_micro_from_macro(adem_burgers_micro *out,
                                          const adem_burgers_params *macro, double L, double nu)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    if (!macro) return adem_fail(ADEM_ERR_NULL, "%s: argument 'macro' is NULL", __func__);
    adem_status st = adem_burgers_check_params(__func__, macro);
    if (st != ADEM_OK) return st;
    ADEM_CHECK_POS(L, "m");
    if (!isfinite(nu) || nu <= -1.0 || nu >= 0.5)
        return adem_fail(ADEM_ERR_INVALID, "%s: nu = %g must be finite and in (-1, 0.5)",
                         __func__, nu);
    const double g = 1.0 / (2.0 * (1.0 + nu));
    out->K_mn = macro->E1 * L;
    out->C_mn = macro->eta1 * L;
    out->K_kn = macro->E2 * L;
    out->C_kn = macro->eta2 * L;
    out->K_ms = out->K_mn * g;
    out->C_ms = out->C_mn * g;
    out->K_ks = out->K_kn * g;
    out->C_ks = out->C_kn * g;
    if (!(isfinite(out->K_mn) && isfinite(out->C_mn) && isfinite(out->K_kn) &&
          isfinite(out->C_kn))) {
        memset(out, 0, sizeof *out);
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: L = %g m times the macro parameters (E1 %g, eta1 %g, E2 %g, eta2 "
                         "%g) overflows",
                         __func__, L, macro->E1, macro->eta1, macro->E2, macro->eta2);
    }
    return ADEM_OK;
}

/* Series combination of two springs; an infinitely stiff partner leaves k unchanged. */
static double series(double k, double k_agg)
{
    return isinf(k_agg) ? k : k * k_agg / (k + k_agg);
}

adem_status adem_burgers_micro_mastic_aggregate(adem_burgers_micro *out,
                                                const adem_burgers_micro *mastic,
                                                double k_n_agg, double k_s_agg)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(mastic);
    const double v[8] = {mastic->K_mn, mastic->C_mn, mastic->K_kn, mastic->C_kn,
                         mastic->K_ms, mastic->C_ms, mastic->K_ks, mastic->C_ks};
    static const char *const name[8] = {"K_mn", "C_mn", "K_kn", "C_kn",
                                        "K_ms", "C_ms", "K_ks", "C_ks"};
    for (int j = 0; j < 8; ++j)
        if (!adem_pos(v[j]))
            return adem_fail(ADEM_ERR_INVALID, "%s: mastic->%s = %g %s must be finite and > 0",
                             __func__, name[j], v[j], (j % 2) ? "N s/m" : "N/m");
    if (isnan(k_n_agg) || k_n_agg <= 0.0)
        return adem_fail(ADEM_ERR_INVALID, "%s: k_n_agg = %g N/m must be > 0", __func__,
                         k_n_agg);
    if (isnan(k_s_agg) || k_s_agg <= 0.0)
        return adem_fail(ADEM_ERR_INVALID, "%s: k_s_agg = %g N/m must be > 0", __func__,
                         k_s_agg);
    *out = *mastic;
    out->K_mn = series(mastic->K_mn, k_n_agg);
    out->K_ms = series(mastic->K_ms, k_s_agg);
    return ADEM_OK;
}
