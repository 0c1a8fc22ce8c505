#!/usr/bin/env python3
"""Figs. 10-11: <P>, <u_p>, <phi_p> against r~ at t~ = 1.7, 2.6, 3.98 (mean over seeds).
Usage: plot_fig10_11_profiles.py OUTDIR"""
import csv
import glob
import os
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TIMES = (1.7, 2.6, 3.98)


def load_field(path):
    data = np.genfromtxt(path, delimiter=",", comments="#", skip_header=3)
    t = np.unique(data[:, 0])
    r = data[: len(data) // len(t), 1]
    shape = (len(t), len(r))
    return t, r, {k: data[:, c].reshape(shape) for k, c in (("P", 2), ("u", 4), ("phi", 5))}


def on_grid(r, r_seed, values):
    """values (at the band centres r_seed) at r by linear interpolation of the finite ones; NaN
    outside them or where none is finite (an empty band inside the pocket)."""
    ok = np.isfinite(values)
    if ok.sum() < 2:
        return np.full(len(r), np.nan)
    out = np.interp(r, r_seed[ok], values[ok])
    out[(r < r_seed[ok][0]) | (r > r_seed[ok][-1])] = np.nan
    return out


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    fig, axes = plt.subplots(len(labels), 3, figsize=(12, 3.4 * len(labels)), squeeze=False)
    for row, label in zip(axes, labels):
        fields = [load_field(p) for p in sorted(glob.glob(os.path.join(out, label, "seed*", "field.csv")))]
        for ax, (key, unit, scale) in zip(row, (("P", "<P> [GPa]", 1e-9), ("u", "<u_p> [m/s]", 1.0),
                                                ("phi", "<phi_p>", 1.0))):
            for time in TIMES:
                profiles = []
                r = fields[0][1]  # each seed's profile on the first seed's bands (their number varies)
                for t, r_seed, f in fields:
                    if t[-1] < time - 0.05:
                        continue
                    profiles.append(on_grid(r, r_seed, f[key][np.argmin(abs(t - time))] * scale))
                if profiles:
                    with warnings.catch_warnings():  # bands empty in every run (inside the pocket) stay NaN
                        warnings.simplefilter("ignore", RuntimeWarning)
                        mean = np.nanmean(profiles, axis=0)
                    ax.plot(r, mean, label="t~ = %g" % time)
            ax.set_xlabel("r~")
            ax.set_ylabel(unit)
            ax.set_title(label)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig10_11_profiles.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
