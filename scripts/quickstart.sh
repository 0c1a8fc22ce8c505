#!/usr/bin/env bash
# Sets up, builds the driver and runs the main job on the built-in default scene.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
"$here/scripts/setup.sh"
"$here/scripts/build.sh" -DBLASTGRAN_BUILD_TESTS=OFF -DBLASTGRAN_BUILD_BENCHMARKS=OFF -DBLASTGRAN_BUILD_EXAMPLES=OFF
"${BLASTGRAN_BUILD_DIR:-$here/build}/bin/blastgran" run --out "${1:-$here/out/default}"
