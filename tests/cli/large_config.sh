#!/usr/bin/env bash
# Large config files are rejected quickly: the repeated-key check is linear in the number of keys
# (a pairwise check took 41 s for 200,000 keys), and a file above the 1 MiB config limit is
# refused from its size, unread.
# usage: large_config.sh BLASTGRAN_EXE SCRATCH_DIR   (env LARGE_CONFIG_SECONDS: bound, default 5)
set -uo pipefail
exe="$1"
scratch="$2"
bound="${LARGE_CONFIG_SECONDS:-5}"
rm -rf "$scratch"
mkdir -p "$scratch"
failed=0

# Runs the driver on config $1 and checks: exit 2, one line on stderr holding $2, within the bound.
check() {
  local config="$1" expect="$2" start end rc
  start=$(date +%s.%N)
  timeout -k 5 60 "$exe" run --config "$config" --out "$scratch/out" > /dev/null 2> "$scratch/stderr" < /dev/null
  rc=$?
  end=$(date +%s.%N)
  local seconds
  seconds=$(awk -v a="$start" -v b="$end" 'BEGIN {printf "%.2f", b - a}')
  local problems=()
  [ "$rc" = 2 ] || problems+=("exit $rc, expected 2")
  [ "$(grep -c . "$scratch/stderr")" -eq 1 ] || problems+=("not one line on stderr")
  grep -qF -- "$expect" "$scratch/stderr" || problems+=("stderr lacks: $expect")
  awk -v s="$seconds" -v b="$bound" 'BEGIN {exit !(s <= b)}' || problems+=("took $seconds s, more than $bound s")
  if [ ${#problems[@]} -gt 0 ]; then
    failed=$((failed + 1))
    echo "FAIL $(basename "$config"): $(IFS=';'; echo "${problems[*]}")" >&2
    sed 's/^/  stderr: /' "$scratch/stderr" | head -3 >&2
  else
    echo "large_config: $(basename "$config") ($(stat -c %s "$config") bytes) rejected in $seconds s"
  fi
}

# 116,000 distinct keys of 9-byte lines (just under 1 MiB), then the first key again.
awk 'BEGIN {for (k = 0; k < 116000; ++k) printf "k%05x=1\n", k; print "k00000=2"}' > "$scratch/many_keys.ini"
check "$scratch/many_keys.ini" "many_keys.ini', line 116001: key 'k00000' repeats line 1"
# 200,000 keys: 1.8 MB, over the limit.
awk 'BEGIN {for (k = 0; k < 200000; ++k) printf "k%05x=1\n", k}' > "$scratch/200k_keys.ini"
check "$scratch/200k_keys.ini" "200k_keys.ini' holds 1800000 bytes, more than the limit of 1048576 bytes"
[ $failed -eq 0 ] || exit 1
