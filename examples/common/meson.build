# Shared by examples/ and tests/bench/ (example_util.h): option numbers and the lookup of the
# data files installed with the examples. Also where the installed programs find the library
# and the data, relative to their own folder when bindir, libdir and datadir are relative to
# the prefix (the rule), so that a moved prefix still works:
#   adem_exe_rpath     install_rpath of the installed programs ($ORIGIN/../lib/<triplet>)
#   adem_exe_datadir   datadir/asphaltdem as seen from bindir (../share/asphaltdem)
ex_bindir = get_option('bindir')
ex_up = ''
foreach part : ex_bindir.split('/')
  if part != '' and part != '.'
    ex_up += '../'
  endif
endforeach
if ex_bindir.startswith('/') or get_option('libdir').startswith('/')
  adem_exe_rpath = get_option('prefix') / get_option('libdir')
else
  adem_exe_rpath = '$ORIGIN/' + ex_up + get_option('libdir')
endif
if ex_bindir.startswith('/') or get_option('datadir').startswith('/')
  adem_exe_datadir = get_option('prefix') / get_option('datadir') / 'asphaltdem'
else
  adem_exe_datadir = ex_up + get_option('datadir') / 'asphaltdem'
endif
adem_datadir = get_option('datadir') / 'asphaltdem'

example_util = static_library('adem-example-util', 'example_util.c',
  c_args : ['-DADEM_EXAMPLE_DATA_DIR="' + adem_exe_datadir + '"'],
  dependencies : [m_dep])
example_util_inc = include_directories('.')
