test_sources += files('test_specimen.c', 'test_specimen_bonds.c')
check_suites += [['specimen', 'validation', 600],
                 ['specimen_bonds', 'unit', 120]]
