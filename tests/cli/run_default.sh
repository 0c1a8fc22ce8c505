#!/usr/bin/env bash
# The main job on a short default scene: it finishes, writes its results, and the summary
# holds the keys the README and issue promise with physically sane values.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"
"$exe" run --t-end 1.0 --vtk-every 0.5 --no-plot --out "$out" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
for f in summary.json timeseries.csv grains.pvd charge.pvd grains_0000.vtp charge_0000.vtu; do
  [ -s "$out/$f" ] || { echo "missing $f"; exit 1; }
done
/usr/bin/python3 - "$out/summary.json" <<'PY'
import json, math, sys
s = json.load(open(sys.argv[1]))
for key in ["label", "M_over_C", "tau_s", "V_G_phi_m_s", "V_mean_m_s", "converged", "V_mean_con_m_s", "particles",
            "elements", "steps",
            "wall_s", "energy_balance_error"]:
    assert key in s, key
# Eq. 1 and Eq. 5 for C-12-50-0.84 with rho_p = 2700 (shared/reference/systems.csv): 22.77, 3.288 us.
assert abs(s["M_over_C"] - 22.765) < 0.01, s["M_over_C"]
assert abs(s["tau_s"] - 3.2878e-6) < 1e-9, s["tau_s"]
# By t = tau the ring has started to move outwards but is still far below the Gurney velocity,
# and still accelerating: no converged value may be reported (issue 11, honest names).
assert 0.0 < s["V_mean_m_s"] < s["V_G_phi_m_s"], s["V_mean_m_s"]
assert s["converged"] is False and s["V_mean_con_m_s"] is None, (s["converged"], s["V_mean_con_m_s"])
assert s["V_mean_growth_per_tau"] is None or s["V_mean_growth_per_tau"] > 0.01, s["V_mean_growth_per_tau"]
# Coupled energy budget (chemical = products + grains + elastic + dissipated) within 1 %.
assert s["energy_balance_error"] < 0.01, s["energy_balance_error"]
# 1/4 of the 25 957 discs of the full ring (systems.csv), within 5 %.
assert abs(s["particles"] / (25957 / 4) - 1) < 0.05, s["particles"]
print("run_default: summary ok")
PY
# The time series carries every energy term: they add up to the initial (chemical) energy with
# exactly the balance error the run reports, row by row.
/usr/bin/python3 - "$out/timeseries.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
terms = ["grain_kinetic_J", "products_internal_J", "products_kinetic_J", "elastic_J", "dissipated_J"]
total = lambda r: sum(float(r[k]) for k in terms)
e0 = total(rows[0])
assert e0 > 0 and float(rows[0]["grain_kinetic_J"]) == 0.0, rows[0]
for r in rows:
    err = abs(total(r) - e0) / e0
    assert abs(err - float(r["energy_balance_error"])) < 1e-9 + 1e-6 * err, (r["t_over_tau"], err, r["energy_balance_error"])
assert float(rows[-1]["dissipated_J"]) > 0 and float(rows[-1]["elastic_J"]) > 0, rows[-1]
print("run_default: energy columns ok over", len(rows), "samples")
PY
# The thermo table: on stdout and in run.log, a line at the start, every --thermo steps, at the end.
grep -q "^     step    t/tau     V_mean" "$out/run.log" || { echo "run.log has no thermo header"; exit 1; }
lines=$(grep -cE '^ +[0-9]+ +[0-9.]+ ' "$out/run.log")
steps=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['steps'])" "$out/summary.json")
[ "$lines" -eq $((steps / 500 + 2)) ] || { echo "run.log: $lines thermo lines for $steps steps"; exit 1; }
grep -q "^     step    t/tau     V_mean" "$out.log" || { echo "no thermo table on stdout"; exit 1; }
echo "run_default: ok"
