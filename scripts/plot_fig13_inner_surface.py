#!/usr/bin/env python3
"""Fig. 13: inner-layer velocity <V~_in>(t~) = V_in / varsigma and gas pressure on the inner surface
<P_in>(t~) (a, b: the C-12-50-X rings; c, d: any other ring or shell), mean and scatter (sample
standard deviation) over seeds on a common t~ grid; writes inner_surface.csv, the PNG and
inner_surface_metrics.csv, one row per run: the largest V~_in and the time <P_in> takes from its
peak to half of it, Dt~_1/2 (the report's claims vin-phi0 and vin-sphere read it).
Usage: plot_fig13_inner_surface.py OUTDIR"""
import csv
import glob
import json
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def half_time(t, p):
    """t~ from the peak of P_in to its first sample below half of the peak (nan if never)."""
    k = int(np.argmax(p))
    below = np.nonzero(p[k:] < 0.5 * p[k])[0]
    return float(t[k + below[0]] - t[k]) if below.size and p[k] > 0 else float("nan")


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    # Panels (a, b): the C-12-50 rings; (c, d): any other ring or shell (the paper's C-48-150-0.84
    # and S-12-60), each family in its own row with its own colours.
    families = [[l for l in labels if l.startswith("C-12-50-")], [l for l in labels if not l.startswith("C-12-50-")]]
    families = [f for f in families if f]
    fig, axes = plt.subplots(len(families), 2, figsize=(11, 4.2 * len(families)), squeeze=False)
    table, metrics = [], []
    for (a, b), family in zip(axes, families):
        colours = plt.cm.viridis([i / max(1, len(family) - 1) for i in range(len(family))])
        for label, colour in zip(family, colours):
            runs = sorted(glob.glob(os.path.join(out, label, "seed*")))
            curves_v, curves_p, grid = [], [], None
            for run in runs:
                s = read(os.path.join(run, "surfaces.csv"))
                scale = json.load(open(os.path.join(run, "summary.json")))["velocity_scale_m_s"]
                metrics.append([label, os.path.basename(run)[len("seed"):], float(np.max(s["V_in_m_s"] / scale)),
                                half_time(s["t_scaled"], s["P_gas_in_Pa"])])
                if grid is None:
                    grid = s["t_scaled"]
                curves_v.append(np.interp(grid, s["t_scaled"], s["V_in_m_s"] / scale))
                curves_p.append(np.interp(grid, s["t_scaled"], s["P_gas_in_Pa"]))
            v, p = np.array(curves_v), np.array(curves_p)
            vm, pm = v.mean(0), p.mean(0)
            vs = v.std(0, ddof=1) if len(runs) > 1 else np.zeros_like(vm)
            ps = p.std(0, ddof=1) if len(runs) > 1 else np.zeros_like(pm)
            a.plot(grid, vm, color=colour, label=label)
            a.fill_between(grid, vm - vs, vm + vs, color=colour, alpha=0.25)
            b.plot(grid, pm / 1e9, color=colour, label=label)
            b.fill_between(grid, (pm - ps) / 1e9, (pm + ps) / 1e9, color=colour, alpha=0.25)
            for k in range(len(grid)):
                table.append((label, len(runs), grid[k], vm[k], vs[k], pm[k], ps[k]))
        a.set_xlabel("t~")
        a.set_ylabel("<V~_in> = V_in / varsigma")
        b.set_xlabel("t~")
        b.set_ylabel("<P_in> [GPa]")
        b.set_yscale("log")
        low, high = b.get_ylim()  # the FEM's artificial-viscosity precursor reaches 1e-14 GPa
        b.set_ylim(max(low, high * 1e-4), high)
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig13_inner_surface.png"), dpi=120)
    with open(os.path.join(out, "inner_surface.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "runs", "t_scaled", "V_in_scaled_mean", "V_in_scaled_std", "P_in_Pa_mean", "P_in_Pa_std"])
        w.writerows(table)
    with open(os.path.join(out, "inner_surface_metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "seed", "V_in_peak", "P_in_half_time"])
        w.writerows([[x if isinstance(x, str) or np.isfinite(x) else "" for x in row] for row in metrics])


if __name__ == "__main__":
    main(sys.argv[1])
