#!/usr/bin/env bash
# The main job: installs the dependencies, builds, and runs the main example on its
# embedded default scene. Extra arguments go to the example.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/.ci/deps.sh"
bash "$root/.ci/build.sh"
exec "${BUILD:-$root/build}/examples/adem-settle" "$@"
