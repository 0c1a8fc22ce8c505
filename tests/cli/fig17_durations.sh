#!/usr/bin/env bash
# examples/fig17_durations on one small run (C-12-24-0.8 on a 22.5-degree wedge, about a second):
#  - one row per tracked band, whose measured durations are the run's own bands.csv values (the
#    same tracker settings);
#  - where the model is evaluated, Eqs. 12-17: Dt~_I + Dt~_II = t~_RW - t~_BW (Eqs. 15-16) and
#    Dt~_III = (1 - r~)(1/V~_RW + 1/V~_BW) (Eq. 17) with the run's waves.json speeds and times;
#  - runs.csv names the RW speed used; the figure exists.
set -euo pipefail
exe="$1"; out="$2"
examples="$(cd "$(dirname "$exe")/../examples" && pwd)"
[ -x "$examples/fig17_durations" ] || { echo "fig17_durations: example not built" >&2; exit 1; }
rm -rf "$out"; mkdir -p "$out"
"$exe" run --system C-12-24-0.8 --sector 22.5 --out "$out/run" --no-plot --vtk-every 0 > "$out/run.txt" 2>&1 ||
  { cat "$out/run.txt"; exit 1; }
"$examples/fig17_durations" "$out/fig17" "$out/run" > "$out/fig17.txt" 2>&1 || { cat "$out/fig17.txt"; exit 1; }
[ -s "$out/fig17/fig17_durations.png" ] || { echo "fig17_durations: no figure" >&2; cat "$out/fig17.txt" >&2; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, os, sys
d = sys.argv[1]
w = json.load(open(os.path.join(d, "run", "waves.json")))
bands = list(csv.DictReader(open(os.path.join(d, "run", "bands.csv"))))
rows = list(csv.DictReader(open(os.path.join(d, "fig17", "durations.csv"))))
run = next(csv.DictReader(open(os.path.join(d, "fig17", "runs.csv"))))
assert len(rows) == len(bands) > 3, (len(rows), len(bands))
num = lambda s: None if s in ("", "nan") else float(s)
for r, b in zip(rows, bands):
    assert math.isclose(float(r["r_scaled"]), float(b["r_scaled"]), rel_tol=1e-8)
    for q in ("dt_I", "dt_II", "dt_III"):
        x, y = num(r[q + "_run"]), num(b[q])
        assert (x is None) == (y is None) and (x is None or math.isclose(x, y, rel_tol=1e-7, abs_tol=1e-9)), (q, r, b)
assert run["model"] == "1" and run["rw_speed"] in ("V_RW", "V_RW_fit"), run
V_BW, V_TEW, V_RW = w["V_BW"], w["V_TEW_t"], w[run["rw_speed"]]
t_out = w["t_DW_in"] + 1 / V_BW
evaluated = 0
for r in rows:
    x = float(r["r_scaled"])
    t_bw, t_rw = w["t_DW_in"] + x / V_BW, t_out + (1 - x) / V_RW
    I, II, III = num(r["dt_I_model"]), num(r["dt_II_model"]), num(r["dt_III_model"])
    if I is not None:
        assert II is not None and math.isclose(I + II, t_rw - t_bw, rel_tol=1e-6), r
        evaluated += 1
    if III is not None:
        assert math.isclose(III, (1 - x) * (1 / V_RW + 1 / V_BW), rel_tol=1e-6), r
        evaluated += 1
assert evaluated == len(rows), (evaluated, len(rows))
# duration_metrics.csv: per duration the bands with both values, the quartiles of model / run - 1
# (linear between order statistics) and the median resolution (half a band's crossing by each of
# the duration's two waves plus one sample interval, over the run's duration).
metrics = next(csv.DictReader(open(os.path.join(d, "fig17", "duration_metrics.csv"))))
times = sorted({float(l.split(",")[0]) for l in open(os.path.join(d, "run", "field.csv")) if l[0].isdigit()})
band, sample = float(rows[1]["r_scaled"]) - float(rows[0]["r_scaled"]), times[1] - times[0]
of = lambda a, b: 0.5 * band * (1 / a + 1 / b) + sample  # each arrival: half a band's crossing, half a sample
resolution = {"dt_I": of(V_BW, V_TEW), "dt_II": of(V_TEW, V_RW), "dt_III": of(V_BW, V_RW)}
def quantile(x, q):
    x = sorted(x); at = q * (len(x) - 1); k = int(at)
    return x[k] + (at - k) * (x[k + 1] - x[k]) if k + 1 < len(x) else x[k]
for q in ("dt_I", "dt_II", "dt_III"):
    pairs = [(num(r[q + "_run"]), num(r[q + "_model"])) for r in rows]
    pairs = [(a, b) for a, b in pairs if a is not None and b is not None and a > 0]
    assert int(metrics[q + "_bands"]) == len(pairs), (q, metrics)
    if len(pairs) < 3:
        assert metrics[q + "_rel_median"] == "", (q, metrics)
        continue
    rel = [b / a - 1 for a, b in pairs]
    for name, value in (("_rel_q25", quantile(rel, 0.25)), ("_rel_median", quantile(rel, 0.5)),
                        ("_rel_q75", quantile(rel, 0.75)), ("_resolution", quantile([resolution[q] / a for a, _ in pairs], 0.5))):
        assert math.isclose(float(metrics[q + name]), value, rel_tol=1e-5, abs_tol=1e-6), (q + name, metrics[q + name], value)
print("fig17_durations: %d bands, model evaluated on each; duration_metrics.csv recomputes" % len(rows))
PY
echo "fig17_durations: ok"
