#!/usr/bin/env bash
# compare_lammps.sh: LAMMPS and adem-bench on the same peer scene, in one invocation.
#
#   tests/bench/compare_lammps.sh --scene settle|dense --n 10000|100000 --threads 1|2
#                                 [--steps S] [--reps R] [--bench PATH] [--peers DIR] [--work DIR]
#
# What it does
#   1. converts shared/peers/inputs/{A,B}_N.xyz into a LAMMPS data file with the peers'
#      xyz2data.py and builds the -var arguments with their lmpvars.py (both run in place from
#      the peers folder, read-only; data and logs go to a temporary WORK dir);
#   2. runs bench_lammps.lmp: `lmp` on 1 rank for --threads 1, `mpirun -np T --bind-to core lmp`
#      otherwise (as the peers' run_all.sh does), and parses its "Loop time of" line and final
#      thermo values with the peers' summarize.py parser;
#   3. runs adem-bench with the same scene, N, steps and thread count (OpenMP threads, bound to
#      cores unless OMP_PROC_BIND / OMP_PLACES are set);
#   4. prints both result lines and the ratios: speed (adem / LAMMPS), relative difference of
#      KE_trans and KE_rot, mean_z difference, Z difference, and the README tolerances; and the
#      CPU use of each best run (LAMMPS's "% CPU use", adem-bench's cpu_seconds): below ~90 %
#      something else ran on the machine and the wall-clock ratio is not to be trusted (with
#      1 thread it also prints the ratio of CPU times, which contention disturbs less).
#   With --reps R both codes run R times, alternating (LAMMPS, adem, LAMMPS, adem, ...), and
#   the best (shortest) loop time of each is compared: the machine is shared and noisy.
#
# Defaults: steps as the peers (settle 20000 / 3000, dense 5000 / 1000 for 10k / 100k);
#   --bench: $ADEM_BENCH, else the first of /tmp/b-bench/tests/bench/adem-bench and
#   build*/tests/bench/adem-bench under the source tree; --peers: ../shared/peers beside the
#   source tree; --work: a fresh mktemp dir (kept; its path is printed).
# Needs: python3, lmp (Debian package lammps), mpirun (openmpi-bin) for --threads > 1.
set -euo pipefail

HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
SRC=$(cd "$HERE/../.." && pwd)
SCENE=settle N=10000 THREADS=1 STEPS="" REPS=1
BENCH=${ADEM_BENCH:-}
PEERS=$(cd "$SRC/.." && pwd)/shared/peers
WORK=""

usage() { sed -n '2,4p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case $1 in
    --scene) SCENE=$2; shift 2 ;;
    --n) N=$2; shift 2 ;;
    --threads) THREADS=$2; shift 2 ;;
    --steps) STEPS=$2; shift 2 ;;
    --reps) REPS=$2; shift 2 ;;
    --bench) BENCH=$2; shift 2 ;;
    --peers) PEERS=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    -h|--help) usage ;;
    *) echo "unknown argument $1" >&2; usage ;;
  esac
done
case $SCENE in
  settle|A) SCENE=settle L=A ;;
  dense|B) SCENE=dense L=B ;;
  *) echo "--scene must be settle or dense" >&2; exit 2 ;;
esac
if [ -z "$STEPS" ]; then
  case $L$N in A100000) STEPS=3000 ;; A*) STEPS=20000 ;; B100000) STEPS=1000 ;; *) STEPS=5000 ;; esac
fi
if [ -z "$BENCH" ]; then
  for c in /tmp/b-bench/tests/bench/adem-bench "$SRC"/build*/tests/bench/adem-bench; do
    [ -x "$c" ] && { BENCH=$c; break; }
  done
fi
[ -n "$BENCH" ] && [ -x "$BENCH" ] || { echo "adem-bench not found: build it (meson setup /tmp/b-bench $SRC && ninja -C /tmp/b-bench) or pass --bench" >&2; exit 1; }
XYZ=$PEERS/inputs/${L}_$N.xyz
[ -f "$XYZ" ] || { echo "no input $XYZ" >&2; exit 1; }
command -v lmp >/dev/null || { echo "lmp (LAMMPS) not installed" >&2; exit 1; }
if [ "$THREADS" != 1 ]; then command -v mpirun >/dev/null || { echo "mpirun not installed" >&2; exit 1; }; fi
[ -n "$WORK" ] || WORK=$(mktemp -d /tmp/adem-cmp.XXXXXX)
mkdir -p "$WORK"
export PYTHONDONTWRITEBYTECODE=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMP_PROC_BIND=${OMP_PROC_BIND:-true} OMP_PLACES=${OMP_PLACES:-cores}

# ---- inputs (the peers' own converters, run from their folder) ----
[ -f "$WORK/${L}_$N.data" ] || python3 "$PEERS/xyz2data.py" "$XYZ" "$WORK"
VARS=$(cd "$PEERS" && python3 lmpvars.py "$L" "$N" "$WORK" "$STEPS")

run_lammps() {  # rep; appends the log path to LOGS
  local log="$WORK/lammps_${L}_${N}_np${THREADS}_r$1.log"
  # shellcheck disable=SC2086
  if [ "$THREADS" = 1 ]; then
    OMP_NUM_THREADS=1 lmp -nocite -log none $VARS -in "$PEERS/bench_lammps.lmp" > "$log" 2>&1
  else
    OMP_NUM_THREADS=1 mpirun -np "$THREADS" --bind-to core lmp -nocite -log none $VARS \
      -in "$PEERS/bench_lammps.lmp" > "$log" 2>&1
  fi || { echo "LAMMPS failed, see $log" >&2; tail -5 "$log" >&2; exit 1; }
  LOGS+=("$log")
}

echo "# compare_lammps: scene=$SCENE n=$N steps=$STEPS threads=$THREADS reps=$REPS work=$WORK"
echo "# machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
LOGS=() ADEM_LINES="$WORK/adem_${L}_${N}_t${THREADS}.txt"
: > "$ADEM_LINES"
for rep in $(seq 1 "$REPS"); do
  run_lammps "$rep"
  "$BENCH" --scene "$SCENE" --n "$N" --steps "$STEPS" --threads "$THREADS" \
    --inputs "$PEERS/inputs" --quiet >> "$ADEM_LINES" 2> "$WORK/adem_stderr_r$rep.txt" ||
    { echo "adem-bench failed:" >&2; cat "$WORK/adem_stderr_r$rep.txt" >&2; exit 1; }
done

# ---- parse (LAMMPS logs with the peers' summarize.parse) and compare ----
PEERS="$PEERS" THREADS="$THREADS" WORK="$WORK" python3 - "$ADEM_LINES" "$SCENE" "${LOGS[@]}" <<'EOF'
import os, re, sys
sys.path.insert(0, os.environ["PEERS"])
import summarize

adem_file, scene, logs = sys.argv[1], sys.argv[2], sys.argv[3:]
lmp = [summarize.parse(p) for p in logs]
if any(r is None or "ket" not in r for r in lmp):
    sys.exit("could not parse a LAMMPS log: %s" % logs)
ad = []
for line in open(adem_file):
    kv = dict(w.split("=", 1) for w in line.split())
    ad.append(kv)
threads = int(os.environ["THREADS"])
# CPU use of each run (a 1-thread run under contention shows < 100 %): LAMMPS's "% CPU use"
# line (average over ranks), adem-bench's "cpu_seconds=" line on stderr
for i, r in enumerate(lmp):
    m = re.search(r"^([0-9.]+)% CPU use", open(logs[i], errors="replace").read(), re.M)
    r["cpu"] = float(m.group(1)) / 100 if m else float("nan")
for i, a in enumerate(ad):
    m = re.search(r"cpu_seconds=([0-9.eE+-]+)", open(os.path.join(os.environ["WORK"], "adem_stderr_r%d.txt" % (i + 1))).read())
    a_cpu = float(m.group(1)) if m else float("nan")
    a["_cpu"] = a_cpu / float(a["seconds"]) / threads
if len(ad) != len(lmp):
    sys.exit("adem-bench printed %d lines for %d runs" % (len(ad), len(lmp)))
bl = min(lmp, key=lambda r: r["loop"])
ba = min(ad, key=lambda r: float(r["seconds"]))
n, steps = bl["N"], bl["steps"]
lmp_ps = n * steps / bl["loop"]
ad_ps = float(ba["particle_steps_per_s"])
for i, (r, a) in enumerate(zip(lmp, ad)):
    if len(lmp) > 1:
        print("# rep %d: lammps %.3f s (cpu use %.0f%%), adem %s s (cpu use %.0f%%)"
              % (i + 1, r["loop"], 100 * r["cpu"], a["seconds"], 100 * a["_cpu"]))
print("lammps: scene=%s n=%d steps=%d threads=%d seconds=%.4f particle_steps_per_s=%.5e "
      "contacts_per_particle=%.4f ke=%.8g ke_rot=%.8g mean_z=%.10g"
      % (scene, n, steps, bl["np"], bl["loop"], lmp_ps, bl["zc"], bl["ket"], bl["ker"], bl["zavg"]))
print("adem:   " + " ".join("%s=%s" % kv for kv in ba.items() if not kv[0].startswith("_")))
ke, ker, mz, zc = (float(ba[k]) for k in ("ke", "ke_rot", "mean_z", "contacts_per_particle"))
tol = 0.005 if scene == "settle" else 0.01
dke = (ke - bl["ket"]) / bl["ket"]
print("ratio:  speed=%.3f (adem %.2f vs lammps %.2f Mpstep/s)  ke_rel=%+.4f%% (tolerance %.1f%%: %s)  "
      "ke_rot_rel=%+.2f%%  mean_z_diff=%+.3e m (%+.2e rel)  Z_diff=%+.4f"
      % (ad_ps / lmp_ps, ad_ps / 1e6, lmp_ps / 1e6, 100 * dke, 100 * tol,
         "ok" if abs(dke) <= tol else "OUT", 100 * (ker - bl["ker"]) / bl["ker"],
         mz - bl["zavg"], (mz - bl["zavg"]) / bl["zavg"], zc - bl["zc"]))
# with contention the wall-clock ratio is unreliable; the CPU-time ratio (1 thread) is steadier
print("cpu:    best runs used %.0f%% (lammps) and %.0f%% (adem) of %d core(s)%s"
      % (100 * bl["cpu"], 100 * ba["_cpu"], threads,
         "; cpu-time speed ratio %.3f" % (bl["loop"] * bl["cpu"] / (float(ba["seconds"]) * ba["_cpu"]))
         if threads == 1 else ""))
if min(bl["cpu"], ba["_cpu"]) < 0.9:
    print("# WARNING: other load on the machine (cpu use < 90 %): timings are not reliable, rerun")
EOF
