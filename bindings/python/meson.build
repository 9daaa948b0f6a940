# Installs the Python package asphaltdem (pure Python over ctypes; numpy needed at run time)
# into the site-packages of the Python that meson finds, with _install_config.py recording
# the installed library directory, so that the installed package finds libasphaltdem
# without ASPHALTDEM_LIBRARY. Hook it from the top-level meson.build, after subdir('lib'):
#   subdir('bindings/python')
# Nothing is built; the tests (tests/python) run from the source tree and do not need this.
pymod = import('python')
py_inst = pymod.find_installation('python3', required : false)
if py_inst.found()
  py_conf = configuration_data()
  py_conf.set_quoted('LIBDIR', get_option('prefix') / get_option('libdir'))
  py_install_config = configure_file(input : 'asphaltdem/_install_config.py.in',
    output : '_install_config.py', configuration : py_conf)
  py_inst.install_sources(
    files('asphaltdem/__init__.py', 'asphaltdem/_lib.py', 'asphaltdem/_structs.py',
          'asphaltdem/contact.py', 'asphaltdem/fixture.py', 'asphaltdem/integrator.py',
          'asphaltdem/material.py', 'asphaltdem/world.py'),
    py_install_config,
    subdir : 'asphaltdem')
endif
