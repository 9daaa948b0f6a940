#!/usr/bin/env bash
# Installs the dependencies, builds and runs the default test suites (unit, validation,
# python and the header checks; not stress, not paraview). Extra arguments go to `meson test`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/.ci/deps.sh"
bash "$root/.ci/build.sh"
meson test -C "${BUILD:-$root/build}" --print-errorlogs --no-suite stress --no-suite paraview "$@"
