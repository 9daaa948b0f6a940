# Each module folder appends its sources to adem_sources.
adem_sources = []
foreach m : ['core', 'world', 'broadphase', 'contact', 'integrate', 'fixture', 'material',
             'specimen', 'io', 'analysis']
  subdir(m)
endforeach

adem_lib = both_libraries('asphaltdem', adem_sources, version_h,
  include_directories : inc,
  c_args : ['-DADEM_BUILDING_SHARED'] + adem_san_args,
  gnu_symbol_visibility : 'hidden',
  dependencies : [m_dep, omp_dep, sundials_dep, hdf5_dep],
  version : meson.project_version(),
  soversion : adem_major,
  install : true)
