/* Parameters of the Burger's law (private to the contact module). */
#ifndef ADEM_BURGERS_H
#define ADEM_BURGERS_H

#include "contact/law.h"

typedef struct bg_branch {
    double inv_km; /* 1 / K_m (0: rigid Maxwell spring) */
    double inv_cm; /* 1 / C_m (0: no Maxwell dashpot) */
    double inv_kk; /* 1 / K_k (0: rigid Kelvin element) */
    double ck;     /* C_k */
} bg_branch;

typedef struct burgers_params {
    bg_branch n, s;
    double mu;
    adem_tension_mode tension;
    double tensile, shear;
    int exact;
} burgers_params;

#endif
