test_sources += files('test_material.c')
check_suites += [['material', 'validation', 300]]
