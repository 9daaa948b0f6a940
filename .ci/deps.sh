#!/usr/bin/env bash
# Installs the Debian 12 packages libasphaltdem needs to build, test and run its examples.
# Run as root (or with sudo). Skips apt when everything is already present.
set -euo pipefail
pkgs=(build-essential pkg-config meson ninja-build cmake libsundials-dev libhdf5-dev check
      python3 python3-numpy python3-pytest python3-h5py python3-matplotlib
      python3-venv python3-setuptools python3-wheel)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#pkgs[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "deps: missing ${missing[*]}; run as root (sudo bash $0)" >&2
  exit 1
fi
echo "deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
