#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (what CI runs).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/setup.sh"
"$here/scripts/build.sh" -DBLASTGRAN_BUILD_TESTS=ON -DBLASTGRAN_BUILD_EXAMPLES=ON -DBLASTGRAN_BUILD_BENCHMARKS=ON
cd "${BLASTGRAN_BUILD_DIR:-$here/build}"
ctest --output-on-failure -j"$(nproc)"
