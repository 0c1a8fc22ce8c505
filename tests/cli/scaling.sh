#!/usr/bin/env bash
# The scaling benchmark's small variant (benchmarks/scaling/scaling.py --quick): P2D_50k and its
# 2x1 periodic tiling, ours only, 20 steps. A tile is an exact periodic copy, so the tiled problem
# must have the base's contacts per particle and, after the same steps, twice its kinetic energy
# (the copies' dynamics agree to round-off: the positions differ by the box length); checked here
# on `bench dem` runs of both files. Timing is not asserted (that is the benchmark's job).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
peers="$here/../../../shared/peers/dem"
rm -rf "$out"; mkdir -p "$out"
PEERS="$peers" /usr/bin/python3 "$here/../../benchmarks/scaling/scaling.py" --exe "$exe" --out "$out/s" --quick > "$out/s.txt" 2>&1 ||
  { cat "$out/s.txt"; exit 1; }
"$exe" bench dem --lammps-data "$peers/data/P2D_50k.data.gz" --steps 20 --warmup 10 > "$out/base.json"
"$exe" bench dem --lammps-data "$out/s/data/P2D_50k_x2x1x1.data" --steps 20 --warmup 10 > "$out/tiled.json"
/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, os, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "s", "scaling.csv"))))
assert [(r["code"], r["N"], r["problem"]) for r in rows] == [
    ("blastgran", "50000", "P2D_50k"), ("blastgran", "100000", "P2D_50k_x2x1x1")], rows
assert rows[0]["contacts_per_particle"] == rows[1]["contacts_per_particle"], rows
assert all(float(r["ns_per_particle_step"]) > 0 for r in rows)
base = json.loads(open(os.path.join(d, "base.json")).read().strip().splitlines()[-1])
tiled = json.loads(open(os.path.join(d, "tiled.json")).read().strip().splitlines()[-1])
assert tiled["particles"] == 2 * base["particles"] == 100000
assert tiled["contacts_per_particle"] == base["contacts_per_particle"]
assert math.isclose(tiled["kinetic_energy_J"], 2 * base["kinetic_energy_J"], rel_tol=1e-7), (tiled, base)  # bench prints 8 digits
print("scaling: the tiling is an exact periodic copy (KE %.10g = 2 x %.10g)" % (tiled["kinetic_energy_J"], base["kinetic_energy_J"]))
PY
echo "scaling: ok"
