# Example programs: each composes the public API only.
executable('adem-settle', 'settle/settle.c', link_with : adem_lib.get_shared_lib(),
  include_directories : pub_inc, dependencies : [m_dep], install : true)
creep_exe = executable('adem-creep-calibration', 'creep_calibration/creep_calibration.c',
  c_args : ['-DADEM_SOURCE_DIR="' + meson.project_source_root() + '"'],
  link_with : adem_lib.get_shared_lib(), include_directories : pub_inc,
  dependencies : [m_dep, hdf5_dep], install : true)
wheel_exe = executable('adem-wheel-tracking', 'wheel_tracking/wheel_tracking.c',
  c_args : ['-DADEM_SOURCE_DIR="' + meson.project_source_root() + '"'],
  link_with : adem_lib.get_shared_lib(), include_directories : pub_inc,
  dependencies : [m_dep], install : true)
executable('adem-wheel-custom', 'wheel_tracking/custom_protocol.c',
  link_with : adem_lib.get_shared_lib(), include_directories : pub_inc,
  dependencies : [m_dep], install : true)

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
