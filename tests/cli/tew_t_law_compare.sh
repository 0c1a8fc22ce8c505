#!/usr/bin/env bash
# Smoke test of benchmarks/tew_t/law_compare.py (docs/results/tew_t/hertz): one short dense-ring
# sweep with the linear spring and one with the Hertzian spring on the same seed (same packing),
# timed by tew_t_estimators.py and paired by seed. The stiffening contact, equal to k_n at 1 % of
# R*, carries the dense ring's BW faster (0.77 against 0.50 in the committed study).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
tools="$here/../../benchmarks/tew_t"
rm -rf "$out"; mkdir -p "$out"
printf '[grains]\nnormal_law = "hertz"\n' > "$out/hertz.toml"
common=(sweep --systems C-12-50-0.84 --seeds 1 --jobs 1 --t-end 4 --sector 22.5)
"$exe" "${common[@]}" --out "$out/linear" > "$out/linear.log"
"$exe" "${common[@]}" --scene "$out/hertz.toml" --out "$out/hertz" > "$out/hertz.log"
for law in linear hertz; do
  /usr/bin/python3 "$tools/tew_t_estimators.py" --out "$out/$law.csv" "$out/$law/runs" > /dev/null
done
/usr/bin/python3 "$tools/law_compare.py" --out "$out/compare.csv" "linear=$out/linear:$out/linear.csv" \
  "hertz=$out/hertz:$out/hertz.csv" > "$out/compare.md"
/usr/bin/python3 - "$out" <<'PY'
import csv, sys
rows = {r["law"]: r for r in csv.DictReader(open(sys.argv[1] + "/compare.csv"))}
assert set(rows) == {"linear", "hertz"}, rows
assert all(r["label"] == "C-12-50-0.84" and r["runs"] == "1" for r in rows.values()), rows
v = {law: float(r["V_BW"]) for law, r in rows.items()}
assert v["hertz"] > 1.2 * v["linear"], v   # the law reached the grains: the stiffer contact is faster
for r in rows.values():
    assert 0.3 < float(r["ratio_tracker"]) < 1.5, r
print("tew_t_law_compare: V_BW linear %.3f, hertz %.3f" % (v["linear"], v["hertz"]))
PY
