#!/usr/bin/env python3
"""Fig. 14: blast front width (90 %-10 % of the <P>(r~) leading edge) against its position.
Usage: plot_fig14_front_width.py OUTDIR"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    fig, ax = plt.subplots(figsize=(6, 4))
    for label in labels:
        for k, path in enumerate(sorted(glob.glob(os.path.join(out, label, "seed*", "fronts.csv")))):
            f = np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))
            if f.size == 0:
                continue
            ax.plot(f["r_centre_scaled"], f["width_scaled"], ".", ms=3, label=label if k == 0 else None)
    ax.set_xlabel("front centre r~")
    ax.set_ylabel("front width (in r~)")
    ax.set_xlim(0, 1)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig14_front_width.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
