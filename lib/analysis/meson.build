# sources of lib/analysis
adem_sources += files('creep_test.c')
