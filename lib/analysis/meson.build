# sources of lib/analysis
adem_sources += files('creep_test.c')
adem_sources += files('rubber.c')
adem_sources += files('wheel_tracking.c')
