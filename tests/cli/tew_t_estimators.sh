#!/usr/bin/env bash
# Smoke test of benchmarks/tew_t/tew_t_estimators.py (docs/results/tew_t): on a short dense-ring run
# it times the TEW_t three ways on the tracker's bands and reports each next to the run's V~_BW.
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"; mkdir -p "$out"
"$exe" run --system C-12-50-0.84 --sector 22.5 --t-end 4 --threads 1 --out "$out/run" --no-plot --vtk-every 0 > "$out/run.log"
/usr/bin/python3 "$here/../../benchmarks/tew_t/tew_t_estimators.py" --out "$out/tew.csv" "$out/run" > "$out/table.md"
/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/tew.csv")))
summary = json.load(open(sys.argv[1] + "/run/summary.json"))
assert [r["estimator"] for r in rows] == ["tracker", "two-line", "drop90"], rows
for r in rows:
    assert int(r["bands"]) >= 5, r                       # the tracker found a TEW_t in several bands
    assert float(r["V_BW"]) == float("%.4g" % summary["V_BW"]), (r, summary["V_BW"])
    assert 0.3 < float(r["ratio"]) < 1.5, r              # a wave speed of the BW's order, not a fit gone wrong
    assert math.isfinite(float(r["dDt_I_dr"])), r
print("tew_t_estimators: " + ", ".join("%s %.2f" % (r["estimator"], float(r["ratio"])) for r in rows))
PY
