# lib/io: checkpoint/restart that continues bit for bit (a settling pack of balls and clumps
# with friction in a box, a bonded Burger's lattice pressed by a moving plane under density
# scaling, a moving spinning cylinder wall on a frictional bed; 1 and 2 threads, written on 1
# and restored on 2), run_until in pieces, extras, bad input, mismatched worlds, truncated
# and damaged files (under ASan: clean errors, never a crash), crash-safe writes (a writer
# killed with SIGKILL at random points), all unit.
test_sources += files('test_io.c')
check_suites += [['io', 'unit', 120]]
# snapshots for viewing: 3 steps of balls, a clump, a plane and a moving cylinder read back
# with the HDF5 C API (shapes, units, values against the world), the XDMF checked
# (well-formed, its datasets exist with its shapes), one file per step, bad input; unit.
test_sources += files('test_snapshot.c')
check_suites += [['snapshot', 'unit', 120]]
