/* Rotation of a tangential history vector into the current tangent plane. */
#ifndef ADEM_ROTATE_H
#define ADEM_ROTATE_H

#include "core/vec.h"

/* Removes the normal component of v and restores its magnitude: a rotation of v with the
 * contact plane. Per step the plane turns by a tiny angle, so 1/sqrt(1 - q) with
 * q = (v.n)^2 / |v|^2 is taken from its series (error < q^3, far below rounding for
 * q < 1e-4) instead of a square root and a division in the hot loop. */
static inline void rotate_into_plane(double *v, const double *n)
{
    double old2 = v3_dot(v, v);
    if (old2 == 0.0) return;
    double vn = v3_dot(v, n);
    for (int k = 0; k < 3; ++k) v[k] -= vn * n[k];
    double vn2 = vn * vn, sc;
    if (vn2 < 1e-4 * old2) {
        double q = vn2 / old2;
        sc = 1.0 + q * (0.5 + 0.375 * q);
    } else {
        double new2 = old2 - vn2;
        if (!(new2 > 0.0)) return;
        sc = sqrt(old2 / new2);
    }
    for (int k = 0; k < 3; ++k) v[k] *= sc;
}

#endif
