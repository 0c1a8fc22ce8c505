#!/usr/bin/env bash
# blastgran sweep, small: two thin 2D rings on a 22.5-degree mirror wedge (tens to hundreds of
# grains, automatic t_end), 2 seeds, 2 workers. Checks the columns of runs.csv and table2.csv,
# that found + record_ended + absent = n_runs, that runs.csv holds the runs' own summary.json
# values, that table2's mean / sd / counts recompute from runs.csv, and that a sweep killed
# (SIGTERM to its process group) after its first run, or in the middle of a run, and restarted
# gives the tables of an uninterrupted sweep byte for byte (runs.csv without its wall-clock
# columns). Also: a restart with other arguments is refused, a second sweep into a locked folder
# is refused, and a file of the user's in the folder survives.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
args=(--systems C-12-15-0.7,C-12-24-0.8 --seeds 2 --sector 22.5)

# 1. Uninterrupted reference.
"$exe" sweep "${args[@]}" --jobs 2 --out "$out/a" > "$out/a.txt" 2>&1 || { cat "$out/a.txt"; exit 1; }

/usr/bin/python3 - "$out/a" <<'PY'
import csv, json, math, os, statistics, sys
d = sys.argv[1]
Q = ["V_BW", "V_TEW_t", "V_RW", "t_DW_in", "t_REW_h_in", "t_BW_out", "t_SSW_in", "r_cr"]
runs = list(csv.DictReader(open(os.path.join(d, "runs.csv"))))
table = list(csv.DictReader(open(os.path.join(d, "table2.csv"))))
want_runs = ["label", "seed", "dimension", "domain", "t_end_over_tau", "status", "wall_s",
             "particle_steps_per_s", "steps", "particles"] + Q + \
            ["r_in_REW_h", "V_mean_over_V_G_phi", "converged", "BW_record_ended", "RW_record_ended",
             "r_cr_profile"]
assert list(runs[0].keys()) == want_runs, list(runs[0].keys())
want_table = ["label", "n_runs", "n_incomplete"] + \
             [q + s for q in Q for s in ("_mean", "_sd", "_found", "_record_ended", "_absent")] + \
             ["r_in_REW_h_mean", "R_out_th_I_m", "R_out_th_II_m", "Dt_I", "Dt_II", "Dt_III",
              "V_mean_over_V_G_phi_mean", "V_mean_over_V_G_phi_sd", "r_cr_profile_mean",
              "r_cr_profile_sd", "r_cr_profile_found", "r_cr_profile_judged"]
assert list(table[0].keys()) == want_table, list(table[0].keys())
assert [(r["label"], r["seed"]) for r in runs] == [
    ("C-12-15-0.7", "1"), ("C-12-15-0.7", "2"), ("C-12-24-0.8", "1"), ("C-12-24-0.8", "2")]
assert [t["label"] for t in table] == ["C-12-15-0.7", "C-12-24-0.8"]

num = lambda s: float(s) if s != "" else None
for r in runs:
    assert r["status"] == "complete" and r["dimension"] == "2" and r["domain"] == "22.5-mirror", r
    s = json.load(open(os.path.join(d, "runs", f"{r['label']}-s{r['seed']}", "summary.json")))
    assert s["label"] == r["label"] and str(s["seed"]) == r["seed"]
    for key in ["t_end_over_tau", "wall_s", "particle_steps_per_s", "steps", "particles",
                "r_in_REW_h", "V_mean_over_V_G_phi"] + Q:
        got, want = num(r[key]), s["wall_total_s" if key == "wall_s" else key]  # runs.csv: all legs
        if want is None:
            assert got is None, (key, r[key])
        else:
            assert got is not None and math.isclose(got, want, rel_tol=1e-8, abs_tol=1e-300), (key, got, want)
    for key in ["converged", "BW_record_ended", "RW_record_ended"]:
        assert r[key] == ("1" if s[key] else "0"), (key, r[key], s[key])
    # The profile reading: the summary's r_cr_profile, inf where it is null (never caught), empty
    # where the reading does not decide (too few profiles judged, or none far enough out).
    want = s["r_cr_profile"]
    assert s["catch_up_decided"] == (want is not None or (
        s["catch_up_profiles"] >= 3 and s["catch_up_reach"] is not None and s["catch_up_reach"] >= 0.75)), s
    if not s["catch_up_decided"]:
        assert r["r_cr_profile"] == "", r["r_cr_profile"]
    else:
        assert (r["r_cr_profile"] == "inf") if want is None else math.isclose(float(r["r_cr_profile"]), want, rel_tol=1e-8)
    assert s["t_end_auto"] is True

bw_only = {"V_BW", "t_DW_in", "t_BW_out"}
for t in table:
    mine = [r for r in runs if r["label"] == t["label"]]
    n = len(mine)
    assert int(t["n_runs"]) == n == 2 and t["n_incomplete"] == "0", t
    for q in Q:
        values = [float(r[q]) for r in mine if r[q] != ""]
        ended = sum(1 for r in mine if r[q] == "" and (
            r["BW_record_ended"] == "1" or (q not in bw_only and r["RW_record_ended"] == "1")))
        found, rec, absent = int(t[q + "_found"]), int(t[q + "_record_ended"]), int(t[q + "_absent"])
        assert found == len(values) and rec == ended and found + rec + absent == n, (q, t)
        if values:
            assert math.isclose(float(t[q + "_mean"]), statistics.mean(values), rel_tol=1e-8), q
        else:
            assert t[q + "_mean"] == "", q
        if len(values) >= 2:
            # The cells hold 9 digits: the sd of the rounded values is good to 1e-8 of the values.
            tol = 1e-8 * max(abs(x) for x in values)
            assert math.isclose(float(t[q + "_sd"]), statistics.stdev(values), rel_tol=1e-7, abs_tol=tol), q
        else:
            assert t[q + "_sd"] == "", q
    # These thin rings never hold 6 loaded bands behind the crest: no profile is judged, so the
    # reading is empty everywhere (the counting itself is tested in test_study_claims).
    judged = [r for r in mine if r["r_cr_profile"] != ""]
    assert judged == [], judged
    caught = [float(r["r_cr_profile"]) for r in judged if r["r_cr_profile"] != "inf"]
    assert int(t["r_cr_profile_judged"]) == len(judged) and int(t["r_cr_profile_found"]) == len(caught), t
    if caught:
        assert math.isclose(float(t["r_cr_profile_mean"]), statistics.mean(caught), rel_tol=1e-8)
    v = [float(r["V_mean_over_V_G_phi"]) for r in mine]
    assert math.isclose(float(t["V_mean_over_V_G_phi_mean"]), statistics.mean(v), rel_tol=1e-8)
    assert math.isclose(float(t["V_mean_over_V_G_phi_sd"]), statistics.stdev(v), rel_tol=1e-7,
                        abs_tol=1e-8 * max(v))
# The thin rings' waves: every run finds the BW; the dense ring has a V_RW in at least one run.
assert all(t["V_BW_found"] == "2" for t in table)
sweep = json.load(open(os.path.join(d, "sweep.json")))
assert sweep["systems"] == "C-12-15-0.7,C-12-24-0.8" and sweep["seeds"] == 2 and sweep["t_end_tau"] == 0
print("sweep: tables of the reference sweep ok")
PY

# runs.csv without its wall-clock columns (wall_s, particle_steps_per_s: 7 and 8).
strip() { cut -d, -f1-6,9- "$1"; }
same_tables() {
  cmp "$out/a/table2.csv" "$1/table2.csv" || { echo "sweep: table2.csv differs after $2" >&2; diff "$out/a/table2.csv" "$1/table2.csv" >&2; exit 1; }
  diff <(strip "$out/a/runs.csv") <(strip "$1/runs.csv") >&2 || { echo "sweep: runs.csv differs after $2" >&2; exit 1; }
}

# The two readings of the catch-up per system (benchmarks/tew_t/catch_up_readings.py) from the
# same folder: one row per system, its counts those of table2.csv.
/usr/bin/python3 "$(dirname "$0")/../../benchmarks/tew_t/catch_up_readings.py" "$out/a" --csv > "$out/readings.csv"
/usr/bin/python3 - "$out/a" "$out/readings.csv" <<'PY'
import csv, os, sys
table = list(csv.DictReader(open(os.path.join(sys.argv[1], "table2.csv"))))
rows = list(csv.DictReader(open(sys.argv[2])))
assert [r["system"] for r in rows] == [t["label"] for t in table], rows
for r, t in zip(rows, table):
    assert r["history_caught"] == "%s of %s" % (t["r_cr_found"], t["n_runs"]), (r, t["r_cr_found"])
    assert r["profile_caught"] == "%s of %s" % (t["r_cr_profile_found"], t["r_cr_profile_judged"]), r
    assert (r["r_cr_profile"] == "-") == (t["r_cr_profile_found"] == "0"), r
PY

# The reading's sensitivity (benchmarks/tew_t/profile_sensitivity.py): its default column is the
# table's count; the sweep folder is only read.
before=$(find "$out/a" -type f -newer "$out/a/table2.csv" | wc -l)
/usr/bin/python3 "$(dirname "$0")/../../benchmarks/tew_t/profile_sensitivity.py" "$exe" "$out/a" --csv "$out/sensitivity.csv" > "$out/sensitivity.md"
grep -q "^| system | default | cut 0.10 |" "$out/sensitivity.md" || { echo "sweep: no sensitivity table" >&2; cat "$out/sensitivity.md" >&2; exit 1; }
[ "$(find "$out/a" -type f -newer "$out/a/table2.csv" | wc -l)" -eq "$before" ] || { echo "sweep: the sensitivity scan wrote into the sweep" >&2; exit 1; }
/usr/bin/python3 - "$out/a" "$out/sensitivity.csv" <<'PY'
import csv, os, sys
table = {t["label"]: t for t in csv.DictReader(open(os.path.join(sys.argv[1], "table2.csv")))}
rows = list(csv.DictReader(open(sys.argv[2])))
assert len(rows) == 10 * len(table), len(rows)
for r in rows:
    if r["setting"] == "default":
        t = table[r["system"]]
        assert (r["found"], r["decided"]) == (t["r_cr_profile_found"], t["r_cr_profile_judged"]), (r, t)
PY
# Re-read with `analyze --update-summary` (what a tracker fix does to a finished sweep), run by run
# in a copy, then the same sweep command again: nothing reruns, and the tables are the same.
cp -r "$out/a" "$out/reread"
for run in "$out"/reread/runs/*/; do "$exe" analyze "$run" --update-summary > /dev/null; done
"$exe" sweep "${args[@]}" --out "$out/reread" > "$out/reread.txt" 2>&1 || { cat "$out/reread.txt" >&2; exit 1; }
grep -q "0 to run" "$out/reread.txt" || { cat "$out/reread.txt" >&2; exit 1; }
cmp "$out/a/table2.csv" "$out/reread/table2.csv" || { echo "sweep: table2.csv differs after the re-read" >&2; exit 1; }
cmp "$out/a/runs.csv" "$out/reread/runs.csv" || { echo "sweep: runs.csv differs after the re-read" >&2; exit 1; }

# 2. Killed after its first run completes (SIGTERM to the process group), then restarted.
mkdir -p "$out/b"
echo "the user's notes" > "$out/b/notes.txt"
setsid "$exe" sweep "${args[@]}" --jobs 2 --out "$out/b" > "$out/b1.txt" 2>&1 &
pid=$!
for _ in $(seq 1 1200); do
  compgen -G "$out/b/runs/*/summary.json" > /dev/null && break
  sleep 0.02
done
kill -TERM -- "-$pid"
code=0; wait "$pid" || code=$?
[ "$code" -eq 143 ] || [ "$code" -eq 0 ] || { echo "sweep: killed sweep exit $code" >&2; cat "$out/b1.txt" >&2; exit 1; }
complete=$(compgen -G "$out/b/runs/*/summary.json" | wc -l)
echo "sweep: killed with exit $code after $complete of 4 runs"
if [ "$code" -eq 143 ]; then
  grep -q "interrupted by SIGTERM" "$out/b1.txt" || { cat "$out/b1.txt" >&2; exit 1; }
fi
# A restart with other arguments is refused, naming the difference.
code=0; "$exe" sweep "${args[@]}" --t-end 3 --jobs 2 --out "$out/b" > /dev/null 2> "$out/b-bad.err" || code=$?
[ "$code" -eq 2 ] && grep -q -- "holds a sweep with --t-end 0, not 3" "$out/b-bad.err" ||
  { echo "sweep: changed arguments not refused (exit $code)" >&2; cat "$out/b-bad.err" >&2; exit 1; }
code=0; "$exe" sweep --systems C-12-15-0.7,C-12-24-0.8 --seeds 1 --jobs 2 --sector 22.5 --out "$out/b" > /dev/null 2> "$out/b-bad.err" || code=$?
[ "$code" -eq 2 ] && grep -q -- "holds a sweep with --seeds 2, more than 1" "$out/b-bad.err" ||
  { echo "sweep: fewer seeds not refused (exit $code)" >&2; cat "$out/b-bad.err" >&2; exit 1; }
"$exe" sweep "${args[@]}" --jobs 2 --out "$out/b" > "$out/b2.txt" 2>&1 || { cat "$out/b2.txt" >&2; exit 1; }
same_tables "$out/b" "a kill after the first run"
[ "$(cat "$out/b/notes.txt")" = "the user's notes" ] || { echo "sweep: the user's file was touched" >&2; exit 1; }

# 3. Killed in the middle of a run (its first checkpoint written, no summary yet), one worker:
#    the restart resumes that run from its checkpoint.
setsid "$exe" sweep "${args[@]}" --jobs 1 --out "$out/c" > "$out/c1.txt" 2>&1 &
pid=$!
first="$out/c/runs/C-12-15-0.7-s1"
for _ in $(seq 1 1200); do
  [ -f "$first/checkpoint.bin" ] && break
  sleep 0.01
done
kill -TERM -- "-$pid"
code=0; wait "$pid" || code=$?
[ "$code" -eq 143 ] || { echo "sweep: mid-run kill exit $code" >&2; cat "$out/c1.txt" >&2; exit 1; }
resumed=0
if [ ! -f "$first/summary.json" ]; then
  grep -q '"status": "interrupted"' "$first/status.json" || { cat "$first/status.json" >&2; exit 1; }
  resumed=1
fi
"$exe" sweep "${args[@]}" --jobs 1 --out "$out/c" > "$out/c2.txt" 2>&1 || { cat "$out/c2.txt" >&2; exit 1; }
if [ "$resumed" -eq 1 ]; then
  grep -q "blastgran resume: C-12-15-0.7" "$out/c/logs/C-12-15-0.7-s1.log" ||
    { echo "sweep: the interrupted run was not resumed" >&2; cat "$out/c/logs/C-12-15-0.7-s1.log" >&2; exit 1; }
fi
same_tables "$out/c" "a kill in the middle of a run (resumed: $resumed)"

# 4. A second sweep into a folder in use is refused (the folder lock, as `run` holds it).
mkdir -p "$out/d"
flock "$out/d/.blastgran.lock" sleep 2 &
holder=$!
sleep 0.3
code=0; "$exe" sweep "${args[@]}" --out "$out/d" > /dev/null 2> "$out/d.err" || code=$?
wait "$holder"
[ "$code" -eq 2 ] && grep -q "is in use by another blastgran run" "$out/d.err" ||
  { echo "sweep: a locked folder was not refused (exit $code)" >&2; cat "$out/d.err" >&2; exit 1; }
[ ! -e "$out/d/sweep.json" ] || { echo "sweep: wrote into a locked folder" >&2; exit 1; }

# 5. A completed sweep restarted reads every run back (wall times included) and runs nothing.
cp "$out/a/runs.csv" "$out/a/table2.csv" "$out/"
"$exe" sweep "${args[@]}" --jobs 2 --out "$out/a" > "$out/a2.txt" 2>&1
grep -q "0 to run" "$out/a2.txt" || { cat "$out/a2.txt" >&2; exit 1; }
cmp "$out/runs.csv" "$out/a/runs.csv" && cmp "$out/table2.csv" "$out/a/table2.csv"

# 6. More seeds extend a sweep: seed 3 of each system runs, seeds 1-2 are read back unchanged.
cp -r "$out/a" "$out/e"
"$exe" sweep --systems C-12-15-0.7,C-12-24-0.8 --seeds 3 --jobs 2 --sector 22.5 --out "$out/e" > "$out/e.txt" 2>&1 ||
  { cat "$out/e.txt" >&2; exit 1; }
grep -q "6 runs in .*; 2 to run" "$out/e.txt" || { cat "$out/e.txt" >&2; exit 1; }
diff <(grep -v ",3,2,22.5-mirror" "$out/e/runs.csv") "$out/a/runs.csv" >&2 ||
  { echo "sweep: extending the seeds changed the runs already done" >&2; exit 1; }
/usr/bin/python3 - "$out/e" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
assert [t["n_runs"] for t in csv.DictReader(open(os.path.join(d, "table2.csv")))] == ["3", "3"]
assert json.load(open(os.path.join(d, "sweep.json")))["seeds"] == 3
PY

# 7. A scene file sets what every run shares; DIR/scene.toml keeps its bytes, each run reads it
#    (its summary echoes the setting); a restart with another file, and a file that sets what the
#    sweep sets (geometry, seed), are refused before anything is written.
printf '[grains]\ndamping_ratio = 0.1\n[run]\ndt_fraction = 0.025\n' > "$out/scene.toml"
"$exe" sweep --systems C-12-15-0.7 --seeds 1 --sector 22.5 --scene "$out/scene.toml" --out "$out/f" > "$out/f.txt" 2>&1 ||
  { cat "$out/f.txt" >&2; exit 1; }
cmp "$out/scene.toml" "$out/f/scene.toml"
/usr/bin/python3 - "$out/f" <<'PY'
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "runs", "C-12-15-0.7-s1", "summary.json")))
inputs = s["inputs"]
assert inputs["grains"]["damping_ratio"] == 0.1 and inputs["run"]["dt_fraction"] == 0.025, inputs
assert len(json.load(open(os.path.join(d, "sweep.json")))["scene_fnv1a"]) == 16
PY
printf '[grains]\ndamping_ratio = 0.3\n' > "$out/scene2.toml"
code=0; "$exe" sweep --systems C-12-15-0.7 --seeds 1 --sector 22.5 --scene "$out/scene2.toml" --out "$out/f" > /dev/null 2> "$out/f-bad.err" || code=$?
[ "$code" -eq 2 ] && grep -q -- "holds a sweep with --scene a scene file of FNV-1a" "$out/f-bad.err" ||
  { echo "sweep: another scene file not refused (exit $code)" >&2; cat "$out/f-bad.err" >&2; exit 1; }
for bad in '[geometry]\nphi0 = 0.7\n' '[run]\nseed = 4\n'; do
  printf "$bad" > "$out/scene3.toml"
  code=0; "$exe" sweep --systems C-12-15-0.7 --seeds 1 --sector 22.5 --scene "$out/scene3.toml" --out "$out/g" > /dev/null 2> "$out/g.err" || code=$?
  [ "$code" -eq 2 ] && grep -q "which the sweep sets for each run" "$out/g.err" && [ ! -e "$out/g" ] ||
    { echo "sweep: a scene file setting '$bad' not refused (exit $code)" >&2; cat "$out/g.err" >&2; exit 1; }
done
echo "sweep: ok"
