#!/usr/bin/env python3
"""Fig. 12: <P_peak>(r~) and <P_d,peak>(r~), mean and range over seeds.
Usage: plot_fig12_peak_decay.py OUTDIR"""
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
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for label in labels:
        runs = [np.genfromtxt(p, delimiter=",", names=True)
                for p in sorted(glob.glob(os.path.join(out, label, "seed*", "peaks.csv")))]
        r = runs[0]["r_scaled"]
        for ax, key in ((a, "P_peak_Pa"), (b, "Pd_peak_Pa")):
            values = np.array([x[key] for x in runs]) / 1e9
            line, = ax.semilogy(r, values.mean(axis=0), label=label)
            ax.fill_between(r, values.min(axis=0), values.max(axis=0), color=line.get_color(), alpha=0.25)
    a.set_ylabel("<P_peak> [GPa]")
    b.set_ylabel("<P_d,peak> [GPa]")
    for ax in (a, b):
        ax.set_xlabel("r~")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig12_peak_decay.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
