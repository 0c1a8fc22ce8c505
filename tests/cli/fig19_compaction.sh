#!/usr/bin/env bash
# examples/fig19_compaction on one small run (C-12-24-0.6 on a 22.5-degree wedge, about a second):
# every number it writes recomputes from the run's own files with the paper's equations:
#  - V~_BW of the run is the run's summary value (the same tracker settings);
#  - the model starts at the sample before the inner gas pressure reaches 1 % of its peak, at the
#    planar shock Hugoniot speed V_BW,0 = V_in,0 phi_comp/(phi_comp - phi0), V_in,0^2 =
#    P (phi_comp - phi0)/(rho_p phi_comp phi0) (Eqs. 38-41) of the pressure that follows;
#  - along the model, mass conservation across the BW (Eq. 22): V_BW = u phi_comp/(phi_comp - phi0)
#    with u = V_in R_in/R_BW (Eq. 18, j = 1), and P_d,BW = rho_p phi_comp V_BW u (Eq. 28);
#  - each Eq. 29 point is the mean <P_d> of field.csv's bands inside the front at that sample;
#  - the figures exist.
set -euo pipefail
exe="$1"; out="$2"
examples="$(cd "$(dirname "$exe")/../examples" && pwd)"
[ -x "$examples/fig19_compaction" ] || { echo "fig19_compaction: example not built" >&2; exit 1; }
rm -rf "$out"; mkdir -p "$out"
"$exe" run --system C-12-24-0.6 --sector 22.5 --out "$out/run" --no-plot --vtk-every 0 > "$out/run.txt" 2>&1 ||
  { cat "$out/run.txt"; exit 1; }
"$examples/fig19_compaction" "$out/fig19" "$out/run" > "$out/fig19.txt" 2>&1 || { cat "$out/fig19.txt"; exit 1; }
for f in compaction.csv fig19_compaction.png fig20_dynamic_pressure.png; do
  [ -s "$out/fig19/$f" ] || { echo "fig19_compaction: no $f" >&2; cat "$out/fig19.txt" >&2; exit 1; }
done
/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "run", "summary.json")))
row = next(csv.DictReader(open(os.path.join(d, "fig19", "compaction.csv"))))
assert row["label"] == "C-12-24-0.6" and row["V_BW_model"] != "", row
assert math.isclose(float(row["V_BW_run"]), s["V_BW"], rel_tol=1e-8), (row["V_BW_run"], s["V_BW"])
assert math.isclose(float(row["phi0"]), s["phi0_achieved"], rel_tol=1e-8)
phi0, phic, rho = float(row["phi0"]), float(row["phi_comp"]), s["grain_density_kg_m3"]
field = [r for r in csv.DictReader(l for l in open(os.path.join(d, "run", "field.csv")) if not l.startswith("#"))]
times = sorted({float(r["t_scaled"]) for r in field})
gas = {float(r["t_scaled"]): float(r["P_gas_Pa"]) for r in field}
peak = max(gas.values())
k0 = next(k for k, t in enumerate(times) if gas[t] >= 0.01 * peak)
assert math.isclose(float(row["t_start"]), times[k0 - 1], rel_tol=1e-8), (row["t_start"], times[k0 - 1])
P = gas[times[k0]]
v_in0 = math.sqrt(P * (phic - phi0) / (rho * phic * phi0))
model = list(csv.DictReader(open(os.path.join(d, "fig19", "C-12-24-0.6-s1", "model.csv"))))
assert math.isclose(float(model[0]["V_BW_m_s"]), v_in0 * phic / (phic - phi0), rel_tol=1e-6), model[0]
R_in0, R_out0 = 0.012, 0.024
for m in model[1:]:
    R_in = R_in0 + float(m["r_in_scaled"]) * (R_out0 - R_in0)
    R_bw = R_in0 + float(m["r_BW_scaled"]) * (R_out0 - R_in0)
    u = float(m["V_in_m_s"]) * R_in / R_bw
    assert math.isclose(float(m["V_BW_m_s"]), u * phic / (phic - phi0), rel_tol=1e-6), m
    assert math.isclose(float(m["P_d_BW_Pa"]), rho * phic * float(m["V_BW_m_s"]) * u, rel_tol=1e-6), m
assert float(model[-1]["r_BW_scaled"]) >= 0.99 and row["model_reached_outer"] == "1"
by_time = {}
for r in field:
    by_time.setdefault(float(r["t_scaled"]), []).append((float(r["r_scaled"]), float(r["Pd_Pa"])))
points = list(csv.DictReader(open(os.path.join(d, "fig19", "C-12-24-0.6-s1", "front_pd.csv"))))
assert len(points) >= 5, len(points)
for p in points:
    t = min(times, key=lambda x: abs(x - float(p["t_scaled"])))
    c, w = float(p["r_centre_scaled"]), float(p["width_scaled"])
    inside = [pd for r, pd in by_time[t] if c - w / 2 <= r <= c + w / 2]
    assert int(p["bands"]) == len(inside) and math.isclose(float(p["P_d_Pa"]), sum(inside) / len(inside),
                                                           rel_tol=1e-6, abs_tol=1e-3), p
print("fig19_compaction: %d model samples and %d front points recompute" % (len(model), len(points)))
PY
echo "fig19_compaction: ok"
