#!/usr/bin/env bash
# The bad-input corpus (tests/bad_input/cases.txt): every case must exit with its code (no
# signal, no hang), print exactly one line on stderr containing the expected text (which names
# the value and the limit), and leave no result file (summary.json, CSV, JSON, VTK, a temporary
# of the atomic writer) in its output folder nor a result on stdout.
# usage: bad_input.sh BLASTGRAN_EXE SCRATCH_DIR   (env BAD_INPUT_TIMEOUT: seconds per case, 60)
set -uo pipefail
exe="$1"
scratch="$2"
here="$(cd "$(dirname "$0")/.." && pwd)"
in="$here/bad_input"
limit="${BAD_INPUT_TIMEOUT:-60}"
rm -rf "$scratch"
mkdir -p "$scratch/cases"

fatal() { echo "bad_input: setup: $*" >&2; exit 1; }

# ---- fixtures -------------------------------------------------------------------------------
echo "a regular file, not a folder" > "$scratch/regular-file"
head -c 4096 /dev/urandom > "$scratch/garbage.bin"
# three grains: another input for a 4-grain checkpoint
sed -e 's/^4 atoms/3 atoms/' -e '/^4 1 0.001/d' -e '/^4 0.2 0 0/d' -e '/^4 0 0.2 0/d' "$in/data/good.data" \
  > "$scratch/three.data"
# Streams and oversized files: every reader must refuse them before reading (not read /dev/zero
# until memory runs out, not block on a FIFO). The oversized files are sparse: no disk is used.
ln -s /dev/zero "$scratch/zero.ckpt"
ln -s /dev/zero "$scratch/zero.data.gz"
mkdir -p "$scratch/zero-run" "$scratch/zero-field"
ln -s /dev/zero "$scratch/zero-run/checkpoint.bin"
ln -s /dev/zero "$scratch/zero-field/field.csv"
mkfifo "$scratch/fifo.ini"
truncate -s $((1024 * 1024 + 1)) "$scratch/big.ini"                  # config limit 1 MiB
truncate -s $((1024 * 1024 * 1024 + 1)) "$scratch/big.data"          # LAMMPS data limit 1 GiB
truncate -s $((1024 * 1024 * 1024 + 1)) "$scratch/big.csv"           # CSV limit 1 GiB
truncate -s $((4 * 1024 * 1024 * 1024 + 1)) "$scratch/big.ckpt"      # checkpoint limit 4 GiB
# gzip: the good file compressed (positive control), cut short, and a bomb of 64 kB that inflates
# to 1 GiB + 64 MiB (17 concatenated members of 64 MiB of zeros) - over the 1 GiB limit.
/usr/bin/python3 - "$scratch" "$in/data/good.data" <<'PY' || fatal "cannot make the gzip fixtures"
import gzip, sys
d, good = sys.argv[1], open(sys.argv[2], "rb").read()
packed = gzip.compress(good)
open(d + "/good.data.gz", "wb").write(packed)
open(d + "/truncated.data.gz", "wb").write(packed[: len(packed) // 2])
member = gzip.compress(bytes(64 << 20), compresslevel=9)
open(d + "/bomb.data.gz", "wb").write(member * 17)
PY
rodir="$scratch/read-only"
mkdir -p "$rodir" && chmod 555 "$rodir"
root=0
[ "$(id -u)" -eq 0 ] && root=1

# Positive controls: the good inputs run, so the failures below are about the defects only.
"$exe" bench dem --lammps-data "$in/data/good.data" --steps 20 --warmup 0 \
  --save-checkpoint "$scratch/good.ckpt" > "$scratch/good.json" 2> "$scratch/good.err" ||
  fatal "good.data failed: $(cat "$scratch/good.err")"
grep -q '"particles": 4' "$scratch/good.json" || fatal "good.data: no result: $(cat "$scratch/good.json")"
"$exe" bench dem --lammps-data "$in/data/good.data" --steps 5 --warmup 0 --load-checkpoint "$scratch/good.ckpt" \
  > /dev/null 2> "$scratch/good-load.err" || fatal "loading good.ckpt failed: $(cat "$scratch/good-load.err")"
"$exe" bench dem --packing-csv "$in/data/good_packing.csv" --dimension 2 --steps 5 --warmup 0 \
  > /dev/null 2> "$scratch/good-packing.err" || fatal "good_packing.csv failed: $(cat "$scratch/good-packing.err")"
"$exe" run --config /dev/null --help > /dev/null 2>&1 || fatal "an empty config file is refused"
# A finished short run whose step limit a long extension would pass.
"$exe" run --system C-12-24-0.8 --sector 45 --t-end 0.1 --no-plot --vtk-every 0 --max-steps 5000 \
  --out "$scratch/tiny-run" > /dev/null 2> "$scratch/tiny-run.err" || fatal "tiny run failed: $(cat "$scratch/tiny-run.err")"
"$exe" bench dem --lammps-data "$in/data/tabs.data" --steps 5 --warmup 0 > /dev/null 2> "$scratch/tabs.err" ||
  fatal "tabs.data (tabs between words) failed: $(cat "$scratch/tabs.err")"
"$exe" bench dem --lammps-data "$scratch/good.data.gz" --steps 5 --warmup 0 > "$scratch/good-gz.json" \
  2> "$scratch/good-gz.err" || fatal "good.data.gz failed: $(cat "$scratch/good-gz.err")"
grep -q '"particles": 4' "$scratch/good-gz.json" || fatal "good.data.gz: no result: $(cat "$scratch/good-gz.json")"

# Corruptions of the valid checkpoint (layout: magic(21) | u32 version | u64 size | u64 sum | payload).
/usr/bin/python3 - "$scratch" <<'PY' || fatal "cannot make the corrupt checkpoints"
import struct, sys, random
d = sys.argv[1]
good = open(d + "/good.ckpt", "rb").read()
head = 21 + 4 + 8 + 8
open(d + "/truncated.ckpt", "wb").write(good[:head + 100])
flipped = bytearray(good); flipped[head + 50] ^= 0x40
open(d + "/flipped.ckpt", "wb").write(bytes(flipped))
open(d + "/version99.ckpt", "wb").write(good[:21] + struct.pack("<I", 99) + good[25:])
def fnv(b):
    h = 0xcbf29ce484222325
    for c in b:
        h = ((h ^ c) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h
random.seed(7)
payload = bytes([3, 0, 0, 0]) + bytes(random.getrandbits(8) for _ in range(300))  # D = 3, then noise
open(d + "/garbage-payload.ckpt", "wb").write(
    good[:21] + good[21:25] + struct.pack("<QQ", len(payload), fnv(payload)) + payload)  # its version
PY

# ---- the cases --------------------------------------------------------------------------------
trim() { local s="$1"; s="${s#"${s%%[![:space:]]*}"}"; printf '%s' "${s%"${s##*[![:space:]]}"}"; }
subst() {
  local s="$1"
  s="${s//@IN@/$in}"; s="${s//@OUT@/$2}"; s="${s//@SCRATCH@/$scratch}"; s="${s//@RODIR@/$rodir}"
  printf '%s' "$s"
}
total=0 failed=0 skipped=0
failures=()
while IFS= read -r line || [ -n "$line" ]; do
  [[ "$line" =~ ^[[:space:]]*(#|$) ]] && continue
  IFS='|' read -r name code expect args <<< "$line"
  name="$(trim "$name")"; code="$(trim "$code")"; expect="$(trim "$expect")"; args="$(trim "$args")"
  if [[ "$args" == *@RODIR@* && $root -eq 1 ]]; then
    skipped=$((skipped + 1)); continue  # root writes into read-only folders
  fi
  total=$((total + 1))
  dir="$scratch/cases/$name"
  out="$dir/out"
  mkdir -p "$dir"
  expect="$(subst "$expect" "$out")"
  read -r -a argv <<< "$(subst "$args" "$out")"
  timeout -k 5 "$limit" "$exe" "${argv[@]}" > "$dir/stdout" 2> "$dir/stderr" < /dev/null
  rc=$?
  problems=()
  if [ $rc -eq 124 ] || [ $rc -eq 137 ]; then
    problems+=("hung (killed after ${limit} s)")
  elif [ $rc -ge 128 ]; then
    problems+=("died of signal $((rc - 128))")
  elif [ "$rc" != "$code" ]; then
    problems+=("exit $rc, expected $code")
  fi
  lines=$(grep -c . "$dir/stderr")
  [ "$lines" -eq 1 ] || problems+=("$lines lines on stderr, expected exactly one")
  grep -qF -- "$expect" "$dir/stderr" || problems+=("stderr lacks: $expect")
  if [ -d "$out" ]; then
    left=$(find "$out" -type f \( -name 'summary.json' -o -name '*.csv' -o -name '*.json' -o -name '*.vt?' \
      -o -name '*.pvd' -o -name '*.ckpt' -o -name '.*.tmp.*' -o -name '.blastgran-write-test.*' \) | head -3)
    # a run's status file may stay, saying the run is not complete (it poses as no result)
    left=$(for f in $left; do
      [[ "$f" == */status.json ]] && grep -q '"complete": false' "$f" && continue
      echo "$f"
    done)
    [ -z "$left" ] || problems+=("left result files: $(echo $left)")
  fi
  if grep -qE '"code": "blastgran"|results:' "$dir/stdout"; then problems+=("printed a result on stdout"); fi
  if [ ${#problems[@]} -gt 0 ]; then
    failed=$((failed + 1))
    failures+=("$name")
    {
      echo "FAIL $name: $(IFS=';'; echo "${problems[*]}")"
      echo "  command: blastgran ${argv[*]}"
      sed 's/^/  stderr: /' "$dir/stderr" | head -5
    } >&2
  fi
done < "$in/cases.txt"

# The read-only folder must still be empty, the fixtures untouched.
[ -z "$(ls -A "$rodir")" ] || { echo "FAIL: files appeared in the read-only folder" >&2; failed=$((failed + 1)); }
chmod 755 "$rodir"
echo "bad_input: $((total - failed)) of $total cases passed, $skipped skipped (root: read-only folder)"
[ $total -ge 100 ] || { echo "bad_input: only $total cases ran" >&2; exit 1; }
[ $failed -eq 0 ] || { echo "bad_input: failed: ${failures[*]}" >&2; exit 1; }
