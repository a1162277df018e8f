#!/usr/bin/env bash
# Installs the Debian packages cubefsi needs (only those missing), then
# configures and builds into build/. Idempotent: fast when all is in place.
#   scripts/setup.sh            Release build in build/
#   CUBEFSI_BUILD=dir scripts/setup.sh   another build folder
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"

packages=(g++ make cmake libopenmpi-dev openmpi-bin libhdf5-openmpi-dev libmetis-dev
          libeigen3-dev libyaml-cpp-dev catch2 python3-numpy python3-h5py python3-matplotlib libxdmf-dev)
# More for the caller (scripts/test.sh adds ParaView for its test).
read -r -a extra <<<"${CUBEFSI_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    sudo="sudo"
  fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [ ! -f "$CUBEFSI_BUILD/CMakeCache.txt" ]; then
  cmake -S "$CUBEFSI_ROOT" -B "$CUBEFSI_BUILD" -DCMAKE_BUILD_TYPE=Release
fi
cmake --build "$CUBEFSI_BUILD" -j "$(nproc)"
