# A project of one's own that builds libasphaltdem as a subproject (tests/install: meson test
# --suite install copies this folder, links the source tree as subprojects/asphaltdem and
# builds it with --wrap-mode=forcefallback, so that an installed copy is not picked instead).
project('adem-subproject-user', 'c', default_options : ['c_std=c11', 'warning_level=2'])
adem_dep = dependency('asphaltdem', fallback : ['asphaltdem', 'asphaltdem_dep'],
  default_options : ['tests=false', 'examples=false'])
fall = executable('free-fall', 'main.c', dependencies : adem_dep)
test('free-fall', fall)
