/* Private: the stress history struct, shared by the response integrator and the fit. */
#ifndef ADEM_MATERIAL_HISTORY_H
#define ADEM_MATERIAL_HISTORY_H

#include <asphaltdem/material.h>

struct adem_stress_history {
    size_t n;      /* knots, >= 1 */
    double *t;     /* s, non-decreasing, no three equal in a row */
    double *sigma; /* Pa */
};

/* Stress on segment k (k < n - 1: linear between knots k and k+1; k = n - 1: constant) at t.
 * Evaluated by segment, not by search, so that the integrator sees a smooth right-hand side
 * inside each segment. A zero-length segment (jump) returns the later knot's stress. */
double adem_history_segment_sigma(const adem_stress_history *h, size_t k, double t);

/* max |sigma_k| over the knots. */
double adem_history_max_abs(const adem_stress_history *h);

#endif
