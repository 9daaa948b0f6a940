#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and runs the virtual wheel tracking test
# on its default (the central section of the AC13 slab). Extra arguments go to
# adem-wheel-tracking (--help lists them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/.ci/deps.sh"
bash "$root/.ci/build.sh"
# OpenMP threads that sleep while they wait: the wheel's steps fork a team per step, and
# spinning threads on cores that other jobs share made a pass 20 times slower (240 s instead of
# 12 s on a loaded 2-core host; not compared on an idle host). Set it to override.
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
exec "${BUILD:-$root/build}/examples/adem-wheel-tracking" "$@"
