# Example programs: each composes the public API only. Installed into bindir with an rpath to
# the installed library (relative: $ORIGIN/../lib/<triplet>), so that they run without
# LD_LIBRARY_PATH; their data files (the creep test's CSV, the plot scripts) go to
# datadir/asphaltdem and are copied beside the programs in the build tree, where
# examples/common/example_util.c finds them (ASPHALTDEM_DATA_DIR overrides).
example_data = files('data/mastic_creep_60C.csv', 'creep_calibration/plot_creep.py',
                     'wheel_tracking/plot_wheel_tracking.py')
install_data(example_data, install_dir : adem_datadir)
example_data_copies = []
foreach f : example_data
  example_data_copies += fs.copyfile(f)
endforeach

example_kw = {'link_with' : [adem_lib.get_shared_lib(), example_util],
              'include_directories' : [pub_inc, example_util_inc],
              'install' : true, 'install_rpath' : adem_exe_rpath}
settle_exe = executable('adem-settle', 'settle/settle.c', dependencies : [m_dep],
  kwargs : example_kw)
creep_exe = executable('adem-creep-calibration', 'creep_calibration/creep_calibration.c',
  dependencies : [m_dep, hdf5_dep], kwargs : example_kw)
wheel_exe = executable('adem-wheel-tracking', 'wheel_tracking/wheel_tracking.c',
  dependencies : [m_dep], kwargs : example_kw)
custom_exe = executable('adem-wheel-custom', 'wheel_tracking/custom_protocol.c',
  dependencies : [m_dep], kwargs : example_kw)

# adem-creep-calibration --snapshot-every on a tiny specimen: the snapshot series' step count,
# times and sphere counts (tests/python/example_creep_snapshots.py); suite python.
example_py = find_program('/usr/bin/python3', required : false)
if get_option('tests') and example_py.found()
  test('example-creep-snapshots', example_py,
    args : [meson.project_source_root() / 'tests' / 'python' / 'example_creep_snapshots.py',
            creep_exe],
    env : ['OMP_WAIT_POLICY=PASSIVE', 'PYTHONDONTWRITEBYTECODE=1'],
    suite : 'python', timeout : 300)
endif

# adem-wheel-tracking: 4 passes, and 2 passes resumed to 4, end with the same state hash and
# the same CSV rows (tests/python/example_wheel_resume.py); suite python.
if get_option('tests') and example_py.found()
  test('example-wheel-resume', example_py,
    args : [meson.project_source_root() / 'tests' / 'python' / 'example_wheel_resume.py',
            wheel_exe],
    env : ['OMP_WAIT_POLICY=PASSIVE', 'PYTHONDONTWRITEBYTECODE=1'],
    suite : 'python', timeout : 600)
endif
