adem_sources += files('motion.c', 'integrator.c')
