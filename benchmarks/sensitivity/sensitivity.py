#!/usr/bin/python3
"""The phi0 / M/C sensitivity study (issue 15): how much each modelling choice moves V~_BW of the dense
and the loose ring, and the drops the paper reports (V~_BW falls 42.6 % / 39.1 % from phi0 0.84 to 0.52
at R_in,0 = 12 / 48 mm, and 22.2 % as M/C goes from 21 to 436).

Each level is one `blastgran sweep` folder (argument vectors, no shell) over the same systems and seeds
with one factor changed through a scene file (`sweep --scene`) or the sweep's --t-end:
  base           today's defaults (k_n = Y per unit depth for discs, xi = 0.2, mu = 0.7, automatic t_end)
  stiffness_x0.5 Y and G halved: k_n = Y/2 per unit depth, the softer of the standard conventions
                 (for spheres k_n = Y d / 2 is Yade's E R; PFC's A E / L gives pi/4 Y d)
  stiffness_x2   Y and G doubled
  damping_0.05 / damping_0.5   the dashpot's ratio to critical (the paper leaves xi to Sec. 4)
  friction_0.3   mu = 0.3 (the paper's calibration, Fig. 2, also shows mu = 0.3)
  record_20      every run to 20 tau (the record-length factor)
The tracker's factors cost no run: `blastgran analyze` re-tracks the base runs' field.csv with other
arrival fractions (BW: crossing of 0.3 / 0.7 of a band's peak, against 0.5) and smoothing windows
(1 / 5 samples, against 3). A level whose runs fail is reported with its failure (the stability study
of a soft contact law: `--soft` adds k_n x 0.25 and x 0.08, the linear stiffness that matches Hertz
at an impact speed of about 200 m/s, LIGGGHTS's `hooke` convention, on the dense ring, one seed).

Output in --out DIR: levels.csv (one row per level and system: n, mean, sd of V~_BW, t~_BW,out,
V~_TEW_t, V_mean/V_G,phi, the V_RW found count, the paired shift of V~_BW from the base over the same
seeds, packing fraction check) and drops.csv (one row per level: the three drops with standard
errors, and their change from the base).

Usage: sensitivity.py --exe build/bin/blastgran --work DIR --out DIR [--seeds 3] [--jobs 1]
                      [--levels a,b,...] [--soft] [--quick]
--quick: the CI variant (two thin rings, levels base and damping_0.5, tracker arrival 0.3).
"""
import argparse
import csv
import json
import math
import os
import statistics
import subprocess
import sys

DENSE_12, LOOSE_12 = "C-12-50-0.84", "C-12-50-0.52"
DENSE_48, LOOSE_48 = "C-48-150-0.84", "C-48-150-0.52"
THICK_12 = "C-12-220-0.84"
SYSTEMS = [DENSE_12, LOOSE_12, DENSE_48, LOOSE_48, THICK_12]

Y_PA, G_PA = 78e9, 32.5e9  # the paper's glass (Sec. 2)


def stiffness_scene(factor):
    return "[grains]\nyoungs_modulus_Pa = {!r}\nshear_modulus_Pa = {!r}\n".format(Y_PA * factor, G_PA * factor)


# name -> (factor, level text, scene file text or None, extra sweep arguments, systems or None = all)
LEVELS = {
    "base": ("base", "defaults", None, [], None),
    "stiffness_x0.5": ("stiffness", "Y, G x 0.5", stiffness_scene(0.5), [], None),
    "stiffness_x2": ("stiffness", "Y, G x 2", stiffness_scene(2.0), [], None),
    "damping_0.05": ("damping", "xi = 0.05", "[grains]\ndamping_ratio = 0.05\n", [], None),
    "damping_0.5": ("damping", "xi = 0.5", "[grains]\ndamping_ratio = 0.5\n", [], None),
    "friction_0.3": ("friction", "mu = 0.3", "[grains]\nfriction = 0.3\n", [], None),
    "record_20": ("record", "t_end = 20 tau", None, ["--t-end", "20"], [DENSE_12, LOOSE_12, DENSE_48, LOOSE_48]),
}
SOFT_LEVELS = {
    "stiffness_x0.25": ("stiffness", "Y, G x 0.25", stiffness_scene(0.25), [], [DENSE_12]),
    "stiffness_x0.08": ("stiffness", "Y, G x 0.08 (Hertz at ~200 m/s)", stiffness_scene(0.08), [], [DENSE_12]),
}
# name -> (factor, level text, analyze arguments)
TRACKER = {
    "arrival_0.3": ("tracker arrival", "BW at 0.3 of the peak", ["--arrival-fraction", "0.3"]),
    "arrival_0.7": ("tracker arrival", "BW at 0.7 of the peak", ["--arrival-fraction", "0.7"]),
    "smoothing_1": ("tracker smoothing", "no smoothing", ["--smoothing", "1"]),
    "smoothing_5": ("tracker smoothing", "5 samples", ["--smoothing", "5"]),
}
QUANTITIES = ["V_BW", "t_BW_out", "V_TEW_t", "V_mean_over_V_G_phi"]


def number(text):
    return float(text) if text not in ("", None) else None


def run_sweep(exe, folder, systems, seeds, jobs, scene, extra):
    os.makedirs(folder, exist_ok=True)
    args = [exe, "sweep", "--systems", ",".join(systems), "--seeds", str(seeds), "--jobs", str(jobs)] + extra
    if scene is not None:
        path = folder + ".toml"
        with open(path, "w") as f:
            f.write(scene)
        args += ["--scene", path]
    args += ["--out", folder]
    with open(folder + ".txt", "w") as log:
        code = subprocess.run(args, stdout=log, stderr=subprocess.STDOUT).returncode
    if code not in (0, 1):  # 1: some runs failed (recorded as failed rows)
        sys.exit("sensitivity: {} exited {} (see {}.txt)".format(" ".join(args[:2]), code, folder))


def read_runs(folder):
    """{(label, seed): row of runs.csv, with a 'failure' of the failed ones' last log line}."""
    out = {}
    for r in csv.DictReader(open(os.path.join(folder, "runs.csv"))):
        r = dict(r)
        r["failure"] = ""
        if r["status"] == "failed":
            log = os.path.join(folder, "logs", "{}-s{}.log".format(r["label"], r["seed"]))
            lines = [l.strip() for l in open(log, errors="replace") if l.strip()] if os.path.exists(log) else []
            r["failure"] = lines[-1][:300] if lines else "failed"
        out[(r["label"], r["seed"])] = r
    return out


def phi_of(folder, label, seed):
    path = os.path.join(folder, "runs", "{}-s{}".format(label, seed), "summary.json")
    return json.load(open(path)).get("phi0_achieved") if os.path.exists(path) else None


def retrack(exe, base, work, name, args):
    """analyze every complete base run again with `args`; rows like runs.csv's."""
    out = {}
    for (label, seed), r in read_runs(base).items():
        if r["status"] != "complete":
            continue
        run = os.path.join(base, "runs", "{}-s{}".format(label, seed))
        dest = os.path.join(work, "tracker", name, "{}-s{}".format(label, seed))
        if not os.path.exists(os.path.join(dest, "waves.json")):
            os.makedirs(dest, exist_ok=True)
            subprocess.run([exe, "analyze", run, "--out", dest] + args, stdout=subprocess.DEVNULL, check=True)
        w = json.load(open(os.path.join(dest, "waves.json")))
        row = dict(r)
        for q in ["V_BW", "t_BW_out", "V_TEW_t", "V_RW"]:
            row[q] = "" if w.get(q) is None else repr(w[q])
        out[(label, seed)] = row
    return out


def stats(values):
    v = [x for x in values if x is not None]
    mean = statistics.mean(v) if v else None
    sd = statistics.stdev(v) if len(v) >= 2 else None
    return len(v), mean, sd


def drop(dense, loose):
    """1 - loose/dense of the means, with the se from the two means' se (independent packings)."""
    n1, m1, s1 = stats(dense)
    n2, m2, s2 = stats(loose)
    if not m1 or m2 is None:
        return None, None
    d = 1.0 - m2 / m1
    if s1 is None or s2 is None:
        return d, None
    se1, se2 = s1 / math.sqrt(n1), s2 / math.sqrt(n2)
    return d, (m2 / m1) * math.sqrt((se1 / m1) ** 2 + (se2 / m2) ** 2)


def fmt(x, digits=4):
    return "" if x is None else "{:.{}g}".format(x, digits)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--exe", required=True)
    p.add_argument("--work", required=True, help="sweep folders (resumable)")
    p.add_argument("--out", required=True, help="levels.csv, drops.csv")
    p.add_argument("--seeds", type=int, default=3)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--levels", default=",".join(LEVELS))
    p.add_argument("--soft", action="store_true")
    p.add_argument("--quick", action="store_true")
    a = p.parse_args()
    global DENSE_12, LOOSE_12
    systems = SYSTEMS
    levels = {k: LEVELS[k] for k in a.levels.split(",")}
    tracker = TRACKER
    if a.quick:  # two thin rings: the machinery, not the physics
        DENSE_12, LOOSE_12 = "C-12-24-0.8", "C-12-24-0.6"
        systems = [DENSE_12, LOOSE_12]
        levels = {"base": LEVELS["base"], "damping_0.5": LEVELS["damping_0.5"]}
        tracker = {"arrival_0.3": TRACKER["arrival_0.3"]}
    if a.soft:
        levels.update(SOFT_LEVELS)
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    exe = os.path.abspath(a.exe)

    results = {}  # level -> (factor, text, runs)
    for name, (factor, text, scene, extra, only) in levels.items():
        mine = [s for s in (only or systems) if s in systems]
        folder = os.path.join(a.work, name)
        run_sweep(exe, folder, mine, 1 if name in SOFT_LEVELS else a.seeds, a.jobs, scene, extra)
        results[name] = (factor, text, read_runs(folder), folder)
    base_folder = results["base"][3]
    for name, (factor, text, args) in tracker.items():
        results[name] = (factor, text, retrack(exe, base_folder, a.work, name, args), None)

    base_runs = results["base"][2]
    level_rows, drop_rows = [], []
    base_drops = None
    for name, (factor, text, runs, folder) in results.items():
        for label in systems:
            mine = {seed: r for (l, seed), r in runs.items() if l == label}
            if not mine:
                continue
            row = {"level": name, "factor": factor, "setting": text, "system": label,
                   "n_runs": len(mine), "n_failed": sum(r["status"] == "failed" for r in mine.values()),
                   "failure": next((r["failure"] for r in mine.values() if r["failure"]), "")}
            for q in QUANTITIES:
                n, m, s = stats([number(r[q]) for r in mine.values() if r["status"] == "complete"])
                row[q + "_n"], row[q + "_mean"], row[q + "_sd"] = n, fmt(m, 6), fmt(s, 4)
            row["V_RW_found"] = sum(1 for r in mine.values() if r["status"] == "complete" and r["V_RW"] != "")
            # Paired shift of V~_BW from the base (same seeds: the same packing, checked below).
            pairs = [(number(r["V_BW"]), number(base_runs[(label, seed)]["V_BW"]))
                     for seed, r in mine.items() if (label, seed) in base_runs]
            rel = [x / b - 1.0 for x, b in pairs if x is not None and b]
            n, m, s = stats(rel)
            row["V_BW_shift"] = fmt(m, 4)
            row["V_BW_shift_se"] = fmt(s / math.sqrt(n) if s is not None else None, 3)
            same_packing = None
            if folder is not None and name != "base":
                phis = [(phi_of(folder, label, seed), phi_of(base_folder, label, seed)) for seed in mine]
                same_packing = all(x == y for x, y in phis if x is not None and y is not None)
            row["same_packing_as_base"] = "" if same_packing is None else int(same_packing)
            level_rows.append(row)

        def values(label):
            return [number(r["V_BW"]) for (l, s), r in runs.items() if l == label and r["status"] == "complete"]

        d = {"level": name, "factor": factor, "setting": text}
        for key, dense, loose in [("drop_phi0_12", DENSE_12, LOOSE_12), ("drop_phi0_48", DENSE_48, LOOSE_48),
                                  ("drop_MC", DENSE_12, THICK_12)]:
            value, se = drop(values(dense), values(loose))
            d[key], d[key + "_se"] = fmt(value, 5), fmt(se, 3)
            if name == "base":
                d[key + "_change"] = ""
            else:
                b = base_drops.get(key) if base_drops else None
                d[key + "_change"] = fmt(value - b, 4) if value is not None and b is not None else ""
        if name == "base":
            base_drops = {k: number(v) for k, v in d.items() if k.startswith("drop") and not k.endswith("_se")}
        drop_rows.append(d)

    for fname, rows in [("levels.csv", level_rows), ("drops.csv", drop_rows)]:
        with open(os.path.join(a.out, fname), "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
            w.writeheader()
            w.writerows(rows)
    print("sensitivity: {} levels; {} and {}".format(len(results), os.path.join(a.out, "levels.csv"),
                                                     os.path.join(a.out, "drops.csv")))


if __name__ == "__main__":
    main()
