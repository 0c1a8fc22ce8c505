#!/usr/bin/env bash
# A run split by --t-end and continued with `blastgran resume DIR --t-end` gives, bit for bit,
# the outputs of the uninterrupted run (summary.json except wall-clock keys, timeseries.csv,
# field.csv and the other analysis files, ParaView files, the final checkpoint).
set -euo pipefail
exe="$1"; out="$2"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"; mkdir -p "$out"
# C-12-24-0.8, 45-degree wedge (570 discs): the blast enters the grains at t/tau ~ 1.5.
common=(--system C-12-24-0.8 --sector 45 --threads 1 --no-plot --vtk-every 0.5 --checkpoint-every 0.5)
"$exe" run "${common[@]}" --t-end 2.5 --out "$out/reference" > "$out/reference.log" 2>&1 || { cat "$out/reference.log"; exit 1; }
# Split inside the blast's entry: the first leg ends at 1.7, then resume extends it to 2.5.
"$exe" run "${common[@]}" --t-end 1.7 --out "$out/split" > "$out/split.log" 2>&1 || { cat "$out/split.log"; exit 1; }
"$exe" resume "$out/split" --t-end 2.5 >> "$out/split.log" 2>&1 || { cat "$out/split.log"; exit 1; }
/usr/bin/python3 "$here/compare_runs.py" "$out/reference" "$out/split"
# A finished run is not resumed again without a later end (exit 2, one line naming the limit).
set +e
"$exe" resume "$out/split" > "$out/again.log" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] || { cat "$out/again.log"; echo "resume of a complete run: exit $rc, expected 2"; exit 1; }
grep -q "is complete (t/tau = 2.5" "$out/again.log" || { cat "$out/again.log"; exit 1; }
# Killed after the loop's last checkpoint but before the summary (signal_kill hits this now and
# then): the resume writes the final outputs without a step, bit-identical to the reference.
cp -r "$out/reference" "$out/late-kill"
rm "$out/late-kill/summary.json"
"$exe" resume "$out/late-kill" > "$out/late-kill.log" 2>&1 || { cat "$out/late-kill.log"; exit 1; }
/usr/bin/python3 "$here/compare_runs.py" "$out/reference" "$out/late-kill"
# A folder without a checkpoint is refused with a clear message.
set +e
"$exe" resume "$out/nowhere" > "$out/none.log" 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "no checkpoint in" "$out/none.log" || { cat "$out/none.log"; exit 1; }
echo "resume_split: ok"
