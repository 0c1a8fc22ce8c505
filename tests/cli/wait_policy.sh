#!/usr/bin/env bash
# The driver's OpenMP threads wait passively unless the user chose a policy
# (src/driver/wait_policy.hpp): started without OMP_WAIT_POLICY it starts itself again with
# "passive"; a policy the user set is kept; a value the runtime does not know is reported as
# "other". The policy changes how threads wait, never what they compute: the 2-thread kinetic
# energies of the three runs agree to the bit (the engine is deterministic for a thread count).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
data="${PEERS:-$here/../../../shared/peers/dem}/data/P2D_50k.data.gz"
rm -rf "$out"; mkdir -p "$out"
[ -f "$data" ] || { echo "wait_policy: no peer data $data" >&2; exit 1; }
bench=("$exe" bench dem --lammps-data "$data" --steps 20 --warmup 2 --threads 2)
env -u OMP_WAIT_POLICY "${bench[@]}" > "$out/unset.json"
env OMP_WAIT_POLICY=ACTIVE "${bench[@]}" > "$out/active.json"
env OMP_WAIT_POLICY=sideways "${bench[@]}" > "$out/other.json"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
runs = {k: json.load(open("%s/%s.json" % (sys.argv[1], k))) for k in ("unset", "active", "other")}
expected = {"unset": "passive", "active": "active", "other": "other"}
for k, d in runs.items():
    assert d["omp_wait_policy"] == expected[k], (k, d["omp_wait_policy"])
    assert d["threads"] == 2 and d["steps"] == 20, d
energies = {d["kinetic_energy_J"] for d in runs.values()}
assert len(energies) == 1, energies
print("wait_policy: passive by default, the user's policy kept; kinetic energy %s J in all three" % energies.pop())
PY
