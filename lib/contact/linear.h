/* Parameters of the linear law (private to the contact module). */
#ifndef ADEM_LINEAR_H
#define ADEM_LINEAR_H

#include "contact/law.h"

typedef struct linear_params {
    adem_stiffness_mode mode;
    double kn, ks;       /* CONTACT mode */
    double emod, kratio; /* MODULUS mode */
    double mu;
    double zeta;         /* damping ratio */
    int clip;
} linear_params;

#endif
