#!/usr/bin/env bash
# Smoke test of benchmarks/roofline/roofline.py (the kernel against one core's limits) on the 2D
# peer problem with few steps: the table is written, its per-particle-step counts are those of a
# contact kernel (hundreds of instructions per particle-step, a few data references per
# instruction at most; instructions per cycle in (0.05, 8): a core retires at most about 6), and the
# cachegrind difference cancels the set-up (the counts do not depend on which pair of step
# counts is differenced, within 2 %).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
peers="${PEERS:-$here/../../../shared/peers/dem}"
rm -rf "$out"; mkdir -p "$out"
command -v valgrind > /dev/null || { echo "roofline: valgrind missing (scripts/setup.sh installs it)" >&2; exit 1; }
for pair in 2,6 3,9; do
  /usr/bin/python3 "$here/../../benchmarks/roofline/roofline.py" --exe "$exe" --peers "$peers" --out "$out/$pair" \
    --problems P2D_50k --steps 20 --cg-steps "$pair" > "$out/$pair.txt" 2>&1 || { cat "$out/$pair.txt"; exit 1; }
done
/usr/bin/python3 - "$out" <<'PY'
import csv, os, sys
out = sys.argv[1]
a, b = (next(csv.DictReader(open(os.path.join(out, p, "roofline.csv")))) for p in ("2,6", "3,9"))
for r in (a, b):
    ir, dr = float(r["instructions_per_particle_step"]), float(r["data_refs_per_particle_step"])
    assert 100 < ir < 5000, r
    assert 0 < dr < 2 * ir, r
    assert 0.05 < float(r["instructions_per_cycle"]) < 8, r
    assert float(r["stream_bandwidth_GB_s"]) > 0.1, r
    assert int(r["particles"]) == 50000 and int(r["dimension"]) == 2, r
rel = abs(float(a["instructions_per_particle_step"]) / float(b["instructions_per_particle_step"]) - 1)
assert rel < 0.02, ("set-up not cancelled", a["instructions_per_particle_step"], b["instructions_per_particle_step"])
print("roofline: %.0f instructions per particle-step (pairs 2,6 and 3,9 within %.2f %%)" % (
    float(a["instructions_per_particle_step"]), 100 * rel))
PY
echo "roofline: ok"
