#!/usr/bin/env bash
# run.sh BLASTGRAN WORK_DIR [2d|3d|all]: the final sweep of issue 15 (docs/results/final_sweep):
#  2d: the 17 rings x 5 seeds on 22.5-degree mirror wedges, the automatic run length;
#  3d: the 6 shells x 5 seeds at the overlap-free phi0 = 0.61 on 1/48 with the radial charge
#      (docs/results/sweep_3d_bw/scene.toml), the automatic run length (4.8-5.6 CPU-hours).
# Two worker processes, one thread each. Resumable: run it again with the same arguments (after
# restore.sh on a new machine) and it goes on where it stopped.
set -euo pipefail
bin="${1:?usage: run.sh BLASTGRAN WORK_DIR [2d|3d|all]}"; work="${2:?usage: run.sh BLASTGRAN WORK_DIR [2d|3d|all]}"
part="${3:-all}"
here="$(cd "$(dirname "$0")/../.." && pwd)"
mkdir -p "$work"
if [ "$part" = 2d ] || [ "$part" = all ]; then
  date -u +"2d start %FT%TZ"
  "$bin" sweep --systems C-12-50-0.4,C-12-50-0.52,C-12-50-0.6,C-12-50-0.69,C-12-50-0.76,C-12-50-0.84,C-48-150-0.52,C-48-150-0.6,C-48-150-0.69,C-48-150-0.76,C-48-150-0.84,C-12-84-0.84,C-12-118-0.84,C-12-152-0.84,C-12-186-0.84,C-12-220-0.84,C-120-240-0.84 \
    --seeds 5 --jobs 2 --t-end 0 --sector 22.5 --out "$work/full2d"
  date -u +"2d done %FT%TZ"
fi
if [ "$part" = 3d ] || [ "$part" = all ]; then
  date -u +"3d start %FT%TZ"
  # The largest shells first, so that the two workers finish together.
  "$bin" sweep --systems S-12-84-0.61,S-12-72-0.61,S-12-60-0.61,S-12-48-0.61,S-12-36-0.61,S-12-24-0.61 \
    --seeds 5 --jobs 2 --t-end 0 --domain 1/48 --scene "$here/docs/results/sweep_3d_bw/scene.toml" --out "$work/full3d"
  date -u +"3d done %FT%TZ"
fi
