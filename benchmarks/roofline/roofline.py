#!/usr/bin/env python3
"""How close the DEM kernel is to what one core sustains (issue 14: "state bytes and flops per
particle-step against what one core sustains").

    roofline.py --exe build/bin/blastgran --peers DIR --out OUT [--problems P3D_25k,P2D_50k,FILE.data] [--steps 400]

(a problem is a peer's name, PEERS/data/<name>.data.gz, or a LAMMPS data file such as a tiling of
benchmarks/scaling/scaling.py)

For each peer problem (PEERS/data/<name>.data.gz), on one thread:
- the native rate: `blastgran bench dem --steps S` (ns per particle-step);
- per particle-step counts by cachegrind (valgrind --tool=cachegrind --cache-sim=yes): two runs of
  `bench dem --warmup 0` with S1 and S2 steps, differenced, so that reading the file and the first
  list build cancel: instructions (Ir), data references, D1 misses, last-level misses;
- instructions per cycle = Ir / (ns x clock), the clock from /proc/cpuinfo;
- bytes per particle-step from L2/L3 (64 B per D1 miss) and from memory (64 B per LL miss), and
  the bandwidth they need at the native rate, beside a one-core streaming bandwidth measured here
  (numpy add of two 256 MB arrays into a third; 24 bytes per element, write-allocate not counted).
This VM exposes no hardware counters (perf stat: "not supported"), so cachegrind's simulated
caches (its default: the host's L1 and last level) stand in for them; cachegrind counts every
instruction exactly. Writes OUT/roofline.csv and prints a table. The valgrind runs take about a
minute per 100 thousand grains.
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys
import time


def bench(exe, data, steps, warmup, prefix=()):
    argv = list(prefix) + [exe, "bench", "dem", "--lammps-data", data, "--steps", str(steps), "--warmup", str(warmup)]
    # A policy set here keeps the driver from starting itself again (src/driver/wait_policy.hpp),
    # which under valgrind would run the measured steps outside the tool.
    env = dict(os.environ, OMP_WAIT_POLICY=os.environ.get("OMP_WAIT_POLICY", "passive"))
    run = subprocess.run(argv, capture_output=True, text=True, check=False, env=env)
    if run.returncode != 0:
        sys.exit("roofline: %s failed:\n%s" % (" ".join(argv), run.stderr[-2000:]))
    result = json.loads([line for line in run.stdout.splitlines() if line.startswith("{")][-1])
    return result, run.stderr


def cachegrind(exe, data, steps, scratch):
    out = os.path.join(scratch, "cachegrind.%d.out" % steps)
    _, text = bench(exe, data, steps, 0, ("valgrind", "--tool=cachegrind", "--cache-sim=yes",
                                          "--cachegrind-out-file=" + out))
    os.remove(out)
    counts = {}
    for key, pattern in (("Ir", r"I\s+refs:\s+([\d,]+)"), ("Dr", r"D\s+refs:\s+([\d,]+)"),
                         ("D1m", r"D1\s+misses:\s+([\d,]+)"), ("LLm", r"LLd misses:\s+([\d,]+)")):
        m = re.search(pattern, text)
        if not m:
            sys.exit("roofline: no '%s' in cachegrind's output:\n%s" % (key, text[-2000:]))
        counts[key] = int(m.group(1).replace(",", ""))
    return counts


def stream_bandwidth():
    """One core's streaming bandwidth [B/s]: c = a + b over 32M doubles, best of 5."""
    import numpy as np
    n = 32 * 1024 * 1024
    a, b, c = np.ones(n), np.ones(n), np.empty(n)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        np.add(a, b, out=c)
        best = min(best, time.perf_counter() - t0)
    return 24.0 * n / best


def clock_hz():
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("cpu MHz"):
                return float(line.split(":")[1]) * 1e6
    return float("nan")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--exe", required=True)
    p.add_argument("--peers", required=True, help="the peers' folder (data/<problem>.data.gz)")
    p.add_argument("--out", required=True)
    p.add_argument("--problems", default="P3D_25k,P3D_100k,P2D_50k")
    p.add_argument("--steps", type=int, default=400, help="native timed steps")
    p.add_argument("--cg-steps", default="5,15", help="the two cachegrind step counts")
    a = p.parse_args()
    s1, s2 = (int(x) for x in a.cg_steps.split(","))
    if not 0 < s1 < s2:
        sys.exit("roofline: --cg-steps %s: give S1,S2 with 0 < S1 < S2" % a.cg_steps)
    os.makedirs(a.out, exist_ok=True)
    hz, bandwidth = clock_hz(), stream_bandwidth()
    rows = []
    for name in a.problems.split(","):
        data = name if os.path.isfile(name) else os.path.join(a.peers, "data", name + ".data.gz")
        name = os.path.basename(name).split(".")[0]
        if not os.path.isfile(data):
            sys.exit("roofline: no %s" % data)
        native, _ = bench(a.exe, data, a.steps, 200)
        c1, c2 = cachegrind(a.exe, data, s1, a.out), cachegrind(a.exe, data, s2, a.out)
        ps = native["particles"] * (s2 - s1)
        per = {k: (c2[k] - c1[k]) / ps for k in c1}
        ns = native["ns_per_particle_step"]
        row = {
            "problem": name, "particles": native["particles"], "dimension": native["dimension"],
            "ns_per_particle_step": ns, "instructions_per_particle_step": per["Ir"],
            "data_refs_per_particle_step": per["Dr"], "D1_misses_per_particle_step": per["D1m"],
            "LL_misses_per_particle_step": per["LLm"], "clock_GHz": hz / 1e9,
            "instructions_per_cycle": per["Ir"] / (ns * 1e-9 * hz),
            "bytes_from_L2_per_particle_step": 64 * per["D1m"], "bytes_from_memory_per_particle_step": 64 * per["LLm"],
            "L2_bandwidth_used_GB_s": 64 * per["D1m"] / ns, "memory_bandwidth_used_GB_s": 64 * per["LLm"] / ns,
            "stream_bandwidth_GB_s": bandwidth / 1e9, "bytes_per_particle_held": native["bytes_per_particle"],
            "neighbour_pairs_per_particle": native["neighbour_pairs_per_particle"],
            "contacts_per_particle": native["contacts_per_particle"],
        }
        rows.append(row)
        print("%-9s %8d grains: %6.1f ns/p-s, %6.0f instr/p-s, IPC %.2f, %5.0f B/p-s from L2 (%.1f GB/s), "
              "%5.1f B/p-s from memory (%.2f GB/s of %.1f)" % (
                  name, row["particles"], ns, per["Ir"], row["instructions_per_cycle"],
                  row["bytes_from_L2_per_particle_step"], row["L2_bandwidth_used_GB_s"],
                  row["bytes_from_memory_per_particle_step"], row["memory_bandwidth_used_GB_s"],
                  row["stream_bandwidth_GB_s"]))
        sys.stdout.flush()
    with open(os.path.join(a.out, "roofline.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
