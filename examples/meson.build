# Example programs: each composes the public API only.
executable('adem-settle', 'settle/settle.c', link_with : adem_lib.get_shared_lib(),
  include_directories : pub_inc, dependencies : [m_dep], install : true)
executable('adem-creep-calibration', 'creep_calibration/creep_calibration.c',
  c_args : ['-DADEM_SOURCE_DIR="' + meson.project_source_root() + '"'],
  link_with : adem_lib.get_shared_lib(), include_directories : pub_inc,
  dependencies : [m_dep, hdf5_dep], install : true)
executable('adem-wheel-tracking', 'wheel_tracking/wheel_tracking.c',
  c_args : ['-DADEM_SOURCE_DIR="' + meson.project_source_root() + '"'],
  link_with : adem_lib.get_shared_lib(), include_directories : pub_inc,
  dependencies : [m_dep], install : true)
executable('adem-wheel-custom', 'wheel_tracking/custom_protocol.c',
  link_with : adem_lib.get_shared_lib(), include_directories : pub_inc,
  dependencies : [m_dep], install : true)
