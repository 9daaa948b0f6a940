#!/bin/sh
# Runs one fuzz target for a fixed number of executions from its seeds:
#   run.sh FUZZER MAKE_SEEDS SEED_ROOT SEED_SUBDIR CORPUS MAX_LEN RUNS [libFuzzer options...]
# The seeds are written once (MAKE_SEEDS SEED_ROOT); new inputs go to CORPUS (kept between
# runs, so that a later run starts where this one stopped). Exits nonzero on a crash, a leak
# or a failed invariant, leaving the input as crash-* / leak-* in the current folder.
set -eu
fuzzer=$1 make_seeds=$2 root=$3 sub=$4 corpus=$5 max_len=$6 runs=$7
shift 7
[ -d "$root/$sub" ] || "$make_seeds" "$root"
mkdir -p "$corpus"
# (allocator_may_return_null: an allocation larger than memory returns NULL, as malloc does
# without ASan, instead of stopping the run: libhdf5 asks for terabytes on some damaged files)
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "$0")" && pwd)/lsan.supp:print_suppressions=1}
# the inputs are written to files: a RAM folder when there is one
[ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ] && TMPDIR=/dev/shm
ADEM_FUZZ_SEEDS=$root # the good files of the structure-aware targets
export ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS TMPDIR ADEM_FUZZ_SEEDS
exec "$fuzzer" -runs="$runs" -seed=1 -max_len="$max_len" -rss_limit_mb=4096 -timeout=30 \
    -print_final_stats=1 "$@" "$corpus" "$root/$sub"
