#!/usr/bin/env bash
# A run that completes with an energy balance error above 1 % (heavy damping, xi = 0.9: the
# dashpot's work is accounted to first order in dt) says so: a warning line on stderr and
# energy_balance_warning in summary.json; a normal run (xi = 0.2) has neither (issue 13).
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
common=(--threads 1 --no-plot --vtk-every 0 --checkpoint-every 0 --thermo 0)
"$exe" run "${common[@]}" --xi 0.9 --out "$out/heavy" > "$out/heavy.log" 2> "$out/heavy.err" || { cat "$out/heavy.err"; exit 1; }
grep -q "^blastgran: warning: energy balance error reached 0\.0[1-9][0-9]*, above 0.01" "$out/heavy.err" ||
  { cat "$out/heavy.err"; echo "energy_warning: no warning for xi = 0.9"; exit 1; }
"$exe" run "${common[@]}" --t-end 2 --out "$out/normal" > "$out/normal.log" 2> "$out/normal.err" || { cat "$out/normal.err"; exit 1; }
! grep -q "energy balance" "$out/normal.err" || { cat "$out/normal.err"; echo "energy_warning: warning on a normal run"; exit 1; }
/usr/bin/python3 - "$out/heavy/summary.json" "$out/normal/summary.json" <<'PY'
import json, sys
heavy, normal = (json.load(open(p)) for p in sys.argv[1:3])
assert heavy["energy_balance_warning"] is True and heavy["energy_balance_error_max"] > 0.01, heavy["energy_balance_error_max"]
assert normal["energy_balance_warning"] is False and normal["energy_balance_error_max"] < 0.005, normal["energy_balance_error_max"]
print("energy_warning: ok (max balance error %.4f at xi 0.9, %.4f at 0.2)" % (heavy["energy_balance_error_max"], normal["energy_balance_error_max"]))
PY
