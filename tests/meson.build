# Check test suites. Each tests/<area>/meson.build appends
#   test_sources += files('test_<module>.c')
#   check_suites += [['<module>', '<group>', <timeout s>]]   # group: unit|validation|stress
# where test_<module>.c exports `Suite *<module>_suite(void)`. One runner runs them all;
# meson runs each suite as its own test (`meson test --suite unit`, ...).
check_dep = dependency('check')
test_sources = []
check_suites = []
fs = import('fs')
foreach area : ['core', 'world', 'contact', 'integrate', 'fixture', 'material', 'specimen',
             'analysis', 'io', 'harden', 'stress']
  if fs.exists(area / 'meson.build') and fs.exists(area / ('test_' + area + '.c'))
    subdir(area)
  endif
endforeach

decls = ''
table = ''
foreach s : check_suites
  decls += 'Suite *@0@_suite(void);\n'.format(s[0])
  table += '    {"@0@", @0@_suite},\n'.format(s[0])
endforeach
suites_conf = configuration_data()
suites_conf.set('DECLS', decls)
suites_conf.set('TABLE', table)
suites_h = configure_file(input : 'suites.h.in', output : 'suites.h', configuration : suites_conf)

test_runner = executable('adem-tests', ['runner.c', 'testutil.c', suites_h] + test_sources,
  include_directories : [inc, include_directories('.')],
  link_with : adem_lib.get_static_lib(),
  dependencies : [check_dep, m_dep, omp_dep, sundials_dep, hdf5_dep])

foreach s : check_suites
  test(s[0], test_runner, args : [s[0]], suite : s[1], timeout : s[2],
       # passive waiting: meson runs two suites at once on two cores, and spinning OpenMP
       # threads of one suite would starve the other's (times out under ASan)
       env : ['CK_DEFAULT_TIMEOUT=' + s[2].to_string(), 'OMP_WAIT_POLICY=PASSIVE',
              'ADEM_SOURCE_ROOT=' + meson.project_source_root()])
endforeach

if fs.exists('headers/meson.build')
  subdir('headers')
endif
if fs.exists('python/meson.build')
  subdir('python')
endif
subdir('install')
if fs.exists('bench/meson.build')
  subdir('bench')
endif

# The example and benchmark programs' command lines (tests/python/example_cli.py): --help at
# once, a bad number, an unknown option, a missing value; suite python.
cli_py = find_program('/usr/bin/python3', required : false)
if cli_py.found()
  cli_specs = [[adem_bench, '--n=1e3x'], [bench_creep, '--duration=nan'],
               [bench_io, '--n=-5'], [bench_wheel, '--passes=2.5'],
               [bench_plane, '--threads=x'], [bench_specimen, '--seed=x'],
               [host_probe, '--threads=0'], [bench_creep_transfer, '--scale=x']]
  if get_option('examples')
    cli_specs += [[settle_exe, '--n=12x'], [creep_exe, '--lambda=abc'],
                  [wheel_exe, '--passes=1.5'], [custom_exe, '--load=x']]
  endif
  cli_args = [meson.current_source_dir() / 'python' / 'example_cli.py']
  cli_deps = []
  foreach c : cli_specs
    cli_args += c[0].full_path() + '=' + c[1]
    cli_deps += c[0]
  endforeach
  test('example-cli', cli_py, args : cli_args, depends : cli_deps, suite : 'python',
       timeout : 120, env : ['PYTHONDONTWRITEBYTECODE=1'])
endif
