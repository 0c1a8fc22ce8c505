#!/usr/bin/env bash
# persist.sh SWEEP_DIR DEST: copies what a sweep folder has finished into DEST (under docs/results),
# so that a sweep longer than one machine's life can go on elsewhere (restore.sh): sweep.json,
# scene.toml, the tables, and of each complete run (one with summary.json) its small files. Left
# out: checkpoints, logs of runs under way, and field.csv (8-40 MB a run; the figures that need
# it are drawn from a few runs run again). Copies only; never deletes anything in either folder.
set -euo pipefail
src="${1:?usage: persist.sh SWEEP_DIR DEST}"; dest="${2:?usage: persist.sh SWEEP_DIR DEST}"
[ -f "$src/sweep.json" ] || { echo "persist.sh: '$src' holds no sweep.json (not a sweep folder)" >&2; exit 2; }
# DEST holds this sweep or nothing: another sweep's folder is never overwritten.
if [ -f "$dest/sweep.json" ] && ! cmp -s "$src/sweep.json" "$dest/sweep.json"; then
  echo "persist.sh: '$dest' holds another sweep (its sweep.json differs from '$src/sweep.json')" >&2; exit 2
fi
mkdir -p "$dest/runs"
for f in sweep.json scene.toml runs.csv table2.csv; do
  [ -f "$src/$f" ] && cp -p "$src/$f" "$dest/$f"
done
small=(summary.json waves.json bands.csv peaks.csv fronts.csv catch_up.csv surfaces.csv timeseries.csv status.json run.log)
copied=0
for run in "$src"/runs/*/; do
  run="${run%/}"; name="$(basename "$run")"
  [ -f "$run/summary.json" ] || continue
  mkdir -p "$dest/runs/$name"
  for f in "${small[@]}"; do [ -f "$run/$f" ] && cp -p "$run/$f" "$dest/runs/$name/$f"; done
  [ -f "$src/logs/$name.log" ] && mkdir -p "$dest/logs" && cp -p "$src/logs/$name.log" "$dest/logs/$name.log"
  copied=$((copied + 1))
done
echo "persist.sh: $copied complete runs of $src in $dest"
