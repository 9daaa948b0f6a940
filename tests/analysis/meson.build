test_sources += files('test_analysis.c', 'test_wheel.c')
check_suites += [['analysis', 'validation', 600],
                 ['wheel', 'validation', 600]]
