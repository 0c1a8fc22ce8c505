#!/usr/bin/env bash
# The TOML scene file (docs/manual/scene_file.md) and `run --packing`:
#  1. examples/scenes/default.toml (the default scene written out key by key, geometry without the
#     label) gives the default run's results bit for bit: summary.json except wall-clock keys and
#     run_id, timeseries.csv, field.csv and every other result file (compare_runs.py);
#  2. an option on the command line overrides the file (--xi 0.3 over damping_ratio = 0.2);
#  3. a scene-file run (examples/scenes/small_uniform.toml: its own geometry, uniform sizes,
#     another JWL set) split by --t-end and resumed equals the uninterrupted run bit for bit;
#  4. `run --packing` of `blastgran pack`'s CSV equals the run that packs itself (same seed);
#     a packing for another geometry is refused (exit 2, one line naming the grain and the ring);
#  5. the key reference in the manual is what `run --print-scene-doc` prints from the description.
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
rm -rf "$out"; mkdir -p "$out"
run() { local log="$1"; shift; "$exe" "$@" > "$out/$log.log" 2>&1 || { cat "$out/$log.log"; echo "failed: $*"; exit 1; }; }

# 1. default.toml == the default scene
run label run --no-plot --vtk-every 0 --out "$out/label"
run toml run --scene "$root/examples/scenes/default.toml" --no-plot --vtk-every 0 --out "$out/toml"
/usr/bin/python3 "$here/compare_runs.py" "$out/label" "$out/toml"
grep -q '"label": "C-12-50-0.84"' "$out/toml/summary.json" || { echo "toml run: label not canonical"; exit 1; }

# 2. the command line wins over the file
"$exe" run --scene "$root/examples/scenes/default.toml" --xi 0.3 --t-end 2 --print-scene > "$out/override.toml"
grep -q '^damping_ratio = 0.3 ' "$out/override.toml" || { cat "$out/override.toml"; echo "--xi did not override"; exit 1; }
grep -q '^t_end_tau = 2.0 ' "$out/override.toml" || { echo "--t-end did not override"; exit 1; }
grep -q '^friction = 0.7 ' "$out/override.toml" || { echo "the file's friction was lost"; exit 1; }
# ... and --print-scene reads back to itself (every key: options -> TOML -> options)
"$exe" run --scene "$out/override.toml" --print-scene > "$out/override2.toml"
cmp "$out/override.toml" "$out/override2.toml" || { diff "$out/override.toml" "$out/override2.toml"; exit 1; }

# 3. resume of a scene-file run
small=(--scene "$root/examples/scenes/small_uniform.toml" --threads 1 --no-plot)
run small_ref run "${small[@]}" --t-end 2.5 --out "$out/small_ref"
run small_split run "${small[@]}" --t-end 1.7 --out "$out/small_split"
run small_resume resume "$out/small_split" --t-end 2.5
/usr/bin/python3 "$here/compare_runs.py" "$out/small_ref" "$out/small_split"
grep -q '"size_distribution": "uniform"' "$out/small_split/summary.json" || { echo "inputs echo lacks the sizes"; exit 1; }
grep -q '"A_Pa": 373770000000' "$out/small_split/summary.json" || { echo "inputs echo lacks the JWL A"; exit 1; }
# A checkpoint of the previous format (2: options by position) is refused, saying so.
mkdir -p "$out/old_format"
/usr/bin/python3 - "$out/small_split/checkpoint.bin" "$out/old_format/checkpoint.bin" <<'PY'
import struct, sys
data = open(sys.argv[1], "rb").read()
magic = b"BLASTGRAN-CHECKPOINT\n"
start = data.index(magic) + len(magic) + 20
body = bytearray(data[start:])
tag = struct.unpack_from("<Q", body, 0)[0]
assert body[8:8 + tag] == b"blastgran-run" and struct.unpack_from("<I", body, 8 + tag)[0] == 6
struct.pack_into("<I", body, 8 + tag, 2)
h = 0xcbf29ce484222325
for c in body:
    h = ((h ^ c) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
header = bytearray(data[len(magic):start])
struct.pack_into("<Q", header, 12, h)
open(sys.argv[2], "wb").write(data[:len(magic)] + bytes(header) + bytes(body))
PY
set +e
"$exe" resume "$out/old_format" > /dev/null 2> "$out/old_format.log"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "holds run format 2; this blastgran reads format 6 only" "$out/old_format.log" \
  || { cat "$out/old_format.log"; echo "old-format checkpoint: exit $rc"; exit 1; }

# 4. run --packing with the packing of `blastgran pack`
common=(--system C-12-24-0.8 --sector 45 --seed 2 --threads 1 --no-plot --vtk-every 0 --t-end 1)
run pack pack --system C-12-24-0.8 --sector 45 --mirror --seed 2 --out "$out/pack"
run packed run "${common[@]}" --out "$out/packed"
run given run "${common[@]}" --packing "$out/pack/packing.csv" --out "$out/given"
/usr/bin/python3 - "$out/packed" "$out/given" <<'PY'
import json, os, sys
a, b = sys.argv[1:3]
skip = {"wall_s", "wall_total_s", "setup_s", "particle_steps_per_s", "run_id"}
sa, sb = (json.load(open(os.path.join(d, "summary.json"))) for d in (a, b))
assert sb["inputs"]["grains"].pop("packing_file").endswith("packing.csv")
sa["inputs"]["grains"].pop("packing_file")
diff = [k for k in sa if k not in skip and sa[k] != sb.get(k)]
assert not diff, f"summary differs in {diff}"
for name in ("timeseries.csv", "field.csv", "bands.csv", "waves.json"):
    assert open(os.path.join(a, name), "rb").read() == open(os.path.join(b, name), "rb").read(), name
PY
# The same packing as a LAMMPS data file (atom_style sphere, z = 0): the same run again.
/usr/bin/python3 - "$out/pack/packing.csv" "$out/pack/packing.data" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
with open(sys.argv[2], "w") as f:
    f.write(f"LAMMPS data file: blastgran pack\n\n{len(rows)} atoms\n1 atom types\n\n")
    f.write("-0.03 0.03 xlo xhi\n-0.03 0.03 ylo yhi\n-0.001 0.001 zlo zhi\n\nAtoms # sphere\n\n")
    for k, r in enumerate(rows):
        f.write(f"{k + 1} 1 {repr(2.0 * float(r['r_m']))} 2700 {r['x_m']} {r['y_m']} 0\n")
PY
run given_data run "${common[@]}" --packing "$out/pack/packing.data" --out "$out/given_data"
for name in timeseries.csv field.csv bands.csv waves.json; do
  cmp "$out/given/$name" "$out/given_data/$name" || { echo "LAMMPS packing: $name differs"; exit 1; }
done
set +e
"$exe" run --system C-12-30-0.8 --sector 45 --packing "$out/pack/packing.csv" --out "$out/misfit" > /dev/null 2> "$out/misfit.log"; rc=$?
set -e
[ "$rc" -eq 2 ] && [ "$(wc -l < "$out/misfit.log")" -eq 1 ] && grep -q "fills 0.4.* of the 45 deg wedge, not phi0 = 0.8" "$out/misfit.log" \
  || { cat "$out/misfit.log"; echo "misfit packing: exit $rc"; exit 1; }
set +e
"$exe" run --system C-14-24-0.8 --sector 45 --packing "$out/pack/packing.csv" --out "$out/misfit2" > /dev/null 2> "$out/misfit2.log"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "is outside the ring \[14, 24\] mm of C-14-24-0.8" "$out/misfit2.log" \
  || { cat "$out/misfit2.log"; echo "packing inside the charge: exit $rc"; exit 1; }

# 5. the manual's key reference is generated from the description
"$exe" run --print-scene-doc > "$out/keys.md"
sed -n '/^<!-- keys: generated by blastgran run --print-scene-doc -->$/,/^<!-- end of keys -->$/p' \
  "$root/docs/manual/scene_file.md" | sed '1d;$d' > "$out/manual_keys.md"
cmp "$out/keys.md" "$out/manual_keys.md" || { diff "$out/keys.md" "$out/manual_keys.md"; echo "docs/manual/scene_file.md is stale: regenerate its keys with blastgran run --print-scene-doc"; exit 1; }
echo "scene_file: ok"
