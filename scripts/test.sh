#!/usr/bin/env bash
# Sets up, builds and runs the whole test suite (what CI runs):
#  1. Release build (tests, examples, benchmarks) in build/, ctest;
#  2. the unit tests of the input readers and kernels, the bad-input corpus and the stability
#     map's small variant under AddressSanitizer + UndefinedBehaviorSanitizer + LeakSanitizer
#     (build type Asan) in build-asan/, with zero findings (halt on the first; UBSan does not
#     recover);
#  3. a short libFuzzer run of every parser (scripts/fuzz.sh) in build-fuzz/.
# Env: BLASTGRAN_BUILD_DIR, BLASTGRAN_ASAN_DIR, FUZZ_BUILD_DIR (build folders);
# BLASTGRAN_SANITIZE=0 skips 2 and 3; BLASTGRAN_FUZZ_SECONDS (default 5 per target).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
jobs="$(nproc)"
stamp() { echo "test.sh: $1 after $((SECONDS / 60)) min $((SECONDS % 60)) s"; }
"$here/scripts/setup.sh"
# The Release build has the sweep over MPI ranks (cli:sweep_mpi); the sanitizer build below is
# the build without MPI, which must behave as before.
"$here/scripts/build.sh" -DBLASTGRAN_BUILD_TESTS=ON -DBLASTGRAN_BUILD_EXAMPLES=ON -DBLASTGRAN_BUILD_BENCHMARKS=ON \
  -DBLASTGRAN_MPI=ON
stamp "release build done"
(cd "${BLASTGRAN_BUILD_DIR:-$here/build}" && ctest --output-on-failure -j"$jobs")
stamp "release tests passed"
[ "${BLASTGRAN_SANITIZE:-1}" = 0 ] && exit 0

# ---- 2. sanitizers ---------------------------------------------------------------------------
# Under ASan: the driver with the bad-input corpus, the stability map's small variant, and the
# unit tests of the code that parses input, indexes arrays or keeps state across steps (readers,
# labels, checkpoints, DEM kernels and symmetry images, meshes, diagnostics). Left to the Release
# pass above: the coupled-scene tests and study-scale runs (ASan makes the DEM 10-50x slower, so
# each takes minutes with nothing the unit tests here do not exercise) and the packaging test.
# The packing-structure diagnostics (test_pack_diagnostics: Voronoi, bond order) run offline on
# finished packings and took 4 of the ASan pass's 5.4 minutes; they stay in the Release pass.
asan_tests=(test_label test_io_files test_io_vtk test_dem_checkpoint test_dem_collision test_dem_symmetry
  test_dem_engine test_dem_history_carry test_dem_ghosts test_dem_contact_list test_dem_contact_law
  test_couple_facet_penalty test_fem_jwl test_fem_mesh test_fem_radial_charge test_pack_size_distribution
  test_diag_stress test_diag_waves test_diag_profile_catch_up test_model_systems test_scene_option_table test_sweep_table
  test_study_claims test_dem_remote_ghosts)
asan_run="^($(IFS='|'; echo "${asan_tests[*]}")):|^cli:(bad_input|stability_map)$"
# Skipped there (minutes under ASan, run in the Release pass): the 3D energy drift over 1e4 steps,
# and the two-part scenes stepped beside the whole one (their checkpoint case, which steps the
# parts through rebuilds, migrations and the remote history carry, stays).
asan_skip='^(test_dem_engine:elastic frictionless assembly conserves energy - 3|test_dem_remote_ghosts:(two parts with remote ghosts step as the whole scene|grains that cross the cut migrate).*)$'
asan="${BLASTGRAN_ASAN_DIR:-$here/build-asan}"
export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=true  # a clone in another folder hits the same cache
launcher=(); command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$here" -B "$asan" -DCMAKE_BUILD_TYPE=Asan -DBLASTGRAN_BUILD_TESTS=ON -DBLASTGRAN_BUILD_EXAMPLES=ON \
  -DBLASTGRAN_BUILD_BENCHMARKS=OFF "${launcher[@]}" > /dev/null
asan_examples=(table2_models charge_convergence)
cmake --build "$asan" -j"$jobs" --target blastgran_cli stability_map "${asan_tests[@]}" "${asan_examples[@]}"
stamp "ASan build done"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
(cd "$asan" && ctest --output-on-failure -j"$jobs" -R "$asan_run" -E "$asan_skip")
# The small variants of the examples that run in seconds under ASan + LeakSanitizer (fig03's
# deliberate 0.68 jam and the coupled studies take minutes there; they run in the Release pass).
scratch="$asan/examples-small" && rm -rf "$scratch" && mkdir -p "$scratch"
"$asan/examples/table2_models" --out "$scratch/table2_models.csv" > /dev/null
"$asan/examples/charge_convergence" "$scratch/charge_convergence" 50 8 > /dev/null
stamp "ASan tests passed"

# ---- 3. fuzzing ------------------------------------------------------------------------------
unset ASAN_OPTIONS UBSAN_OPTIONS
FUZZ_BUILD_DIR="${FUZZ_BUILD_DIR:-$here/build-fuzz}" "$here/scripts/fuzz.sh" "${BLASTGRAN_FUZZ_SECONDS:-5}"
stamp "fuzzing done"
