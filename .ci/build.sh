#!/usr/bin/env bash
# Configures (once) and builds libasphaltdem in BUILD (default: build/ in the repository).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD:-$root/build}
if [ ! -f "$build/build.ninja" ]; then
  meson setup "$build" "$root" ${MESON_ARGS:-}
fi
ninja -C "$build"
