#!/usr/bin/env python3
"""Plots the fig03_packing example (paper Fig. 3): (a) the ring sector and (b) the shell's 1/48
domain coloured by local Voronoi volume fraction, (c) f(d) and P(d) against the target and
(d) the radial phi profiles. Usage: plot_fig03.py OUTDIR (writes OUTDIR/fig03.png)."""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PatchCollection  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def read(folder, name):
    rows = list(csv.DictReader(row for row in open(os.path.join(folder, name)) if not row.startswith("#")))
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def grains_panel(ax, g, title, three_d=False):
    # Shell: project onto the x-y plane, nearest layer last so it is drawn on top.
    order = sorted(range(len(g["x_m"])), key=lambda i: g["z_m"][i]) if three_d else range(len(g["x_m"]))
    circles = [Circle((g["x_m"][i] * 1e3, g["y_m"][i] * 1e3), g["r_m"][i] * 1e3) for i in order]
    patches = PatchCollection(circles, cmap="viridis", linewidths=0)
    patches.set_array([g["phi_local"][i] for i in order])
    patches.set_clim(0.5, 0.95 if not three_d else 0.8)
    ax.add_collection(patches)
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(title)
    plt.colorbar(patches, ax=ax, label="local volume fraction")


def main(folder):
    summary = json.load(open(os.path.join(folder, "summary.json")))
    fig, axes = plt.subplots(2, 2, figsize=(12, 10))
    ring, shell = summary["ring"], summary["shell"]
    grains_panel(axes[0][0], read(folder, "ring_grains.csv"),
                 "(a) ring, phi0 = %.4f, N = %d" % (ring["phi0_achieved"], ring["particles"]))
    grains_panel(axes[0][1], read(folder, "shell_grains.csv"),
                 "(b) shell 1/48, phi0 = %.4f, N = %d" % (shell["phi0_achieved"], shell["particles"]), True)
    ax = axes[1][0]
    twin = ax.twinx()
    for name, style in (("ring", "b"), ("shell", "r")):
        s = read(folder, name + "_sizes.csv")
        d = [x * 1e6 for x in s["d_m"]]
        ax.step(d, [f * 1e-6 for f in s["f_per_m"]], style + "-", where="mid", label="f(d) %s" % name)
        twin.plot(d, s["P"], style + "--", label="P(d) %s" % name)
    s = read(folder, "ring_sizes.csv")
    ax.plot([x * 1e6 for x in s["d_m"]], [f * 1e-6 for f in s["f_target_per_m"]], "k-", lw=1, label="target f(d)")
    twin.plot([x * 1e6 for x in s["d_m"]], s["P_target"], "k:", lw=1, label="target P(d)")
    ax.set_xlabel("d_p [um]")
    ax.set_ylabel("f(d) [1/um]")
    twin.set_ylabel("P(d)")
    ax.set_title("(c) sizes: Gaussian 400-800 um, mean 550, sigma 50 um")
    ax.legend(fontsize=8, loc="center left")
    twin.legend(fontsize=8, loc="center right")
    ax = axes[1][1]
    for name, style in (("ring", "b-"), ("shell", "r-")):
        p = read(folder, name + "_radial.csv")
        ax.plot(p["r_tilde"], p["phi"], style, label=name)
    ax.set_xlabel("r~ = (r - R_in) / (R_out - R_in)")
    ax.set_ylabel("phi (bins of d/4)")
    ax.set_title("(d) radial packing fraction profile")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "fig03.png"), dpi=110)
    print("wrote", os.path.join(folder, "fig03.png"))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "fig03_out")
