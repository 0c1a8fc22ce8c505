#!/usr/bin/env bash
# restore.sh DEST SWEEP_DIR: makes SWEEP_DIR a sweep folder holding the complete runs persist.sh
# kept in DEST, so that `blastgran sweep` with the same arguments goes on from there (a run folder
# with summary.json counts as complete). Refuses a SWEEP_DIR that exists.
set -euo pipefail
src="${1:?usage: restore.sh DEST SWEEP_DIR}"; dest="${2:?usage: restore.sh DEST SWEEP_DIR}"
[ -f "$src/sweep.json" ] || { echo "restore.sh: '$src' holds no sweep.json" >&2; exit 2; }
[ -e "$dest" ] && { echo "restore.sh: '$dest' exists; restore into a new folder" >&2; exit 2; }
mkdir -p "$dest"
cp -pr "$src/." "$dest/"
echo "restore.sh: $(ls "$dest/runs" | wc -l) complete runs in $dest"
