#!/usr/bin/env bash
# run.svg, the plot the driver draws itself (issue 14: no Python in a run): well-formed XML, two
# panels whose drawn points map back to timeseries.csv through the axis transform the SVG
# declares, the V_mean = V_G,phi line at 1, the pressure on a log axis drawn where positive;
# --no-plot writes none and changes no other output.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out" "$out-noplot"
"$exe" run --t-end 1.0 --vtk-every 0 --out "$out" > "$out.log" 2>&1 || { cat "$out.log"; exit 1; }
grep -q "plot: $out/run.svg" "$out.log" || { echo "no plot line"; cat "$out.log"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, os, sys
import xml.etree.ElementTree as ET
folder = sys.argv[1]
ns = {"s": "http://www.w3.org/2000/svg"}
root = ET.parse(os.path.join(folder, "run.svg")).getroot()  # raises on malformed XML
assert root.tag == "{http://www.w3.org/2000/svg}svg", root.tag
rows = list(csv.DictReader(open(os.path.join(folder, "timeseries.csv"))))
summary = json.load(open(os.path.join(folder, "summary.json")))
panels = root.findall("s:g[@class='panel']", ns)
assert len(panels) == 2, len(panels)

def transform(g):
    a = {k[5:]: g.get(k) for k in g.keys() if k.startswith("data-")}
    log = a["y-scale"] == "log"
    x0, x1, y0, y1 = (float(a[k]) for k in ("x-min", "x-max", "y-min", "y-max"))
    left, right, top, bottom = (float(a[k]) for k in ("left", "right", "top", "bottom"))
    Y = (lambda y: math.log10(y)) if log else (lambda y: y)
    to_x = lambda px: x0 + (px - left) / (right - left) * (x1 - x0)
    to_y = lambda py: Y(y0) + (bottom - py) / (bottom - top) * (Y(y1) - Y(y0))  # axis units
    # 0.005 px of rounding (two decimals) in data units
    tol_x = 0.006 * (x1 - x0) / (right - left)
    tol_y = 0.006 * (Y(y1) - Y(y0)) / (bottom - top)
    return to_x, to_y, Y, tol_x, tol_y, log

def points(g):
    lines = g.findall("s:polyline[@class='series']", ns)
    assert len(lines) == 1, len(lines)
    return [tuple(map(float, p.split(","))) for p in lines[0].get("points").split()]

def check(g, xs, ys):
    to_x, to_y, Y, tol_x, tol_y, _ = transform(g)
    pts = points(g)
    assert len(pts) == len(xs), (len(pts), len(xs))
    for k in (0, len(xs) // 2, -1):
        assert abs(to_x(pts[k][0]) - xs[k]) <= tol_x, (k, to_x(pts[k][0]), xs[k])
        assert abs(to_y(pts[k][1]) - Y(ys[k])) <= tol_y, (k, to_y(pts[k][1]), ys[k])
    # Tick labels are the numbers at their positions (y ticks: axis units, decades on a log axis).
    texts = [t for t in g.findall("s:text", ns) if t.get("class") is None]
    ticks = [t for t in texts if t.get("text-anchor") == "end"]
    assert len(ticks) >= 2, len(ticks)
    for t in ticks:
        assert abs(to_y(float(t.get("y"))) - Y(float(t.text))) <= tol_y + 1e-9, (t.text, t.get("y"))
    xticks = [t for t in texts if t.get("text-anchor") == "middle"]
    assert len(xticks) >= 2, len(xticks)
    for t in xticks:
        assert abs(to_x(float(t.get("x"))) - float(t.text)) <= tol_x + 1e-9, (t.text, t.get("x"))

t = [float(r["t_over_tau"]) for r in rows]
v = [float(r["V_mean_over_V_G_phi"]) for r in rows]
velocity, pressure = panels
check(velocity, t, v)
_, to_y, _, _, tol_y, log = transform(velocity)
assert not log
ref = velocity.findall("s:line[@class='reference']", ns)
assert len(ref) == 1 and ref[0].get("stroke-dasharray"), ref
assert abs(to_y(float(ref[0].get("y1"))) - 1.0) <= tol_y and ref[0].get("y1") == ref[0].get("y2"), ref[0].attrib
title = velocity.find("s:text[@class='title']", ns).text
assert title == "%s: mean ring velocity (V_G,phi = %.0f m/s)" % (summary["label"], summary["V_G_phi_m_s"]), title
assert velocity.find("s:text[@class='y-label']", ns).text == "V_mean / V_G,phi"
assert velocity.find("s:text[@class='x-label']", ns).text == "t / tau"
# The pressure panel: log axis, only the positive samples (zero until the detonation arrives).
assert transform(pressure)[5]
positive = [(float(r["t_over_tau"]), float(r["P_gas_in_Pa"]) / 1e9) for r in rows if float(r["P_gas_in_Pa"]) > 0]
assert 0 < len(positive) < len(rows), (len(positive), len(rows))
check(pressure, [p[0] for p in positive], [p[1] for p in positive])
assert float(pressure.get("data-x-min")) == t[0] and float(pressure.get("data-x-max")) == t[-1]
assert "GPa" in pressure.find("s:text[@class='y-label']", ns).text
print("run_plot: svg ok,", len(rows), "samples,", len(positive), "with gas pressure")
PY
# --no-plot: no run.svg, and every other output as with the plot.
"$exe" run --t-end 1.0 --vtk-every 0 --no-plot --out "$out-noplot" > "$out-noplot.log" 2>&1 ||
  { cat "$out-noplot.log"; exit 1; }
[ ! -e "$out-noplot/run.svg" ] || { echo "--no-plot wrote run.svg"; exit 1; }
! grep -q "plot:" "$out-noplot.log" || { echo "--no-plot printed a plot line"; exit 1; }
# The same results but for run.svg and the switch itself (summary.json's inputs.run.plot).
/usr/bin/python3 - "$out" "$out-noplot" <<'PY'
import json, os, sys
a, b = sys.argv[1:]
files = lambda d: sorted(f for f in os.listdir(d) if not f.startswith(".") and not f.endswith(".log")
                         and f not in ("run.svg", "status.json", "checkpoint.bin"))
assert files(a) == files(b), set(files(a)) ^ set(files(b))
for name in files(a):
    if name == "summary.json":
        sa, sb = (json.load(open(os.path.join(d, name))) for d in (a, b))
        assert sa["inputs"]["run"].pop("plot") is True and sb["inputs"]["run"].pop("plot") is False
        for key in ("wall_s", "wall_total_s", "setup_s", "particle_steps_per_s", "run_id"):
            sa.pop(key), sb.pop(key)
        assert sa == sb, {k: (sa.get(k), sb.get(k)) for k in set(sa) | set(sb) if sa.get(k) != sb.get(k)}
    else:
        assert open(os.path.join(a, name), "rb").read() == open(os.path.join(b, name), "rb").read(), name
print("run_plot: --no-plot changes nothing else,", len(files(a)), "files")
PY
echo "run_plot: ok"
