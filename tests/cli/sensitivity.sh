#!/usr/bin/env bash
# The sensitivity study's small variant (benchmarks/sensitivity/sensitivity.py --quick): two thin
# rings (C-12-24-0.8 dense, C-12-24-0.6 loose), two seeds, levels base and damping_0.5 (one sweep
# folder each, the level's scene file through `sweep --scene`) and the tracker level arrival_0.3
# (the base runs re-tracked by `analyze`). Checks that every mean, sd, paired shift and drop (with
# its standard error) in levels.csv / drops.csv recomputes from the runs' own summary.json and
# waves.json, that the damping level's runs really ran at xi = 0.5 on the base's packings, and
# that a second call starts no run and writes the same tables.
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
study="$here/../../benchmarks/sensitivity/sensitivity.py"
rm -rf "$out"; mkdir -p "$out"
args=(--exe "$exe" --work "$out/w" --out "$out/r" --seeds 2 --jobs 2 --quick)
/usr/bin/python3 "$study" "${args[@]}" > "$out/first.txt" 2>&1 || { cat "$out/first.txt"; exit 1; }
cp "$out/r/levels.csv" "$out/levels1.csv"; cp "$out/r/drops.csv" "$out/drops1.csv"

/usr/bin/python3 - "$out" <<'PY'
import csv, json, math, os, statistics, sys
d = sys.argv[1]
levels = list(csv.DictReader(open(os.path.join(d, "r", "levels.csv"))))
drops = {r["level"]: r for r in csv.DictReader(open(os.path.join(d, "r", "drops.csv")))}
dense, loose = "C-12-24-0.8", "C-12-24-0.6"
assert [(r["level"], r["system"]) for r in levels] == [
    (l, s) for l in ("base", "damping_0.5", "arrival_0.3") for s in (dense, loose)], levels
assert list(drops) == ["base", "damping_0.5", "arrival_0.3"]

def run_values(level, system, key):
    out = {}
    for seed in (1, 2):
        if level == "arrival_0.3":
            w = json.load(open(os.path.join(d, "w", "tracker", level, f"{system}-s{seed}", "waves.json")))
        else:
            w = json.load(open(os.path.join(d, "w", level, "runs", f"{system}-s{seed}", "summary.json")))
            if level == "damping_0.5":
                assert w["damping_ratio"] == 0.5, w["damping_ratio"]
                base = json.load(open(os.path.join(d, "w", "base", "runs", f"{system}-s{seed}", "summary.json")))
                assert base["damping_ratio"] == 0.2 and w["phi0_achieved"] == base["phi0_achieved"]
        out[seed] = w[key]
    return out

close = lambda a, b, tol: math.isclose(float(a), b, rel_tol=tol, abs_tol=1e-12)
for r in levels:
    v = run_values(r["level"], r["system"], "V_BW")
    assert None not in v.values(), (r, v)
    assert close(r["V_BW_mean"], statistics.mean(v.values()), 1e-4), r
    assert close(r["V_BW_sd"], statistics.stdev(v.values()), 2e-3), r
    b = run_values("base", r["system"], "V_BW")
    shift = statistics.mean(v[s] / b[s] - 1 for s in v)
    if r["level"] == "base":
        assert float(r["V_BW_shift"]) == 0.0
    else:
        assert close(r["V_BW_shift"], shift, 2e-3) or abs(shift) < 1e-6, (r, shift)
    assert r["n_runs"] == "2" and r["n_failed"] == "0"
for level, r in drops.items():
    vd, vl = run_values(level, dense, "V_BW"), run_values(level, loose, "V_BW")
    md, ml = statistics.mean(vd.values()), statistics.mean(vl.values())
    want = 1 - ml / md
    se = (ml / md) * math.sqrt((statistics.stdev(vd.values()) / math.sqrt(2) / md) ** 2 +
                               (statistics.stdev(vl.values()) / math.sqrt(2) / ml) ** 2)
    assert close(r["drop_phi0_12"], want, 1e-3), (level, r["drop_phi0_12"], want)
    assert close(r["drop_phi0_12_se"], se, 1e-2), (level, r["drop_phi0_12_se"], se)
    assert r["drop_MC"] == "" and r["drop_phi0_48"] == ""  # their systems are not in the quick variant
    if level != "base":
        b = float(drops["base"]["drop_phi0_12"])
        assert close(r["drop_phi0_12_change"], float(r["drop_phi0_12"]) - b, 2e-3) or abs(float(r["drop_phi0_12"]) - b) < 1e-6
print("sensitivity: tables recompute from the runs")
PY

/usr/bin/python3 "$study" "${args[@]}" > "$out/second.txt" 2>&1 || { cat "$out/second.txt"; exit 1; }
for level in base damping_0.5; do
  grep -q "0 to run" "$out/w/$level.txt" || { echo "sensitivity: the second call ran $level again" >&2; cat "$out/w/$level.txt" >&2; exit 1; }
done
cmp "$out/levels1.csv" "$out/r/levels.csv" && cmp "$out/drops1.csv" "$out/r/drops.csv"
echo "sensitivity: ok"
