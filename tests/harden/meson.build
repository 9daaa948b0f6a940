# Hardening (issue 15): the reported bad inputs, each reproduced and now refused
# (test_harden.c), and the table-driven bad input over every public function
# (test_badinput.c, its rows in badinput_probes.h). The list of public functions is generated
# from the headers, so that a function without a row fails the badinput suite.
harden_headers = []
foreach h : public_headers
  harden_headers += files('../../include/asphaltdem/' + h)
endforeach
public_functions_h = custom_target('public-functions',
  output : 'public_functions.h',
  input : files('../headers/check_header.sh'),
  depend_files : harden_headers,
  command : [find_program('sh'), '@INPUT@', '--functions',
             meson.project_source_root() / 'include', '@OUTPUT@'])
test_sources += files('test_harden.c', 'test_badinput.c') + [public_functions_h]
check_suites += [['harden', 'unit', 60], ['badinput', 'unit', 600]]
