#!/usr/bin/python3
"""ns per particle-step against N (issue 14): ours (`blastgran bench dem`, one thread) and LAMMPS
(`lmp`, one rank, the peers' bench_lammps.in), on the peers' benchmark problems and their periodic
tilings, from 10^3 to 10^6 discs and to 4 x 10^5 spheres.

Problems. Large N: the canonical periodic files of ../shared/peers/dem/data tiled nx x ny (x nz):
P2D_50k -> 0.2M (2x2) and 1.0M (4x5) discs, P3D_25k -> 0.2M (2x2x2), P3D_100k -> 0.4M (2x2x1)
spheres. A tile is an exact periodic copy (ids renumbered, velocities copied), so every tiling has
the base problem's contacts per particle and, per particle, its dynamics: only the memory size
changes, which is what the chart measures. Small N (10^3, 10^4): made by the peers' own recipe
(PROBLEMS.md section 7: tools/gen_init.py, inputs/prep_lammps.in, tools/finalize.py), cached in
OUT/data; this needs LAMMPS.

Each (code, problem) runs `--reps` times interleaved (ours, LAMMPS, ours, ...) with steps chosen
for about `--work` particle-steps; the median is kept. Output: OUT/scaling.csv (code, dim, N,
problem, steps, ns_per_particle_step (median), contacts_per_particle, reps) and OUT/scaling.png.
Flatness: for each code and dimension, the largest over the smallest ns per particle-step over the
N of at least 10^4 (the issue's target for ours: within 10 %) is printed and written to
OUT/flatness.csv.

Usage: scaling.py --exe build/bin/blastgran --out DIR [--reps 2] [--work 2e7] [--no-lammps]
       [--quick]   (CI: P2D_50k and its 2x1 tiling, ours only, a few steps)
"""
import argparse
import csv
import gzip
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PEERS = os.environ.get("PEERS", os.path.join(HERE, "..", "..", "..", "shared", "peers", "dem"))
MAX_DATA_BYTES = 2 << 30  # a 1M-disc data file is about 120 MB


def read_data(path):
    """A LAMMPS data file (atom_style sphere; Atoms 'id type d rho x y z', Velocities) as
    (header lines without counts and box, box [(lo, hi)] * 3, atoms, velocities)."""
    opener = gzip.open if path.endswith(".gz") else open
    if os.stat(path).st_size > MAX_DATA_BYTES:
        sys.exit("scaling: %s is larger than %d bytes" % (path, MAX_DATA_BYTES))
    with opener(path, "rt") as f:
        lines = f.read().splitlines()
    box, atoms, velocities, section = [None, None, None], [], [], None
    for line in lines[1:]:
        s = line.split("#")[0].strip()
        if not s:
            continue
        for k, axis in enumerate("xyz"):
            if s.endswith("%slo %shi" % (axis, axis)):
                lo, hi = s.split()[:2]
                box[k] = (float(lo), float(hi))
        if s in ("Atoms", "Velocities"):
            section = s
            continue
        if section == "Atoms":
            atoms.append(s.split())
        elif section == "Velocities":
            velocities.append(s.split())
    if None in box or len(atoms) != len(velocities):
        sys.exit("scaling: %s is not a data file of the peers' form" % path)
    return lines[0], box, atoms, velocities


def tile(source, target, reps):
    """Writes `source` tiled reps = (nx, ny, nz) times as `target` (ids renumbered)."""
    title, box, atoms, velocities = read_data(source)
    n = len(atoms)
    L = [hi - lo for lo, hi in box]
    out = [title + " (tiled %s)" % "x".join(map(str, reps)), "", "%d atoms" % (n * reps[0] * reps[1] * reps[2]),
           "1 atom types", ""]
    for k, axis in enumerate("xyz"):
        out.append("%.12e %.12e %slo %shi" % (box[k][0], box[k][0] + reps[k] * L[k], axis, axis))
    out += ["", "Atoms", ""]
    vel = ["", "Velocities", ""]
    copy = 0
    for ix in range(reps[0]):
        for iy in range(reps[1]):
            for iz in range(reps[2]):
                shift = (ix * L[0], iy * L[1], iz * L[2])
                for a, v in zip(atoms, velocities):
                    new_id = int(a[0]) + copy * n
                    x = [float(a[4 + k]) + shift[k] for k in range(3)]
                    out.append("%d %s %s %s %.12e %.12e %.12e" % (new_id, a[1], a[2], a[3], x[0], x[1], x[2]))
                    vel.append(" ".join([str(new_id)] + v[1:]))
                copy += 1
    with open(target, "w") as f:
        f.write("\n".join(out + vel) + "\n")


def make_small(dim, n, folder, lmp):
    """The peers' recipe (PROBLEMS.md section 7) for an N-particle problem."""
    phi_init, phi_final, mu = (0.30, 0.60, 0.1) if dim == 3 else (0.40, 0.80, 0.25)
    name = "P%dD_%d" % (dim, n)
    init, raw, final = (os.path.join(folder, name + s) for s in (".init", ".raw", ".data"))
    if os.path.exists(final):
        return final
    text = subprocess.run([sys.executable, os.path.join(PEERS, "tools", "gen_init.py"), str(dim), str(n),
                           str(phi_init), str(phi_final), "7", init], check=True, capture_output=True, text=True).stdout
    L = float(text.split()[text.split().index("L") + 1])
    subprocess.run([lmp, "-in", os.path.join(PEERS, "inputs", "prep_lammps.in"), "-var", "dim", str(dim), "-var", "init",
                    init, "-var", "L", repr(L), "-var", "out", raw, "-var", "ncomp", "3000", "-var", "nrelax", "2000",
                    "-var", "mu", str(mu), "-log", os.path.join(folder, name + ".prep.log"), "-screen", "none"],
                   check=True)
    subprocess.run([sys.executable, os.path.join(PEERS, "tools", "finalize.py"), str(dim), raw, final, "11"],
                   check=True, capture_output=True)
    return final


def ours(exe, data, steps):
    text = subprocess.run([exe, "bench", "dem", "--lammps-data", data, "--steps", str(steps), "--warmup",
                           str(max(10, steps // 10)), "--threads", "1"], check=True, capture_output=True,
                          text=True).stdout
    j = json.loads(text.strip().splitlines()[-1])
    return j["ns_per_particle_step"], j["contacts_per_particle"], j["particles"]


def lammps(lmp, data, dim, steps, folder):
    log = os.path.join(folder, "lammps.log")
    subprocess.run([lmp, "-in", os.path.join(PEERS, "inputs", "bench_lammps.in"), "-var", "dim", str(dim), "-var",
                    "data", data, "-var", "nwarm", str(max(10, steps // 10)), "-var", "nsteps", str(steps), "-var",
                    "newton", "on", "-var", "pstyle", "hooke", "-log", log, "-screen", "none"], check=True)
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", open(log).read())
    seconds, nsteps, atoms = [(float(a), int(b), int(c)) for a, b, c in loops if int(b) == steps][-1]
    z = re.findall(r"CONTACTS_PER_PARTICLE ([0-9.eE+-]+)", open(log).read())
    return seconds / (nsteps * atoms) * 1e9, float(z[-1]) if z else None, atoms


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--exe", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--reps", type=int, default=2)
    p.add_argument("--work", type=float, default=2e7, help="particle-steps per timed run")
    p.add_argument("--no-lammps", action="store_true")
    p.add_argument("--quick", action="store_true")
    a = p.parse_args()
    data_dir = os.path.join(a.out, "data")
    os.makedirs(data_dir, exist_ok=True)
    exe = os.path.abspath(a.exe)
    lmp = None if a.no_lammps or a.quick else shutil.which("lmp")
    base = {name: os.path.join(PEERS, "data", name + ".data.gz") for name in ("P2D_50k", "P3D_25k", "P3D_100k")}

    # (dim, problem name, path)
    problems = []
    tilings = [(2, "P2D_50k", (2, 1, 1))] if a.quick else [
        (2, "P2D_50k", (2, 2, 1)), (2, "P2D_50k", (4, 5, 1)), (3, "P3D_25k", (2, 2, 2)), (3, "P3D_100k", (2, 2, 1))]
    if not a.quick:
        if lmp:
            for dim in (2, 3):
                for n in (1000, 10000):
                    problems.append((dim, "P%dD_%d" % (dim, n), make_small(dim, n, data_dir, lmp)))
        problems += [(2, "P2D_50k", base["P2D_50k"]), (3, "P3D_25k", base["P3D_25k"]), (3, "P3D_100k", base["P3D_100k"])]
    else:
        problems.append((2, "P2D_50k", base["P2D_50k"]))
    for dim, name, reps in tilings:
        tag = "%s_x%s" % (name, "x".join(map(str, reps)))
        path = os.path.join(data_dir, tag + ".data")
        if not os.path.exists(path):
            tile(base[name], path + ".tmp", reps)
            os.replace(path + ".tmp", path)
        problems.append((dim, tag, path))

    rows = []
    for dim, name, path in problems:
        n_guess = int(re.search(r"(\d+) atoms", open(path, "rt").read(4096) if not path.endswith(".gz")
                                else gzip.open(path, "rt").read(4096)).group(1))
        steps = 20 if a.quick else max(100, int(a.work / n_guess))
        samples = {"blastgran": [], "lammps": []}
        z = {}
        for rep in range(1 if a.quick else a.reps):
            ns, zz, n = ours(exe, path, steps)
            samples["blastgran"].append(ns)
            z["blastgran"] = zz
            if lmp:
                ns, zz, n = lammps(lmp, path, dim, steps, a.out)
                samples["lammps"].append(ns)
                z["lammps"] = zz
        for code, values in samples.items():
            if values:
                rows.append({"code": code, "dim": dim, "N": n_guess, "problem": name, "steps": steps,
                             "ns_per_particle_step": "%.4g" % statistics.median(values),
                             "contacts_per_particle": "" if z.get(code) is None else "%.5g" % z[code],
                             "reps": len(values)})
                print("scaling: %-9s %dD N=%-8d %-20s %s ns/particle-step" % (code, dim, n_guess, name,
                                                                             rows[-1]["ns_per_particle_step"]))
                sys.stdout.flush()
    with open(os.path.join(a.out, "scaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    flat = []
    for code in ("blastgran", "lammps"):
        for dim in (2, 3):
            v = [float(r["ns_per_particle_step"]) for r in rows if r["code"] == code and r["dim"] == dim and r["N"] >= 10000]
            if len(v) >= 2:
                flat.append({"code": code, "dim": dim, "n_sizes": len(v), "max_over_min": "%.4f" % (max(v) / min(v))})
                print("scaling: %s %dD max/min over N >= 1e4: %s" % (code, dim, flat[-1]["max_over_min"]))
    if flat:
        with open(os.path.join(a.out, "flatness.csv"), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(flat[0].keys()))
            w.writeheader()
            w.writerows(flat)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for (code, dim), style in {("blastgran", 2): "o-C0", ("blastgran", 3): "s-C0", ("lammps", 2): "o--C3",
                                   ("lammps", 3): "s--C3"}.items():
            pts = sorted((r["N"], float(r["ns_per_particle_step"])) for r in rows if r["code"] == code and r["dim"] == dim)
            if pts:
                ax.plot([x for x, _ in pts], [y for _, y in pts], style[:-2], color=style[-2:],
                        label="%s %s" % (code, "discs" if dim == 2 else "spheres"))
        ax.set_xscale("log")
        ax.set_ylim(bottom=0)
        ax.set_xlabel("N (particles)")
        ax.set_ylabel("ns per particle-step (1 thread / rank)")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, "scaling.png"), dpi=120)
    except ImportError:
        print("scaling: no matplotlib, no chart")


if __name__ == "__main__":
    main()
