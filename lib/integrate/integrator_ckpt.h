/* Checkpoints of an integrator (io/ckset.h, group "integrator/"): its step, the steps since
 * the last estimate and the key fields of its definition (checked at a restore). */
#ifndef ADEM_INTEGRATOR_CKPT_H
#define ADEM_INTEGRATOR_CKPT_H

#include <asphaltdem/integrator.h>

#include "io/ckset.h"

adem_status integrator_ckpt_save(const adem_integrator *it, ck_set *out);
adem_status integrator_ckpt_check(const adem_integrator *it, const ck_set *in);
void integrator_ckpt_apply(adem_integrator *it, const ck_set *in);
const adem_world *integrator_world(const adem_integrator *it);

#endif
