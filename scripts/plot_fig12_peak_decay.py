#!/usr/bin/env python3
"""Fig. 12: <P_peak>(r~) and <P_d,peak>(r~), mean and range over seeds; writes the PNG and
peak_decay_metrics.csv, one row per run: how fast each peak declines, the rate k of a least-squares
fit ln P = c - k r~ over the bands 0.1 <= r~ <= 0.8 (short of the drop at the outer surface the
paper describes) and over the tempered decline alone, 0.3 <= r~ <= 0.8 (the rapid early decline
left out: the two can order the systems differently), and the bands' median ratio P_d,peak / P_peak
(the report's claims ppeak-decay*, pdpeak-decay* and pd-order read it).
Usage: plot_fig12_peak_decay.py OUTDIR"""
import csv
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


FIT_FROM, FIT_TO = 0.1, 0.8  # r~ range of the decay fit
TEMPERED_FROM = 0.3  # the tempered decline's fit starts here


def decay_rate(r, p, start=FIT_FROM):
    """-d ln P / d r~ by least squares over the bands in [start, FIT_TO] with a positive peak;
    nan with fewer than 3 such bands."""
    keep = (r >= start) & (r <= FIT_TO) & np.isfinite(p) & (p > 0)
    if keep.sum() < 3:
        return float("nan")
    return -float(np.polyfit(r[keep], np.log(p[keep]), 1)[0])


def metrics(label, seed, run):
    r, p, pd = run["r_scaled"], run["P_peak_Pa"], run["Pd_peak_Pa"]
    keep = (r >= FIT_FROM) & (r <= FIT_TO) & np.isfinite(p) & np.isfinite(pd) & (p > 0)
    ratio = float(np.median(pd[keep] / p[keep])) if keep.any() else float("nan")
    return [label, seed, decay_rate(r, p), decay_rate(r, pd), decay_rate(r, p, TEMPERED_FROM),
            decay_rate(r, pd, TEMPERED_FROM), ratio]


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    for label in labels:
        paths = sorted(glob.glob(os.path.join(out, label, "seed*", "peaks.csv")))
        runs = [np.genfromtxt(p, delimiter=",", names=True) for p in paths]
        for path, run in zip(paths, runs):
            rows.append(metrics(label, os.path.basename(os.path.dirname(path))[len("seed"):], run))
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
    with open(os.path.join(out, "peak_decay_metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["label", "seed", "P_peak_decay_rate", "Pd_peak_decay_rate", "P_peak_tempered_rate",
                    "Pd_peak_tempered_rate", "Pd_over_P"])
        w.writerows([[x if isinstance(x, str) or np.isfinite(x) else "" for x in row] for row in rows])


if __name__ == "__main__":
    main(sys.argv[1])
