/* Private: the CVODES integration behind adem_burgers_response(), reused by the fit. */
#ifndef ADEM_MATERIAL_RESPONSE_H
#define ADEM_MATERIAL_RESPONSE_H

#include <asphaltdem/material.h>

/* Validates the output times for history h: finite, non-decreasing, >= the first knot. The
 * message names fn, the array name `what` and the bad index. */
adem_status adem_burgers_check_times(const char *fn, const char *what, const double *t,
                                     size_t n, const adem_stress_history *h);

/* Integrates without validating p, h, t or def (the callers do); strain[n] and, when sens is
 * not NULL, sens[4 n] as documented for adem_burgers_response(). CVODES failures are reported
 * as ADEM_ERR_SOLVER under the name fn. */
adem_status adem_burgers_solve(const char *fn, double *strain, double *sens,
                               const adem_burgers_params *p, const adem_stress_history *h,
                               const double *t, size_t n, const adem_burgers_solver_def *def);

/* ADEM_OK or ADEM_ERR_UNINIT / ADEM_ERR_INVALID naming the bad field. */
adem_status adem_burgers_check_solver_def(const char *fn, const adem_burgers_solver_def *def);

#endif
