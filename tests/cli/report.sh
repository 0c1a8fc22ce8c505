#!/usr/bin/env bash
# blastgran report DIR on a tiny sweep (the two thin rings of sweep.sh, 2 seeds, a few seconds):
# paper_comparison.md holds the claims rows and, per system, the numbers of table2.csv; the
# figures are non-empty PNGs (python with matplotlib present); only paper_comparison.md and
# figures/ are added to the folder; --out FILE links the figures relative to FILE; a failing plot
# script gives a one-line warning, the markdown and exit 0. Bad input: a folder that is not a sweep
# folder, a table2.csv with a bad number, with wrong columns, cut short: one-line errors naming the
# file, line and value, exit non-zero, nothing written.
set -euo pipefail
exe="$1"; out="$2"
rm -rf "$out"; mkdir -p "$out"
d="$out/sweep"
"$exe" sweep --systems C-12-15-0.7,C-12-24-0.8 --seeds 2 --sector 22.5 --jobs 2 --out "$d" > "$out/sweep.txt" 2>&1 ||
  { cat "$out/sweep.txt"; exit 1; }
echo "user's notes" > "$d/notes.txt"
(cd "$d" && find . | sort) > "$out/before.txt"

"$exe" report "$d" > "$out/report.txt" 2> "$out/report.err" || { cat "$out/report.txt" "$out/report.err"; exit 1; }
grep -q "7 of 7 figures" "$out/report.txt" || { cat "$out/report.txt" "$out/report.err"; exit 1; }
(cd "$d" && find . | sort) > "$out/after.txt"
# Only paper_comparison.md and figures/ are new (the lock file is gone again).
added="$(comm -13 "$out/before.txt" "$out/after.txt" | grep -v -e '^./paper_comparison.md$' -e '^./figures' || true)"
[ -z "$added" ] || { echo "report: wrote more than paper_comparison.md and figures/: $added" >&2; exit 1; }
[ -z "$(comm -23 "$out/before.txt" "$out/after.txt")" ] || { echo "report: removed files" >&2; exit 1; }
grep -q "user's notes" "$d/notes.txt"

/usr/bin/python3 - "$d" <<'PY'
import csv, os, sys
d = sys.argv[1]
md = open(os.path.join(d, "paper_comparison.md")).read()
table = list(csv.DictReader(open(os.path.join(d, "table2.csv"))))
for claim in ["vbw-mc-2d", "vbw-mc-3d", "vbw-phi0-12", "vbw-phi0-48", "vbw-slowest", "tew-faster",
              "rw-dies-0.4", "gurney-2d", "thI-phi0-12", "thII-rin", "ppeak-decay"]:
    assert "| %s |" % claim in md, claim
# The thin rings are none of the paper's named systems: those claims are "not measured".
row = [l for l in md.splitlines() if l.startswith("| vbw-mc-2d |")][0]
assert "| not measured |" in row and "not in the sweep" in row, row

def est(r, q):  # as study::format_estimate: mean to 3 significant digits, sd to 2 (zeros kept), n found
    mean, sd, n = r[q + "_mean"], r[q + "_sd"], int(r[q + "_found"])
    if mean == "":
        return "none (n = %d)" % n
    if sd == "":
        return "%s (n = %d)" % (format(float(mean), "#.3g"), n)
    return "%s +- %s (n = %d)" % (format(float(mean), "#.3g"), format(float(sd), "#.2g"), n)

lines = {l.split("|")[1].strip(): l for l in md.splitlines() if l.startswith("| C-12-")}
for r in table:
    line = lines[r["label"]]
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    assert cells[2] == est(r, "V_BW"), (cells[2], est(r, "V_BW"))
    assert cells[3] == est(r, "V_TEW_t"), (cells[3], est(r, "V_TEW_t"))
    assert cells[4] == est(r, "V_RW"), (cells[4], est(r, "V_RW"))
    assert cells[5] == est(r, "r_cr"), (cells[5], est(r, "r_cr"))
    g = r["V_mean_over_V_G_phi_mean"]
    assert cells[8].startswith(format(float(g), "#.3g") if g else "none"), (cells[8], g)
    assert cells[9] == "%s / 0 / 0" % r["n_runs"], cells[9]
for name in ["fig04_parameter_space", "vbw_phi0", "vbw_mc", "wave_speeds", "fig17_thresholds",
             "gurney_ratio", "fig06_scaled_vmean"]:
    path = os.path.join(d, "figures", name + ".png")
    data = open(path, "rb").read()
    assert len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n", path
    assert "](figures/%s.png)" % name in md, name
PY

# --out FILE elsewhere: the figures linked relative to it.
mkdir -p "$out/elsewhere"
"$exe" report "$d" --out "$out/elsewhere/cmp.md" --no-plot > /dev/null
grep -q "](../sweep/figures/vbw_mc.png)" "$out/elsewhere/cmp.md"

# A plot script that fails (as without matplotlib): a one-line warning, the markdown, exit 0. The
# driver looks for the script next to it first (PREFIX/share/blastgran/scripts).
mkdir -p "$out/prefix/bin" "$out/prefix/share/blastgran/scripts" "$out/noplot"
cp "$exe" "$out/prefix/bin/blastgran"
printf 'import sys\nsys.exit("no matplotlib here")\n' > "$out/prefix/share/blastgran/scripts/plot_sweep.py"
cp "$d/sweep.json" "$d/table2.csv" "$d/runs.csv" "$out/noplot/"
"$out/prefix/bin/blastgran" report "$out/noplot" > "$out/noplot.txt" 2> "$out/noplot.err"
if [ "$(wc -l < "$out/noplot.err")" -ne 1 ] || ! grep -q "warning: no figures" "$out/noplot.err"; then
  cat "$out/noplot.err"; exit 1
fi
grep -q "not rendered" "$out/noplot/paper_comparison.md"

# A folder in use (a sweep still writing it holds the lock): refused, naming the holder.
flock "$d/.blastgran.lock" sleep 5 &
holder=$!
sleep 0.5
if "$exe" report "$d" --no-plot 2> "$out/locked.err"; then echo "report: ran in a locked folder" >&2; exit 1; fi
grep -q "is in use by another blastgran run" "$out/locked.err" || { cat "$out/locked.err"; exit 1; }
kill "$holder" 2> /dev/null || true
wait "$holder" 2> /dev/null || true

# Bad input: one line naming what is wrong, exit non-zero, no markdown written.
expect_error() {  # expect_error TEXT DIR
  local text="$1" dir="$2"
  if "$exe" report "$dir" --no-plot > "$out/bad.txt" 2> "$out/bad.err"; then
    echo "report: accepted $dir" >&2; exit 1
  fi
  [ "$(wc -l < "$out/bad.err")" -eq 1 ] || { echo "report: not one line:" >&2; cat "$out/bad.err" >&2; exit 1; }
  grep -qF -- "$text" "$out/bad.err" || { echo "report: expected '$text', got:" >&2; cat "$out/bad.err" >&2; exit 1; }
  [ ! -e "$dir/paper_comparison.md" ] || { echo "report: wrote into $dir" >&2; exit 1; }
}
mkdir -p "$out/empty"
expect_error "is not a sweep folder: no sweep.json" "$out/empty"
expect_error "is not a sweep folder: no sweep.json" "$d/runs/C-12-15-0.7-s1"
expect_error "is not a folder" "$out/missing"
for case in number columns short; do
  b="$out/bad-$case"; mkdir -p "$b"; cp "$d/sweep.json" "$d/runs.csv" "$b/"
  case "$case" in
    number)  # line 3, column 4 (V_BW_mean)
      awk -F, 'BEGIN{OFS=","} NR==3{$4="0.4O2"} {print}' "$d/table2.csv" > "$b/table2.csv"
      expect_error "table2.csv', line 3, column 4 (V_BW_mean): '0.4O2' is not a number" "$b" ;;
    columns)
      sed '1s/V_RW_mean/V_RW_avg/' "$d/table2.csv" > "$b/table2.csv"
      expect_error "column 14 is 'V_RW_avg' where a sweep's table2.csv has 'V_RW_mean'" "$b" ;;
    short)
      head -c -30 "$d/table2.csv" > "$b/table2.csv"
      expect_error "table2.csv', line 3:" "$b" ;;
  esac
done
# --note: the paragraph appears under the title as given; a file with a control character is refused.
# (On a copy: the lock test's sleep may still hold the lock of $d.)
n="$out/noted-sweep"; cp -r "$d" "$n"
printf 'Made by commit abc1234 on the CI machine in 12 s.\n' > "$out/note.md"
"$exe" report "$n" --no-plot --note "$out/note.md" --out "$out/noted.md" > /dev/null
[[ "$(sed -n 3p "$out/noted.md")" == "Sweep \`"* ]] &&
  [ "$(sed -n 5p "$out/noted.md")" = "Made by commit abc1234 on the CI machine in 12 s." ] ||
  { echo "report: the note is not the paragraph after the sweep's" >&2; sed -n 1,6p "$out/noted.md" >&2; exit 1; }
printf 'bad \033[31m note\n' > "$out/bad-note.md"
if "$exe" report "$n" --no-plot --note "$out/bad-note.md" --out "$out/bad-noted.md" 2> "$out/bad-note.err"; then
  echo "report: accepted a note with a control character" >&2; exit 1
fi
grep -q "holds a control character (byte 27)" "$out/bad-note.err" || { cat "$out/bad-note.err" >&2; exit 1; }
[ ! -e "$out/bad-noted.md" ] || { echo "report: wrote a markdown despite the bad note" >&2; exit 1; }

# Several sweep folders: their tables merged into --out-dir (each system from one sweep), the report
# names every sweep, the figures find the runs in the source folders; the sources are not written.
e="$out/sweep2"
"$exe" sweep --systems C-12-20-0.8 --seeds 1 --sector 22.5 --out "$e" > "$out/sweep2.txt" 2>&1 ||
  { cat "$out/sweep2.txt"; exit 1; }
(cd "$e" && find . | sort) > "$out/before2.txt"
m="$out/merged"
"$exe" report "$n" "$e" --out-dir "$m" > "$out/merged.txt" 2>&1 || { cat "$out/merged.txt"; exit 1; }
grep -q "3 systems of 2 sweep folders; 7 of 7 figures" "$out/merged.txt" || { cat "$out/merged.txt"; exit 1; }
(cd "$e" && find . | sort) | cmp - "$out/before2.txt" || { echo "report: wrote into a source folder" >&2; exit 1; }
cmp "$m/table2.csv" <(cat "$n/table2.csv"; tail -n +2 "$e/table2.csv")
cmp "$m/runs.csv" <(cat "$n/runs.csv"; tail -n +2 "$e/runs.csv")
grep -q "Sweep \`$n\`: systems C-12-15-0.7,C-12-24-0.8; 2 seed" "$m/paper_comparison.md"
grep -q "Sweep \`$e\`: systems C-12-20-0.8; 1 seed" "$m/paper_comparison.md"
grep -q "| C-12-20-0.8 |" "$m/paper_comparison.md"
merge_error() {  # merge_error TEXT ARGS...
  local text="$1"; shift
  if "$exe" report "$@" --no-plot > /dev/null 2> "$out/bad.err"; then echo "report: accepted $*" >&2; exit 1; fi
  [ "$(wc -l < "$out/bad.err")" -eq 1 ] && grep -qF -- "$text" "$out/bad.err" ||
    { echo "report: expected '$text', got:" >&2; cat "$out/bad.err" >&2; exit 1; }
}
merge_error "give the folder for it (--out-dir D)" "$n" "$e"
merge_error "system C-12-20-0.8 appears twice" "$n" "$e" "$e" --out-dir "$out/m2"
merge_error "is one of the sweep folders" "$n" "$e" --out-dir "$e"
[ ! -e "$out/m2" ] || { echo "report: wrote a merged folder for refused input" >&2; exit 1; }

# --studies: the Fig. 10-20 statements from the studies' per-run tables (a folder holding none of the
# table, or a run given twice, is refused; figures_from_runs.sh reads real ones).
mkdir -p "$out/no-studies"
merge_error "holds none of fig10_11_profiles/profile_metrics.csv, fig12_peak_decay/peak_decay_metrics.csv," "$n" --out "$out/s.md" --studies "$out/no-studies"
mkdir -p "$out/studies/fig13_inner_surface"
printf 'label,seed,V_in_peak,P_in_half_time\nC-12-15-0.7,1,0.2,0.1\nC-12-15-0.7,1,0.3,0.1\n' \
  > "$out/studies/fig13_inner_surface/inner_surface_metrics.csv"
merge_error "run C-12-15-0.7 seed 1 appears twice" "$n" --out "$out/s.md" --studies "$out/studies"
[ ! -e "$out/s.md" ] || { echo "report: wrote a markdown for refused study tables" >&2; exit 1; }
printf 'label,seed,V_in_peak,P_in_half_time\nC-12-50-0.4,1,0.2,0.1\nC-12-50-0.4,2,0.21,0.11\nC-12-50-0.84,1,0.1,0.2\nC-12-50-0.84,2,0.11,0.21\n' \
  > "$out/studies/fig13_inner_surface/inner_surface_metrics.csv"
"$exe" report "$n" --no-plot --out "$out/s.md" --studies "$out/studies" > /dev/null
grep -q "^| vin-phi0 | .* | 2 of 2 orderings agree, 0 opposite .* | agrees |" "$out/s.md" &&
  grep -q "^| ppeak-decay | .* | needs a study |" "$out/s.md" ||
  { echo "report: --studies statements not as expected" >&2; grep -E "vin-phi0|ppeak-decay" "$out/s.md" >&2; exit 1; }
echo "report: ok"
