# meson test -C BUILD --suite install (not in the default run: the default test setup of the
# top-level meson.build excludes the suite; each test builds the library again, 1-3 minutes on
# two cores). install: a --prefix install in a temporary folder used from the prefix alone
# (README's C program, static link, README's Python snippet, the installed examples, pip in a
# venv); subproject: tests/install/subproject with this tree as its subproject.
inst_py = find_program('/usr/bin/python3', required : false)
if inst_py.found()
  inst_env = ['MESON=' + find_program('meson').full_path(),
              'NINJA=' + find_program('ninja').full_path()]
  test('install', inst_py,
    args : [files('install_test.py'), 'install', meson.project_source_root()] + cc.cmd_array(),
    env : inst_env, suite : 'install', timeout : 1800, is_parallel : false)
  test('subproject', inst_py,
    args : [files('install_test.py'), 'subproject', meson.project_source_root()],
    env : inst_env, suite : 'install', timeout : 1200, is_parallel : false)
endif
