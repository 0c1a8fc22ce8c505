#!/usr/bin/env bash
# Installs blastgran's build dependencies from Debian packages (idempotent and quiet):
# only packages that are missing are installed.
set -euo pipefail
packages=(build-essential cmake libeigen3-dev libboost-dev libboost-program-options-dev libnanoflann-dev
          catch2 libfmt-dev libbenchmark-dev python3-matplotlib zlib1g-dev ccache libtomlplusplus-dev
          libhdf5-dev python3-vtk9 python3-h5py xvfb xauth  # HDF5 frames (optional at build time); frame tests
          clang libclang-rt-14-dev  # clang + its libFuzzer/sanitizer runtimes: scripts/fuzz.sh
          libopenmpi-dev openmpi-bin  # sweep over MPI ranks (-DBLASTGRAN_MPI=ON, optional at build time)
          valgrind)  # benchmarks/roofline: instruction and cache counts (this VM has no hardware counters)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
