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

/** The law of a model. */
ADEM_API adem_contact_law adem_contact_model_law(const adem_contact_model *model);

/**
 * Assigns (a copy of) `model` to contacts between materials `mat_a` and `mat_b` (either
 * order; also used for sphere-wall contacts where one side is a fixture's material).
 * `model` NULL removes the assignment. Takes effect at the next step.
 */
ADEM_API adem_status adem_world_set_contact_model(adem_world *world, int32_t mat_a,
                                                  int32_t mat_b,
                                                  const adem_contact_model *model);

#ifdef __cplusplus
}
#endif

#endif
