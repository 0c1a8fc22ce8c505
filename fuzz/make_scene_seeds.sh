#!/usr/bin/env bash
# Regenerates the scene-checkpoint fuzz seeds (fuzz/corpus/scene_checkpoint/run-*.bin) from a real
# run's checkpoint, after a change of the run format: the fuzzer should start from a checkpoint
# the current reader accepts. Mode byte 0: the whole file; mode byte 1: the payload behind the
# container header (magic, version u32, size u64, checksum u64), which fuzz_input.hpp re-wraps.
# Usage: fuzz/make_scene_seeds.sh path/to/blastgran
set -euo pipefail
exe="$1"
here="$(cd "$(dirname "$0")" && pwd)"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
"$exe" run --system C-12-15-0.7 --sector 10 --t-end 0.1 --vtk-every 0 --no-plot --checkpoint-every 0.05 \
  --out "$scratch/run" > /dev/null
/usr/bin/python3 - "$scratch/run/checkpoint.bin" "$here/corpus/scene_checkpoint" <<'PY'
import sys
data = open(sys.argv[1], "rb").read()
magic = b"BLASTGRAN-CHECKPOINT\n"
assert data.startswith(magic), "not a blastgran checkpoint"
header = len(magic) + 4 + 8 + 8
open(sys.argv[2] + "/run-C-12-15-0.7-sector10.bin", "wb").write(b"\x00" + data)
open(sys.argv[2] + "/run-C-12-15-0.7-sector10-payload.bin", "wb").write(b"\x01" + data[header:])
PY
echo "seeds written to $here/corpus/scene_checkpoint"
