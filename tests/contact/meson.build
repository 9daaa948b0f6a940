# lib/contact: bad input of contact.h (unit); the linear law against closed forms
# (validation): restitution, attraction clipping, Coulomb limit, MODULUS stiffness.
test_sources += files('test_contact.c', 'test_linear_law.c')
check_suites += [['contact', 'unit', 30],
                 ['linear_law', 'validation', 120]]
# the Burger's law against closed-form creep, recovery and relaxation (validation)
test_sources += files('test_burgers.c')
check_suites += [['burgers', 'validation', 300]]
