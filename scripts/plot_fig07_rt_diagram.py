#!/usr/bin/env python3
"""Fig. 7: R-t diagrams of <P> (first seed of each system) with the surface trajectories.
Usage: plot_fig07_rt_diagram.py OUTDIR  (reads OUTDIR/systems.csv, OUTDIR/<label>/seed1/field.csv)"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load_field(path):
    data = np.genfromtxt(path, delimiter=",", comments="#", skip_header=3)
    t = np.unique(data[:, 0])
    r = data[: len(data) // len(t), 1]
    shape = (len(t), len(r))
    return t, r, {k: data[:, c].reshape(shape) for k, c in (("P", 2), ("Pd", 3), ("u", 4), ("phi", 5))}, \
        data[:: len(r), 6], data[:: len(r), 7]


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    n = len(labels)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 3.8), squeeze=False)
    for ax, label in zip(axes[0], labels):
        t, r, f, r_in, r_out = load_field(os.path.join(out, label, "seed1", "field.csv"))
        P = np.nan_to_num(f["P"]) / 1e9
        mesh = ax.pcolormesh(t, r, P.T, shading="nearest", cmap="jet", vmin=0.0, vmax=np.percentile(P, 99.5))
        ax.plot(t, r_in, "w--", lw=1)
        ax.plot(t, r_out, "w--", lw=1)
        ax.set_xlabel("t~ = t / tau")
        ax.set_ylabel("r~")
        ax.set_title(label)
        fig.colorbar(mesh, ax=ax, label="<P> [GPa]")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig07_rt_diagram.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
