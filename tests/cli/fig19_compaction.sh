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
#  - up to mid-ring: the run's BW transit from t_start to r~ = 0.5 (bw.csv, linear between points)
#    and the inner surface then (surfaces.csv); the model's from model.csv, which holds every k-th
#    sample (to within one of its rows); their relative differences;
#  - Fig. 20: P_d,BW at mid-ring, the power-law and exponential fits over 0.1 <= r~ <= 0.9 (from
#    model.csv's rows: within 1 %), and rho_p phi_comp u^2 = P_d,BW (phi_comp - phi0) / phi_comp
#    (Eq. 22; the example uses the model's own u); the resolutions of the mid-ring comparison;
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
# Up to mid-ring.
num = lambda k: float(row[k])
bw = [(float(r["t_scaled"]), float(r["r_scaled"])) for r in csv.DictReader(open(os.path.join(d, "fig19", "C-12-24-0.6-s1", "bw.csv")))]
k = next(k for k, (t, r) in enumerate(bw) if r >= 0.5)
t_mid = bw[k][0] if k == 0 else bw[k - 1][0] + (0.5 - bw[k - 1][1]) / (bw[k][1] - bw[k - 1][1]) * (bw[k][0] - bw[k - 1][0])
t0 = num("t_start")
assert math.isclose(num("mid_transit_run"), t_mid - t0, rel_tol=1e-6), (row["mid_transit_run"], t_mid - t0)
surfaces = [(float(r["t_scaled"]), float(r["r_in_scaled"])) for r in csv.DictReader(open(os.path.join(d, "fig19", "C-12-24-0.6-s1", "surfaces.csv")))]
r_in_run = min(surfaces, key=lambda p: abs(p[0] - t_mid))[1]
assert math.isclose(num("mid_r_in_run"), r_in_run, rel_tol=1e-6, abs_tol=1e-12), (row["mid_r_in_run"], r_in_run)
mt = [float(m["t_scaled"]) for m in model]
spacing = mt[1] - mt[0]  # model.csv's row spacing in t~
t_model = next(float(m["t_scaled"]) for m in model if float(m["r_BW_scaled"]) >= 0.5)
assert t_model - spacing - 1e-9 <= t0 + num("mid_transit_model") <= t_model + 1e-9, (row["mid_transit_model"], t_model - t0)
first_after = next(k for k, m in enumerate(model) if float(m["t_scaled"]) >= t_mid)
lo, hi = sorted((float(model[first_after]["r_in_scaled"]), float(model[max(first_after - 1, 0)]["r_in_scaled"])))
assert lo - 1e-9 <= num("mid_r_in_model") <= hi + 1e-9, (row["mid_r_in_model"], lo, hi)
for rel, a, b in (("mid_transit_model_over_run_minus_1", "mid_transit_model", "mid_transit_run"),
                  ("mid_r_in_model_over_run_minus_1", "mid_r_in_model", "mid_r_in_run")):
    assert math.isclose(num(rel), num(a) / num(b) - 1, rel_tol=1e-6, abs_tol=1e-9), (rel, row)
# Fig. 20 from model.csv's rows.
pts = [(float(m["r_BW_scaled"]), float(m["P_d_BW_Pa"])) for m in model]
fit = [(r, math.log(p)) for r, p in pts if 0.1 <= r <= 0.9 and p > 0]
def line(xs, ys):
    n = len(xs); mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs); syy = sum((y - my) ** 2 for y in ys); sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    return sxy / sxx, sxy * sxy / (sxx * syy)
b, r2p = line([math.log(r) for r, _ in fit], [y for _, y in fit])
_, r2e = line([r for r, _ in fit], [y for _, y in fit])
assert len(fit) >= 10 and math.isclose(num("P_d_BW_exponent"), b, rel_tol=1e-2), (row["P_d_BW_exponent"], b)
assert abs(num("P_d_BW_power_r2") - r2p) < 1e-2 and abs(num("P_d_BW_exponential_r2") - r2e) < 1e-2, (row, r2p, r2e)
p_mid = next(p for r, p in pts if r >= 0.5)
assert math.isclose(num("P_d_BW_mid_Pa"), p_mid, rel_tol=2e-2), (row["P_d_BW_mid_Pa"], p_mid)
# The example takes rho_p phi_comp u^2 from the model's own u behind the BW; Eq. 22 says it is
# P_d,BW (phi_comp - phi0) / phi_comp.
assert math.isclose(num("P_d_momentum_mid_Pa"), num("P_d_BW_mid_Pa") * (phic - phi0) / phic, rel_tol=1e-6), row
# Resolutions: a band's crossing at the run's V~_BW plus one sample, over the transit; a band's
# width over the inner surface's displacement.
radii = sorted({float(r["r_scaled"]) for r in field})
band = radii[1] - radii[0]
assert math.isclose(num("mid_transit_resolution"), (band / num("V_BW_run") + times[1] - times[0]) / num("mid_transit_run"),
                    rel_tol=1e-6), row
assert math.isclose(num("mid_r_in_resolution"), band / num("mid_r_in_run"), rel_tol=1e-6), row
print("fig19_compaction: %d model samples and %d front points recompute; mid-ring and Fig. 20 columns too" % (len(model), len(points)))
PY
echo "fig19_compaction: ok"
