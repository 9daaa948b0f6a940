/* Functions of the world that other modules call (the world struct stays private). */
#ifndef ADEM_WORLD_LINK_H
#define ADEM_WORLD_LINK_H

#include <asphaltdem/world.h>

#include "fixture/fixture_set.h"
#include "world/store.h"

struct fixture_set *world_fixtures(adem_world *w);
adem_store *world_store(adem_world *w);
int world_threads(const adem_world *w);
int32_t world_nmat(const adem_world *w);
/* Model table (nmat x nmat). */
adem_contact_model *const *world_table(const adem_world *w);
/* Marks contact lists invalid (bodies or walls added, moved, or models changed). */
void world_invalidate(adem_world *w);
/* Counts the calls of world_invalidate: bodies, fixtures or contact models added, changed or
 * removed, bodies fixed or freed (the integrator's automatic step is estimated again). */
uint64_t world_revision(const adem_world *w);
/* Frees the models replaced since the last rebuild of the contact lists. */
void world_free_retired(adem_world *w);
/* Largest contact-law stiffness a sphere of material `mat` and radius r can meet (N/m). */
double world_max_stiffness(const adem_world *w, int32_t mat, double r);

/* One time step of length dt. Returns ADEM_ERR_UNSTABLE or ADEM_ERR_CALLBACK on failure. */
typedef struct step_params {
    double dt;
    double alpha;          /* local damping */
    int density_scaling;
    double safety;
    double max_speed;
    double min_mass;       /* kg, with density_scaling = MOTION_SCALE_MIN_MASS */
    int plane;             /* 0: 3-D motion; 1, 2, 3: plane mode, normal along axis plane - 1
                            * (0 so that zero-initialised parameters mean 3-D) */
} step_params;
/* One step. chain = 1 promises that the next call is world_step with the same p and that
 * nothing reads or changes the world in between: this step may then run the next one's first
 * half kick and drift in the same pass as its own completion. */
adem_status world_step(adem_world *w, const step_params *p, int chain);
/* n steps with the same p, as n calls of world_step, all chained but the last (the same
 * results, bit for bit), the chained ones in one team of threads where they can. */
adem_status world_step_chained(adem_world *w, const step_params *p, int64_t n);
/* Evaluates the forces of the current state without advancing history (run set-up). */
adem_status world_setup_forces(adem_world *w);
int world_forces_valid(const adem_world *w);
/* The steps compute the contacts' stiffness sums (store.kstiff) at every step whose count
 * is a multiple of this (and at every step under density scaling). */
#define WORLD_STIFFNESS_EVERY 64
/* Critical-step estimate of the current state (forces must be valid), s. */
double world_critical_dt(adem_world *w);
adem_status world_setup_forces_p(adem_world *w, const step_params *p);
/* The inertial masses of the last step (adem_integrator_mass_scaling_get). */
adem_status world_mass_scaling(const adem_world *w, double *added, double *max_factor);
double world_time(const adem_world *w);
int64_t world_steps(const adem_world *w);

#endif
