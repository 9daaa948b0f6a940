#include "material/response.h"

#include "core/core.h"
#include "material/burgers.h"
#include "material/history.h"

#include <cvodes/cvodes.h>
#include <float.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

void adem_burgers_solver_def_init(adem_burgers_solver_def *def)
{
    if (!def) return;
    memset(def, 0, sizeof *def);
    def->version = ADEM_DEF_VERSION;
    def->rtol = 1e-10;
    def->atol = 0.0;
    def->max_steps = 100000;
}

adem_status adem_burgers_check_solver_def(const char *fn, const adem_burgers_solver_def *def)
{
    if (def->version != ADEM_DEF_VERSION)
        return adem_fail(ADEM_ERR_UNINIT,
                         "%s: solver def was not initialised by adem_burgers_solver_def_init "
                         "(version field 0x%x)", fn, (unsigned)def->version);
    if (!isfinite(def->rtol) || def->rtol < 1e-14 || def->rtol > 1e-2)
        return adem_fail(ADEM_ERR_INVALID, "%s: rtol = %g must be in [1e-14, 1e-2]", fn,
                         def->rtol);
    if (!adem_nonneg(def->atol))
        return adem_fail(ADEM_ERR_INVALID, "%s: atol = %g must be finite and >= 0", fn,
                         def->atol);
    if (def->max_steps <= 0)
        return adem_fail(ADEM_ERR_INVALID, "%s: max_steps = %ld must be > 0", fn,
                         def->max_steps);
    return ADEM_OK;
}

adem_status adem_burgers_check_times(const char *fn, const char *what, const double *t,
                                     size_t n, const adem_stress_history *h)
{
    if (n == 0) return adem_fail(ADEM_ERR_INVALID, "%s: n = 0 times, need at least 1", fn);
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(t[i]))
            return adem_fail(ADEM_ERR_INVALID, "%s: %s[%zu] = %g s must be finite", fn, what,
                             i, t[i]);
        if (i > 0 && t[i] < t[i - 1])
            return adem_fail(ADEM_ERR_INVALID,
                             "%s: %s[%zu] = %g s is before %s[%zu] = %g s (times must be "
                             "non-decreasing)", fn, what, i, t[i], what, i - 1, t[i - 1]);
    }
    if (t[0] < h->t[0])
        return adem_fail(ADEM_ERR_INVALID,
                         "%s: %s[0] = %g s is before the start of the stress history, %g s",
                         fn, what, t[0], h->t[0]);
    return ADEM_OK;
}

typedef struct {
    adem_burgers_params p;
    const adem_stress_history *h;
    size_t seg; /* current history segment */
    char msg[256];
} solve_data;

static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *user_data)
{
    const solve_data *d = user_data;
    const sunrealtype *yv = N_VGetArrayPointer(y);
    sunrealtype *f = N_VGetArrayPointer(ydot);
    double s = adem_history_segment_sigma(d->h, d->seg, t);
    f[0] = s / d->p.eta1;
    f[1] = (s - d->p.E2 * yv[1]) / d->p.eta2;
    return 0;
}

static int jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user_data,
               N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
{
    (void)t, (void)y, (void)fy, (void)tmp1, (void)tmp2, (void)tmp3;
    const solve_data *d = user_data;
    SM_ELEMENT_D(J, 0, 0) = 0.0;
    SM_ELEMENT_D(J, 0, 1) = 0.0;
    SM_ELEMENT_D(J, 1, 0) = 0.0;
    SM_ELEMENT_D(J, 1, 1) = -d->p.E2 / d->p.eta2;
    return 0;
}

/* Right-hand side of the sensitivity w.r.t. ln p_iS: p dy'/dp + J s. */
static int rhs_sens(int ns, sunrealtype t, N_Vector y, N_Vector ydot, int iS, N_Vector yS,
                    N_Vector ySdot, void *user_data, N_Vector tmp1, N_Vector tmp2)
{
    (void)ns, (void)ydot, (void)tmp1, (void)tmp2;
    const solve_data *d = user_data;
    const sunrealtype *yv = N_VGetArrayPointer(y), *s = N_VGetArrayPointer(yS);
    sunrealtype *f = N_VGetArrayPointer(ySdot);
    const double sig = adem_history_segment_sigma(d->h, d->seg, t);
    const double a = d->p.E2 / d->p.eta2;
    f[0] = 0.0;
    f[1] = -a * s[1];
    switch (iS) {
    case 1: f[0] = -sig / d->p.eta1; break;
    case 2: f[1] -= a * yv[1]; break;
    case 3: f[1] -= (sig - d->p.E2 * yv[1]) / d->p.eta2; break;
    default: break;
    }
    return 0;
}

static void err_handler(int code, const char *module, const char *function, char *msg,
                        void *eh_data)
{
    solve_data *d = eh_data;
    snprintf(d->msg, sizeof d->msg, "%s (%s, %s, code %d)", msg ? msg : "?",
             module ? module : "?", function ? function : "?", code);
}

typedef struct {
    SUNContext ctx;
    N_Vector y;
    N_Vector *yS;
    SUNMatrix A;
    SUNLinearSolver LS;
    void *mem;
} cvodes_objs;

static void objs_free(cvodes_objs *o)
{
    if (o->yS) N_VDestroyVectorArray(o->yS, 4);
    if (o->mem) CVodeFree(&o->mem);
    if (o->LS) SUNLinSolFree(o->LS);
    if (o->A) SUNMatDestroy(o->A);
    if (o->y) N_VDestroy(o->y);
    if (o->ctx) SUNContext_Free(&o->ctx);
}

/* Strain (and its log-parameter sensitivities) at output i from the current state. */
static void store(const solve_data *d, const cvodes_objs *o, int want_sens, double ti,
                  size_t i, double *strain, double *sens)
{
    const double sig = adem_history_segment_sigma(d->h, d->seg, ti);
    const sunrealtype *yv = N_VGetArrayPointer(o->y);
    strain[i] = sig / d->p.E1 + yv[0] + yv[1];
    if (!want_sens) return;
    for (int j = 0; j < 4; ++j) {
        const sunrealtype *s = N_VGetArrayPointer(o->yS[j]);
        sens[4 * i + (size_t)j] = s[0] + s[1] + (j == 0 ? -sig / d->p.E1 : 0.0);
    }
}

#define CV_TRY(call)                                                                        \
    do {                                                                                    \
        int flag_ = (call);                                                                 \
        if (flag_ < 0) {                                                                    \
            st = adem_fail(ADEM_ERR_SOLVER, "%s: CVODES %s failed at t = %g s (flag %d): %s", \
                           fn, #call, tcur, flag_, d.msg[0] ? d.msg : "no message");        \
            goto done;                                                                      \
        }                                                                                   \
    } while (0)

adem_status adem_burgers_solve(const char *fn, double *strain, double *sens,
                               const adem_burgers_params *p, const adem_stress_history *h,
                               const double *t, size_t n, const adem_burgers_solver_def *def)
{
    adem_status st = ADEM_OK;
    solve_data d = {.p = *p, .h = h, .seg = 0, .msg = ""};
    cvodes_objs o = {0};
    const int want_sens = sens != NULL;
    double tcur = h->t[0];

    double atol = def->atol;
    if (atol <= 0.0) {
        double smax = adem_history_max_abs(h);
        atol = 1e-3 * def->rtol * (smax > 0.0 ? smax : 1.0) / fmax(p->E1, p->E2);
    }

    if (SUNContext_Create(NULL, &o.ctx) != 0 || !(o.y = N_VNew_Serial(2, o.ctx)) ||
        !(o.mem = CVodeCreate(CV_BDF, o.ctx)) || !(o.A = SUNDenseMatrix(2, 2, o.ctx)) ||
        !(o.LS = SUNLinSol_Dense(o.y, o.A, o.ctx)) ||
        (want_sens && !(o.yS = N_VCloneVectorArray(4, o.y)))) {
        st = adem_fail(ADEM_ERR_NOMEM, "%s: could not create the CVODES objects", fn);
        goto done;
    }
    N_VConst(0.0, o.y);
    if (want_sens)
        for (int j = 0; j < 4; ++j) N_VConst(0.0, o.yS[j]);
    CV_TRY(CVodeSetErrHandlerFn(o.mem, err_handler, &d));

    /* Distance below which an output time counts as the current time: CVODES refuses to
     * start a step towards a tout that close. */
    const double close_rel = 16.0 * DBL_EPSILON;
    int started = 0;
    size_t i = 0;
    const size_t nk = h->n;
    for (size_t k = 0; k < nk && i < n; ++k) {
        const double tk = h->t[k];
        const double tend = k + 1 < nk ? h->t[k + 1] : INFINITY;
        if (isfinite(tend) && tend - tk <= close_rel * fmax(fabs(tk), fabs(tend)))
            continue; /* a jump */
        d.seg = k;
        tcur = tk;
        /* Restart at every knot: the history's kink would otherwise sit inside the BDF
         * polynomial of the previous segment. */
        if (!started) {
            CV_TRY(CVodeInit(o.mem, rhs, tk, o.y));
            CV_TRY(CVodeSetUserData(o.mem, &d));
            CV_TRY(CVodeSStolerances(o.mem, def->rtol, atol));
            CV_TRY(CVodeSetLinearSolver(o.mem, o.LS, o.A));
            CV_TRY(CVodeSetJacFn(o.mem, jac));
            CV_TRY(CVodeSetMaxNumSteps(o.mem, def->max_steps));
            if (want_sens) {
                CV_TRY(CVodeSensInit1(o.mem, 4, CV_STAGGERED, rhs_sens, o.yS));
                CV_TRY(CVodeSensEEtolerances(o.mem));
                CV_TRY(CVodeSetSensErrCon(o.mem, SUNTRUE));
            }
            started = 1;
        } else {
            CV_TRY(CVodeReInit(o.mem, tk, o.y));
            if (want_sens) CV_TRY(CVodeSensReInit(o.mem, CV_STAGGERED, o.yS));
        }
        /* SUNDIALS 6.4 keeps an old stop time across CVodeReInit and cannot clear it, so the
         * open last segment stops at the last output instead. */
        const double tstop = isfinite(tend) ? tend : t[n - 1];
        if (tstop > tk) CV_TRY(CVodeSetStopTime(o.mem, tstop));

        double tret = tk;
        while (i < n && t[i] < tend) {
            if (t[i] - tcur > close_rel * fmax(fabs(tcur), fabs(t[i]))) {
                CV_TRY(CVode(o.mem, t[i], o.y, &tret, CV_NORMAL));
                if (want_sens) CV_TRY(CVodeGetSens(o.mem, &tret, o.yS));
                tcur = t[i];
            }
            store(&d, &o, want_sens, t[i], i, strain, sens);
            ++i;
        }
        if (i < n && isfinite(tend)) {
            CV_TRY(CVode(o.mem, tend, o.y, &tret, CV_NORMAL));
            if (want_sens) CV_TRY(CVodeGetSens(o.mem, &tret, o.yS));
            tcur = tend;
        }
    }
done:
    objs_free(&o);
    return st;
}

adem_status adem_burgers_response(double *out_strain, double *out_sens,
                                  const adem_burgers_params *params,
                                  const adem_stress_history *history, const double *t,
                                  size_t n, const adem_burgers_solver_def *def)
{
    ADEM_CHECK_NULL(out_strain);
    adem_status st = adem_burgers_check_params(__func__, params);
    if (st != ADEM_OK) return st;
    ADEM_CHECK_NULL(history);
    ADEM_CHECK_NULL(t);
    ADEM_CHECK_ARRAY(n, 4, sizeof(double)); /* (the sensitivities: 4 per time) */
    adem_burgers_solver_def dflt;
    if (!def) {
        adem_burgers_solver_def_init(&dflt);
        def = &dflt;
    }
    if ((st = adem_burgers_check_solver_def(__func__, def)) != ADEM_OK) return st;
    if ((st = adem_burgers_check_times(__func__, "t", t, n, history)) != ADEM_OK) return st;
    return adem_burgers_solve(__func__, out_strain, out_sens, params, history, t, n, def);
}
