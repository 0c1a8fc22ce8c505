#!/usr/bin/env bash
# Smoke test of the headline benchmark: `blastgran bench dem` runs every problem of the peers'
# benchmark set (shared/peers/dem/PROBLEMS.md, section 2; the data files present) for a few
# steps and reports a throughput, so that none can silently stop running again (the 2D problem
# once did: its thin z slab tripped a 3D box check).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
data="${PEERS:-$here/../../../shared/peers/dem}/data"
rm -rf "$out"; mkdir -p "$out"
[ -d "$data" ] || { echo "bench_peers: no peer data in $data" >&2; exit 1; }
ran=0
for file in "$data"/P*_[0-9]*k.data.gz; do
  name="$(basename "$file" .data.gz)"
  expected_dim=3; [[ "$name" == P2D* ]] && expected_dim=2
  "$exe" bench dem --lammps-data "$file" --steps 5 --warmup 1 --threads 1 > "$out/$name.json" 2> "$out/$name.err" ||
    { cat "$out/$name.err"; echo "bench_peers: $name failed" >&2; exit 1; }
  /usr/bin/python3 - "$out/$name.json" "$name" "$expected_dim" <<'PY'
import json, re, sys
d = json.load(open(sys.argv[1]))
n = int(re.search(r"_(\d+)k$", sys.argv[2]).group(1)) * 1000
assert d["dimension"] == int(sys.argv[3]), d
assert d["particles"] == n, (d["particles"], n)
assert d["steps"] == 5 and d["particle_steps_per_s"] > 0, d
assert 1.0 < d["contacts_per_particle"] < 12.0, d  # a dense packing: some contacts, not a blow-up
PY
  ran=$((ran + 1))
done
[ "$ran" -ge 3 ] || { echo "bench_peers: only $ran problems found in $data" >&2; exit 1; }
echo "bench_peers: $ran problems ran"
