# Installs the Python package asphaltdem (pure Python over ctypes; numpy needed at run time) for
# the interpreter of the option `python` (default /usr/bin/python3, Debian's), with
# _install_config.py recording the installed library directory, so that the installed package
# finds libasphaltdem without ASPHALTDEM_LIBRARY. Hooked from the top-level meson.build after
# subdir('lib'). Nothing is built; the tests (tests/python) run from the source tree.
#
# Where: the interpreter's own site directory under the prefix when it has one (Debian's
# python3: /usr/local/lib/python3.X/dist-packages for the prefix /usr/local,
# /usr/lib/python3/dist-packages for /usr), which it imports from without PYTHONPATH; otherwise
# (another prefix) meson's choice for it (python.purelibdir), to be put on PYTHONPATH. Meson
# prints the folder at configure time.
#
# py_modules lists every module of the package: tests/python/test_install_list.py fails when a
# .py file of bindings/python/asphaltdem is missing from it (or it names a missing one).
py_modules = ['__init__.py', '_lib.py', '_structs.py', 'checkpoint.py', 'contact.py',
              'experiment.py', 'fixture.py', 'integrator.py', 'material.py', 'snapshot.py',
              'specimen.py', 'wheel_tracking.py', 'world.py']

pymod = import('python')
py_default = '/usr/bin/python3'
py_inst = pymod.find_installation(get_option('python'),
  required : get_option('python') != py_default)
py_install_dir = ''
if py_inst.found()
  # the first of the interpreter's site directories that lies under prefix/lib...
  py_site = run_command(py_inst, '-c', '''
import os, site, sys
prefix = os.path.normpath(sys.argv[1])
for d in (site.getsitepackages() if hasattr(site, "getsitepackages") else []):
    rel = os.path.relpath(os.path.normpath(d), prefix)
    if rel.split(os.sep)[0] == "lib":
        print(rel)
        break
''', get_option('prefix'), check : true).stdout().strip()
  if py_site != '' and get_option('python.purelibdir') == ''
    py_install_dir = get_option('prefix') / py_site / 'asphaltdem'
  else
    py_install_dir = py_inst.get_install_dir(pure : true) / 'asphaltdem'
  endif
  py_conf = configuration_data()
  py_conf.set_quoted('LIBDIR', get_option('prefix') / get_option('libdir'))
  py_install_config = configure_file(input : 'asphaltdem/_install_config.py.in',
    output : '_install_config.py', configuration : py_conf)
  py_files = []
  foreach m : py_modules
    py_files += files('asphaltdem' / m)
  endforeach
  install_data(py_files, py_install_config, install_dir : py_install_dir)
  message('Python package asphaltdem installs for @0@ into @1@'.format(
    py_inst.full_path(), py_install_dir))
else
  message('Python bindings not installed: @0@ not found (-Dpython=PATH names another)'.format(
    get_option('python')))
endif
