/* The world struct: private to lib/world/. */
#ifndef ADEM_WORLD_PRIV_H
#define ADEM_WORLD_PRIV_H

#include <asphaltdem/contact.h>

#include "broadphase/broadphase.h"
#include "core/spinbar.h"
#include "fixture/fixture_set.h"
#include "integrate/motion.h"
#include "world/store.h"

typedef struct material_rec {
    double density;
    char name[64];
} material_rec;

struct adem_world {
    adem_world_def def;
    adem_store s;
    material_rec *mats;
    int32_t nmat, capmat;
    adem_contact_model **table; /* capmat x capmat, row-major over [0, nmat) */
    adem_contact_model **retired; /* replaced models, kept until the next list rebuild
                                     (the contact buckets still point to them) */
    size_t nretired, capretired;
    adem_broadphase *bp;
    fixture_set *fs;
    double skin;               /* resolved skin */
    int forces_valid;
    uint64_t revision; /* counts the changes of bodies, fixtures, contact models, fixing */
    int unstable;
    motion_ws ws;              /* masses used by the kicks of the current step */
    adem_split split;          /* per-thread shares of the per-sphere passes */
    adem_tslots tred;          /* per-thread results of a step's team (step.c) */
    adem_flagbar_slot *barslot; /* nbarslot lines: the barrier of chained steps (step.c) */
    int nbarslot;
    size_t rebuild_min; /* spheres from which a rebuild's parts besides the pair search
                           run on the world's threads (tests lower it) */
    size_t chain_min; /* spheres per thread below which chained steps fork a team per step
                         instead of keeping one that spins between steps (step.c; tests
                         lower it to run small scenes through the kept team) */
    /* written at every step by the thread that runs it, read by the team's other threads
     * never: on lines apart from the fields above, which they read at every step */
    ADEM_LINE_PAD(pad_);
    int64_t steps;
    double time, dt_last;
    double drift; /* bound on the free spheres' displacement since the last list build, m */
    /* bound on the spheres' displacement since the pair lists' build, as it was when the wall
     * candidates were last rebuilt on their own (0 when they were rebuilt with the pairs): the
     * candidates hold while it plus the displacement now plus the walls' travel stay within
     * half the skin, so that a fast wall (a wheel) rebuilds them alone, not the pair lists */
    double wall_disp0;
    /* 1: the last step already ran the first half of the next one (world_step's chain),
     * with time step half_dt; its drift bound and pebble displacement */
    int half_done;
    double half_dt, half_drift, half_peb2;
    adem_world_timings timing; /* where the steps' time went */
};

/* Mass properties of the union of spheres (clump_mass.c). */
adem_status clump_mass_props(size_t n, const double *pos, const double *rad, int resolution,
                             double *volume, double centre[3], double inertia[9]);

#endif
