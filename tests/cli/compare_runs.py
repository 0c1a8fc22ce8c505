#!/usr/bin/env python3
"""Compares two `blastgran run` output folders for bit-identity (used by the resume, signal and
failure CLI tests): the same result files, byte for byte, and summary.json equal except for the
wall-clock keys. Hidden files (atomic-write temporaries) and logs are ignored."""
import json
import os
import sys

# run_id names a run (each fresh run draws its own), it is not a result.
WALL_CLOCK_KEYS = {"wall_s", "wall_total_s", "setup_s", "particle_steps_per_s", "run_id"}
# status.json carries the run's own timings and checkpoint bookkeeping, checkpoint.bin the
# packer's wall time: not results. run.svg draws timeseries.csv and summary.json, compared themselves
# (and is absent after --no-plot).
NOT_RESULTS = {"status.json", "run.svg", "checkpoint.bin"}


def result_files(folder):
    return sorted(f for f in os.listdir(folder)
                  if not f.startswith(".") and f not in NOT_RESULTS and not f.endswith(".log"))


def main(a, b):
    fa, fb = result_files(a), result_files(b)
    if fa != fb:
        sys.exit(f"different files: {sorted(set(fa) ^ set(fb))}")
    if "summary.json" not in fa:
        sys.exit("no summary.json: a run did not complete")
    for name in fa:
        if name == "summary.json":
            sa, sb = (json.load(open(os.path.join(d, name))) for d in (a, b))
            for key in WALL_CLOCK_KEYS:
                sa.pop(key, None)
                sb.pop(key, None)
            if sa != sb:
                diff = {k: (sa.get(k), sb.get(k)) for k in set(sa) | set(sb) if sa.get(k) != sb.get(k)}
                sys.exit(f"summary.json differs: {diff}")
        elif open(os.path.join(a, name), "rb").read() != open(os.path.join(b, name), "rb").read():
            sys.exit(f"{name} differs")
    print(f"identical: {len(fa)} files ({', '.join(fa[:6])}, ...)")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
