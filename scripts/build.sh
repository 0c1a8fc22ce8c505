#!/usr/bin/env bash
# Configures and builds blastgran in build/ (Release). Extra arguments go to cmake.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${BLASTGRAN_BUILD_DIR:-$here/build}"
# ccache (installed by setup.sh) makes a rebuild of unchanged sources nearly free: CI's Release,
# ASan and fuzz builds of a clean clone hit the cache of the previous build on the same machine.
export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=true  # a clone in another folder hits the same cache
launcher=(); command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
cmake --build "$build" -j"$(nproc)"
