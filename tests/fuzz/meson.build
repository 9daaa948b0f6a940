# libFuzzer targets of the readers (tests/fuzz/README.md), built with -Dfuzz=true and CC=clang:
# the creep CSV reader, and the specimen and checkpoint HDF5 readers byte by byte and through
# the structure-aware HDF5 editor. `meson test --suite fuzz` runs each for a fixed number of
# executions from the seeds that make_seeds writes (not part of the default test run: the
# suite exists only in a fuzz build).
fuzz_common = static_library('adem-fuzz-common', 'fuzz_common.c', c_args : adem_san_args,
  include_directories : pub_inc, dependencies : [hdf5_dep])
fuzz_link = ['-fsanitize=fuzzer']
fuzz_deps = [m_dep, omp_dep, sundials_dep, hdf5_dep]
make_seeds = executable('adem-fuzz-make-seeds', 'make_seeds.c',
  include_directories : pub_inc, link_with : [fuzz_common, adem_lib.get_static_lib()],
  dependencies : fuzz_deps)
fuzz_run = files('run.sh')
fuzz_sh = find_program('sh')
# name, source, structure-aware, seed folder, -max_len, executions, libFuzzer options. The
# byte-level HDF5 targets run in fork mode for a fixed time, going on after a crash inside
# libhdf5 (which run.sh sorts out and counts apart); any crash of ours fails the test. The
# edit targets take edit scripts of any length from the start (-len_control=0: their seeds
# are a few bytes, and libFuzzer would otherwise let the length grow over ~1e5 executions).
# (the suite's budget: about a minute in all on 2 cores, tests/fuzz/README.md)
foreach t : [['csv', 'fuzz_csv.c', '0', 'csv', '4096', '100000', []],
             ['specimen', 'fuzz_specimen.c', '0', 'specimen', '200000', '100000000',
              ['-fork=1', '-ignore_crashes=1', '-max_total_time=10']],
             ['specimen-edit', 'fuzz_specimen.c', '1', 'specimen_edit', '256', '1000',
              ['-len_control=0']],
             ['checkpoint', 'fuzz_checkpoint.c', '0', 'checkpoint', '300000', '100000000',
              ['-fork=1', '-ignore_crashes=1', '-max_total_time=10']],
             ['checkpoint-edit', 'fuzz_checkpoint.c', '1', 'checkpoint_edit', '256', '1000',
              ['-len_control=0']]]
  exe = executable('adem-fuzz-' + t[0], t[1],
    c_args : ['-DFUZZ_STRUCTURE=' + t[2]] + adem_san_args,
    include_directories : inc,
    link_with : [fuzz_common, adem_lib.get_static_lib()],
    link_args : fuzz_link,
    dependencies : fuzz_deps)
  test('fuzz-' + t[0], fuzz_sh,
    args : [fuzz_run, exe, make_seeds, meson.current_build_dir() / 'seeds', t[3],
            meson.current_build_dir() / 'corpus-' + t[0], t[4], t[5]] + t[6],
    suite : 'fuzz', timeout : 600, is_parallel : false)
endforeach
