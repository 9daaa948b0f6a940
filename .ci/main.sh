#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and runs the virtual wheel tracking test
# on its default (the central section of the AC13 slab). Extra arguments go to
# adem-wheel-tracking (--help lists them).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/.ci/deps.sh"
bash "$root/.ci/build.sh"
exec "${BUILD:-$root/build}/examples/adem-wheel-tracking" "$@"
