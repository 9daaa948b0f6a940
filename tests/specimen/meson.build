test_sources += files('test_specimen.c')
check_suites += [['specimen', 'validation', 600]]
