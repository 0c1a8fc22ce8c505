#!/usr/bin/env python3
"""Speed/accuracy chart of the charge solvers: Taylor-wave L1(p) against element size and wall time.

usage: /usr/bin/python3 plot_charge_convergence.py OUT_DIR   (reads OUT_DIR/charge_convergence.csv,
writes OUT_DIR/charge_convergence.png)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1] if len(sys.argv) > 1 else "charge_convergence_out"
rows = list(csv.DictReader(open(os.path.join(out, "charge_convergence.csv"))))
series = {}
for r in rows:
    series.setdefault((r["model"], r["geometry"]), []).append(r)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.5))
styles = {("radial", "cylindrical"): "o-", ("radial", "spherical"): "s-", ("mesh2d", "cylindrical"): "^-",
          ("mesh3d", "spherical"): "v-"}
names = {"radial": "1D", "mesh2d": "2D FEM", "mesh3d": "3D FEM"}
for key, rs in series.items():
    h = [float(r["h_over_grain"]) for r in rs]
    e = [float(r["l1_pressure"]) for r in rs]
    w = [float(r["wall_s"]) for r in rs]
    label = f"{names.get(key[0], key[0])} {key[1]}"
    ax1.loglog(h, e, styles.get(key, "x-"), label=label)
    ax2.loglog(w, e, styles.get(key, "x-"), label=label)
# first-order guide and the coupling range (boundary elements of 3-10 grain diameters)
h_ref = [0.03, 5.0]
ax1.loglog(h_ref, [0.5 * x / 5.0 for x in h_ref], "k:", label="first order")
ax1.axvspan(3, 10, color="0.9", label="3-10 grain diameters")
ax1.axhline(0.05, color="r", lw=0.8, ls="--")
ax1.axhline(0.025, color="r", lw=0.8, ls="--")
ax1.set_xlabel("element size h / grain diameter (550 um), R = 12 mm")
ax1.set_ylabel("L1 error of p vs Taylor wave")
ax1.legend(fontsize=8)
ax1.grid(True, which="both", alpha=0.3)
ax2.set_xlabel("wall time to D t = 0.9 R [s] (1 core)")
ax2.set_ylabel("L1 error of p vs Taylor wave")
ax2.grid(True, which="both", alpha=0.3)
ax2.legend(fontsize=8)
fig.suptitle("TNT charge: programmed-burn Lagrangian solvers against the exact Taylor wave")
fig.tight_layout()
png = os.path.join(out, "charge_convergence.png")
fig.savefig(png, dpi=120)
print("wrote", png)
