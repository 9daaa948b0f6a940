project('asphaltdem', 'c',
  version : '0.1.0',
  license : 'BSD-3-Clause',
  meson_version : '>= 1.0.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=release',
                     'b_ndebug=if-release', 'default_library=both'])

cc = meson.get_compiler('c')
ver = meson.project_version().split('.')
adem_major = ver[0]

add_project_arguments(cc.get_supported_arguments(['-D_POSIX_C_SOURCE=200809L', '-fno-math-errno', '-fno-trapping-math', '-ffp-contract=off',
  '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes', '-Wno-unknown-pragmas']),
  language : 'c')

m_dep = cc.find_library('m', required : false)
omp_dep = dependency('openmp', required : get_option('openmp'))
sundials_dep = dependency('SUNDIALS', method : 'cmake',
  modules : ['SUNDIALS::cvodes', 'SUNDIALS::nvecserial', 'SUNDIALS::sunlinsoldense',
             'SUNDIALS::sunmatrixdense'])
hdf5_dep = dependency('hdf5-serial', required : false)
if not hdf5_dep.found()
  hdf5_dep = dependency('hdf5', language : 'c')
endif

if get_option('fuzz')
  # libFuzzer targets of the readers (tests/fuzz): the library is instrumented for coverage
  # here, the targets link libFuzzer's main
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs CC=clang (libFuzzer)')
  endif
  add_project_arguments('-fsanitize=fuzzer-no-link', language : 'c')
endif

inc = include_directories('include', 'lib')
pub_inc = include_directories('include')

subdir('include')
subdir('lib')
subdir('bindings/python')

asphaltdem_dep = declare_dependency(
  link_with : adem_lib.get_shared_lib(),
  include_directories : pub_inc,
  dependencies : [m_dep, omp_dep])
meson.override_dependency('asphaltdem', asphaltdem_dep)

pkg = import('pkgconfig')
pkg.generate(adem_lib.get_shared_lib(),
  name : 'asphaltdem',
  description : 'Discrete-element simulation of asphalt mixtures',
  subdirs : [],
  requires_private : ['hdf5-serial'])

if get_option('examples')
  subdir('examples')
endif
if get_option('tests')
  subdir('tests')
endif
if get_option('fuzz')
  subdir('tests/fuzz')
endif
