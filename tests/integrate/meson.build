# lib/integrate: bad input, running, callbacks, the time step, instability (unit); the
# integrator against closed forms (validation): free fall, energy of an elastic pack, free
# rotation of an asymmetric clump, local damping, density scaling; plane mode (validation).
test_sources += files('test_integrate.c', 'test_motion.c', 'test_plane.c')
check_suites += [['integrate', 'unit', 60],
                 ['motion', 'validation', 240],
                 ['plane', 'validation', 240]]
