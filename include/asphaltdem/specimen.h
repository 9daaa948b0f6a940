/**
 * @file specimen.h
 * @brief Virtual asphalt-mixture specimens: gradation, irregular aggregates, mastic, air voids.
 *
 * A specimen is pure geometry, independent of any world: coarse aggregates (sizes above the
 * coarse/fine split, 2.36 mm for AC13) as random convex polyhedra, each represented by
 * overlapping pebbles (a greedy cover by inscribed spheres, by default grown to the
 * polyhedron's volume) that become one rigid clump; the asphalt
 * mastic (binder + fines) as balls of one radius on a dense lattice filling the space the
 * aggregates leave; air voids as mastic balls deleted at random. The same definition and seed
 * give the same specimen bit for bit, for any thread count.
 *
 * Pipeline:
 * @code
 * adem_specimen_def d; adem_specimen_def_init(&d);   // the study's AC13 slab
 * adem_specimen *s;    adem_specimen_generate(&s, &d);
 * adem_specimen_stats st; adem_specimen_stats_get(s, &st);  // achieved gradation, fractions
 * // Burger's models for (mastic, mastic) and (mastic, aggregate) first: the bonds need them
 * adem_specimen_add_to_world(s, world, agg_material, mastic_material, &first_id);  // + bonds
 * @endcode
 *
 * Definitions used throughout (stated once here):
 * - **Sieve size of an aggregate**: the side of the smallest square aperture its polyhedron
 *   passes through in some orientation (the test that defines a sieve). For a convex body
 *   that is min over orthonormal pairs (e1, e2) of max(w(e1), w(e2)), w the body's width
 *   function (passage along e1 x e2): a sphere of diameter d has d, a cube of side a has a, a
 *   box a >= b >= c has min(b, (b + c) / sqrt 2). Computed by adem_specimen_aperture_compute
 *   (see there for its accuracy). An aggregate of sieve size d passes every sieve larger than
 *   d and is retained on every sieve <= d; generation scales each aggregate so that its sieve
 *   size is the size drawn for it in its sieve class, and the passing figures of the stats
 *   are by this size and by mass (volume; area x thickness in a plane section).
 * - **Shape indices** come from the principal extents (extents of the polyhedron along the
 *   principal axes of its inertia, sorted L >= I >= S): elongation = I / L, flatness = S / I
 *   (both in (0, 1], 1 = equant). **Angularity index** = A / A_e, the surface area of the
 *   polyhedron over that of the ellipsoid with the same principal-extent ratios and the same
 *   volume (area by Thomsen's formula, within 1.1 %): 1 for a smooth ellipsoid, larger for
 *   more angular faces and edges, independent of elongation and flatness to first order.
 * - **Volume fractions** are of the mould volume. The aggregate fraction counts the true
 *   polyhedra; the pebble fraction counts the pebble unions (what the world's clumps are made
 *   of: the same with ADEM_PEBBLE_VOLUME_MATCHED, smaller by the volume error with
 *   ADEM_PEBBLE_INSCRIBED). **True air voids**: the volume outside the polyhedra that no
 *   kept mastic ball accounts for, a kept ball accounting for its Voronoi cell among all
 *   mastic sites (kept and deleted; relocated and gap-fill balls are sites) truncated at
 *   sqrt(2) r from its centre (a complete lattice has none; deleted sites and gaps no ball
 *   reaches are voids); generation deletes sites until they meet air_voids_pct, and the stats
 *   measure them (air_voids_true_pct, Monte Carlo with its standard error). The older count
 *   is kept beside it: each site stands for an equal share of the volume not taken by the
 *   polyhedra, the air voids the shares of the deleted sites, the mastic those of the kept
 *   ones (aggregate + mastic + air voids = 1 exactly, air_voids_pct, mastic_fraction).
 * - **Pebble-union volume error** of an aggregate: 1 - V(union of its pebbles) / V(polyhedron);
 *   **shape error**: V(polyhedron XOR union) / V(polyhedron), the part of the aggregate the
 *   pebbles miss plus the part they add. Both are measured on a stratified random sample (one
 *   point per cell of a grid offset by half a spacing from the grid the cover was built on, so
 *   the cover was not fitted to it; from about 400 points inside the smallest aggregates, a
 *   standard error of about 0.02, to thousands in the largest). With
 *   ADEM_PEBBLE_INSCRIBED every pebble lies inside the polyhedron, the volume error is >= 0
 *   and equals the shape error (about 0.25-0.3 for 24 pebbles on angular shapes: spheres
 *   cannot fill edges and corners); with ADEM_PEBBLE_VOLUME_MATCHED (the default) the same
 *   cover is then grown by one common distance so that the volumes agree (volume error about
 *   0, within the grid's resolution), at the price of pebbles poking out of the faces.
 * - **Body indices** of a specimen: aggregates 0 .. n_aggregates-1 in placement order (largest
 *   first), then mastic balls n_aggregates .. n_aggregates+n_mastic-1. adem_specimen_add_to_world
 *   adds them in this order, so world id = first id + body index.
 */
#ifndef ASPHALTDEM_SPECIMEN_H
#define ASPHALTDEM_SPECIMEN_H

#include <asphaltdem/base.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque specimen handle. */
typedef struct adem_specimen adem_specimen;

/** Most sieves a gradation may have. */
#define ADEM_SPECIMEN_MAX_SIEVES 16

/** Shape of the mould the specimen is made in. Every mould's bounding box is [0, size]. */
typedef enum adem_mould_type {
    /** box, standard 300 x 300 x 50 mm (wheel tracking slab) */
    ADEM_MOULD_SLAB = 0,
    /** cylinder with its axis along z through (D/2, D/2): size = (D, D, H), standard
     *  D = 100 mm, H = 150 mm (creep test) */
    ADEM_MOULD_CYLINDER = 1,
    /** box, standard 250 x 30 x 35 mm (bending beam, JTG T0715) */
    ADEM_MOULD_BEAM = 2,
    /** box of any size; mould_size must be given */
    ADEM_MOULD_BOX = 3
} adem_mould_type;

/** How aggregate sizes are drawn inside one sieve class [d_lo, d_hi). */
typedef enum adem_size_dist {
    /** number uniform in d */
    ADEM_SIZE_UNIFORM = 0,
    /** number uniform in log d */
    ADEM_SIZE_LOG_UNIFORM = 1,
    /** mass uniform in log d, i.e. the gradation curve is a straight line between the two
     *  sieves on the usual semi-log chart (number density ~ d^-4) */
    ADEM_SIZE_MASS_LOG_UNIFORM = 2
} adem_size_dist;

/** Lattice of the mastic balls (both have packing density pi / sqrt(18) = 0.7405). */
typedef enum adem_lattice { ADEM_LATTICE_FCC = 0, ADEM_LATTICE_HCP = 1 } adem_lattice;

/** How the pebbles of an aggregate relate to its polyhedron. */
typedef enum adem_pebble_fit {
    /** greedy cover by inscribed spheres only: the union lies inside the polyhedron and is
     *  smaller than it by the volume error (PFC's bubble-pack templates behave alike; the
     *  masses are then put right by adem_specimen_stats.aggregate_clump_density) */
    ADEM_PEBBLE_INSCRIBED = 0,
    /** the inscribed cover with every radius grown by one common distance (at most 0.3 x the
     *  largest inscribed radius) chosen so that the union has the polyhedron's volume: the
     *  clumps have the aggregates' true volumes, and the aggregate skeleton its true volume
     *  fraction */
    ADEM_PEBBLE_VOLUME_MATCHED = 1
} adem_pebble_fit;

/** What generation does when random placement cannot reach the target aggregate content. */
typedef enum adem_packing_mode {
    /** fail with ADEM_ERR_NOT_CONVERGED naming the achieved and target fractions */
    ADEM_PACKING_STRICT = 0,
    /** keep the aggregates that could be placed (largest first), fill the rest with mastic,
     *  and report the lower aggregate fraction and the shifted gradation in the stats */
    ADEM_PACKING_ACCEPT_LOWER = 1,
    /** place all aggregates in a mould taller by loose_height_factor and fill no mastic: the
     *  specimen is "loose" until adem_specimen_compact() pushes the aggregates into the mould
     *  height (gravity + platen, by the engine) and then fills the mastic and air voids */
    ADEM_PACKING_LOOSE = 2
} adem_packing_mode;

/**
 * Definition of a specimen; fill with adem_specimen_def_init(), which sets the study's AC13
 * slab (DESIGN.md section 6). Percentages are by mass unless said otherwise.
 */
typedef struct adem_specimen_def {
    uint32_t version; /**< set by adem_specimen_def_init(); do not touch */

    /* ---- gradation */
    int n_sieves; /**< number of sieves used, 2 .. ADEM_SPECIMEN_MAX_SIEVES; default 10 */
    double sieve_size[ADEM_SPECIMEN_MAX_SIEVES];  /**< sieve openings, m, strictly decreasing;
         default AC13: 16, 13.2, 9.5, 4.75, 2.36, 1.18, 0.6, 0.3, 0.15, 0.075 mm */
    double passing_pct[ADEM_SPECIMEN_MAX_SIEVES]; /**< % passing each sieve, in [0, 100],
        non-increasing, 100 at the first sieve; default AC13: 100, 96.8, 80.5, 60.6, 40.5,
        22.7, 16.8, 10.3, 7.4, 5.5 */
    double coarse_limit; /**< coarse/fine split, m: must be one of sieve_size; aggregates
        retained on it are modelled as clumps, the fines go into the mastic; default 2.36e-3 */
    adem_size_dist size_distribution; /**< sizes within a sieve class; default
        ADEM_SIZE_MASS_LOG_UNIFORM */

    /* ---- mix design */
    double asphalt_content_pct; /**< binder, % by mass of the mix; default 4.8 */
    double aggregate_density;   /**< aggregate (coarse and fine), kg/m^3; default 2700 */
    double binder_density;      /**< binder, kg/m^3; default 1030 */
    double mastic_density;      /**< mastic (binder + fines, no air), kg/m^3; 0 = from its
                                     composition by the mix design; default 0 */
    double air_voids_pct;       /**< target air voids, % of the specimen volume, [0, 100);
                                     default 4.0 */
    double coarse_fraction;     /**< coarse-aggregate volume fraction of the specimen, in
                                     (0, 0.74]; 0 = from the mix design (asphalt content,
                                     densities, air voids, passing at coarse_limit); default 0 */

    /* ---- mould */
    adem_mould_type mould; /**< default ADEM_MOULD_SLAB */
    double mould_size[3];  /**< m; (x, y, z) extents of the box, or (D, D, H) of the
                                cylinder (size[1] ignored); all 0 = the mould type's
                                standard size; required for ADEM_MOULD_BOX; default 0 0 0 */

    /* ---- aggregate shape: convex hull of random points on an ellipsoid */
    int shape_points;       /**< points on the ellipsoid whose convex hull is one aggregate,
                                 8 .. 256 (fewer = more angular); default 20 */
    double elongation_mean; /**< mean of I/L of the generating ellipsoid (truncated
                                 normal), in (0, 1]; default 0.72 */
    double elongation_sd;   /**< its standard deviation, >= 0; default 0.10 */
    double elongation_min;  /**< its lower truncation (upper = 1), in (0, 1]; default 0.4 */
    double flatness_mean;   /**< mean of S/I (truncated normal), in (0, 1]; default 0.70 */
    double flatness_sd;     /**< its standard deviation, >= 0; default 0.10 */
    double flatness_min;    /**< its lower truncation (upper = 1), in (0, 1]; default 0.4 */

    /* ---- pebble cover of each polyhedron (greedy inscribed spheres on a grid) */
    int pebble_grid;            /**< grid points along the longest extent of an aggregate on
                                     which the cover is built (at least 6 across its thinnest
                                     extent), 6 .. 64; default 14 */
    int pebble_max;             /**< most pebbles per aggregate, 1 .. 1000; default 24 */
    double pebble_min_ratio;    /**< smallest pebble radius as a fraction of the aggregate's
                                     largest inscribed radius, (0, 1]; default 0.3 */
    double pebble_volume_tol;   /**< the cover stops once the uncovered part of the polyhedron
                                     (on the cover grid) is below this fraction, (0, 1);
                                     default 0.12 */
    adem_pebble_fit pebble_fit; /**< default ADEM_PEBBLE_VOLUME_MATCHED */

    /* ---- placement */
    adem_packing_mode packing;  /**< default ADEM_PACKING_ACCEPT_LOWER */
    int placement_attempts;     /**< random trials (each with a short push-out relaxation)
                                     per aggregate before it counts as unplaceable, >= 1;
                                     default 400 */
    double aggregate_gap;       /**< least surface distance between pebbles of different
                                     aggregates, m, >= 0; default 0 */
    double loose_height_factor; /**< mould height multiplier for ADEM_PACKING_LOOSE, >= 1;
                                     default 1.6 */

    /* ---- mastic and air voids */
    int fill_mastic;             /**< 1: fill mastic and air voids; 0: aggregates only;
                                      default 1 */
    double mastic_radius;        /**< radius of the mastic balls, m; the diameter must not
                                      exceed coarse_limit; default 1e-3 */
    adem_lattice lattice;        /**< default ADEM_LATTICE_FCC */
    double mastic_overlap_ratio; /**< gap rule: a lattice ball is kept if its overlap with
                                     every pebble is at most this times mastic_radius, i.e. its
                                     centre is at least r + r_pebble - ratio r from every pebble
                                     centre (and not inside any polyhedron), [0, 1); default
                                     0.8: the mastic reaches into the narrow gaps and wedges
                                     between aggregates (the pores of a 50 % coarse skeleton are
                                     about one 2 mm ball wide), which the true air voids count
                                     as voids where no ball reaches (0.5, the former default,
                                     leaves 8 % of the AC13 slab unreached) */
    int mastic_relocate;         /**< 1: a lattice ball that fails the gap rule gets a second
                                      chance: it is pushed out of the pebbles (by at most one
                                      radius) and kept if it then passes the gap rule and stays
                                      at least 1.9 r from every other ball; this fills the pore
                                      space near aggregates much better; 0: the plain lattice;
                                      default 1 */
    double bond_gap_ratio;       /**< two spheres (mastic-mastic or mastic-pebble) are bonded
                                      if the gap between their surfaces is at most this times
                                      mastic_radius, [0, 1); default 0.25 */

    /* ---- run */
    uint64_t seed;        /**< seed of every random choice; default 1 */
    int threads;          /**< OpenMP threads for the pebble covers and the mastic fill,
                               0 .. ADEM_WORLD_MAX_THREADS (0 = OpenMP's default); the
                               result does not depend on it; default 0 */
    int clump_resolution; /**< adem_clump_def.resolution used by
                               adem_specimen_add_to_world; default 32 */
    /* ---- fields added at the end */
    double mastic_fill_spacing; /**< gap fill after the lattice (and relocation): candidate
                                     centres on a grid of r / 2 are kept where they pass the gap
                                     rule and lie at least this times mastic_radius from every
                                     ball, so that the mastic accounts for the gaps the lattice
                                     misses; 0 = no gap fill, else in [1, 2]; default 1.5 (with
                                     overlap 0.8 the space no ball reaches falls to about 2-3 %
                                     of the AC13 slab and of a 50 mm box: the 4 % air voids are
                                     then met by the true measure, at about 2.8 times the balls
                                     of the former lattice with overlap 0.5) */
} adem_specimen_def;

/** Fills `def` with the defaults listed in adem_specimen_def (the AC13 slab). */
ADEM_API void adem_specimen_def_init(adem_specimen_def *def);

/**
 * Generates a specimen from `def`:
 * 1. volume fractions from the mix design: with mix mass fractions Pb (binder) and 1 - Pb
 *    (aggregate), the aggregate volume fraction is
 *    (1 - Va) ((1-Pb)/rho_a) / ((1-Pb)/rho_a + Pb/rho_b), of which the coarse part is the
 *    mass fraction retained on coarse_limit (AC13 defaults: coarse 0.5045, mastic 0.4555,
 *    air 0.04);
 * 2. aggregates per sieve class, largest class first, drawn until each class's mass is as
 *    close to its target as one particle allows; each a random convex polyhedron with
 *    generating-axis extents in the ratios (1/e, 1, f) (e, f the drawn elongation and
 *    flatness), scaled so that its sieve size (square aperture) is the drawn size d (the
 *    intermediate extent is then about 1.15-1.25 d);
 * 3. a greedy inscribed-sphere pebble cover of each polyhedron;
 * 4. random placement without overlap in the mould, largest first: random orientation, a
 *    position drawn among the voxels with room for the aggregate's largest pebble (a
 *    clearance field updated as aggregates land), then a short push-out relaxation;
 *    pebble-pebble and pebble-mould tests on a spatial hash grid; once the pebbles are
 *    clear, the polyhedra: no vertex of one more than 0.05 mm inside another (their corners
 *    reach past the pebbles; max_polyhedron_penetration in the stats), pushed apart by the
 *    relaxation otherwise (a compaction, adem_specimen_compact, moves the clumps by their
 *    pebbles only and may let corners in again);
 * 5. unless ADEM_PACKING_LOOSE or fill_mastic = 0: mastic lattice, gap rule, relocation, gap
 *    fill (mastic_fill_spacing), air voids by random deletion of sites until the true air
 *    voids (estimated on a sample of 8 points a site) are as close to air_voids_pct as one
 *    more deletion allows, or none where more than that is unreached; bonds.
 *
 * Fails with ADEM_ERR_NULL, ADEM_ERR_UNINIT (def never initialised), ADEM_ERR_INVALID (bad
 * gradation, NaN, impossible packing fraction, mastic ball larger than the smallest aggregate,
 * mould smaller than the largest aggregate, ...; the message names the field and value),
 * ADEM_ERR_NOT_CONVERGED (ADEM_PACKING_STRICT or LOOSE and the aggregates did not fit),
 * ADEM_ERR_NOMEM. `*out` is NULL on failure.
 */
ADEM_API adem_status adem_specimen_generate(adem_specimen **out, const adem_specimen_def *def);

/** Destroys a specimen. NULL is a no-op. */
ADEM_API void adem_specimen_destroy(adem_specimen *spec);

/** Copy of the definition the specimen was generated from (`out` gets it), with mould_size
 *  resolved to the mould's actual size. */
ADEM_API adem_status adem_specimen_get_def(const adem_specimen *spec, adem_specimen_def *out);

/** 1 if the specimen is loose (ADEM_PACKING_LOOSE, not yet compacted), 0 otherwise (and for
 *  NULL, with the last error set). */
ADEM_API int adem_specimen_is_loose(const adem_specimen *spec);

/**
 * Bounding box of the specimen's mould, m (a loose specimen: the tall placement box; a
 * section: the slab's box when its normal is a coordinate axis, else the source mould's).
 */
ADEM_API adem_status adem_specimen_bounds(const adem_specimen *spec, double lo[3], double hi[3]);

/* ---------------------------------------------------------------- statistics */

/** What a specimen achieved against its definition. Fractions are of the mould volume (a
 *  loose specimen's: of the mould it is to be compacted into). */
typedef struct adem_specimen_stats {
    int n_sieves;                                        /**< as in the def */
    double sieve_size[ADEM_SPECIMEN_MAX_SIEVES];         /**< m */
    double passing_target_pct[ADEM_SPECIMEN_MAX_SIEVES]; /**< the def's gradation, % */
    /** achieved % passing of the whole aggregate: coarse aggregates by their sieve size,
     *  fines from the mastic volume by the mix design (their split below coarse_limit
     *  follows the def's curve) */
    double passing_pct[ADEM_SPECIMEN_MAX_SIEVES];
    /** target % passing of the coarse part only (sieves >= coarse_limit; 0 below) */
    double coarse_passing_target_pct[ADEM_SPECIMEN_MAX_SIEVES];
    /** achieved % passing of the coarse part only, by mass = volume of the polyhedra */
    double coarse_passing_pct[ADEM_SPECIMEN_MAX_SIEVES];
    double mould_volume;              /**< m^3 (a section: the slab inside the mould) */
    double aggregate_fraction_target; /**< coarse-aggregate volume fraction aimed at */
    double aggregate_fraction;        /**< polyhedra (a section: clipped to the slab) */
    double pebble_fraction;           /**< pebble unions (sum of aggregate volume x (1 - error)) */
    double mastic_fraction_target;    /**< 1 - target aggregate fraction - target air voids */
    double mastic_fraction;           /**< kept mastic shares (see the file comment) */
    double air_voids_target_pct;      /**< % of the specimen volume */
    /** achieved by the count of deleted shares (see the file comment), % of the specimen
     *  volume; the true measure is air_voids_true_pct */
    double air_voids_pct;
    double mastic_solid_fraction; /**< volume of the mastic balls themselves */
    /** how much of the space the polyhedra leave the mastic sites fill, counting each site as
     *  its lattice cell (4 sqrt(2) r^3): 1 = a complete lattice; below 1 when the pores of the
     *  aggregate skeleton are not much wider than a mastic ball, above it with the gap fill's
     *  balls closer than the lattice's */
    double mastic_fill_ratio;
    double mastic_density; /**< mastic (no air), kg/m^3, given or from the mix */
    /** density to give the mastic balls' material, kg/m^3: the mastic density x the mean
     *  cell volume a kept ball accounts for (mastic_true_fraction x volume / balls) / the ball
     *  volume, so that the balls weigh what the mastic they stand for does and nothing more
     *  (a complete FCC lattice: 4 sqrt(2) r^3 / (4/3 pi r^3) = 1.35); without the true
     *  volumetrics (a specimen read from a file) the lattice cell 4 sqrt(2) r^3 */
    double mastic_ball_density;
    /** density to give the aggregates' material so that the clumps (pebble unions) weigh
     *  what the polyhedra would, kg/m^3 */
    double aggregate_clump_density;
    int64_t aggregates;                /**< placed aggregates */
    int64_t aggregates_unplaced;       /**< drawn but not placeable (ADEM_PACKING_ACCEPT_LOWER) */
    int64_t pebbles;                   /**< all pebbles */
    int64_t mastic_balls;              /**< mastic balls kept */
    int64_t mastic_sites;              /**< lattice sites that passed the gap rule */
    int64_t mastic_deleted;            /**< sites deleted as air voids */
    int64_t bonds;                     /**< all bonds (sphere pairs) */
    int64_t bonds_mastic_mastic;       /**< mastic-mastic bonds */
    int64_t bonds_mastic_aggregate;    /**< mastic-pebble bonds */
    double pebbles_per_aggregate_mean; /**< mean pebbles per aggregate */
    int32_t pebbles_per_aggregate_min; /**< fewest */
    int32_t pebbles_per_aggregate_max; /**< most */
    double volume_error_mean;          /**< mean pebble-union volume error (fraction) */
    double volume_error_max;           /**< largest one */
    double shape_error_mean;           /**< mean shape error (fraction) */
    double shape_error_max;            /**< largest one */
    double elongation_mean;            /**< mean I/L from the principal extents */
    double flatness_mean;              /**< mean S/I from the principal extents */
    double angularity_mean;            /**< mean angularity index (see the file comment) */
    /** largest overlap of two pebbles of different aggregates, m (0 after placement; contact
     *  overlaps after compaction) */
    double max_aggregate_overlap;
    /** largest distance by which a pebble or mastic ball pokes out of the mould, m */
    double max_mould_excess;
    int64_t compaction_steps; /**< engine steps of the last compaction (0 = none) */
    /* ---- true volumetrics and sampling errors (fields added at the end) */
    /** true air voids, % of the specimen volume: the volume outside the polyhedra that no kept
     *  mastic ball accounts for, a kept ball accounting for its Voronoi cell among all lattice
     *  sites (kept and deleted; relocated balls are sites) truncated at sqrt(2) r from its
     *  centre (a complete lattice has none; deleted sites and gaps no ball reaches are voids).
     *  Monte Carlo on a stratified sample (one point in each of about 1e6 cells, reproducible);
     *  NaN for a loose specimen, one without mastic, or one read from a file (its deleted sites
     *  are not in the file) */
    double air_voids_true_pct;
    /** standard error of air_voids_true_pct, sqrt(p (1 - p) / N) (an upper bound for the
     *  stratified sample), percentage points */
    double air_voids_true_se_pct;
    /** the part of the true air voids farther than sqrt(2) r from every site, % of the
     *  specimen volume: what no deletion order can change (the floor of air_voids_true_pct) */
    double air_voids_unreached_pct;
    /** volume accounted for by the kept balls, fraction (1 - aggregates - true air voids, the
     *  aggregates as the sample sees them) */
    double mastic_true_fraction;
    int64_t volume_samples; /**< points of that sample */
    /** deepest vertex of a polyhedron inside another polyhedron (its distance to the nearest
     *  face), m: the interpenetration of the aggregates */
    double max_polyhedron_penetration;
    /** sampling standard error of coarse_passing_pct, percentage points: the spread of the
     *  mass passing of a specimen of these stones drawn from the target gradation,
     *  sqrt(P (1 - P) sum m_i^2) / sum m_i (m_i the stones' masses, P the target passing of
     *  the coarse part): a small specimen of few large stones cannot be closer than this */
    double coarse_passing_se_pct[ADEM_SPECIMEN_MAX_SIEVES];
} adem_specimen_stats;

/**
 * Computes the statistics of `spec` (the overlap and excess checks are O(spheres) on a hash
 * grid, so this is not free on a large specimen).
 */
ADEM_API adem_status adem_specimen_stats_get(const adem_specimen *spec, adem_specimen_stats *out);

/* ---------------------------------------------------------------- geometry accessors */

/** Number of aggregates (0 for NULL, with the last error set). */
ADEM_API int64_t adem_specimen_aggregate_count(const adem_specimen *spec);
/** Number of pebbles of all aggregates (0 for NULL, with the last error set). */
ADEM_API int64_t adem_specimen_pebble_count(const adem_specimen *spec);
/** Number of mastic balls (0 for NULL, with the last error set). */
ADEM_API int64_t adem_specimen_mastic_count(const adem_specimen *spec);
/** Number of bonds (0 for NULL, with the last error set). */
ADEM_API int64_t adem_specimen_bond_count(const adem_specimen *spec);
/** Radius of the mastic balls, m (0 for NULL, with the last error set). */
ADEM_API double adem_specimen_mastic_radius(const adem_specimen *spec);

/** One aggregate. */
typedef struct adem_aggregate_info {
    double sieve_size;    /**< m (the intermediate generating-axis extent) */
    double volume;        /**< polyhedron volume, m^3 */
    double volume_error;  /**< pebble-union volume error (fraction) */
    double shape_error;   /**< shape error (fraction) */
    double centroid[3];   /**< polyhedron centroid, m */
    double extent[3];     /**< principal extents L >= I >= S, m */
    double angularity;    /**< angularity index */
    int64_t first_pebble; /**< index of its first pebble in adem_specimen_get_pebbles() */
    int32_t n_pebbles;    /**< its pebbles */
    int32_t n_vertices;   /**< vertices of its polyhedron */
    int32_t n_faces;      /**< triangles of its polyhedron */
} adem_aggregate_info;

/** Information on aggregate `index` (ADEM_ERR_RANGE if out of range). */
ADEM_API adem_status adem_specimen_get_aggregate(const adem_specimen *spec, int64_t index,
                                                 adem_aggregate_info *out);

/**
 * Polyhedron of aggregate `index`: `vertices` gets 3 n_vertices doubles (m, world frame),
 * `faces` 3 n_faces vertex indices (0-based into this aggregate's vertices, counter-clockwise
 * seen from outside). Either may be NULL. Capacities are in doubles and ints.
 */
ADEM_API adem_status adem_specimen_get_aggregate_shape(const adem_specimen *spec, int64_t index,
                                                       double *vertices, size_t vertex_cap,
                                                       int32_t *faces, size_t face_cap);

/**
 * Copies all pebbles, aggregate by aggregate: `pos` 3 per pebble (m), `radius` 1 per pebble
 * (m), `aggregate` the aggregate index of each (each output may be NULL). `cap` is in pebbles;
 * `*count` (may be NULL) gets the pebble count. ADEM_ERR_CAPACITY if cap < count (nothing is
 * written). With all three buffers NULL only counts.
 */
ADEM_API adem_status adem_specimen_get_pebbles(const adem_specimen *spec, double *pos,
                                               double *radius, int64_t *aggregate, size_t cap,
                                               size_t *count);

/**
 * Pebble offsets: `offsets` (cap >= n_aggregates + 1) gets the index of the first pebble of
 * every aggregate and, last, the pebble count (aggregate a owns [offsets[a], offsets[a+1])).
 */
ADEM_API adem_status adem_specimen_get_pebble_offsets(const adem_specimen *spec, int64_t *offsets,
                                                      size_t cap);

/** Copies the mastic ball centres (3 per ball, m); `cap` in balls; as get_pebbles. */
ADEM_API adem_status adem_specimen_get_mastic(const adem_specimen *spec, double *pos, size_t cap,
                                              size_t *count);

/** Kind of a bond. */
typedef enum adem_bond_type {
    ADEM_BOND_MASTIC_MASTIC = 0,   /**< two mastic balls */
    ADEM_BOND_MASTIC_AGGREGATE = 1 /**< an aggregate's pebble (side 0) and a mastic ball */
} adem_bond_type;

/**
 * Copies the bonds: sphere pairs in contact or within bond_gap_ratio x mastic_radius of each
 * other when the specimen was made (they become Burger's bonded contacts). For bond k:
 * `body[2k]`, `body[2k+1]` are specimen body indices (side 0 < side 1, so an aggregate is
 * always side 0); `pebble[2k + i]` is the pebble's index within its aggregate on an aggregate
 * side and -1 on a mastic side; `type[k]` an ::adem_bond_type. Sorted by (side 0, its pebble,
 * side 1). Each output may be NULL; `cap` is in bonds; `*count` (may be NULL) gets the bond
 * count; ADEM_ERR_CAPACITY if cap < count.
 */
ADEM_API adem_status adem_specimen_get_bonds(const adem_specimen *spec, int64_t *body,
                                             int32_t *pebble, int32_t *type, size_t cap,
                                             size_t *count);

/** How the mastic hangs together through the specimen's bonds (adem_specimen_get_bonds). */
typedef struct adem_specimen_connectivity {
    int64_t mastic_balls; /**< mastic balls */
    int64_t aggregates;   /**< aggregates */
    /** clusters of mastic balls joined by mastic-mastic bonds (a ball without any such bond
     *  is a cluster of its own) */
    int64_t clusters;
    int64_t isolated_balls;          /**< balls without a mastic-mastic bond */
    int64_t largest_cluster;         /**< balls in the largest cluster */
    double largest_cluster_fraction; /**< that, as a fraction of the mastic balls */
    /** aggregates with a mastic-aggregate bond to a ball of the largest cluster */
    int64_t aggregates_joined;
    int64_t aggregates_unbonded; /**< aggregates without any mastic-aggregate bond */
    /** the largest cluster of the whole bond graph (mastic-mastic and mastic-aggregate bonds,
     *  so that balls may be joined through an aggregate): its balls, fraction of the mastic
     *  balls (the plane section stats' cluster_mastic_fraction) */
    double joint_cluster_fraction;
    int64_t joint_cluster_aggregates; /**< aggregates in that cluster */
} adem_specimen_connectivity;

/**
 * Computes the connectivity of the mastic of `spec` through its bonds (union-find over the
 * bonds; O(bodies + bonds)). Ties between clusters of one size go to the one holding the
 * lowest body index.
 */
ADEM_API adem_status adem_specimen_connectivity_get(adem_specimen_connectivity *out,
                                                    const adem_specimen *spec);

/* ---------------------------------------------------------------- world */

/**
 * Adds the specimen to `world` and bonds it: one clump per aggregate (its pebbles, material
 * `aggregate_material`, adem_clump_def.resolution = the def's clump_resolution), in body-index
 * order, then all mastic balls in one adem_world_add_balls() call with `mastic_material`;
 * then every bond of the specimen (adem_specimen_get_bonds: each mastic-mastic and
 * mastic-pebble pair whose surfaces were at most bond_gap_ratio x mastic_radius apart, or
 * overlapping, when the specimen was made) becomes a Burger's bond in the world, unloaded
 * at its distance (adem_world_bonds_add; no neighbour skin limits it). The world must have
 * a Burger's model for (mastic_material, mastic_material) and, if any aggregate is bonded,
 * for (mastic_material, aggregate_material) before the call (adem_world_set_contact_model);
 * adem_world_bond_counts() then gives the bonds (adem_specimen_bond_count() of them).
 * `*out_first_id` (may be NULL) gets the world id of body 0; the ids are consecutive, and the
 * specimen records them (adem_specimen_get_world_ids). Give the materials the densities
 * adem_specimen_stats reports (aggregate_clump_density, mastic_ball_density) for the mix's
 * true masses. Fails with ADEM_ERR_RANGE for an unknown material, ADEM_ERR_STATE if a model
 * the bonds need is missing or not a Burger's one (nothing added then) or if the world's ids
 * are not consecutive. The world has no removal, so a failure part-way (out of memory)
 * leaves the bodies added so far in the world; the message says how many.
 */
ADEM_API adem_status adem_specimen_add_to_world(adem_specimen *spec, adem_world *world,
                                                int32_t aggregate_material, int32_t mastic_material,
                                                int64_t *out_first_id);

/**
 * World ids of the specimen's bodies [first, first + count) from the last
 * adem_specimen_add_to_world (ADEM_ERR_STATE if never added, ADEM_ERR_RANGE, ADEM_ERR_CAPACITY
 * if cap < count).
 */
ADEM_API adem_status adem_specimen_get_world_ids(const adem_specimen *spec, int64_t first,
                                                 int64_t count, int64_t *out, size_t cap);

/* ---------------------------------------------------------------- compaction */

/** Definition of the compaction stage; fill with adem_compact_def_init(). */
typedef struct adem_compact_def {
    uint32_t version;     /**< set by adem_compact_def_init() */
    double gravity;       /**< gravity along -z, m/s^2; default 9.81 */
    double kn;            /**< normal stiffness of the aggregate contacts (linear law), N/m;
                               soft on purpose (compaction is quasi-static); default 2e5 */
    double ks_ratio;      /**< ks = kn / ks_ratio; default 2.5 */
    double friction;      /**< aggregate-aggregate Coulomb coefficient during compaction
                               (0 packs densest); default 0.1 */
    double wall_friction; /**< aggregate-mould coefficient; default 0 */
    double local_damping; /**< PFC local damping; default 0.7 */
    double platen_speed;  /**< speed of the platen going down to the mould height, m/s;
                               default 0.2 */
    int64_t max_steps;    /**< step budget; default 200000 */
    int64_t settle_steps; /**< steps with the platen static at the mould height (the "static
                               platen"), at least; default 1000 */
    double settle_speed;  /**< then stop once the RMS speed of the aggregates (checked every
                               100 steps) is below this, m/s (with density scaling a pseudo-
                               velocity), or has not dropped by 5 % in 5 checks (rattlers keep
                               a floor of motion); default 0.01 */
    int density_scaling;  /**< 1: quasi-static density scaling (adem_integrator_def), so the
                               step is set by the platen, not by the lightest aggregate;
                               default 1 */
    double dt;            /**< time step, s; 0 = with density scaling: the platen moves 2 % of
                               the smallest pebble radius per step; without: the engine's
                               automatic estimate; default 0 */
    int threads;          /**< world threads, 0 .. ADEM_WORLD_MAX_THREADS (0 = default);
                               default 0 */
} adem_compact_def;

/** Fills `def` with the defaults listed in adem_compact_def. */
ADEM_API void adem_compact_def_init(adem_compact_def *def);

/**
 * Compacts the aggregate skeleton of `spec` with the engine: a private world with the
 * aggregates as clumps, gravity, the mould as walls (box: 5 planes; cylinder: 48 planes
 * inscribed in the circle, so everything stays inside it) and a frictionless platen that comes
 * down from the top of the placement box to the mould height at platen_speed and then stays
 * there while the skeleton settles. The aggregates' poses are then taken from the world,
 * the mastic is (re)filled, air voids deleted and bonds found with the specimen's def, and a
 * loose specimen becomes a complete one. Fails with ADEM_ERR_NOT_CONVERGED if the step budget
 * ends first (the specimen is unchanged), or with the engine's status.
 *
 * Limitation: the engine's contacts are the clumps' pebbles, and a pebble cover leaves the
 * polyhedra's corners out, so corners come to lie inside neighbouring aggregates, unlike
 * generated placement (at most 0.05 mm): measured on a 24 x 24 x 20 mm box compacted from
 * 1.3 times its height, the deepest corner is 0.85 mm with the default 24 pebbles, 1.55 mm
 * with 6 (max_polyhedron_penetration in the stats reports it). Pushing the aggregates apart
 * afterwards does not help: the compacted skeleton is jammed at the mould height (tried:
 * translations and turns over 500 sweeps leave 0.33 mm, with new pebble overlaps of 0.04 mm).
 * Use the default placement where the polyhedra must not interpenetrate.
 */
ADEM_API adem_status adem_specimen_compact(adem_specimen *spec, const adem_compact_def *def);

/* ---------------------------------------------------------------- sections */

/**
 * Extracts the slab { x : |normal . (x - point)| <= thickness / 2 } of `src` (thickness 0 =
 * one mastic ball diameter) into a new specimen `*out`:
 * - aggregates are **trimmed**: an aggregate keeps the pebbles that intersect the slab, with
 *   their true centres and radii (so its cross-section inside the slab is exact, and pebbles
 *   may poke out of the slab faces by up to their radius); an aggregate with no such pebble
 *   is dropped; the polyhedron is kept whole for shape statistics and is clipped to the slab
 *   for the volume fractions;
 * - mastic balls with centres inside the slab are kept;
 * - bonds whose two spheres are kept are kept.
 * The cut axis (adem_specimen_section_info) is recorded for the periodic or frictionless
 * boundaries that a later model puts on the cut faces. ADEM_ERR_INVALID for a point that is
 * not finite or beyond ADEM_MAX_LENGTH, a normal of zero or non-finite length, a negative or
 * non-finite thickness, or a slab that misses the mould's box.
 */
ADEM_API adem_status adem_specimen_section(adem_specimen **out, const adem_specimen *src,
                                           const double point[3], const double normal[3],
                                           double thickness);

/** Where a section was cut. */
typedef struct adem_section_info {
    int is_section;   /**< 1 for a section, 0 otherwise (the rest is then 0) */
    int cut_axis;     /**< 0, 1, 2 when the normal is the x, y or z axis (up to sign), else -1 */
    double point[3];  /**< the slab's mid-plane point, m */
    double normal[3]; /**< unit normal of the cut */
    double thickness; /**< m */
    double max_protrusion; /**< largest distance a kept pebble pokes out of the slab, m */
} adem_section_info;

/** Section information of `spec`. */
ADEM_API adem_status adem_specimen_section_info(const adem_specimen *spec, adem_section_info *out);

/* ---------------------------------------------------------------- plane sections */

/**
 * Definition of a planar (2-D) section; fill with adem_plane_section_def_init(). NAN and 0
 * defaults are resolved from the source specimen when the section is made.
 */
typedef struct adem_plane_section_def {
    uint32_t version;      /**< set by adem_plane_section_def_init(); do not touch */
    int normal_axis;       /**< axis of the section normal, 0, 1 or 2; default 1 (the x-z
                                section along the wheel path) */
    double position;       /**< coordinate of the cut plane along normal_axis, m; NAN = the
                                middle of the source mould; default NAN */
    double thickness;      /**< nominal thickness t of the 2-D sample, m (what the masses and a
                                load per thickness refer to), >= 0; 0 = one mastic ball
                                diameter; default 0 */
    double mastic_radius;  /**< radius of the mastic balls, m, >= 0 (diameter at most the source
                                def's coarse_limit and the section height); 0 = the source
                                specimen's; default 0 */
    double air_voids_pct;  /**< target air voids, % of the section AREA, [0, 100); NAN = the
                                source def's air_voids_pct; default NAN */
    double bond_gap_ratio; /**< bond reach as in adem_specimen_def, [0, 1); NAN = the source
                                def's; default NAN */
    int pebble_max;        /**< most disks per aggregate cross-section, 1 .. 1000; default 16 */
    double min_chip_area;  /**< m^2, >= 0: cross-sections smaller than this are dropped and
                                their area becomes mastic (the bias is reported in the stats);
                                default 0 = keep all */
    uint64_t seed;         /**< seed of the air-void deletion; default 0 = the source def's
                                seed */
    int threads;           /**< OpenMP threads for the disk covers, 0 ..
                                ADEM_WORLD_MAX_THREADS (0 = the source def's); the result
                                does not depend on it; default 0 */
} adem_plane_section_def;

/** Fills `def` with the defaults listed in adem_plane_section_def. */
ADEM_API void adem_plane_section_def_init(adem_plane_section_def *def);

/**
 * Makes a true 2-D sample `*out` of `src`: every sphere of the result is centred IN the plane
 * { x : x[normal_axis] = position } (in-plane axes u, v: the other two axes in increasing
 * order, v the vertical one for normal_axis 0 and 1).
 * 1. Aggregates: the cross-section polygon of each polyhedron (convex) is covered by disks
 *    (spheres centred in the plane): a greedy inscribed-circle cover on a grid (as the 3-D
 *    pebble cover) of at most pebble_max disks, grown by one common distance so that the
 *    union's area matches the polygon's (as ADEM_PEBBLE_VOLUME_MATCHED), but limited so that
 *    no disk reaches more than 0.1 mm into another aggregate's polygon. The polyhedra of the
 *    3-D specimen may interpenetrate (their pebbles do not), so polygons may overlap: every
 *    pair of disks of different aggregates that overlaps then gives up its overlap in
 *    proportion to the radii (no two aggregates overlap in the result), a disk shrunk below
 *    5 % of its aggregate's largest inscribed radius is removed, and an aggregate left without
 *    one counts as a chip. An aggregate with a non-empty cross-section is one clump; its polygon is
 * kept (adem_specimen_get_section_polygon), its polyhedron too. Cross-sections smaller than
 *    min_chip_area are dropped.
 * 2. Mastic: balls on a triangular lattice in the plane, spacing 2 r (coordination 6), rows
 *    from the bottom of the mould section (lowest row touching v = lo) to its top (top row
 *    touching v = hi): the row spacing sqrt(3) r is stretched or compressed to the nearest
 *    whole number of rows (reported). The 3-D gap rule (overlap with every disk at most the
 *    source def's mastic_overlap_ratio x r, centre outside every polygon), then relocation
 *    (a failing site pushed out of the disks by at most r, kept if it then passes and stays
 *    >= 1.9 r from the balls kept so far), then a gap fill: candidate centres on a grid of
 *    r / 4 are added where they pass the same tests, so mastic reaches every gap in which a
 *    ball fits; then relaxation sweeps: each ball in turn takes the step of r / 4 that covers
 *    the most void area (item 3), if it keeps every bond and the tests above, and the gap
 *    fill runs again, until nothing moves (at most 6 sweeps).
 * 3. Air voids, by true area (after the connectivity of item 4): a pixel (raster of r / 20)
 *    outside the polygons belongs to its nearest site (every ball made: lattice, relocated,
 *    gap fill, attached) within sqrt(2) r, and is mastic if that site is a kept ball, else
 *    void (the Voronoi rule of the 3-D true air voids; a complete lattice has no voids).
 *    Sites are deleted at random (seed) until the void area is as close to air_voids_pct of
 *    the section area as one deletion allows; a deletion that would leave an aggregate
 *    without a bonded ball, a ball without any bond, or its bonded neighbours unjoined within
 *    6 r of it is skipped. Area that no ball reaches (gaps narrower than the gap rule lets a
 *    ball into, holes between balls too small for one more) is void from the start
 *    (air_voids_unreached_pct: in the AC13 slab's section about 3 % with 1 mm balls and the
 *    default gap rule 0.8, 7-8 % with the former 0.5); a target below it cannot be met and
 *    every ball is then kept.
 * 4. Bonds as in the 3-D specimen (gap <= bond_gap_ratio r). Connectivity is then enforced:
 *    an aggregate outside the largest bonded cluster gets a new ball touching it and bonded
 *    to the cluster (or the nearest cluster ball is moved to touch it); one that no ball can
 *    reach (a sliver wedged between other aggregates: a few in a thousand) is dropped, its
 *    area becoming mastic or void; balls outside the cluster in groups without an aggregate
 *    are deleted and count as voids. What was done is in adem_plane_section_stats.
 * The result is a section (adem_specimen_section_info: is_section 1, cut_axis = normal_axis,
 * thickness t) and a specimen like any other (add_to_world, stats_get, save and load).
 * Fails with ADEM_ERR_NULL, ADEM_ERR_UNINIT, ADEM_ERR_INVALID (bad field: the message names
 * it and its value; a plane that misses the mould), ADEM_ERR_STATE (src loose or already a
 * section), ADEM_ERR_NOMEM. `*out` is NULL on failure.
 */
ADEM_API adem_status adem_specimen_plane_section_create(adem_specimen **out,
                                                        const adem_specimen *src,
                                                        const adem_plane_section_def *def);

/** Statistics of a plane section (adem_specimen_plane_section_stats_get). Areas are in the
 *  plane, fractions of the section area. */
typedef struct adem_plane_section_stats {
    double section_area; /**< area of the mould's section, m^2 */
    double thickness;    /**< nominal thickness t, m */
    double position;     /**< coordinate of the plane along the normal axis, m */
    int32_t normal_axis; /**< 0, 1 or 2 */
    int32_t rows;        /**< lattice rows */
    /** lattice row spacing / (sqrt(3) r): > 1 stretched (adjacent rows a small gap apart),
     *  < 1 compressed (slight overlap) */
    double row_spacing_ratio;
    double aggregate_area_fraction;        /**< polygons kept */
    double aggregate_area_fraction_before; /**< all non-empty polygons, before chip removal */
    int64_t chips_removed;                 /**< cross-sections below min_chip_area dropped */
    /** aggregate area of the polygons dropped (chips and aggregates_dropped), fraction of the
     *  section (it became mastic or void) */
    double chip_area_fraction;
    /** disk-union area error 1 - sum A(union) / sum A(polygon), area weighted (stratified
     *  sample, standard error below 0.3 %) */
    double disk_area_error;
    double disk_area_error_max;  /**< largest |1 - A(union) / A(polygon)| of one aggregate */
    double disk_shape_error;     /**< mean A(polygon XOR union) / A(polygon) */
    double disk_fraction;        /**< union of the disks, fraction of the section area */
    double mastic_area_fraction; /**< area outside the polygons accounted for by kept balls */
    double air_voids_target_pct; /**< % of the section area */
    /** area outside the polygons that no kept ball centre is within sqrt(2) r of, % (the
     *  former rule; the true measure, the Voronoi rule, is air_voids_true_pct: never less) */
    double air_voids_pct;
    /** |air voids on the raster of r / 20 - on the raster of r / 40|, percentage points: the
     *  error of the pixel count */
    double air_voids_raster_error_pct;
    double raster_pixel;             /**< pixel of the area measure, m (r / 20) */
    int64_t aggregates;              /**< clumps */
    int64_t disks;                   /**< all disks */
    int32_t disks_per_aggregate_max; /**< most disks of one aggregate */
    int64_t mastic_balls;            /**< balls kept */
    int64_t lattice_sites;           /**< lattice sites that passed the gap rule */
    int64_t relocated;               /**< sites kept after relocation */
    int64_t gap_filled;              /**< balls added by the gap fill */
    int64_t relaxed;                 /**< local moves of balls onto voids (relaxation sweeps) */
    int64_t deleted;                 /**< balls deleted as air voids */
    int64_t stray_deleted;           /**< balls outside the cluster deleted (counted as voids) */
    int64_t attach_added; /**< balls added to bond an isolated aggregate to the cluster */
    int64_t attach_moved; /**< balls moved to touch an isolated aggregate */
    /** aggregates that no ball could bond to the cluster, dropped (their area became
     *  mastic or void) */
    int64_t aggregates_dropped;
    /** air voids before any deletion, % of the section area: the area no ball reaches (gaps
     *  narrower than the gap rule lets a ball into, holes between balls too small for one
     *  more); a target below it cannot be met */
    double air_voids_unfillable_pct;
    int64_t bonds;                  /**< all bonds */
    int64_t bonds_mastic_mastic;    /**< mastic-mastic bonds */
    int64_t bonds_mastic_aggregate; /**< mastic-disk bonds */
    /** balls in the largest bonded cluster (mastic-mastic and mastic-aggregate bonds), fraction
     *  of the mastic balls */
    double cluster_mastic_fraction;
    int64_t cluster_aggregates; /**< aggregates in that cluster */
    int64_t isolated_balls;     /**< balls with no bond */
    /** mould top - highest ball top, m (0: the top row touches the top face) */
    double top_gap;
    /** lowest ball bottom - mould bottom, m (0: the bottom row rests on the bottom) */
    double bottom_gap;
    double max_mould_excess; /**< largest distance a sphere pokes out of the section, m */
    double mastic_density;   /**< mastic (no air), kg/m^3 */
    /** mastic density x (mean cell area x t) / ball volume, kg/m^3, the cells those of the
     *  true measure (mastic_true_area_fraction x area / balls): the balls then weigh what the
     *  mastic area they stand for does in a sample of thickness t, and nothing more */
    double mastic_ball_density;
    /** aggregate density x sum(polygon area x t) / sum(union volume of the disks as spheres),
     *  kg/m^3: one material for all clumps */
    double aggregate_clump_density;
    double clump_factor_min; /**< smallest per-aggregate factor A t / V(union) */
    double clump_factor_max; /**< largest one */
    /** mass of the lightest aggregate body with aggregate_clump_density, kg */
    double lightest_aggregate_mass;
    double lightest_aggregate_area; /**< polygon area of that aggregate, m^2 */
    double mastic_ball_mass;        /**< one ball with mastic_ball_density, kg */
    /* ---- true volumetrics and the gradation (fields added at the end) */
    /** true air voids, % of the section area: the area outside the polygons that no kept ball
     *  accounts for, a kept ball accounting for its Voronoi cell among all sites (kept and
     *  deleted, stray-deleted ones included) truncated at sqrt(2) r; raster of r / 20; NaN for
     *  a section read from a file (its deleted sites are not in the file) */
    double air_voids_true_pct;
    /** |the same on a raster of r / 40 - on r / 20|, percentage points */
    double air_voids_true_raster_error_pct;
    /** the part of it farther than sqrt(2) r from every site, % of the section area */
    double air_voids_unreached_pct;
    /** area accounted for by the kept balls, fraction of the section area */
    double mastic_true_area_fraction;
    int32_t n_sieves;                                    /**< as in the source def */
    double sieve_size[ADEM_SPECIMEN_MAX_SIEVES];         /**< m */
    double passing_target_pct[ADEM_SPECIMEN_MAX_SIEVES]; /**< the def's gradation, % */
    /** whole mix passing, % by mass: the coarse stones of the section by their sieve size
     *  (the square aperture of the 3-D stone) and mass (polygon area x t), the fines the
     *  mastic's share of the true mastic area (Table 2's composition by the mix design),
     *  below coarse_limit split as the def's curve */
    double passing_pct[ADEM_SPECIMEN_MAX_SIEVES];
    double coarse_passing_target_pct[ADEM_SPECIMEN_MAX_SIEVES]; /**< coarse part only, % */
    double coarse_passing_pct[ADEM_SPECIMEN_MAX_SIEVES];        /**< coarse part, by mass, % */
    /** sampling standard error of coarse_passing_pct, percentage points: a thin cut holds
     *  few large stones; sqrt(P (1 - P) sum A_i^2) / sum A_i over its stones (areas A_i, P the
     *  target passing of the coarse part), the spread of the area passing of a cut of these
     *  stones drawn from the target gradation */
    double coarse_passing_se_pct[ADEM_SPECIMEN_MAX_SIEVES];
} adem_plane_section_stats;

/**
 * Statistics of the plane section `spec` (ADEM_ERR_STATE if it is not one). Rasterises the
 * section twice (r / 20 and r / 40 pixels), so it costs about a second on the full slab.
 */
ADEM_API adem_status adem_specimen_plane_section_stats_get(adem_plane_section_stats *out,
                                                           const adem_specimen *spec);

/**
 * Cross-section polygon of aggregate `index` of a plane section: `vertices` gets 3 doubles per
 * vertex (m, world frame, counter-clockwise about the +normal axis in the (u, v) order of
 * adem_specimen_plane_section_create), `*n_vertices` (may be NULL) the count; `cap` is in
 * vertices; vertices NULL only counts. ADEM_ERR_STATE if spec is not a plane section,
 * ADEM_ERR_RANGE, ADEM_ERR_CAPACITY.
 */
ADEM_API adem_status adem_specimen_get_section_polygon(const adem_specimen *spec, int64_t index,
                                                       double *vertices, size_t cap,
                                                       int32_t *n_vertices);

/* ---------------------------------------------------------------- slices (experimental)
 * Experimental: the pieces' pebble covers and the mastic fill may change in a minor release. */

/** Version of adem_slice_def (set by adem_slice_def_init()). */
#define ADEM_SLICE_DEF_VERSION 0x534c0001u

/** Definition of a slice with flat-cut stones; fill with adem_slice_def_init(). */
typedef struct adem_slice_def {
    uint32_t version;       /**< set by adem_slice_def_init(); do not touch */
    int normal_axis;        /**< axis of the cut faces' normal, 0, 1 or 2; default 1 (a slice
                                 along the wheel path, x-z faces) */
    double position;        /**< the slice's mid-plane along normal_axis, m; NAN (default) =
                                 the middle of the source's box */
    double thickness;       /**< m, > 0, at least two mastic ball diameters and inside the
                                 source's box; default 0.01 */
    double min_chip_volume; /**< m^3, >= 0: cut pieces smaller than this are dropped (their
                                 space is filled with mastic); NAN (default) = the volume of
                                 one mastic ball */
} adem_slice_def;

/** Fills `def` with the defaults listed in adem_slice_def. NULL is a no-op. */
ADEM_API void adem_slice_def_init(adem_slice_def *def);

/**
 * A 3-D slice of `src` between the two planes x[normal_axis] = position -+ thickness / 2,
 * with its stones **cut flat** there, in a new specimen `*out`, for a model with walls on
 * the cut faces (frictionless side walls: ADEM_WHEEL_TRACKING_SLICE):
 * - an aggregate wholly inside the slice is copied as it is (polyhedron and pebbles);
 * - an aggregate that a face cuts becomes the convex piece of its polyhedron inside the
 *   slice, with a pebble cover of its own made as adem_specimen_generate makes one (src's
 *   pebble settings), its pebbles then trimmed to the faces (a pebble's radius is cut to
 *   its centre's distance from the face it pokes through) and shrunk where it overlaps a
 *   pebble of another stone (the source's stones do not overlap); its sieve size, extents and
 *   volume are the piece's; a piece smaller than min_chip_volume is dropped;
 * - the mastic is filled anew in the slice's box (src's mastic settings: lattice, ball
 *   radius, air-void target by the true measure, bonds), as adem_specimen_generate fills a
 *   mould, so that the balls reach the cut faces; src's own mastic balls are not used.
 * The slice is a specimen in its own mould (its box, adem_specimen_bounds: src's box with the
 * slice's extent along the axis; its def stays src's), not a section
 * (adem_specimen_section_info says is_section 0): the cut faces are two of its mould's walls.
 * What the cut did is in adem_slice_stats. `src` must be a compacted (not loose) specimen of
 * a box mould. A saved slice loads as a specimen in its box.
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_UNINIT (def not initialised); ADEM_ERR_INVALID
 *         (a field out of range, named in the message; a section or a plane section as
 *         src); ADEM_ERR_NOMEM. `*out` is NULL on failure.
 */
ADEM_API adem_status adem_specimen_slice_create(adem_specimen **out, const adem_specimen *src,
                                                const adem_slice_def *def);

/** What adem_specimen_slice_create did. Volume fractions are of the slice's box. */
typedef struct adem_slice_stats {
    int64_t aggregates_whole;    /**< copied as they were */
    int64_t aggregates_cut;      /**< cut by a face and kept as pieces */
    int64_t chips_dropped;       /**< pieces smaller than min_chip_volume */
    double aggregate_fraction_cut;  /**< the source's polyhedra clipped to the slice, before
                                         any piece is dropped */
    double aggregate_fraction;   /**< the slice's polyhedra (after dropping chips) */
    double chip_fraction;        /**< the dropped pieces */
    double max_trim;             /**< largest cut of a pebble radius at a face, m */
    double max_separation;       /**< largest shrink of a piece's pebble that overlapped a
                                      pebble of another stone (its cover is grown to the
                                      piece's volume, the source's placement kept stones
                                      apart), m */
    double position, thickness;  /**< where the slice lies, m */
    int normal_axis;
} adem_slice_stats;

/**
 * The figures of a slice made by adem_specimen_slice_create in this process (a saved and
 * loaded slice is a specimen in its box and no longer has them).
 * @return ADEM_OK; ADEM_ERR_NULL; ADEM_ERR_INVALID when `spec` is not such a slice
 */
ADEM_API adem_status adem_specimen_slice_stats_get(adem_slice_stats *out,
                                                   const adem_specimen *spec);

/* ---------------------------------------------------------------- sieve size (experimental)
 * Experimental: the search's settings and so its last digits may change in a minor release. */

/**
 * Sieve size of a convex body: `*out` gets the side of the smallest square aperture that the
 * convex hull of `points` (3 doubles each, m, `n_points` of them) passes through in some
 * orientation, m; `passage` (may be NULL) the unit direction of passage (normal to the
 * square). The inner problem, the smallest square about the body's projection along a
 * direction, is solved exactly (the widths along the square's sides are piecewise
 * sinusoids between the projection's edge normals: the larger of the two is smallest at a
 * breakpoint or where they cross). The passage direction is searched globally (the three
 * axes of the points' frame and 96 directions on the half sphere) and then locally (a
 * pattern search from the 4 best, to 1e-4 rad). The result is the aperture of an actual
 * orientation, so it is never below the true one. Accuracy on 300 default aggregates against
 * a far finer search (20000 directions, 12 local searches to 1e-9 rad): mean excess 5e-5,
 * 99 % within 1e-3, the largest 0.3 %; 4000 default aggregates, each also turned into 4
 * other frames (the search then meets other local minima): 1.2 % of them above the best of
 * the 5 by more than 1e-3, none by more than 1e-2 (the largest 0.9 %); the 40 000 of the
 * AC13 slab, computed again in the world frame: within 2.2 % of their generation-frame value
 * (tests/bench/README.md). Boxes whose optimum lies along an axis of the points' frame are
 * exact to round-off, turned arbitrarily within 1e-4. Cost: about 0.4-0.8 ms for a 20-vertex
 * aggregate (about 800 projections). Fails with ADEM_ERR_NULL, ADEM_ERR_INVALID (n_points outside
 * [1, 1e6], a coordinate not finite: the message names it), ADEM_ERR_NOMEM; `*out` is NaN on
 * failure.
 */
ADEM_API adem_status adem_specimen_aperture_compute(double *out, double passage[3],
                                                    const double *points, size_t n_points);

/* ---------------------------------------------------------------- files */

/** Schema version of the specimen files this library writes, and the newest it reads (it
 *  also reads schema 1, the contiguous layout of earlier releases). */
#define ADEM_SPECIMEN_SCHEMA_VERSION 2

/** adem_specimen_load() refuses a dataset of more rows than this (2^31 - 1). */
#define ADEM_SPECIMEN_MAX_FILE_ROWS 2147483647

/**
 * Saves the specimen to an HDF5 file `path` and an XDMF file beside it (path with ".h5"
 * replaced by ".xdmf", or ".xdmf" appended) that ParaView opens (File > Open, the Xdmf3
 * reader): the pebbles and the mastic balls as two point sets with a `radius` point
 * attribute (Glyph filter, Sphere, scale by radius, factor 2).
 *
 * Crash-safe: each file is written to a temporary name in its folder (path.tmp.<pid>),
 * flushed to disk and renamed over its target, so a crash mid-write leaves the previous file
 * whole; the temporaries of writers that died are removed at the next save or load of the
 * same path. The .h5 is complete before the .xdmf is replaced.
 *
 * Schema (version 2; n_a aggregates, n_p pebbles, n_v vertices, n_f faces, n_m mastic balls,
 * n_b bonds; double = IEEE little-endian 64-bit, int64 and int32 little-endian). Every
 * dataset is chunked (16384 rows), shuffled, deflate-compressed (level 4) and Fletcher-32
 * checksummed, and those with a unit carry a string attribute `units` ("m", "m^2", "m^3",
 * "1" for dimensionless); indices and counts have none. Zero-length datasets have shape (0)
 * or (0, k).
 * @verbatim
 * /                         attributes:
 *   format          string  "asphaltdem-specimen"
 *   schema_version  int32   2
 *   library_version string  "major.minor.patch" of the writer
 *   units           string  the unit system (SI) of the attributes below
 *   loose           int32   1 = not yet compacted
 *   lo, hi          double[3]  mould bounding box, m
 *   unplaced        int64   aggregates that could not be placed
 *   mastic_sites    int64   lattice sites that passed the gap rule
 *   mastic_deleted  int64   sites deleted as air voids
 *   share_volume    double  mould volume per site not taken by the polyhedra, m^3
 *   compaction_steps int64
 * /def                      group; one attribute per adem_specimen_def field, same name
 *                           (arrays for sieve_size, passing_pct, mould_size; enums int32;
 *                           seed uint64), except version; units those of the def's fields
 * /aggregates               group
 *   sieve_size      double[n_a]     m
 *   volume          double[n_a]     polyhedron volume, m^3
 *   volume_error    double[n_a]     1
 *   shape_error     double[n_a]     1
 *   centroid        double[n_a][3]  m
 *   extent          double[n_a][3]  principal extents L, I, S, m
 *   angularity      double[n_a]     1
 *   pebble_offset   int64[n_a + 1]  aggregate a owns pebbles [off[a], off[a+1])
 *   vertex_offset   int64[n_a + 1]
 *   face_offset     int64[n_a + 1]
 *   vertices        double[n_v][3]  m
 *   faces           int32[n_f][3]   vertex indices local to the aggregate
 * /pebbles                  group
 *   position        double[n_p][3]  m
 *   radius          double[n_p]     m
 *   id              int64[n_p]      0, 1, ..., n_p - 1 (the XDMF's vertex cells; not read)
 * /mastic                   group, attribute radius (double, m)
 *   position        double[n_m][3]  m
 *   radius          double[n_m]     m, the attribute's value for each ball (for viewing; not
 *                                   read)
 *   id              int64[n_m]      0, 1, ..., n_m - 1 (the XDMF's vertex cells; not read)
 * /bonds                    group
 *   body            int64[n_b][2]   specimen body indices (aggregates, then mastic balls)
 *   pebble          int32[n_b][2]   pebble index within the aggregate, -1 for a ball
 *   type            int32[n_b]      adem_bond_type
 * /section                  group, only in sections; attributes point (double[3], m),
 *                           normal (double[3], unit), thickness (double, m), cut_axis
 *                           (int32: 0, 1, 2, or -1 for an oblique cut), max_protrusion
 *                           (double, m); a plane section (adem_specimen_plane_section_create)
 *                           adds:
 *   (attributes)            plane int32 1; axis, pebble_max, rows int32; position,
 *                           air_target_pct, min_chip_area, row_spacing_ratio, area_before
 *                           (m^2), base_void_area (m^2) double; rect_lo, rect_hi double[2]
 *                           (the section rectangle in the in-plane axes, m); seed uint64;
 *                           chips_removed, lattice_sites, relocated, gap_filled, deleted,
 *                           stray_deleted, attach_added, attach_moved, dropped int64
 *   polygon_offset  int64[n_a + 1]  aggregate a owns polygon vertices [off[a], off[a+1])
 *   polygon_vertices double[n_pv][3] m, world frame, in the plane
 *   polygon_area    double[n_a]     m^2
 *   union_area      double[n_a]     area of the union of its disks, m^2
 *   union_volume    double[n_a]     volume of the union of its disks as spheres, m^3
 *   polygon_shape_error double[n_a] A(polygon XOR union) / A(polygon)
 * @endverbatim
 * Schema 1 (earlier releases) is the same without the chunking, compression, checksums,
 * `units` attributes, the root `units` and the /pebbles/id, /mastic/radius, /mastic/id
 * datasets. Fails with ADEM_ERR_IO (the previous files are then left as they were; if only
 * the XDMF could not be written the .h5 is new).
 */
ADEM_API adem_status adem_specimen_save(const adem_specimen *spec, const char *path);

/**
 * Loads a specimen saved by adem_specimen_save() (schema 1 or 2). Everything read is
 * checked before use, so that a damaged or hostile file gets an error, never a crash: the
 * type class and shape of every dataset, and its row count against the others, against
 * ADEM_SPECIMEN_MAX_FILE_ROWS and against the bytes the file stores for it, all before
 * anything is allocated; the definition in /def (as adem_specimen_generate checks it); radii,
 * volumes and sieve sizes finite and > 0, every other value finite; offsets non-decreasing
 * from 0 to their total; face, bond and pebble indices in range; bond types, the cut axis and
 * the section's normal. Fails with ADEM_ERR_IO (cannot open), ADEM_ERR_FORMAT (not an HDF5
 * file, truncated or damaged, missing or mis-shaped dataset, a value out of range; the
 * message names the dataset or attribute), ADEM_ERR_VERSION (a schema_version newer than
 * ADEM_SPECIMEN_SCHEMA_VERSION). `*out` is NULL on failure.
 */
ADEM_API adem_status adem_specimen_load(adem_specimen **out, const char *path);

#ifdef __cplusplus
}
#endif

#endif /* ASPHALTDEM_SPECIMEN_H */
