# Python bindings (bindings/python/asphaltdem, ctypes) tested with pytest against the shared
# library of this build. Skipped (not configured) when /usr/bin/python3 is absent; numpy and
# pytest must be importable by it (Debian: python3-numpy, python3-pytest).
py = find_program('/usr/bin/python3', required : false)
# An ASan build (build-asan): the interpreter is not built with AddressSanitizer, so its
# runtime is loaded first (LD_PRELOAD), as a library built with it needs; the interpreter's
# own allocations that it keeps to the end are not leaks of ours (detect_leaks=0); a UBSan
# report stops the test.
py_san_env = []
if get_option('b_sanitize').contains('address')
  asan_rt = run_command(cc.cmd_array() + ['-print-file-name=' + (cc.get_id() == 'clang' ?
                        'libclang_rt.asan-x86_64.so' : 'libasan.so')],
                        check : false).stdout().strip()
  if fs.is_absolute(asan_rt) and fs.exists(asan_rt)
    py_san_env = ['LD_PRELOAD=' + asan_rt, 'ASAN_OPTIONS=detect_leaks=0:abort_on_error=1',
                  'UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1']
  endif
endif
if py.found()
  test('python', py,
    args : ['-m', 'pytest', '-q', meson.current_source_dir()],
    env : ['ASPHALTDEM_LIBRARY=' + adem_lib.get_shared_lib().full_path(), 'OMP_WAIT_POLICY=PASSIVE',
           'PYTHONPATH=' + meson.project_source_root() / 'bindings' / 'python',
           # test_install_list.py reads meson-info
           'ADEM_BUILD_ROOT=' + meson.project_build_root(),
           # keep the source tree free of __pycache__ folders
           'PYTHONDONTWRITEBYTECODE=1'] + py_san_env,
    suite : 'python',
    timeout : 300,
    depends : adem_lib.get_shared_lib())
endif

# ParaView loads the XDMF of a snapshot series (3 time steps, the points and cells of each
# grid: paraview) and of a specimen file (pebbles and mastic balls with their radii:
# paraview-specimen); their own suite, not in the default run: meson test -C build --suite
# paraview. Exit 77 (skip) without pvpython/pvbatch.
if py.found()
  foreach t : [['paraview', 'paraview_snapshot.py'], ['paraview-specimen', 'paraview_specimen.py']]
    test(t[0], py,
      args : [meson.current_source_dir() / t[1]],
      env : ['ASPHALTDEM_LIBRARY=' + adem_lib.get_shared_lib().full_path(),
             'OMP_WAIT_POLICY=PASSIVE',
             'PYTHONPATH=' + meson.project_source_root() / 'bindings' / 'python',
             'PYTHONDONTWRITEBYTECODE=1'],
      suite : 'paraview',
      timeout : 300,
      depends : adem_lib.get_shared_lib())
  endforeach
endif
