/**
 * @file contact.h
 * @brief Contact models and their assignment to pairs of materials.
 *
 * A contact model is an immutable parameter set of one contact law. Assigning it to a pair of
 * materials (adem_world_set_contact_model) copies it into the world, so the handle may be
 * destroyed afterwards. Pairs of materials without a model do not interact.
 *
 * Sign and geometry conventions of every law: for spheres 1 and 2 with centres x1, x2 and
 * radii r1, r2, the normal n = (x2 - x1)/|x2 - x1| points from 1 to 2, the overlap is
 * d = r1 + r2 - |x2 - x1| (> 0 in contact), the contact point is x1 + (r1 - d/2) n. Forces are
 * reported as the force on side 2. Walls are side 1 with n pointing into the domain.
 */
#ifndef ASPHALTDEM_CONTACT_H
#define ASPHALTDEM_CONTACT_H

#include <asphaltdem/base.h>
#include <asphaltdem/world.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Opaque contact-model handle. */
typedef struct adem_contact_model adem_contact_model;

/** Contact laws. */
typedef enum adem_contact_law {
    ADEM_LAW_NONE = -1,  /**< no model: what adem_contact_model_law(NULL) returns */
    ADEM_LAW_LINEAR = 0, /**< linear spring-dashpot with Coulomb friction */
    ADEM_LAW_BURGERS = 1 /**< Burger's viscoelastic (Kelvin + Maxwell in series) */
} adem_contact_law;

/** How the linear law gets its stiffness. */
typedef enum adem_stiffness_mode {
    /** k_n and k_s given per contact, N/m (PFC linear model) */
    ADEM_STIFFNESS_CONTACT = 0,
    /** from an effective modulus, PFC "deformability": k_n = E* pi r_min^2 / L with
     *  L = r1 + r2 (ball-ball) or r (ball-wall), k_s = k_n / kratio */
    ADEM_STIFFNESS_MODULUS = 1
} adem_stiffness_mode;

/** How the linear law gets its normal damping. */
typedef enum adem_damping_mode {
    /** c_n = 2 ratio sqrt(m_eff k_n), m_eff = m1 m2 / (m1 + m2) (the body's mass at a wall) */
    ADEM_DAMPING_RATIO = 0,
    /** the ratio that gives a head-on coefficient of restitution e:
     *  ratio = -ln e / sqrt(pi^2 + ln^2 e) */
    ADEM_DAMPING_RESTITUTION = 1
} adem_damping_mode;

/** Definition of a linear contact model; fill with adem_linear_def_init(). */
typedef struct adem_linear_def {
    uint32_t version;          /**< set by adem_linear_def_init() */
    adem_stiffness_mode stiffness_mode; /**< default ADEM_STIFFNESS_CONTACT */
    double kn;                 /**< normal stiffness, N/m (CONTACT mode); default 1e5 */
    double ks;                 /**< shear stiffness, N/m (CONTACT mode); default 1e5 * 2/7 */
    double emod;               /**< effective modulus E*, Pa (MODULUS mode); default 55.5e9 */
    double kratio;             /**< k_n / k_s (MODULUS mode); default 2.5 */
    double friction;           /**< Coulomb coefficient mu >= 0; default 0.5 */
    adem_damping_mode damping_mode; /**< default ADEM_DAMPING_RATIO */
    double damping;            /**< the ratio (>= 0; 1 = critical) or the restitution e in
                                    (0, 1]; default 0 */
    int clip_attraction;       /**< 1: a net attractive normal force (spring + dashpot < 0
                                    at the end of a damped impact) is set to zero, as YADE
                                    does; 0: kept, as LAMMPS and LIGGGHTS do. Default 0.
                                    The Coulomb limit is mu |F_n| of the (clipped) total. */
} adem_linear_def;

/** Fills `def` with the defaults listed in adem_linear_def. */
ADEM_API void adem_linear_def_init(adem_linear_def *def);

/** Creates a linear contact model. Fails on non-positive stiffness, negative friction,
 *  negative ratio or restitution outside (0, 1]. */
ADEM_API adem_status adem_contact_model_linear_create(adem_contact_model **out,
                                                      const adem_linear_def *def);

/** Destroys a model. NULL is a no-op. */
ADEM_API void adem_contact_model_destroy(adem_contact_model *model);

/** The law of a model; ADEM_LAW_NONE for NULL (with the last error set). */
ADEM_API adem_contact_law adem_contact_model_law(const adem_contact_model *model);

/**
 * Assigns (a copy of) `model` to contacts between materials `mat_a` and `mat_b` (either
 * order; also used for sphere-wall contacts where one side is a fixture's material).
 * `model` NULL removes the assignment. Takes effect at the next step.
 */
ADEM_API adem_status adem_world_set_contact_model(adem_world *world, int32_t mat_a,
                                                  int32_t mat_b,
                                                  const adem_contact_model *model);


/**
 * The law of the model assigned to materials (`mat_a`, `mat_b`) in `*out`. Fails with
 * ADEM_ERR_RANGE (a material that is not the world's) or ADEM_ERR_STATE (no model assigned).
 */
ADEM_API adem_status adem_world_contact_law_get(adem_contact_law *out, const adem_world *world,
                                                int32_t mat_a, int32_t mat_b);

/* ---------------------------------------------------------------- Burger's law */

/** Which Burger's contacts carry tension. */
typedef enum adem_tension_mode {
    /** bonds (contacts marked by adem_world_bond_contacts or adem_world_bonds_add, e.g. a
     *  specimen's by adem_specimen_add_to_world) carry tension and compression;
     *  other contacts act in compression only (the study's choice); default */
    ADEM_TENSION_BONDED = 0,
    /** every sphere-sphere contact carries tension once it has touched, while it exists
     *  (it ends when the spheres separate beyond the neighbour cutoff); sphere-wall contacts
     *  act in compression only in every mode */
    ADEM_TENSION_ALL = 1,
    /** compression only, bonds included */
    ADEM_TENSION_NONE = 2
} adem_tension_mode;

/** How the Kelvin element is advanced over a step. */
typedef enum adem_kelvin_update {
    /** trapezoidal rule (DESIGN.md section 5), second order, unconditionally stable */
    ADEM_KELVIN_TRAPEZOIDAL = 0,
    /** exact solution of the Kelvin element for a force varying linearly over the step */
    ADEM_KELVIN_EXPONENTIAL = 1
} adem_kelvin_update;

/**
 * Definition of a Burger's contact model: a Kelvin element (K_k || C_k) in series with a
 * Maxwell element (K_m, C_m), in the normal direction and, with its own parameters, for the
 * shear vector, plus a Coulomb slider in shear. Fill with adem_burgers_def_init().
 *
 * Per contact the law keeps the normal force F_n, the Kelvin displacement u_kn, the shear
 * force vector F_s and the Kelvin shear displacement u_ks (both rotated into the current
 * tangent plane) and the overlap of the last step; each step advances them with the
 * increment of the overlap (normal) and of the tangential displacement v_t dt (shear).
 * Limits: C_m = INFINITY removes the Maxwell dashpot, K_k = INFINITY removes the Kelvin
 * element (Maxwell alone), C_k = 0 makes the Kelvin element a plain spring.
 * Where a contact may not carry tension (tension_mode), a negative normal force is set to
 * zero and the shear force to zero with it while the internal displacements go on; an
 * unbonded contact is forgotten when its overlap becomes negative. The Coulomb limit
 * |F_s| <= mu F_n applies to unbonded contacts (and broken bonds); it caps F_s and leaves
 * u_ks. A bond breaks when its tension exceeds tensile_strength or its shear force exceeds
 * shear_strength (0 = unbreakable); it then acts as an unbonded contact.
 */
typedef struct adem_burgers_def {
    uint32_t version;     /**< set by adem_burgers_def_init() */
    double K_mn;          /**< Maxwell normal spring, N/m; default 1e5 */
    double C_mn;          /**< Maxwell normal dashpot, N s/m; default 1e7 */
    double K_kn;          /**< Kelvin normal spring, N/m; default 2.4e4 */
    double C_kn;          /**< Kelvin normal dashpot, N s/m; default 3.6e5 */
    double K_ms;          /**< Maxwell shear spring, N/m; default K_mn / 2.7 */
    double C_ms;          /**< Maxwell shear dashpot, N s/m; default C_mn / 2.7 */
    double K_ks;          /**< Kelvin shear spring, N/m; default K_kn / 2.7 */
    double C_ks;          /**< Kelvin shear dashpot, N s/m; default C_kn / 2.7 */
    double friction;      /**< Coulomb coefficient of unbonded contacts; default 0.5 */
    adem_tension_mode tension_mode;   /**< default ADEM_TENSION_BONDED */
    double tensile_strength; /**< N; 0 = bonds never break in tension; default 0 */
    double shear_strength;   /**< N; 0 = bonds never break in shear; default 0 */
    adem_kelvin_update kelvin_update; /**< default ADEM_KELVIN_TRAPEZOIDAL */
} adem_burgers_def;

/** Fills `def` with the defaults listed in adem_burgers_def. */
ADEM_API void adem_burgers_def_init(adem_burgers_def *def);

/** Creates a Burger's contact model. Fails on non-positive springs (other than the
 *  INFINITY limits), negative dashpots or friction, negative strengths. */
ADEM_API adem_status adem_contact_model_burgers_create(adem_contact_model **out,
                                                       const adem_burgers_def *def);

/**
 * Marks as bonds the current sphere-sphere pairs of materials (mat_a, mat_b) whose gap
 * |x2 - x1| - r1 - r2 is at most `gap` (m, >= 0; pairs that overlap are included): their
 * contact model must be a Burger's model; the bond starts unloaded at the present distance.
 * A bond stays in the contact list however far its spheres move apart. `*out_count` (may be
 * NULL) gets the number of new bonds. Pebbles of one clump are never bonded to each other.
 */
ADEM_API adem_status adem_world_bond_contacts(adem_world *world, int32_t mat_a, int32_t mat_b,
                                              double gap, int64_t *out_count);

/**
 * Bonds the sphere pairs listed in `sphere_ids` (2 `n_pairs` stable sphere ids: pair q is
 * sphere_ids[2q], sphere_ids[2q + 1], the ids numbered as adem_world_spheres_get() numbers
 * them: 0, 1, ... in order of creation). Each pair becomes a bond at its present distance
 * (the nearest periodic image), unloaded, as in adem_world_bond_contacts(), however far
 * apart its spheres are: no neighbour skin limits it (a pair farther apart than the skin
 * joins the contact list as a bond). A pair already bonded, or whose bond broke, is left as
 * it is; a pair listed twice is bonded once. `*out_count` (may be NULL) gets the number of
 * new bonds. All pairs are checked before any is bonded: ADEM_ERR_NULL, ADEM_ERR_RANGE (an
 * id that is no sphere; the message gives its index and value), ADEM_ERR_INVALID (a sphere
 * with itself, two pebbles of one clump, or materials whose model is missing or has no
 * bonds: the message names the pair and the materials), ADEM_ERR_NOMEM.
 */
ADEM_API adem_status adem_world_bonds_add(int64_t *out_count, adem_world *world,
                                          const int64_t *sphere_ids, size_t n_pairs);

/** Numbers of intact bonds and of bonds broken since the world was made. */
ADEM_API adem_status adem_world_bond_counts(const adem_world *world, int64_t *out_intact,
                                            int64_t *out_broken);

/* ---------------------------------------------------------------- contact history (experimental)
 * Experimental: the layout of a law's state may grow in a minor release (its width is in
 * each record). */

/** Most doubles of history a law keeps per contact (adem_contact_state.state). */
#define ADEM_CONTACT_STATE_MAX 16

/**
 * The history of one sphere-sphere contact between steps: what a run carries from step to
 * step besides the bodies' positions and velocities, and what a driver reads, extrapolates
 * and writes back (cycle jumping) or moves into another world.
 *
 * Layout of `state` by law (vectors in the world frame, rotated into the contact's tangent
 * plane at every step):
 * - ADEM_LAW_LINEAR, 3 doubles: the tangential spring's force on side 2 (N).
 * - ADEM_LAW_BURGERS, 10 doubles: [0] flags (a bit set held as a double: 1 bonded, 2 the bond
 *   broke, 4 touched once (ADEM_TENSION_ALL)), [1] the overlap of the last step (m), [2] the
 *   normal force F_n (N, > 0 in compression), [3] the Kelvin normal displacement u_kn (m),
 *   [4..6] the shear elements' force F_s (N; side 2 gets -F_s), [7..9] the Kelvin shear
 *   displacement u_ks (m). The Maxwell dashpots' displacements follow from them:
 *   u_dashpot = u - F / K_m - u_k.
 */
typedef struct adem_contact_state {
    int64_t sphere[2];      /**< the spheres' stable ids (adem_world_spheres_get's numbering),
                                 sphere[0] < sphere[1] */
    int32_t image[3];       /**< periodic image of sphere[1]: the periods added to its
                                 position along x, y, z (0 0 0 without periodic bounds) */
    adem_contact_law law;   /**< the law of the pair's model */
    int32_t width;          /**< doubles of `state` in use (3 linear, 10 Burger's) */
    double state[ADEM_CONTACT_STATE_MAX]; /**< the law's history; unused doubles are 0 */
} adem_contact_state;

/**
 * Copies the history of every listed sphere-sphere contact that has one (a state that is not
 * all zero: the pairs in contact and the bonds, intact, broken or apart) into `out`
 * (capacity `cap`), sorted by sphere[0], then sphere[1] (then image); `*count` gets their
 * number. With out == NULL only counts. ADEM_ERR_CAPACITY if cap is smaller (nothing is
 * written). Until the contact list is built (the first step, or adem_world_bond_contacts)
 * the count is 0. Sphere-wall contacts are not included: their history (the linear law's
 * tangential spring) lives in the fixtures.
 */
ADEM_API adem_status adem_world_contact_states_get(adem_contact_state *out, size_t cap,
                                                   size_t *count, const adem_world *world);

/**
 * Writes the histories `in[0 .. n)` into the contact list: each record goes to the listed
 * pair (sphere[0], sphere[1], image). Records whose pair is not in the list are skipped:
 * `*out_matched` (may be NULL) gets the number written. The list is the one of the last
 * step; after adem_world_set_state moved bodies it is still that one, and the next rebuild
 * carries the written histories to the pairs that remain. A value equal to the present one
 * changes nothing (a world given back its own histories runs on bit-identically); otherwise
 * the next step evaluates the forces afresh from the new histories.
 * Every record is checked before any is written: ADEM_ERR_NULL; ADEM_ERR_RANGE (a sphere id
 * that is no sphere, sphere[0] >= sphere[1], an image beyond -1024 .. 1023 periods);
 * ADEM_ERR_INVALID (a law or width other than the listed pair's, a value that is not finite,
 * unused doubles not zero, Burger's flags that the law cannot hold, a pair given twice); each
 * message names the record and the value.
 */
ADEM_API adem_status adem_world_contact_states_set(size_t *out_matched, adem_world *world,
                                                   const adem_contact_state *in, size_t n);

#ifdef __cplusplus
}
#endif

#endif
