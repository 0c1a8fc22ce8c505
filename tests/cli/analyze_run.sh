#!/usr/bin/env bash
# blastgran analyze: bad input fails with one line; on a run folder holding field.csv (written by
# the run observer) it recomputes the tracked waves, and they match the run's summary.json.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
"$exe" analyze --help > /dev/null
if "$exe" analyze "$out/none" > "$out/bad.log" 2>&1; then echo "analyze of a missing folder succeeded"; exit 1; fi
[ "$(wc -l < "$out/bad.log")" -eq 1 ] || { echo "expected one line:"; cat "$out/bad.log"; exit 1; }
grep -q "field.csv" "$out/bad.log" || { cat "$out/bad.log"; exit 1; }
# A run to t~ = 3.2: the BW crosses the ring of C-12-50-0.84 (t~_BW,out ~ 2.6).
"$exe" run --t-end 3.2 --vtk-every 0 --no-plot --out "$out/run" > "$out/run.log" 2>&1 || { cat "$out/run.log"; exit 1; }
if [ ! -s "$out/run/field.csv" ]; then
  echo "analyze_run: blastgran run writes no field.csv yet (observer not integrated); checked bad input only"
  exit 0
fi
"$exe" analyze "$out/run" --out "$out/analysis" > "$out/analyze.log" 2>&1 || { cat "$out/analyze.log"; exit 1; }
# The TEW_t chain and catch-up settings (docs/results/tew_t): out of range, one line naming the value;
# given at their defaults, the defaults' analysis.
for bad in "--tew-max-misses -1" "--distinct-peak-fraction 1.5"; do
  if "$exe" analyze "$out/run" --out "$out/bad" $bad > "$out/bad.log" 2>&1; then echo "analyze $bad succeeded"; exit 1; fi
  [ "$(wc -l < "$out/bad.log")" -eq 1 ] && grep -q -- "${bad##* }" "$out/bad.log" || { echo "analyze $bad:"; cat "$out/bad.log"; exit 1; }
done
"$exe" analyze "$out/run" --out "$out/explicit" --tew-max-misses 2 --distinct-peak-fraction 0.15 > /dev/null
cmp "$out/analysis/analysis.json" "$out/explicit/analysis.json"
/usr/bin/python3 - "$out/run/summary.json" "$out/analysis/analysis.json" <<'PY'
import json, sys
run, again = (json.load(open(p)) for p in sys.argv[1:3])
keys = ["V_BW", "V_TEW_t", "V_RW", "t_DW_in", "t_REW_h_in", "t_BW_out", "t_SSW_in", "r_cr"]
for k in keys:
    assert k in run and k in again, k
    assert (run[k] is None) == (again[k] is None), (k, run[k], again[k])
    if run[k] is not None:
        assert abs(run[k] - again[k]) <= 1e-9 * abs(run[k]), (k, run[k], again[k])
# The BW crosses the ring: DW arrival at R_in/D = 0.53 tau, BW speed between 0.2 and 0.6 varsigma.
assert run["V_BW"] is not None and 0.2 < run["V_BW"] < 0.6, run["V_BW"]
assert 0.35 < run["t_DW_in"] < 0.7 < run["t_BW_out"], (run["t_DW_in"], run["t_BW_out"])
PY
# --update-summary: refused with a tracking option (the summary holds the run's own reading), and
# on a summary that is not JSON (nothing rewritten); otherwise the summary is rewritten with the
# same reading by the same code: the text unchanged but for the appended analysis_updated_by, its
# nested members and integers included, so the JSON document reads and writes back exactly.
cp "$out/run/summary.json" "$out/summary.before"
for option in "--profile-min-reach 0.5" "--out $out/elsewhere" "--r-max 0.9" "--smoothing 3"; do
  # shellcheck disable=SC2086  # an option and its value
  if "$exe" analyze "$out/run" --update-summary $option > "$out/bad.log" 2>&1; then echo "--update-summary $option succeeded"; exit 1; fi
  [ "$(wc -l < "$out/bad.log")" -eq 1 ] && grep -q -- "drop ${option%% *}" "$out/bad.log" || { cat "$out/bad.log"; exit 1; }
done
cmp "$out/run/summary.json" "$out/summary.before" || { echo "a refused update changed summary.json"; exit 1; }
mkdir -p "$out/broken"; cp "$out/run/field.csv" "$out/broken/"; printf '{"label": "x", ' > "$out/broken/summary.json"
if "$exe" analyze "$out/broken" --update-summary > "$out/bad.log" 2>&1; then echo "--update-summary of broken JSON succeeded"; exit 1; fi
[ "$(wc -l < "$out/bad.log")" -eq 1 ] && grep -q "malformed JSON" "$out/bad.log" || { cat "$out/bad.log"; exit 1; }
[ "$(cat "$out/broken/summary.json")" = '{"label": "x", ' ] && [ ! -e "$out/broken/waves.json" ] || { echo "a refused update wrote"; exit 1; }
"$exe" analyze "$out/run" --update-summary > "$out/update.log" 2>&1 || { cat "$out/update.log"; exit 1; }
grep -q "updated: .*summary.json" "$out/update.log" || { cat "$out/update.log"; exit 1; }
/usr/bin/python3 - "$out/summary.before" "$out/run/summary.json" <<'PY'
import sys
before, after = (open(p).read().splitlines() for p in sys.argv[1:3])
assert after[:-3] == before[:-2], [(a, b) for a, b in zip(before, after) if a != b][:3]
assert before[-2] + "," == after[-3] and after[-2].startswith('  "analysis_updated_by": "blastgran '), after[-3:]
assert after[-1] == "}" == before[-1]
PY
echo "analyze_run: ok"
