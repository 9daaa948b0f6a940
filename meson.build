project('asphaltdem', 'c',
  version : '0.1.0',
  license : 'BSD-3-Clause',
  meson_version : '>= 1.0.0',
  default_options : ['c_std=c11', 'warning_level=2', 'buildtype=release',
                     'b_ndebug=if-release', 'default_library=both'])

cc = meson.get_compiler('c')
fs = import('fs')
ver = meson.project_version().split('.')
adem_major = ver[0]

add_project_arguments(cc.get_supported_arguments(['-D_POSIX_C_SOURCE=200809L', '-fno-math-errno', '-fno-trapping-math', '-ffp-contract=off',
  '-Wshadow', '-Wstrict-prototypes', '-Wmissing-prototypes', '-Wno-unknown-pragmas']),
  language : 'c')

# gcc's -fsanitize=undefined leaves out float-cast-overflow, which clang's has (a NaN or an
# out-of-range double cast to an integer is undefined behaviour): the library is checked for
# it in both (c_args of the library: b_sanitize cannot name it)
adem_san_args = []
if get_option('b_sanitize').contains('undefined')
  adem_san_args = cc.get_supported_arguments('-fsanitize=float-cast-overflow')
endif

m_dep = cc.find_library('m', required : false)
omp_dep = dependency('openmp', required : get_option('openmp'))
sundials_libs = ['cvodes', 'nvecserial', 'sunlinsoldense', 'sunmatrixdense']
sundials_modules = []
foreach l : sundials_libs
  sundials_modules += 'SUNDIALS::' + l
endforeach
sundials_dep = dependency('SUNDIALS', method : 'cmake', modules : sundials_modules)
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
  # (as c_args of the library and of the targets: add_project_arguments would have meson warn
  # that b_sanitize should be used, which cannot name it)
  adem_san_args += ['-fsanitize=fuzzer-no-link']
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

# pkg-config: -lasphaltdem, and for static linking (pkg-config --static) what the library needs,
# as flags and .pc names only: hdf5 through Requires.private, the sundials libraries as -l
# flags (Debian's libsundials-dev has no .pc file), libm and OpenMP. (Given the library
# object, pkg.generate would write the sundials libraries as absolute .so paths.) A program
# linked against a prefix outside the loader's path needs an rpath: README, "Installing".
pkg = import('pkgconfig')
pkg_libs_private = []
foreach l : sundials_libs
  pkg_libs_private += '-lsundials_' + l
endforeach
pkg_requires_private = []
if hdf5_dep.type_name() == 'pkgconfig'
  pkg_requires_private += hdf5_dep.name()
else
  pkg_libs_private += hdf5_dep
endif
pkg.generate(
  name : 'asphaltdem',
  filebase : 'asphaltdem',
  description : 'Discrete-element simulation of asphalt mixtures',
  libraries : ['-L${libdir}', '-lasphaltdem'],
  libraries_private : pkg_libs_private + [m_dep, omp_dep],
  requires_private : pkg_requires_private)

if get_option('examples') or get_option('tests')
  subdir('examples/common')
endif
if get_option('examples')
  subdir('examples')
endif
if get_option('tests')
  subdir('tests')
  # plain `meson test` leaves out the suite install (a fresh build and install each,
  # minutes): meson test --suite install runs it (.ci/run does)
  add_test_setup('default', is_default : true, exclude_suites : ['install'])
endif
if get_option('fuzz')
  subdir('tests/fuzz')
endif
