#!/usr/bin/env bash
# scaling.sh: thread scaling of adem-bench measured against what this machine's cores can give.
#
#   tests/bench/scaling.sh --scene settle|dense --n 10000|100000 [--steps S] [--reps R]
#                          [--threads T] [--bench PATH]
#
# On a shared or mixed host (cloud vCPUs on busy cores, performance and efficiency cores) the
# cores are not equally fast, and "T threads / 1 thread" depends on which core the single
# thread got. This script measures, alternating R times:
#   - one thread pinned to each CPU k in turn (taskset -c k): rate r_k;
#   - T threads (default: all CPUs), bound to the cores as adem-bench does: rate R_T.
# and prints, from the best run of each:
#   speedup  = R_T / max_k r_k            (against the fastest single core)
#   capacity = sum_k r_k / max_k r_k      (what perfect balance on these cores would give)
#   efficiency = speedup / capacity
# The runs here are seconds apart; where the host's speed drifts faster than that, use
# `adem-bench --interleave K` instead (the same figures from worlds that take turns in blocks
# of K steps within one run).
# Needs taskset (util-linux).
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
SCENE=settle N=10000 STEPS="" REPS=3 THREADS=$(nproc)
BENCH=${ADEM_BENCH:-}
usage() { sed -n '2,6p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --scene) SCENE=$2; shift 2 ;;
    --n) N=$2; shift 2 ;;
    --steps) STEPS=$2; shift 2 ;;
    --reps) REPS=$2; shift 2 ;;
    --threads) THREADS=$2; shift 2 ;;
    --bench) BENCH=$2; shift 2 ;;
    -h|--help) usage ;;
    *) echo "unknown argument $1" >&2; usage ;;
  esac
done
if [ -z "$BENCH" ]; then
  for b in /tmp/b-bench/tests/bench/adem-bench "$SRC"/build*/tests/bench/adem-bench; do
    if [ -x "$b" ]; then BENCH=$b; break; fi
  done
fi
[ -x "${BENCH:-}" ] || { echo "scaling.sh: adem-bench not found (build it, or --bench PATH)" >&2; exit 1; }
ARGS=(--scene "$SCENE" --n "$N")
[ -n "$STEPS" ] && ARGS+=(--steps "$STEPS")
NCPU=$(nproc)

rate() { # prints the particle_steps_per_s of one run
  "$@" 2>/dev/null | sed -n 's/.*particle_steps_per_s=\([0-9.e+]*\).*/\1/p'
}
best() { # best of a list of numbers
  printf '%s\n' "$@" | sort -g | tail -1
}
declare -A R1
RT=()
for rep in $(seq 1 "$REPS"); do
  for k in $(seq 0 $((NCPU - 1))); do
    R1[$k]="${R1[$k]:-} $(rate taskset -c "$k" "$BENCH" "${ARGS[@]}" --threads 1)"
  done
  RT+=("$(rate "$BENCH" "${ARGS[@]}" --threads "$THREADS")")
done
sum=0 top=0
for k in $(seq 0 $((NCPU - 1))); do
  # shellcheck disable=SC2086
  b=$(best ${R1[$k]})
  printf 'cpu %d, 1 thread: %.4g particle-steps/s (runs:%s)\n' "$k" "$b" "${R1[$k]}"
  sum=$(awk -v a="$sum" -v b="$b" 'BEGIN{print a + b}')
  top=$(awk -v a="$top" -v b="$b" 'BEGIN{print (b > a) ? b : a}')
done
bt=$(best "${RT[@]}")
printf '%d threads: %.4g particle-steps/s (runs: %s)\n' "$THREADS" "$bt" "${RT[*]}"
awk -v s="$SCENE" -v n="$N" -v t="$THREADS" -v bt="$bt" -v top="$top" -v sum="$sum" 'BEGIN{
  sp = bt / top; cap = sum / top;
  printf "scaling: scene=%s n=%s threads=%d speedup=%.3f capacity=%.3f efficiency=%.3f\n",
         s, n, t, sp, cap, sp / cap }'
