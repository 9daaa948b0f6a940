# Hardening (issue 15): the reported bad inputs, each reproduced and now refused (test_harden.c).
test_sources += files('test_harden.c')
check_suites += [['harden', 'unit', 60]]
