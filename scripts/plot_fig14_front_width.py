#!/usr/bin/env python3
"""Fig. 14: blast front width (90 %-10 % of the <P>(r~) leading edge) against its position; writes
the PNG and front_width_metrics.csv, one row per run: how fast the front widens, the slope of a
least-squares line of the width against the front centre over 0.1 <= r~ <= 0.9, on the way out only
(t~ <= t~_BW,out of the run: later "fronts" are the unloading profile) and for positive widths (the
report's claims front-widens and front-width read it).
Usage: plot_fig14_front_width.py OUTDIR"""
import csv
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


FIT_FROM, FIT_TO = 0.1, 0.9  # front centres of the widening fit


def widening(f, t_out):
    """d(width)/d(r~) by least squares over the fronts centred in [FIT_FROM, FIT_TO] before the BW
    reaches the outer surface at t~ = t_out (the whole record if it never did), widths > 0; nan
    with fewer than 3."""
    r, w, t = f["r_centre_scaled"], f["width_scaled"], f["t_scaled"]
    keep = (r >= FIT_FROM) & (r <= FIT_TO) & np.isfinite(w) & (w > 0) & (t <= t_out)
    return float(np.polyfit(r[keep], w[keep], 1)[0]) if keep.sum() >= 3 else float("nan")


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    fig, ax = plt.subplots(figsize=(6, 4))
    rows = []
    for label in labels:
        for k, path in enumerate(sorted(glob.glob(os.path.join(out, label, "seed*", "fronts.csv")))):
            f = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
            seed = os.path.basename(os.path.dirname(path))[len("seed"):]
            t_out = json.load(open(os.path.join(os.path.dirname(path), "summary.json"))).get("t_BW_out")
            t_out = t_out if isinstance(t_out, (int, float)) and math.isfinite(t_out) else math.inf
            rows.append([label, seed, widening(f, t_out) if f.size else float("nan")])
            if f.size == 0:
                continue
            ax.plot(f["r_centre_scaled"], f["width_scaled"], ".", ms=3, label=label if k == 0 else None)
    ax.set_xlabel("front centre r~")
    ax.set_ylabel("front width (in r~)")
    ax.set_xlim(0, 1)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig14_front_width.png"), dpi=120)
    with open(os.path.join(out, "front_width_metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "seed", "front_widening"])
        w.writerows([[x if isinstance(x, str) or np.isfinite(x) else "" for x in row] for row in rows])


if __name__ == "__main__":
    main(sys.argv[1])
