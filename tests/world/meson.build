# lib/world: bad input and state access (unit), periodic boundaries (unit), clump mass
# properties against closed forms (validation), thread-count determinism (unit), when the
# neighbour lists are rebuilt (unit), the two pair searches give the same list (unit).
test_sources += files('test_world.c', 'test_periodic.c', 'test_clump_mass.c',
                      'test_determinism.c', 'test_lists.c', 'test_search.c')
check_suites += [['world', 'unit', 60],
                 ['periodic', 'unit', 60],
                 ['clump_mass', 'validation', 120],
                 ['determinism', 'unit', 300],
                 ['lists', 'unit', 60],
                 ['search', 'unit', 120]]
