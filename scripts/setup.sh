#!/usr/bin/env bash
# Installs the Debian 12 packages ecodrive needs (only those missing), then configures
# and builds it into build/. Safe to run again: it only does what is not done yet.
# Usage: scripts/setup.sh [BUILD_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}

packages=(build-essential cmake pkg-config libtorch-dev coinor-libipopt-dev libeigen3-dev
  libyaml-cpp-dev libgtest-dev libcli11-dev libbenchmark-dev libblas-dev libopenblas0-pthread
  python3-matplotlib python3-torch openmpi-bin libopenmpi-dev python3-dev python3-numpy python3-pytest
  pybind11-dev python3-pybind11 sumo)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "ecodrive setup: installing ${missing[*]}"
  sudo=""
  [[ $(id -u) -ne 0 ]] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)"
echo "ecodrive setup: built $build/bin/ecodrive and the Python package $build/python/ecodrive"
