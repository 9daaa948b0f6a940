/* Sieve size by square aperture (aperture.c). */
#ifndef ADEM_SPECIMEN_APERTURE_H
#define ADEM_SPECIMEN_APERTURE_H

#include <stddef.h>

/* Directions of the global grid on the half sphere, local searches started from its best
 * points, the local search's smallest step (rad), its poll directions and its most
 * evaluations. Accuracy of the result against a far finer search: tests/specimen and
 * include/asphaltdem/specimen.h. */
#define ADEM_SPC_AP_GRID 96
#define ADEM_SPC_AP_STARTS 4
#define ADEM_SPC_AP_HMIN 1e-4
#define ADEM_SPC_AP_DIRS 8
#define ADEM_SPC_AP_EVALS 400

/* Doubles of work space adem_spc_aperture needs for nv points. */
size_t adem_spc_aperture_work(int nv);

/* Side of the smallest square enclosing the convex hull of n points (2 doubles each), over all
 * rotations of the square (exact up to round-off); work: room for 8 n + 2 doubles. */
double adem_spc_square2(const double *pts, int n, double *work);

/* Smallest square aperture the convex hull of nv points (3 doubles each, any frame) passes
 * through in any orientation; n_out (may be NULL) gets the passage direction. work: room for
 * adem_spc_aperture_work(nv) doubles. */
double adem_spc_aperture(const double *v, int nv, double *work, double n_out[3]);

#endif
