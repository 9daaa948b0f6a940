# sources of lib/material: the macro Burger's model of the mastic (analytic creep, CVODES
# response to stress histories, Levenberg-Marquardt calibration, creep CSV reader,
# macro -> micro conversion).
adem_sources += files('burgers.c', 'history.c', 'response.c', 'fit.c', 'creep_csv.c')
