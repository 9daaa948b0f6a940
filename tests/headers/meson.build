# Every public header compiles on its own with -std=c11 -pedantic -Werror (STYLE.md,
# HEADERS), against the source include folder and the generated version.h in the build
# folder; and every header of include/asphaltdem/ is in the public_headers list.
hdr_sh = find_program('sh')
hdr_script = files('check_header.sh')
hdr_src = meson.project_source_root() / 'include'
hdr_bld = meson.project_build_root() / 'include'
foreach h : public_headers
  test('header-' + h.split('.')[0], hdr_sh,
       args : [hdr_script, hdr_src, hdr_bld, h] + cc.cmd_array(),
       suite : 'unit', timeout : 60)
endforeach
test('headers-listed', hdr_sh, args : [hdr_script, '--listed', hdr_src] + public_headers,
     suite : 'unit', timeout : 30)
