#!/usr/bin/env bash
# Every figure from a sweep in one command (scripts/render_figures.py, the wave studies' --from-runs):
# a small sweep (C-12-50-0.84 and C-12-50-0.52 on a 22.5-degree wedge, 2 seeds, t~ = 4) with one
# run marked unfinished, then
#  - every wave study, fig17 and fig19 draw their PNG, and the report its markdown, whose statements
#    of Figs. 10-20 are read off the studies' per-run tables;
#  - fig10/11's per-run table recomputes from each run's field.csv;
#  - a study's table.csv holds each finished run's own summary.json values bit for bit (the
#    shortest round-trip text on both sides), the unfinished run is left out and said so;
#  - a study's panel whose system the sweep lacks is left out and said so (fig09's thicker rings);
#  - the scratch copies of the runs are removed, the sweep folder is only read;
#  - refusals, each one line and exit 1: a study needing snapshots (fig15), a folder that is not a
#    sweep, no system of the study in the sweep, a seed folder in OUTDIR that the sweep did not give
#    (it is left in place).
set -euo pipefail
exe="$1"; out="$2"
bin="$(cd "$(dirname "$exe")" && pwd)"
examples="$bin/../examples"
scripts="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../scripts" && pwd)"
[ -x "$examples/fig13_inner_surface" ] || { echo "figures_from_runs: examples not built" >&2; exit 1; }
rm -rf "$out"; mkdir -p "$out"
"$exe" sweep --systems C-12-50-0.84,C-12-50-0.52 --seeds 2 --sector 22.5 --t-end 4 --jobs 2 --out "$out/sweep" \
  > "$out/sweep.txt" 2>&1 || { cat "$out/sweep.txt"; exit 1; }
# Mark one run unfinished, as a sweep killed in that run leaves it (no summary.json yet).
status="$out/sweep/runs/C-12-50-0.52-s2/status.json"
sed -i 's/"complete": true/"complete": false/; s/"status": "complete"/"status": "running"/' "$status"
mv "$out/sweep/runs/C-12-50-0.52-s2/summary.json" "$out/sweep/unfinished-summary.json"
find "$out/sweep" -type f -exec sha256sum {} + | sort > "$out/before.sha"

/usr/bin/python3 "$scripts/render_figures.py" --bin "$bin" --out "$out/figs" "$out/sweep" > "$out/render.txt" 2>&1 ||
  { cat "$out/render.txt"; exit 1; }
find "$out/sweep" -type f -exec sha256sum {} + | sort > "$out/after.sha"
cmp -s "$out/before.sha" "$out/after.sha" || { echo "figures_from_runs: the sweep folder changed" >&2; exit 1; }
[ ! -e "$out/figs/wave_studies/.runs" ] || { echo "figures_from_runs: scratch copies left" >&2; exit 1; }
[ -s "$out/figs/paper_comparison.md" ] || { echo "figures_from_runs: no report" >&2; exit 1; }
for study in fig07_rt_diagram fig08_wave_system fig09_trajectories fig10_11_profiles fig12_peak_decay \
             fig13_inner_surface fig14_front_width fig16_pressure_histories table2_waves; do
  [ -s "$out/figs/wave_studies/$study/$study.png" ] || { echo "figures_from_runs: no $study.png" >&2; cat "$out/render.txt"; exit 1; }
done
[ -s "$out/figs/wave_studies/fig17_durations/fig17_durations.png" ] &&
  [ -s "$out/figs/wave_studies/fig19_compaction/fig19_compaction.png" ] ||
  { echo "figures_from_runs: no fig17/fig19" >&2; cat "$out/render.txt"; exit 1; }
grep -q "C-12-50-0.52 seed 2: skipped, .*not complete (status running)" "$out/figs/wave_studies/fig13_inner_surface/study.log" ||
  { echo "figures_from_runs: the unfinished run was not reported" >&2; exit 1; }
grep -q "C-12-84-0.84: no finished run in the sweeps given; its panel is left out" \
  "$out/figs/wave_studies/fig09_trajectories/study.log" || { echo "figures_from_runs: missing panel not reported" >&2; exit 1; }

/usr/bin/python3 - "$out" "$scripts" <<'PY'
import csv, importlib.util, json, math, os, sys
import numpy as np
out = sys.argv[1]
# The profile reading on a hand-made profile: the innermost band (r~ 0.02, inside the margin of
# the inner surface at 0.0) holds the largest <P> and <u_p>; the peak is read beyond it, at
# r~ = 0.3, with its height above the lowest <P> behind it (0.5 at r~ = 0.2); past t~_BW,out nothing.
spec = importlib.util.spec_from_file_location("fig10_11", os.path.join(sys.argv[2], "plot_fig10_11_profiles.py"))
fig10_11 = importlib.util.module_from_spec(spec)
spec.loader.exec_module(fig10_11)
r = np.array([0.02, 0.1, 0.2, 0.3, 0.4])
row = lambda v: np.array([v])
field = {"P": row([9.0, 1.0, 0.5, 2.0, 1.5]), "u": row([50.0, 5.0, 4.0, 3.0, np.nan]),
         "phi": row([0.5, 0.8, 0.85, 0.9, 0.7]), "r_inner": row([0.0] * 5)}
assert fig10_11.profile_metrics(np.array([1.7]), r, field, 1.7, 3.0) == [2.0, 1.5, 5.0, 0.9]
assert all(math.isnan(x) for x in fig10_11.profile_metrics(np.array([1.7]), r, field, 1.7, 1.6))
study = os.path.join(out, "figs", "wave_studies", "fig13_inner_surface")
labels = {r["system_index"]: r["label"] for r in csv.DictReader(open(os.path.join(study, "systems.csv")))}
assert sorted(labels.values()) == ["C-12-50-0.52", "C-12-50-0.84"], labels
rows = list(csv.DictReader(open(os.path.join(study, "table.csv"))))
keys = ["V_BW", "V_TEW_t", "V_RW", "t_DW_in", "t_REW_h_in", "t_BW_out", "t_SSW_in", "r_cr"]
seen = []
for r in rows:
    label, seed = labels[str(int(float(r["system_index"])))], int(float(r["seed"]))
    seen.append((label, seed))
    s = json.load(open(os.path.join(out, "sweep", "runs", "%s-s%d" % (label, seed), "summary.json")))
    for k in keys:
        a, b = float(r[k]), s[k]
        assert (b is None and math.isnan(a)) or a == b, (label, seed, k, a, b)
    assert float(r["particles"]) == s["particles"] and float(r["packing_seed"]) == s["seed"], (r, s)
assert sorted(seen) == [("C-12-50-0.52", 1), ("C-12-50-0.84", 1), ("C-12-50-0.84", 2)], seen
fig09 = [r["label"] for r in csv.DictReader(open(os.path.join(out, "figs", "wave_studies", "fig09_trajectories", "systems.csv")))]
assert fig09 == ["C-12-50-0.84"], fig09
# The per-run tables of Figs. 12-14 (one row per finished run) and the report's statements on them.
for name, file, columns in (("fig12_peak_decay", "peak_decay_metrics.csv", ["P_peak_decay_rate", "Pd_peak_decay_rate",
                                                                  "P_peak_tempered_rate", "Pd_peak_tempered_rate", "Pd_over_P"]),
                            ("fig13_inner_surface", "inner_surface_metrics.csv", ["V_in_peak", "P_in_half_time"]),
                            ("fig14_front_width", "front_width_metrics.csv", ["front_widening"])):
    metrics = list(csv.DictReader(open(os.path.join(out, "figs", "wave_studies", name, file))))
    assert sorted((r["label"], int(r["seed"])) for r in metrics) == sorted(seen), (file, metrics)
    for r in metrics:  # every quantity found; positive but the rates that may rise and the widening
        for c in columns:
            assert r[c] != "" and math.isfinite(float(r[c])), (file, r)
            assert c in ("P_peak_tempered_rate", "Pd_peak_decay_rate", "Pd_peak_tempered_rate",
                         "front_widening") or float(r[c]) > 0, (file, c, r)
# Figs. 10-11's table: the profile nearest t~ = 1.7 and 2.6 of each run (field.csv), over the bands
# beyond r~_in + 0.05: its largest <P>, the peak's height above the lowest <P> behind it, the largest
# <u_p> and <phi_p>; empty once the BW has left the ring (waves.json's t~_BW,out).
profiles = list(csv.DictReader(open(os.path.join(out, "figs", "wave_studies", "fig10_11_profiles", "profile_metrics.csv"))))
assert sorted((r["label"], int(r["seed"])) for r in profiles) == sorted(seen), profiles
read = 0
for r in profiles:
    run = os.path.join(out, "sweep", "runs", "%s-s%s" % (r["label"], r["seed"]))
    field = [[float(x) for x in l.split(",")] for l in open(os.path.join(run, "field.csv")) if l[0].isdigit()]
    t_out = json.load(open(os.path.join(run, "waves.json")))["t_BW_out"]
    times = sorted({x[0] for x in field})
    for time, tag in ((1.7, "t17"), (2.6, "t26")):
        names = [n % tag for n in ("P_peak_%s_Pa", "P_amplitude_%s_Pa", "u_p_peak_%s_m_s", "phi_peak_%s")]
        if t_out is not None and time > t_out:
            assert all(r[n] == "" for n in names), (r, t_out)
            continue
        t = min(times, key=lambda x: abs(x - time))
        sample = [x for x in field if x[0] == t and x[1] > x[6] + 0.05]  # r~ beyond r~_in + 0.05
        P = [x[2] for x in sample if math.isfinite(x[2])]
        at = P.index(max(P))
        want = (P[at], P[at] - min(P[: at + 1]), max(x[4] for x in sample if math.isfinite(x[4])),
                max(x[5] for x in sample if math.isfinite(x[5])))
        for name, value in zip(names, want):
            assert math.isclose(float(r[name]), value, rel_tol=1e-9, abs_tol=1e-9), (r, name, value)
        read += 1
assert read >= len(profiles), (read, len(profiles))  # at t~ = 1.7 every run's BW is inside the ring
report = open(os.path.join(out, "figs", "paper_comparison.md")).read()
def claim_row(cid):
    return next(line for line in report.splitlines() if line.startswith("| %s |" % cid))
for cid in ("ppeak-decay", "pdpeak-decay", "pd-order", "vin-phi0", "front-widens", "front-width", "peak-phi0"):
    row = claim_row(cid)
    assert "needs a study" not in row and "C-12-50-0.52" in row, row
# The dense ring is a Fig. 17, 19 and 20 system (the loose one is not in FIG17_SYSTEMS, and its BW
# is not tracked by t~ = 4: no compaction model, so pd-bw's orderings are not measured).
assert "| not measured |" in claim_row("pd-bw"), claim_row("pd-bw")
for cid in ("durations-I", "durations-II", "compaction-model", "pd-bw-power"):
    row = claim_row(cid)
    assert "needs a study" not in row and "not measured" not in row and "C-12-50-0.84" in row, row
print("figures_from_runs: %d rows equal their summaries; panels as found; Figs. 10-20 statements read" % len(rows))
PY

# Refusals: one line on stderr, exit 1.
refuse() {  # expected-text program args...
  local want="$1"; shift
  local code=0; "$@" > /dev/null 2> "$out/err.txt" || code=$?
  [ "$code" -eq 1 ] && [ "$(wc -l < "$out/err.txt")" -eq 1 ] && grep -q "$want" "$out/err.txt" ||
    { echo "figures_from_runs: expected a refusal ($want), exit $code:"; cat "$out/err.txt"; exit 1; }
}
refuse "needs grain snapshots" "$examples/fig15_force_chains" "$out/x15" --from-runs "$out/sweep"
refuse "is not a sweep folder" "$examples/fig13_inner_surface" "$out/x13" --from-runs "$out/figs"
refuse "none of the study's systems" "$examples/fig08_wave_system" "$out/x08" --from-runs "$out/sweep" --systems S-12-24-0.61
# A seed folder the sweeps did not give (left from an earlier study) would join the figure: refused.
"$examples/fig13_inner_surface" "$out/x13b" --from-runs "$out/sweep" > /dev/null 2>&1
mkdir -p "$out/x13b/C-12-50-0.84/seed9"
refuse "seed9' is not a run of the sweeps given" "$examples/fig13_inner_surface" "$out/x13b" --from-runs "$out/sweep"
[ -d "$out/x13b/C-12-50-0.84/seed9" ] || { echo "figures_from_runs: the user's folder was removed" >&2; exit 1; }
echo "figures_from_runs: ok"
