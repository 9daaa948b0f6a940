# adem-bench: libasphaltdem on the peer benchmark scenes (shared/peers, beside the source tree).
#   meson test -C BUILD --benchmark            (all registered benchmarks)
#   meson test -C BUILD --benchmark bench-dense-10k
# and tests/bench/compare_lammps.sh for the side-by-side run with LAMMPS.
bench_fs = import('fs')
bench_inputs = meson.project_source_root() / '..' / 'shared' / 'peers' / 'inputs'

adem_bench = executable('adem-bench', 'adem_bench.c',
  c_args : ['-DADEM_BENCH_INPUTS="' + bench_inputs + '"'],
  include_directories : [pub_inc, example_util_inc],
  link_with : [adem_lib.get_static_lib(), example_util],
  dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])

# name, scene, N, threads, timeout (s); step counts are the peers' defaults
foreach b : [['bench-settle-10k', 'settle', '10000', '1', 300],
             ['bench-dense-10k', 'dense', '10000', '1', 300],
             ['bench-settle-10k-2t', 'settle', '10000', '2', 300],
             ['bench-dense-10k-2t', 'dense', '10000', '2', 300],
             ['bench-settle-100k', 'settle', '100000', '1', 600],
             ['bench-dense-100k', 'dense', '100000', '1', 600]]
  letter = b[1] == 'settle' ? 'A' : 'B'
  if bench_fs.exists(bench_inputs / (letter + '_' + b[2] + '.xyz'))
    benchmark(b[0], adem_bench,
      args : ['--scene', b[1], '--n', b[2], '--threads', b[3], '--inputs', bench_inputs],
      timeout : b[4], suite : 'bench')
  endif
endforeach
# thread scaling on the same physics in the same seconds (adem-bench --interleave): two
# threads against one pinned to each CPU, in turns of K steps; fails unless bit-identical
foreach b : [['bench-scaling-settle-10k', 'settle', '10000', '500', 300],
             ['bench-scaling-dense-10k', 'dense', '10000', '250', 300]]
  letter = b[1] == 'settle' ? 'A' : 'B'
  if bench_fs.exists(bench_inputs / (letter + '_' + b[2] + '.xyz'))
    benchmark(b[0], adem_bench,
      args : ['--scene', b[1], '--n', b[2], '--threads', '2', '--interleave', b[3], '--quiet',
              '--inputs', bench_inputs],
      timeout : b[4], suite : 'bench')
  endif
endforeach

# Specimen generation: the full AC13 slab and the creep cylinder, time and counts.
bench_specimen = executable('bench-specimen', 'bench_specimen.c', include_directories : [pub_inc, example_util_inc],
  link_with : [adem_lib.get_static_lib(), example_util], dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-specimen', bench_specimen, args : ['0'], timeout : 600, suite : 'bench')

# Bonding the default slab and its plane section: before (bond_contacts on the grid search)
# and after (adem_specimen_add_to_world), bond counts and sets, the mastic's connectivity.
bench_bonds = executable('bench-bonds', 'bench_bonds.c', include_directories : [pub_inc, inc],
  link_with : adem_lib.get_static_lib(), dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-bonds', bench_bonds, args : ['1'], timeout : 1800, suite : 'bench')

# The creep calibration's parameters on specimens of other sizes and ball radii, carried over
# and predicted by the size factor (out-of-sample error against the macro curve), and the
# size study of the elastic factor (--study, --invariance).
bench_creep_transfer = executable('bench-creep-transfer', 'bench_creep_transfer.c',
  include_directories : [pub_inc, example_util_inc],
  link_with : [adem_lib.get_static_lib(), example_util],
  dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-creep-transfer', bench_creep_transfer, timeout : 1200, suite : 'bench')

# Virtual creep test: run time against error for dt and the time scaling lambda (~8 min).
bench_creep = executable('adem-bench-creep', 'bench_creep.c', include_directories : [pub_inc, example_util_inc],
  link_with : [adem_lib.get_static_lib(), example_util], dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-creep', bench_creep, timeout : 1200, suite : 'bench')

# What the machine's cores give threads: core-to-core round trip, region and barrier cost,
# per-thread compute and memory rates alone and together (figures for README's speed notes).
host_probe = executable('host-probe', 'host_probe.c',
  include_directories : [inc, example_util_inc], link_with : example_util,
  dependencies : [omp_dep])
benchmark('host-probe', host_probe, timeout : 120, suite : 'bench')

# Plane sections of the default slab and of a thin box around the same cut: times and figures.
bench_plane = executable('bench-plane-section', 'bench_plane_section.c',
  include_directories : [pub_inc, example_util_inc], link_with : [adem_lib.get_static_lib(), example_util],
  dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-plane-section', bench_plane, args : ['0'], timeout : 1200, suite : 'bench')

# Virtual wheel tracking on the central section: cost of a pass and run time against error for
# the acceleration, time step, aggregate stiffness and threads (tests/bench/README.md).
bench_wheel = executable('adem-bench-wheel', 'bench_wheel.c', include_directories : [pub_inc, example_util_inc],
  link_with : [adem_lib.get_static_lib(), example_util], dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-wheel', bench_wheel, timeout : 3600, suite : 'bench')
benchmark('bench-wheel-quick', bench_wheel, args : ['--quick'], timeout : 1200, suite : 'bench')
# the rubber's tuning: patch and pressure by the fit, on the frozen and the compliant section
bench_rubber = executable('adem-bench-rubber', 'bench_rubber.c', include_directories : pub_inc,
  link_with : adem_lib.get_shared_lib(), dependencies : [m_dep])
benchmark('bench-rubber', bench_rubber, timeout : 1200, suite : 'bench')

# Output and restart: snapshot write time and size per 1e5 spheres by deflate level, checkpoint
# write/restore time and size for 1e4 and 1e5 balls against a step; --specimen adds the default
# slab's specimen file (tests/bench/README.md).
bench_io = executable('adem-bench-io', 'bench_io.c', include_directories : [pub_inc, example_util_inc],
  link_with : [adem_lib.get_static_lib(), example_util], dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-io', bench_io, timeout : 1200, suite : 'bench')

# The specimen audit of issue 14 (gradation by square aperture, true air voids, ball density,
# interpenetration) by definitions independent of the library's statistics.
bench_audit = executable('bench-specimen-audit', 'bench_audit.c', include_directories : pub_inc,
  link_with : adem_lib.get_static_lib(), dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep])
benchmark('bench-specimen-audit', bench_audit, timeout : 1800, suite : 'bench')
