conf = configuration_data()
conf.set('MAJOR', ver[0])
conf.set('MINOR', ver[1])
conf.set('PATCH', ver[2])
conf.set('VERSION', meson.project_version())
version_h = configure_file(input : 'version.h.in', output : 'version.h',
  configuration : conf, install : true, install_dir : get_option('includedir') / 'asphaltdem')

# One entry per public header; tests/headers compiles each alone with -pedantic.
public_headers = ['asphaltdem.h', 'base.h', 'world.h', 'contact.h', 'fixture.h',
                  'integrator.h', 'material.h', 'specimen.h', 'experiment.h',
                  'wheel_tracking.h', 'io.h']
install_headers(public_headers, subdir : 'asphaltdem')
