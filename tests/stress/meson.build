# Long runs (suite 'stress', not in the default test command: `meson test --suite stress`):
# energy of an undamped pack over thousands of contact times at three steps (order 2, no
# drift), a time-step sweep across the stability limit, and a long compressed pack of balls
# and clumps bit-identical for 1, 2, 3 threads and skewed shares.
test_sources += files('test_stress.c')
check_suites += [['stress', 'stress', 900]]
