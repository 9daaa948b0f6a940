adem_sources += files('broadphase.c')
