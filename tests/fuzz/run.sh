#!/bin/sh
# Runs one fuzz target from its seeds and sorts the crashes it found:
#   run.sh FUZZER MAKE_SEEDS SEED_ROOT SEED_SUBDIR CORPUS MAX_LEN RUNS [libFuzzer options...]
# The seeds are written once (MAKE_SEEDS SEED_ROOT); new inputs go to CORPUS (kept between
# runs, so that a later run starts where this one stopped), crash inputs to CORPUS.crashes/.
# With -fork=1 -ignore_crashes=1 (the byte-level HDF5 targets) the run goes on after a crash.
# Each crash input (an out-of-memory one too) is run again and sorted by where it failed:
# inside Debian's libhdf5 (the first frame of the report that is not a sanitizer interceptor
# or libc lies in libhdf5: counted and listed, reported separately) or in the library and its
# fuzz target (a sanitizer report in our code, a failed invariant, a hang): the exit status is
# nonzero when there is one of those. Inputs that do not fail alone are run again together;
# slow inputs (over 10 s) are listed, not counted as failures.
set -eu
fuzzer=$1 make_seeds=$2 root=$3 sub=$4 corpus=$5 max_len=$6 runs=$7
shift 7
[ -d "$root/$sub" ] || "$make_seeds" "$root"
mkdir -p "$corpus" "$corpus.crashes"
# (allocator_may_return_null: an allocation larger than memory returns NULL, as malloc does
# without ASan, instead of stopping the run: libhdf5 asks for terabytes on some damaged files)
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:allocator_may_return_null=1}
UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(cd "$(dirname "$0")" && pwd)/lsan.supp:print_suppressions=1}
# the inputs are written to files: a RAM folder when there is one
[ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ] && TMPDIR=/dev/shm
ADEM_FUZZ_SEEDS=$root # the good files of the structure-aware targets
export ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS TMPDIR ADEM_FUZZ_SEEDS
rc=0
"$fuzzer" -runs="$runs" -seed=1 -max_len="$max_len" -rss_limit_mb=4096 -timeout=30 \
    -print_final_stats=1 -artifact_prefix="$corpus.crashes/" "$@" "$corpus" "$root/$sub" || rc=$?
hdf5=0 ours=0 slow=0 lost=""
# where a crash input fails, run again alone with the campaign's limits: ours, hdf5 or none
# (the first frame of the report that is not a sanitizer's, libc's or libFuzzer's; calls of
# memcpy and friends from the library are instrumented (__asan_memcpy), so that the
# interceptor frames __interceptor_* come from uninstrumented code: libhdf5, libc)
classify() {
    out=$("$fuzzer" -runs=1 -rss_limit_mb=4096 -timeout=30 "$@" 2>&1 || true)
    top=$(printf '%s\n' "$out" | grep -E '^ +#[0-9]+ 0x' |
          grep -vE '__interceptor_|__asan|__sanitizer|__ubsan|__lsan| in (malloc|calloc|realloc|free) |libc\.so|/string/|sysdeps|ScopedReport|fuzzer::' |
          head -n 1)
    if printf '%s\n' "$out" | grep -q "invariant '"; then
        where=ours
    elif printf '%s\n' "$out" | grep -qE 'runtime error:'; then
        where=ours # (UBSan instruments our code only)
    elif printf '%s\n' "$top" | grep -q libhdf5; then
        where=hdf5
    elif [ -z "$top" ]; then
        where=none
    else
        where=ours
    fi
}
for f in "$corpus.crashes"/*; do
    [ -f "$f" ] || continue
    case $(basename "$f") in
    timeout-*) ours=$((ours + 1)); echo "fuzz: OURS (hang over 30 s): $f"; continue ;;
    slow-unit-*) slow=$((slow + 1)); echo "fuzz: slow input (over 10 s, not a failure): $f"; continue ;;
    esac
    classify "$f"
    case $where in
    hdf5) hdf5=$((hdf5 + 1)); echo "fuzz: inside libhdf5: $f:$top" ;;
    ours) ours=$((ours + 1)); echo "fuzz: OURS: $f"; printf '%s\n' "$out" | grep -E "ERROR|runtime error|invariant|^ +#[0-9]+ 0x" | head -n 12 ;;
    none) lost="$lost $f" ;;
    esac
done
# Those that do not fail alone failed after other inputs in the same process (libhdf5 keeps
# state between files: its metadata cache, free lists): run together, the first that fails
# is sorted as above; the others are counted as not reproduced.
if [ -n "$lost" ]; then
    n=$(echo $lost | wc -w)
    # shellcheck disable=SC2086
    classify $lost
    last=$(printf '%s\n' "$out" | grep '^Running: ' | tail -n 1 | sed 's/^Running: //')
    case $where in
    hdf5) hdf5=$((hdf5 + 1)); n=$((n - 1)); echo "fuzz: inside libhdf5 (after the other inputs that did not fail alone): $last:$top" ;;
    ours) ours=$((ours + 1)); n=$((n - 1)); echo "fuzz: OURS (after the other inputs that did not fail alone): $last"; printf '%s\n' "$out" | grep -E "ERROR|runtime error|invariant|^ +#[0-9]+ 0x" | head -n 12 ;;
    esac
    echo "fuzz: $n crash inputs that do not fail when run again, alone or together:$lost"
fi
echo "fuzz: $(basename "$fuzzer"): crashes inside libhdf5: $hdf5, in the library: $ours, not reproduced: ${n:-0}, slow inputs: $slow (fuzzer exit $rc)"
[ "$ours" -eq 0 ] || exit 1
# without -ignore_crashes the fuzzer stops at a crash: its status then says so
case " $* " in *" -ignore_crashes=1 "*) exit 0 ;; esac
[ "$rc" -eq 0 ] || [ "$hdf5" -gt 0 ]
