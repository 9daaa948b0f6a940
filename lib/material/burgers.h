/* Private: validation of Burger's parameters, shared by the module's functions. */
#ifndef ADEM_MATERIAL_BURGERS_H
#define ADEM_MATERIAL_BURGERS_H

#include <asphaltdem/material.h>

/* ADEM_OK, or ADEM_ERR_NULL / ADEM_ERR_INVALID with "fn: E1 = -3 Pa must be finite and > 0". */
adem_status adem_burgers_check_params(const char *fn, const adem_burgers_params *p);

#endif
