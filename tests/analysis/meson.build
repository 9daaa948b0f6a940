test_sources += files('test_analysis.c')
check_suites += [['analysis', 'validation', 600]]
