/* The wheel's rubber, tuned on the specimen's own surface (private to lib/analysis).
 *
 * The standard (JTG E20 T0719, like EN 12697-22's small device) sets the wheel's contact
 * pressure on a rigid flat plate: 0.7 MPa over a patch of the wheel's width and ~22 mm length
 * under 765 N. In the DEM the wheel is a rigid cylinder with a soft linear contact law
 * (stiffness k per wheel-sphere contact) standing on the specimen's surface spheres, so the
 * patch it makes depends on k and on how many surface spheres it meets at each depth. The fit
 * below holds the specimen rigid (its initial positions: the plate of the standard is the
 * specimen's own surface, frozen) and finds the k at which the wheel, pressed with the load at
 * sample positions along its path, makes a patch of the target length on average: at each
 * position the sinking e solves k sum_i delta_i(e) = load (delta_i the overlap of sphere i with
 * the cylinder; sum monotone in e), the patch is the extent along the travel of the contact
 * points (the measure adem_wheel_tracking_pass.patch reports), and the mean patch over the
 * positions falls monotonically as k grows. Bisection on log k; the patch is a step function of
 * e at one position, the mean over the positions is smooth enough for a 1e-4 tolerance. */
#ifndef ADEM_ANALYSIS_RUBBER_H
#define ADEM_ANALYSIS_RUBBER_H

#include <stddef.h>

#include <asphaltdem/base.h>

typedef struct rubber_surface {
    const double *x, *r; /* sphere centres (3 per sphere) and radii */
    size_t n;
    double y_centre, half_width; /* spheres with |y - y_centre| <= half_width are under it */
    double x_from, x_to;         /* the sampled path of the axle along x */
    int samples;                 /* positions along it (>= 1) */
    double radius;               /* wheel radius R, m */
    double load;                 /* N */
} rubber_surface;

typedef struct rubber_fit {
    double stiffness;     /* k per contact, N/m */
    double patch_mean;    /* m, over the positions, at k */
    double patch_sd;      /* m, standard deviation over the positions */
    double patch_min, patch_max;
    double sink_mean;     /* mean rubber deflection (sinking below first touch), m */
    int positions;        /* positions with a surface under the wheel */
} rubber_fit;

/* The patch (extent of the contacts along x) and the sum of overlaps at stiffness k, for every
 * sampled position; their statistics in *out (out->stiffness = k). */
adem_status rubber_patch_at(rubber_fit *out, const rubber_surface *s, double k);

/* The stiffness at which the mean patch is `patch` (m). ADEM_ERR_ILL_POSED where no sphere lies
 * under the path or no stiffness in [1e-3, 1e12] N/m reaches it. */
adem_status rubber_fit_compute(rubber_fit *out, const rubber_surface *s, double patch);

#endif
