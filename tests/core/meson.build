# Status codes, messages, version, NULL no-ops (lib/core).
test_sources += files('test_core.c')
check_suites += [['core', 'unit', 30]]
