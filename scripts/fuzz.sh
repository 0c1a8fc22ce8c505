#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/) with clang in their own build folder and runs each for
# the given number of seconds, starting from the seed corpora in fuzz/corpus/<target>/.
#   scripts/fuzz.sh [seconds-per-target]        (default 5; env FUZZ_BUILD_DIR, FUZZ_JOBS)
# Two passes:
#   1. every target with inputs of at most FUZZ_MAX_LEN bytes (default 4096; the scene
#      checkpoint target, whose seed is a real run's checkpoint, at least its largest seed);
#   2. large inputs: the config, CSV and LAMMPS targets with inputs up to FUZZ_LARGE_MAX_LEN
#      bytes (default 1 MiB, the config file limit) for FUZZ_LARGE_SECONDS (default: the same
#      seconds), from generated seeds of 10^4-10^5 keys, columns and atoms, so that
#      quadratic checks and unbounded reads are reachable (an input slower than -timeout fails).
#      FUZZ_LARGE_SECONDS=0 skips this pass.
# New inputs go to FUZZ_BUILD_DIR/corpus/<target>/ (the seeds stay untouched); a crash leaves
# its input in FUZZ_BUILD_DIR/artifacts/<target>/ and makes the script fail. The last line per
# target reports executions and crashes.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${1:-5}"
max_len="${FUZZ_MAX_LEN:-4096}"
large_max_len="${FUZZ_LARGE_MAX_LEN:-1048576}"
large_seconds="${FUZZ_LARGE_SECONDS:-$seconds}"
build="${FUZZ_BUILD_DIR:-$here/build-fuzz}"
targets=(label config csv lammps checkpoint scene_checkpoint json)
large_targets=(config csv lammps)
cxx="$(command -v clang++ || command -v clang++-14 || true)"
[ -n "$cxx" ] || { echo "fuzz: clang++ not found (scripts/setup.sh installs it)" >&2; exit 1; }
if [ ! -f "$build/CMakeCache.txt" ]; then
  export CCACHE_BASEDIR="$here" CCACHE_NOHASHDIR=true  # a clone in another folder hits the same cache
  launcher=(); command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER="$cxx" "${launcher[@]}" \
    -DBLASTGRAN_BUILD_FUZZERS=ON -DBLASTGRAN_BUILD_TESTS=OFF -DBLASTGRAN_BUILD_EXAMPLES=OFF \
    -DBLASTGRAN_BUILD_BENCHMARKS=OFF -DBLASTGRAN_BUILD_DRIVER=OFF -DBLASTGRAN_USE_OPENMP=OFF > "$build.cmake.log" ||
    { cat "$build.cmake.log"; exit 1; }
fi
lock=(); command -v flock > /dev/null && lock=(flock /tmp/blastgran-build.lock)
"${lock[@]}" cmake --build "$build" --target "${targets[@]/#/fuzz_}" -j"${FUZZ_JOBS:-2}"
status=0

# Runs target $1 for $2 seconds with inputs of at most $3 bytes from the corpora $4...
fuzz_one() {
  local t="$1" secs="$2" len="$3" pass="$4"
  shift 4
  local corpus="$build/corpus/$t" artifacts="$build/artifacts/$pass/$t"
  rm -rf "$artifacts"; mkdir -p "$corpus" "$artifacts"
  local log="$build/fuzz_${t}_$pass.log" rc execs crashes
  # -rss_limit_mb: the readers refuse sizes a file cannot hold, so 2 GB is never needed;
  # -len_control=0: long inputs from the start (the large pass is about them)
  set +e
  "$build/fuzz/fuzz_$t" "$corpus" "$@" -max_total_time="$secs" -max_len="$len" -len_control=0 \
    -rss_limit_mb=2048 -malloc_limit_mb=2048 -timeout=10 -print_final_stats=1 -artifact_prefix="$artifacts/" \
    > "$log" 2>&1
  rc=$?
  set -e
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  crashes=$(find "$artifacts" -type f | wc -l)
  echo "fuzz $t ($pass, inputs <= $len bytes): $execs executions in ${secs} s, $crashes crashes (exit $rc)"
  if [ $rc -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    grep -E 'ERROR|SUMMARY|==[0-9]+==|runtime error|deadly signal|timeout' "$log" | head -10 >&2 || true
    ls "$artifacts" >&2
  fi
}

# Pass 1: short inputs (the scene checkpoint's seeds are whole checkpoints: never cut them).
for t in "${targets[@]}"; do
  len="$max_len"
  if [ "$t" = scene_checkpoint ]; then
    largest=$(find "$here/fuzz/corpus/$t" -type f -printf '%s\n' | sort -n | tail -1)
    [ "${largest:-0}" -gt "$len" ] && len="$largest"
  fi
  fuzz_one "$t" "$seconds" "$len" short "$here/fuzz/corpus/$t"
done

# Pass 2: large inputs from generated seeds (deterministic; not stored in the repository).
if [ "$large_seconds" != 0 ]; then
  seeds="$build/seeds-large"
  rm -rf "$seeds"; mkdir -p "$seeds/config" "$seeds/csv" "$seeds/lammps"
  # 116,000 distinct keys (just under 1 MiB), the last repeating the first: the repeated-key
  # check over all of them (a pairwise check needs 14 s here, more than -timeout)
  awk 'BEGIN {for (k = 0; k < 116000; ++k) printf "k%05x=1\n", k; print "k00000=2"}' > "$seeds/config/many-keys.ini"
  # a header of 100,000 column names and one row: the duplicate-name check over all of them
  awk 'BEGIN {for (k = 0; k < 100000; ++k) printf "%sc%d", (k ? "," : ""), k; print ""
    for (k = 0; k < 100000; ++k) printf "%s1", (k ? "," : ""); print ""}' > "$seeds/csv/wide.csv"
  # 10,000 atoms in a 0.1 m box, with velocities
  awk 'BEGIN {n = 10000; print "generated"; print ""; print n " atoms"; print "1 atom types"
    for (a = 0; a < 3; ++a) print "0 0.1 " substr("xyz", a + 1, 1) "lo " substr("xyz", a + 1, 1) "hi"
    print ""; print "Atoms # sphere"; print ""
    for (i = 1; i <= n; ++i) printf "%d 1 0.001 2500 %.6f %.6f %.6f\n", i, (i % 97) * 0.001, (i % 89) * 0.001, (i % 83) * 0.001
    print ""; print "Velocities"; print ""
    for (i = 1; i <= n; ++i) printf "%d 0.1 0 0\n", i }' > "$seeds/lammps/many-atoms.data"
  for t in "${large_targets[@]}"; do
    fuzz_one "$t" "$large_seconds" "$large_max_len" large "$seeds/$t" "$here/fuzz/corpus/$t"
  done
fi
exit $status
