#!/usr/bin/env bash
# Times blastgran's DEM engine beside LAMMPS and LIGGGHTS on the peers' benchmark problems
# (shared/peers/dem/PROBLEMS.md) in one session, and prints the throughput ratios.
#   benchmarks/compare_peers.sh [BLASTGRAN_EXE] [PROBLEM ...]     (default problems: P3D_100k P2D_50k)
# Env: PEERS (path of shared/peers/dem), STEPS, WARM, REPS (default 1), THREADS (default "1 2").
# Needs the peers installed once: shared/peers/dem/run-peers.sh install
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
exe="${1:-$here/build/bin/blastgran}"; shift || true
peers="${PEERS:-$here/../shared/peers/dem}"
problems=("$@"); [ ${#problems[@]} -gt 0 ] || problems=(P3D_100k P2D_50k)
steps="${STEPS:-2000}"; warm="${WARM:-200}"; reps="${REPS:-1}"; threads="${THREADS:-1 2}"
out="${OUT:-/tmp/blastgran-peers}"; mkdir -p "$out"
: > "$out/ours.jsonl"
for p in "${problems[@]}"; do
  for rep in $(seq 1 "$reps"); do
    for t in $threads; do
      "$exe" bench dem --lammps-data "$peers/data/$p.data.gz" --steps "$steps" --warmup "$warm" --threads "$t" |
        sed "s/^{/{\"problem\": \"$p\", /" >> "$out/ours.jsonl"
    done
  done
done
ranks=$(echo "$threads" | tr ' ' '\n' | sort -u | tr '\n' ' ')
STEPS="$steps" WARM="$warm" REPS="$reps" RANKS="$ranks" OUT="$out/peers" "$peers/run-peers.sh" "${problems[@]}" > "$out/peers.txt"
/usr/bin/python3 - "$out/ours.jsonl" "$out/peers.txt" <<'PY'
import json, statistics, sys
ours = {}
for line in open(sys.argv[1]):
    d = json.loads(line)
    ours.setdefault((d["problem"], d["threads"]), []).append(d)
peers = {}
for line in open(sys.argv[2]):
    code, problem, n, ranks, wall, rate, z = line.split()[:7]
    peers.setdefault((problem.split("-")[0], int(n), int(ranks)), {})[code] = float(rate)
print("%-9s %-3s %14s %14s %14s %8s %10s %9s" % ("problem", "T", "blastgran p-s/s", "lammps", "liggghts", "ratio", "bytes/grain", "z"))
for (problem, t), runs in sorted(ours.items()):
    rate = statistics.median(r["particle_steps_per_s"] for r in runs)
    peer = peers.get((problem.split("_")[0], runs[0]["particles"], t), {})
    best = max(peer.values()) if peer else float("nan")
    print("%-9s %-3d %14.4g %14.4g %14.4g %8.2f %10.1f %9.3f" % (problem, t, rate, peer.get("lammps", float("nan")),
          peer.get("liggghts", float("nan")), rate / best, runs[0]["bytes_per_particle"], runs[0]["contacts_per_particle"]))
PY
