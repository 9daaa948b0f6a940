/* Geometry of convex polyhedra for the specimen module: hull, mass properties, clipping. */
#ifndef ADEM_SPECIMEN_GEOM_H
#define ADEM_SPECIMEN_GEOM_H

#include <stddef.h>
#include <stdint.h>

#define ADEM_SPC_PI 3.14159265358979323846

/* Convex hull of n points (3 doubles each, 4 <= n <= 256). Writes outward counter-clockwise
 * triangles (indices into pts) to faces (room for 3 * (2n - 4) ints) and returns their count,
 * or -1 if the points are degenerate (coplanar within eps). */
int adem_spc_hull(const double *pts, int n, int32_t *faces, double eps);

/* Volume, centroid and second moment about the centroid S = integral (x-c)(x-c)^T dV
 * (row-major 3x3) of a closed, outward-oriented triangle mesh. */
void adem_spc_mesh_mass(const double *v, const int32_t *f, int nf, double *vol, double c[3],
                        double S[9]);

/* Surface area of a triangle mesh. */
double adem_spc_mesh_area(const double *v, const int32_t *f, int nf);

/* Volume of the part of a closed outward mesh with normal . x <= offset (|normal| = 1). */
double adem_spc_mesh_clip_volume(const double *v, const int32_t *f, int nf, const double normal[3],
                                 double offset);

/* Eigen-decomposition of a symmetric 3x3 matrix (Jacobi): A = V diag(w) V^T, columns of V
 * (row-major) are the eigenvectors; w in ascending order. */
void adem_spc_sym3_eigen(const double A[9], double w[3], double V[9]);

/* Plane of each face: planes[4k..4k+3] = (n, d) with n outward unit and n . x <= d inside. */
void adem_spc_mesh_planes(const double *v, const int32_t *f, int nf, double *planes);

/* Area of the ellipsoid with semi-axes a, b, c (Thomsen's formula, within 1.061 %). */
double adem_spc_ellipsoid_area(double a, double b, double c);

#endif
