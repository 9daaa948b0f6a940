/* Small vector and quaternion helpers (inline). Quaternions are (w, x, y, z). */
#ifndef ADEM_VEC_H
#define ADEM_VEC_H

#include <math.h>

static inline double v3_dot(const double *a, const double *b)
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void v3_cross(const double *a, const double *b, double *out)
{
    double c0 = a[1] * b[2] - a[2] * b[1];
    double c1 = a[2] * b[0] - a[0] * b[2];
    double c2 = a[0] * b[1] - a[1] * b[0];
    out[0] = c0, out[1] = c1, out[2] = c2;
}

static inline double v3_norm(const double *a) { return sqrt(v3_dot(a, a)); }

/* out = q * p (Hamilton product). */
static inline void quat_mul(const double *q, const double *p, double *out)
{
    double w = q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3];
    double x = q[0] * p[1] + q[1] * p[0] + q[2] * p[3] - q[3] * p[2];
    double y = q[0] * p[2] - q[1] * p[3] + q[2] * p[0] + q[3] * p[1];
    double z = q[0] * p[3] + q[1] * p[2] - q[2] * p[1] + q[3] * p[0];
    out[0] = w, out[1] = x, out[2] = y, out[3] = z;
}

static inline void quat_normalize(double *q)
{
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (int k = 0; k < 4; ++k) q[k] /= n;
}

/* Rotation matrix (row-major) of a unit quaternion: world = R body. */
static inline void quat_to_mat(const double *q, double *R)
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    R[0] = 1 - 2 * (y * y + z * z), R[1] = 2 * (x * y - w * z), R[2] = 2 * (x * z + w * y);
    R[3] = 2 * (x * y + w * z), R[4] = 1 - 2 * (x * x + z * z), R[5] = 2 * (y * z - w * x);
    R[6] = 2 * (x * z - w * y), R[7] = 2 * (y * z + w * x), R[8] = 1 - 2 * (x * x + y * y);
}

static inline void mat_vec(const double *R, const double *a, double *out)
{
    double o0 = R[0] * a[0] + R[1] * a[1] + R[2] * a[2];
    double o1 = R[3] * a[0] + R[4] * a[1] + R[5] * a[2];
    double o2 = R[6] * a[0] + R[7] * a[1] + R[8] * a[2];
    out[0] = o0, out[1] = o1, out[2] = o2;
}

static inline void mat_tvec(const double *R, const double *a, double *out)
{
    double o0 = R[0] * a[0] + R[3] * a[1] + R[6] * a[2];
    double o1 = R[1] * a[0] + R[4] * a[1] + R[7] * a[2];
    double o2 = R[2] * a[0] + R[5] * a[1] + R[8] * a[2];
    out[0] = o0, out[1] = o1, out[2] = o2;
}

/* Unit quaternion of a proper rotation matrix (row-major). */
static inline void mat_to_quat(const double *R, double *q)
{
    double tr = R[0] + R[4] + R[8];
    if (tr > 0) {
        double s = sqrt(tr + 1.0) * 2;
        q[0] = 0.25 * s, q[1] = (R[7] - R[5]) / s, q[2] = (R[2] - R[6]) / s,
        q[3] = (R[3] - R[1]) / s;
    } else if (R[0] > R[4] && R[0] > R[8]) {
        double s = sqrt(1.0 + R[0] - R[4] - R[8]) * 2;
        q[0] = (R[7] - R[5]) / s, q[1] = 0.25 * s, q[2] = (R[1] + R[3]) / s,
        q[3] = (R[2] + R[6]) / s;
    } else if (R[4] > R[8]) {
        double s = sqrt(1.0 + R[4] - R[0] - R[8]) * 2;
        q[0] = (R[2] - R[6]) / s, q[1] = (R[1] + R[3]) / s, q[2] = 0.25 * s,
        q[3] = (R[5] + R[7]) / s;
    } else {
        double s = sqrt(1.0 + R[8] - R[0] - R[4]) * 2;
        q[0] = (R[3] - R[1]) / s, q[1] = (R[2] + R[6]) / s, q[2] = (R[5] + R[7]) / s,
        q[3] = 0.25 * s;
    }
    quat_normalize(q);
}

#endif
