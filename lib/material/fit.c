#include <asphaltdem/material.h>

#include "core/core.h"
#include "material/burgers.h"
#include "material/history.h"
#include "material/response.h"

#include <float.h>
#include <math.h>
#include <string.h>

static const char *const pname[4] = {"E1", "eta1", "E2", "eta2"};

void adem_burgers_fit_def_init(adem_burgers_fit_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->weighting = ADEM_FIT_RELATIVE;
    def->relative_floor = 1e-3;
    def->max_iter = 100;
    def->xtol = 1e-9;
    def->ftol = 1e-12;
    def->gtol = 1e-10;
    def->max_condition = 1e10;
    adem_burgers_solver_def_init(&def->solver);
}

static void p_to_array(const adem_burgers_params *p, double a[4])
{
    a[0] = p->E1, a[1] = p->eta1, a[2] = p->E2, a[3] = p->eta2;
}

static adem_burgers_params p_from_array(const double a[4])
{
    return (adem_burgers_params){a[0], a[1], a[2], a[3]};
}

static adem_status check_fit_def(const char *fn, const adem_burgers_fit_def *def)
{
    if (def->version != ADEM_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: 'def' was not initialised by adem_burgers_fit_def_init "
                         "(version field 0x%x)", fn, (unsigned)def->version);
    double a[4];
    p_to_array(&def->initial, a);
    int nzero = 0;
    for (int j = 0; j < 4; ++j) nzero += a[j] == 0.0;
    if (nzero != 4)
        for (int j = 0; j < 4; ++j)
            if (!adem_pos(a[j]))
                return adem_fail(ADEM_ERR_INVALID,
                                 "%s: def->initial.%s = %g must be finite and > 0 (or all "
                                 "four 0 for the automatic estimate)", fn, pname[j], a[j]);
    if (def->weighting != ADEM_FIT_RELATIVE && def->weighting != ADEM_FIT_ABSOLUTE)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->weighting = %d is not an "
                         "adem_fit_weighting", fn, (int)def->weighting);
    if (!(def->relative_floor > 0.0 && def->relative_floor <= 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->relative_floor = %g must be in (0, 1]",
                         fn, def->relative_floor);
    if (def->max_iter <= 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: def->max_iter = %d must be > 0", fn,
                         def->max_iter);
    if (!adem_pos(def->xtol))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->xtol = %g must be finite and > 0", fn,
                         def->xtol);
    if (!adem_pos(def->ftol))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->ftol = %g must be finite and > 0", fn,
                         def->ftol);
    if (!adem_pos(def->gtol))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->gtol = %g must be finite and > 0", fn,
                         def->gtol);
    if (!(isfinite(def->max_condition) && def->max_condition > 1.0))
        return adem_fail(ADEM_ERR_INVALID, "%s: def->max_condition = %g must be finite and "
                         "> 1", fn, def->max_condition);
    return adem_burgers_check_solver_def(fn, &def->solver);
}

/* ---- small dense linear algebra on 4 x 4 symmetric matrices ---------------------------- */

/* Cholesky solve of M x = b; returns 0 if M is not positive definite. */
static int chol_solve4(const double M[4][4], const double b[4], double x[4])
{
    double L[4][4] = {{0}};
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j <= i; ++j) {
            double s = M[i][j];
            for (int k = 0; k < j; ++k) s -= L[i][k] * L[j][k];
            if (i == j) {
                if (!(s > 0.0)) return 0;
                L[i][i] = sqrt(s);
            } else {
                L[i][j] = s / L[j][j];
            }
        }
    double y[4];
    for (int i = 0; i < 4; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= L[i][k] * y[k];
        y[i] = s / L[i][i];
    }
    for (int i = 3; i >= 0; --i) {
        double s = y[i];
        for (int k = i + 1; k < 4; ++k) s -= L[k][i] * x[k];
        x[i] = s / L[i][i];
    }
    return 1;
}

/* Eigenvalues of a symmetric 4 x 4 matrix (cyclic Jacobi). */
static void sym_eig4(const double M[4][4], double ev[4])
{
    double a[4][4];
    memcpy(a, M, sizeof a);
    for (int sweep = 0; sweep < 60; ++sweep) {
        double off = 0.0, diag = 0.0;
        for (int p = 0; p < 4; ++p) {
            diag += a[p][p] * a[p][p];
            for (int q = p + 1; q < 4; ++q) off += a[p][q] * a[p][q];
        }
        if (off <= 1e-32 * diag) break;
        for (int p = 0; p < 4; ++p)
            for (int q = p + 1; q < 4; ++q) {
                if (a[p][q] == 0.0) continue;
                double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
                double c = 1.0 / sqrt(t * t + 1), s = t * c;
                for (int k = 0; k < 4; ++k) {
                    double akp = a[k][p], akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for (int k = 0; k < 4; ++k) {
                    double apk = a[p][k], aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
    }
    for (int p = 0; p < 4; ++p) ev[p] = a[p][p];
}

/* Condition number of the correlation form D^-1/2 A D^-1/2 (infinite if singular), and the
 * inverse of A (when it is positive definite; returns 0 otherwise). */
static int analyse(const double A[4][4], double *cond, double Ainv[4][4])
{
    double C[4][4], ev[4], d[4];
    for (int j = 0; j < 4; ++j) d[j] = sqrt(A[j][j]);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) C[i][j] = (d[i] > 0 && d[j] > 0) ? A[i][j] / (d[i] * d[j]) : 0;
    sym_eig4(C, ev);
    double lo = ev[0], hi = ev[0];
    for (int j = 1; j < 4; ++j) lo = fmin(lo, ev[j]), hi = fmax(hi, ev[j]);
    *cond = lo > 0.0 ? hi / lo : INFINITY;
    for (int c = 0; c < 4; ++c) {
        double e[4] = {0}, x[4];
        e[c] = 1.0;
        if (!chol_solve4(A, e, x)) return 0;
        for (int r = 0; r < 4; ++r) Ainv[r][c] = x[r];
    }
    return 1;
}

/* ---- automatic starting point ---------------------------------------------------------- */

/* Estimate for a creep test: uses the first hold at the largest |stress| of the history. */
static adem_status initial_guess(const char *fn, adem_burgers_params *out,
                                 const adem_stress_history *h, const double *t,
                                 const double *eps, size_t n)
{
    const double smax = adem_history_max_abs(h);
    size_t ka = 0;
    while (fabs(h->sigma[ka]) < smax) ++ka;
    const double s = h->sigma[ka];
    double t_hold_end = INFINITY;
    for (size_t k = ka + 1; k < h->n; ++k)
        if (h->sigma[k] != s) {
            t_hold_end = h->t[k - 1];
            break;
        }
    /* Centroid of the loading: the flow strain in the hold is s (t - t_c) / eta1. */
    double impulse = 0.0;
    for (size_t k = 0; k < ka; ++k)
        impulse += 0.5 * (h->sigma[k] + h->sigma[k + 1]) * (h->t[k + 1] - h->t[k]);
    const double t_c = h->t[ka] - impulse / s;

    size_t i0 = 0, i1 = 0; /* hold points [i0, i1) */
    while (i0 < n && t[i0] < h->t[ka]) ++i0;
    i1 = i0;
    while (i1 < n && t[i1] <= t_hold_end) ++i1;
    const size_t m = i1 - i0;
    if (m < 3 || t[i1 - 1] <= t[i0])
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: cannot estimate a starting point: %zu data points in the hold "
                         "at %g Pa from t = %g s (need 3 at distinct times); set def->initial",
                         fn, m, s, h->t[ka]);
    const double J_last = eps[i1 - 1] / s;
    if (!(J_last > 0.0))
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: strain[%zu] = %g at t = %g s has the opposite sign of the hold "
                         "stress %g Pa", fn, i1 - 1, eps[i1 - 1], t[i1 - 1], s);

    /* Late slope and its intercept at t_c, from the last third of the hold (by time). */
    const double t_late = t[i0] + (2.0 / 3.0) * (t[i1 - 1] - t[i0]);
    size_t il = i0;
    while (il < i1 && t[il] < t_late) ++il;
    if (i1 - il < 2) il = i1 - 2;
    double sx = 0, sy = 0, sxx = 0, sxy = 0, cnt = 0;
    for (size_t i = il; i < i1; ++i) {
        double x = t[i] - t_c, y = eps[i] / s;
        sx += x, sy += y, sxx += x * x, sxy += x * y, cnt += 1;
    }
    const double den = cnt * sxx - sx * sx;
    double slope = den > 0 ? (cnt * sxy - sx * sy) / den : 0.0;
    double eta1;
    if (slope > 0.0) {
        eta1 = 1.0 / slope;
    } else { /* no measurable flow: a viscosity giving a thousandth of the strain */
        eta1 = 1e3 * (t[i1 - 1] - t_c) / J_last;
        slope = 1.0 / eta1;
    }
    const double b = (sy - slope * sx) / cnt;

    double J0 = eps[i0] / s - (t[i0] - t_c) / eta1;
    if (!(J0 > 0.0)) J0 = 0.5 * eps[i0] / s > 0 ? 0.5 * eps[i0] / s : 0.1 * J_last;
    double D = b - J0;
    if (!(D > 0.05 * J0)) D = 0.05 * J0;
    const double E1 = 1.0 / J0, E2 = 1.0 / D;

    double tau = NAN;
    const double target = (1.0 - exp(-1.0)) * D;
    double prev_x = 0.0, prev_u = 0.0;
    for (size_t i = i0; i < i1; ++i) {
        double x = t[i] - t_c;
        double u = eps[i] / s - J0 - x / eta1;
        if (u >= target) {
            tau = (i > i0 && u > prev_u) ? prev_x + (target - prev_u) * (x - prev_x) / (u - prev_u)
                                         : x;
            break;
        }
        prev_x = x, prev_u = u;
    }
    const double span = t[i1 - 1] - t_c;
    if (!(tau > 1e-3 * span)) tau = isnan(tau) ? span / 3.0 : 1e-3 * span;
    *out = (adem_burgers_params){E1, eta1, E2, E2 * tau};
    return ADEM_OK;
}

/* ---- Levenberg-Marquardt ---------------------------------------------------------------- */

typedef struct {
    const adem_stress_history *h;
    const double *t, *eps, *w;
    size_t n;
    const adem_burgers_solver_def *solver;
    double *model, *sens;
} fit_problem;

/* Weighted residual r and Jacobian J (n x 4, d r / d ln p) at log-parameters x; S = |r|^2. */
static adem_status evaluate(const char *fn, const fit_problem *fp, const double x[4],
                            double *r, double *J, double *S)
{
    double a[4];
    for (int j = 0; j < 4; ++j) a[j] = exp(x[j]);
    for (int j = 0; j < 4; ++j)
        if (!adem_pos(a[j]))
            return adem_fail(ADEM_ERR_SOLVER, "%s: %s = %g left the representable range", fn,
                             pname[j], a[j]);
    adem_burgers_params p = p_from_array(a);
    adem_status st = adem_burgers_solve(fn, fp->model, fp->sens, &p, fp->h, fp->t, fp->n,
                                        fp->solver);
    if (st != ADEM_OK) return st;
    double sum = 0.0;
    for (size_t i = 0; i < fp->n; ++i) {
        r[i] = fp->w[i] * (fp->model[i] - fp->eps[i]);
        sum += r[i] * r[i];
        for (int j = 0; j < 4; ++j) J[4 * i + (size_t)j] = fp->w[i] * fp->sens[4 * i + (size_t)j];
    }
    *S = sum;
    return isfinite(sum) ? ADEM_OK
                         : adem_fail(ADEM_ERR_SOLVER, "%s: non-finite residual", fn);
}

static void normal_equations(const double *J, const double *r, size_t n, double A[4][4],
                             double g[4])
{
    memset(A, 0, 16 * sizeof(double));
    memset(g, 0, 4 * sizeof(double));
    for (size_t i = 0; i < n; ++i) {
        const double *Ji = J + 4 * i;
        for (int a = 0; a < 4; ++a) {
            g[a] += Ji[a] * r[i];
            for (int b = 0; b <= a; ++b) A[a][b] += Ji[a] * Ji[b];
        }
    }
    for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b) A[a][b] = A[b][a];
}

adem_status adem_burgers_fit(adem_burgers_fit_result *out, const adem_stress_history *history,
                             const double *t, const double *strain, size_t n,
                             const adem_burgers_fit_def *def)
{
    ADEM_CHECK_NULL(out);
    memset(out, 0, sizeof *out);
    ADEM_CHECK_NULL(history);
    ADEM_CHECK_NULL(t);
    ADEM_CHECK_NULL(strain);
    ADEM_CHECK_ARRAY(n, 16, sizeof(double)); /* (the work block: 16 doubles per point) */
    adem_burgers_fit_def dflt;
    if (!def) {
        adem_burgers_fit_def_init(&dflt);
        def = &dflt;
    }
    adem_status st = check_fit_def(__func__, def);
    if (st != ADEM_OK) return st;
    if (n < 5)
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: n = %zu data points cannot determine the 4 parameters (need at "
                         "least 5)", __func__, n);
    if ((st = adem_burgers_check_times(__func__, "t", t, n, history)) != ADEM_OK) return st;
    double emax = 0.0, emin = INFINITY, emaxs = -INFINITY;
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(strain[i]))
            return adem_fail(ADEM_ERR_INVALID, "%s: strain[%zu] = %g must be finite",
                             __func__, i, strain[i]);
        emax = fmax(emax, fabs(strain[i]));
        emin = fmin(emin, strain[i]);
        emaxs = fmax(emaxs, strain[i]);
    }
    if (t[n - 1] == t[0])
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: all %zu data points are at t = %g s; a time range is needed",
                         __func__, n, t[0]);
    if (adem_history_max_abs(history) == 0.0)
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: the stress history is zero everywhere, the strain does not "
                         "depend on the parameters", __func__);
    if (emaxs - emin <= 1e-12 * emax)
        return adem_fail(ADEM_ERR_ILL_POSED,
                         "%s: the strain is constant (%g at all %zu points); it cannot "
                         "determine the parameters", __func__, emin, n);

    adem_burgers_params p0 = def->initial;
    if (p0.E1 == 0.0 && (st = initial_guess(__func__, &p0, history, t, strain, n)) != ADEM_OK)
        return st;

    /* One block: weights, residual and Jacobian (current and trial), model and sensitivity. */
    double *buf = adem_calloc(n, 16 * sizeof *buf);
    if (!buf) return ADEM_ERR_NOMEM;
    double *w = buf, *r = buf + n, *J = buf + 2 * n, *r_new = buf + 6 * n, *J_new = buf + 7 * n;
    fit_problem fp = {history, t, strain, w, n, &def->solver, buf + 11 * n, NULL};
    fp.sens = fp.model + n;
    const double wfloor = def->relative_floor * emax;
    for (size_t i = 0; i < n; ++i)
        w[i] = def->weighting == ADEM_FIT_RELATIVE ? 1.0 / fmax(fabs(strain[i]), wfloor) : 1.0;

    double x[4], a0[4];
    p_to_array(&p0, a0);
    for (int j = 0; j < 4; ++j) x[j] = log(a0[j]);
    double S;
    if ((st = evaluate(__func__, &fp, x, r, J, &S)) != ADEM_OK) goto done;

    double A[4][4], g[4], lambda = 1e-3;
    int converged = 0, iter = 0;
    while (!converged && iter < def->max_iter) {
        ++iter;
        normal_equations(J, r, n, A, g);
        for (int j = 0; j < 4; ++j)
            if (!(A[j][j] > 0.0)) {
                st = adem_fail(ADEM_ERR_ILL_POSED,
                               "%s: %s = %g has no influence on the strain at the data times",
                               __func__, pname[j], exp(x[j]));
                goto done;
            }
        double gmax = 0.0;
        for (int j = 0; j < 4; ++j) gmax = fmax(gmax, fabs(g[j]) / sqrt(A[j][j]));
        if (S == 0.0 || gmax <= def->gtol * sqrt(S)) {
            converged = 1;
            break;
        }
        for (;;) {
            double M[4][4], neg_g[4], dx[4];
            memcpy(M, A, sizeof M);
            for (int j = 0; j < 4; ++j) M[j][j] *= 1.0 + lambda, neg_g[j] = -g[j];
            if (!chol_solve4(M, neg_g, dx)) {
                lambda *= 10.0;
                if (lambda > 1e20) break;
                continue;
            }
            double dmax = 0.0;
            for (int j = 0; j < 4; ++j) dmax = fmax(dmax, fabs(dx[j]));
            /* At most a factor e^2 per step: the linear model is poor far away. */
            if (dmax > 2.0)
                for (int j = 0; j < 4; ++j) dx[j] *= 2.0 / dmax;
            double x_new[4], S_new = INFINITY;
            for (int j = 0; j < 4; ++j) x_new[j] = x[j] + dx[j];
            adem_status est = evaluate(__func__, &fp, x_new, r_new, J_new, &S_new);
            if (est == ADEM_OK && S_new < S) {
                /* Predicted reduction of the linear model: -(2 dx.g + dx.A.dx). */
                double pred = 0.0;
                for (int a = 0; a < 4; ++a) {
                    double Ad = 0.0;
                    for (int b = 0; b < 4; ++b) Ad += A[a][b] * dx[b];
                    pred -= 2.0 * dx[a] * g[a] + dx[a] * Ad;
                }
                const double actual = S - S_new;
                memcpy(x, x_new, sizeof x);
                memcpy(r, r_new, n * sizeof *r);
                memcpy(J, J_new, 4 * n * sizeof *J);
                if ((actual <= def->ftol * S && pred <= def->ftol * S) ||
                    fmin(dmax, 2.0) <= def->xtol)
                    converged = 1;
                S = S_new;
                lambda = fmax(lambda / 10.0, 1e-12);
                break;
            }
            /* Rejected: a step below xtol means no better point can be resolved. */
            if (fmin(dmax, 2.0) <= def->xtol) {
                converged = 1;
                break;
            }
            lambda *= 10.0;
            if (lambda > 1e20) break;
        }
        if (lambda > 1e20) break;
    }

    /* Statistics at the final point. */
    normal_equations(J, r, n, A, g);
    double Ainv[4][4] = {{0}}, cond = INFINITY;
    const int spd = analyse(A, &cond, Ainv);
    const double s2 = S / (double)(n - 4);
    double a[4], se[4];
    for (int j = 0; j < 4; ++j) a[j] = exp(x[j]);
    for (int r_ = 0; r_ < 4; ++r_)
        for (int c = 0; c < 4; ++c) out->log_cov[r_][c] = spd ? s2 * Ainv[r_][c] : INFINITY;
    for (int j = 0; j < 4; ++j) se[j] = a[j] * sqrt(out->log_cov[j][j]);
    out->params = p_from_array(a);
    out->std_error = p_from_array(se);
    out->initial = p0;
    out->condition = cond;
    out->iterations = iter;
    out->converged = converged;
    out->n = n;
    double ssr = 0.0, mean = 0.0, sst = 0.0;
    for (size_t i = 0; i < n; ++i) mean += strain[i];
    mean /= (double)n;
    for (size_t i = 0; i < n; ++i) {
        double d = r[i] / w[i];
        ssr += d * d;
        sst += (strain[i] - mean) * (strain[i] - mean);
    }
    out->rms = sqrt(ssr / (double)n);
    out->rms_weighted = sqrt(S / (double)n);
    out->r2 = 1.0 - ssr / sst;

    if (!(cond <= def->max_condition)) {
        int worst = 0;
        for (int j = 1; j < 4; ++j)
            if (out->log_cov[j][j] > out->log_cov[worst][worst]) worst = j;
        st = adem_fail(ADEM_ERR_ILL_POSED,
                       "%s: condition number %.3g of the scaled J^T J exceeds max_condition = "
                       "%g after %d iterations: the data cannot determine E1, eta1, E2, eta2 "
                       "separately (least determined: %s = %g, relative standard error %.3g)",
                       __func__, cond, def->max_condition, iter, pname[worst], a[worst],
                       sqrt(out->log_cov[worst][worst]));
    } else if (!converged) {
        st = adem_fail(ADEM_ERR_NOT_CONVERGED,
                       "%s: Levenberg-Marquardt did not converge in max_iter = %d iterations "
                       "(weighted RMS residual %g, lambda %g)", __func__, def->max_iter,
                       out->rms_weighted, lambda);
    }
done:
    free(buf);
    return st;
}
