/* Private state of the specimen module, shared by its files. */
#ifndef ADEM_SPECIMEN_IMPL_H
#define ADEM_SPECIMEN_IMPL_H

#include <asphaltdem/specimen.h>

#include "core/core.h"

#ifdef _OPENMP
#include <omp.h>
/* Threads for a parallel loop of the module (0 in the def = OpenMP's default). */
#define ADEM_SPC_THREADS(def) ((def)->threads > 0 ? (def)->threads : omp_get_max_threads())
#else
#define ADEM_SPC_THREADS(def) 1
#endif

/* Mix design and mould derived from a validated definition. */
typedef struct adem_spc_design {
    double mould_size[3];    /* resolved extents, m */
    double mould_volume;     /* m^3 */
    int cylinder;            /* 1 for ADEM_MOULD_CYLINDER */
    int coarse_index;        /* index of coarse_limit among the sieves */
    double coarse_fraction;  /* target coarse-aggregate volume fraction */
    double air_fraction;     /* target air voids, fraction */
    double mastic_fraction;  /* 1 - coarse - air */
    double mastic_density;   /* kg/m^3 */
    double fines_mass_ratio; /* fines / (fines + binder) by mass in the mastic */
    int n_class;             /* non-empty coarse sieve classes, largest first */
    double class_lo[ADEM_SPECIMEN_MAX_SIEVES], class_hi[ADEM_SPECIMEN_MAX_SIEVES];
    double class_frac[ADEM_SPECIMEN_MAX_SIEVES]; /* mass fraction of the coarse part */
    double d_max;                                /* upper sieve of the largest non-empty class, m */
} adem_spc_design;

/* One aggregate while a specimen is being generated: shape in its local frame (centroid at
 * the origin), then its pose. */
typedef struct adem_spc_agg {
    double size;    /* sieve size (square aperture), m */
    uint64_t index; /* draw index (selects its random streams) */
    int nv, nf, np;
    double *v;        /* 3 nv, local */
    int32_t *f;       /* 3 nf */
    double *pp, *pr;  /* pebbles: 3 np local centres, np radii */
    double volume;    /* m^3 */
    double err;       /* pebble-union volume error */
    double shape_err; /* volume of the symmetric difference / polyhedron volume */
    double extent[3]; /* principal extents, descending */
    double angularity;
    double R[9], t[3]; /* pose: x_world = R x_local + t */
    int placed;
} adem_spc_agg;

/* A plane section's own data (adem_specimen_plane_section_create). */
typedef struct adem_spc_plane {
    int on;           /* 1 for a plane section */
    int axis, iu, iv; /* normal axis and the in-plane axes (u, v) */
    double position;
    double rect_lo[2], rect_hi[2]; /* section rectangle of the mould in (u, v), m */
    double air_target_pct, min_chip_area;
    int32_t pebble_max, rows;
    uint64_t seed;
    double row_spacing_ratio;
    double area_before; /* polygon area before chip removal, m^2 */
    int64_t chips_removed, lattice_sites, relocated, gap_filled, relaxed, deleted, stray_deleted,
        attach_added, attach_moved, dropped;
    double base_void_area; /* void area before any deletion, m^2 */
    double *poly_area, *union_area, *union_volume, *shape_err; /* per aggregate */
    int64_t *poly_off;                                         /* n_agg + 1 */
    double *poly_v; /* 3 per polygon vertex, world frame */
    int64_t n_poly_v;
} adem_spc_plane;

struct adem_specimen {
    adem_specimen_def def; /* as given, with mould_size resolved */
    adem_spc_design design;
    double lo[3], hi[3]; /* mould (or loose placement) box */
    int loose;
    int64_t unplaced;
    int64_t compaction_steps;

    int64_t n_agg, n_peb, n_vert, n_face;
    double *agg_size, *agg_volume, *agg_err, *agg_shape_err, *agg_centroid, *agg_extent,
        *agg_angularity;
    int64_t *peb_off, *vert_off, *face_off; /* n_agg + 1 each */
    double *peb_pos, *peb_rad, *vert;
    int32_t *face;

    int64_t n_mastic;
    double *mastic_pos;
    int64_t mastic_sites, mastic_deleted;
    double share_volume;
    /* Deleted sites (air voids), 3 each: with the kept balls, the sites of the true air-void
     * measure. Known when n_void_sites == mastic_deleted (a file of schema 1 holds none). */
    double *void_pos;
    int64_t n_void_sites;

    int64_t n_bond;
    int64_t *bond_body; /* 2 per bond */
    int32_t *bond_peb;  /* 2 per bond */
    int32_t *bond_type; /* 1 per bond */

    int is_section, cut_axis;
    double sec_point[3], sec_normal[3], sec_thickness, sec_protrusion;

    adem_spc_plane plane;

    int is_slice; /* made by adem_specimen_slice_create (slice.c) */
    adem_slice_stats slice;

    int in_world;
    int64_t world_first;
};

/* gradation.c */
adem_status adem_spc_validate(const adem_specimen_def *def, adem_spc_design *out);
adem_status adem_spc_sample(const adem_specimen_def *def, const adem_spc_design *ds,
                            adem_spc_agg **out, int64_t *n_out);

/* shape.c */
/* The shape of draw `index` at unit scale (its generating-axis extents 1/e, 1, f), with its
 * aperture in a->size; adem_spc_shape_scale then scales it to the sieve size `size`. */
adem_status adem_spc_shape_make(adem_spc_agg *a, const adem_specimen_def *def, uint64_t index);
void adem_spc_shape_scale(adem_spc_agg *a, double size);
/* The mesh of a->v, a->f from the hull `faces` (nf triangles) of pts (n <= 256 points; those
 * not on the hull are left out). Frees a and fails with ADEM_ERR_NOMEM naming `fn`. */
adem_status adem_spc_shape_mesh(adem_spc_agg *a, const double *pts, int n, const int32_t *faces,
                                int nf, const char *fn);
/* Moves the mesh's centroid to the origin (the shift in centroid, may be NULL) and sets the
 * volume, principal extents, angularity and sieve size (aperture). */
void adem_spc_shape_measure(adem_spc_agg *a, double centroid[3]);
adem_status adem_spc_shape_cover(adem_spc_agg *a, const adem_specimen_def *def);
void adem_spc_agg_free(adem_spc_agg *a);

/* Placement keeps every vertex of a polyhedron at most this deep inside another one, m. */
#define ADEM_SPC_POLY_TOL 5e-5
/* pack.c: places aggs (sorted largest first) in [lo, hi] (a cylinder if ds->cylinder). */
adem_status adem_spc_place(adem_spc_agg *aggs, int64_t n, const adem_specimen_def *def,
                           const adem_spc_design *ds, const double lo[3], const double hi[3],
                           int64_t *n_placed);

/* mastic.c: fills mastic, deletes air voids, finds bonds (replacing any previous ones). */
adem_status adem_spc_fill_mastic(adem_specimen *s);

/* True volumetrics of a 3-D specimen (mastic.c): fractions of the region's volume (the mould,
 * or a section's slab) on a stratified sample of about n_samples points. */
typedef struct adem_spc_voids {
    double void_frac;      /* outside the polyhedra, not accounted for by a kept ball */
    double se;             /* its standard error, sqrt(p (1 - p) / N) */
    double unreached_frac; /* outside the polyhedra and farther than sqrt(2) r from any site */
    double mastic_frac;    /* accounted for by the kept balls */
    double agg_frac;       /* inside a polyhedron */
    int64_t samples;
} adem_spc_voids;
/* NaN figures when the deleted sites are not known (a specimen read from a file). */
adem_status adem_spc_true_voids(const adem_specimen *s, int64_t n_samples, adem_spc_voids *out);
/* adem_specimen_stats_get (which takes 1e6 samples) with n_samples for the true volumetrics
 * of a 3-D specimen: the fuzz target of the loader (tests/fuzz) takes a few thousand, which
 * run the same code in a thousandth of the time. s and o are not NULL. */
adem_status adem_spc_stats(const adem_specimen *s, int64_t n_samples, adem_specimen_stats *o);
/* Largest overlap of two pebbles of different aggregates, m. */
adem_status adem_spc_max_overlap(const adem_specimen *s, double *out);
/* Deepest vertex of a polyhedron inside another polyhedron (distance to its nearest face), m. */
adem_status adem_spc_max_penetration(const adem_specimen *s, double *out);

/* bonds.c: whether `w` has the Burger's models the specimen's bonds need (ADEM_ERR_STATE
 * naming the pair otherwise); the bonds made in `w`, the specimen's spheres numbered from
 * first_sphere (its pebbles aggregate by aggregate, then its balls). */
adem_status adem_spc_check_bond_models(const adem_specimen *s, const adem_world *w,
                                       int32_t aggregate_material, int32_t mastic_material);
adem_status adem_spc_bond_world(const adem_specimen *s, adem_world *w, int64_t first_sphere,
                                int64_t *out_count);

/* plane.c */
/* Cross-section of the convex polyhedron (nv vertices v, nf triangles f) with the plane
 * x[axis] = c: its vertices in the in-plane axes (u, v) = the other two axes in increasing
 * order, counter-clockwise, written to uv (room for 2 * cap doubles); returns the count
 * (0 when the plane misses the polyhedron or cuts it in a point or segment). */
int adem_spc_section_polygon(const double *v, const int32_t *f, int nf, int axis, double c,
                             double *uv, int cap);
/* Area of a polygon of n vertices (2 doubles each), counter-clockwise = positive. */
double adem_spc_polygon_area(const double *uv, int n);
void adem_spc_plane_free(adem_spc_plane *p);

/* specimen.c */
adem_specimen *adem_spc_alloc(void);
adem_status adem_spc_alloc_aggregates(adem_specimen *s, int64_t n_agg, int64_t n_peb,
                                      int64_t n_vert, int64_t n_face);
void adem_spc_free_mastic(adem_specimen *s);
/* Closed triangle mesh of the mould box or cylinder (a prism of nside sides). */
adem_status adem_spc_mould_mesh(const adem_specimen *s, int nside, double **v, int32_t **f,
                                int *nf);

#endif
