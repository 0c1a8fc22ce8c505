#!/usr/bin/env python3
"""Plot the profiles written by `blastgran charge` against the exact Taylor wave.

usage: /usr/bin/python3 scripts/plot_charge_profiles.py OUT_DIR [SHARED_REFERENCE_DIR]
Reads OUT_DIR/profiles.csv and OUT_DIR/summary.json, and the Taylor wave of the same geometry from
shared/reference/taylor_{cylindrical,spherical}.csv (xi = r/(D t)); writes OUT_DIR/profiles.png.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
ref_dir = sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "..", "..", "shared", "reference")
summary = json.load(open(os.path.join(out, "summary.json")))
rows = list(csv.DictReader(open(os.path.join(out, "profiles.csv"))))
r = [float(x["r_m"]) * 1e3 for x in rows]
fig, axes = plt.subplots(1, 3, figsize=(13, 4))
for ax, key, scale, label in zip(axes, ["p_Pa", "u_m_s", "rho_kg_m3"], [1e-9, 1.0, 1.0],
                                 ["p [GPa]", "u [m/s]", "rho [kg/m^3]"]):
    ax.plot(r, [float(x[key]) * scale for x in rows], ".", ms=2, label=f"{summary['model']} (N = "
            f"{summary['cells_per_radius']})")
    ax.set_xlabel("r [mm]")
    ax.set_ylabel(label)
front = summary["d_cj_m_s"] * summary["t_reached_s"]
geometry = "cylindrical" if summary["geometry"] == "cylinder" else "spherical"
ref_file = os.path.join(ref_dir, f"taylor_{geometry}.csv")
if front <= summary["radius_m"] and os.path.exists(ref_file):
    ref = [row for row in csv.reader(open(ref_file)) if row and not row[0].startswith(("#", "xi"))]
    xi = [float(x[0]) for x in ref]
    for ax, col, scale in zip(axes, [1, 2, 3], [1e-9, 1.0, 1.0]):
        ax.plot([x * front * 1e3 for x in xi], [float(x[col]) * scale for x in ref], "k-", lw=1,
                label="exact Taylor wave")
axes[0].legend(fontsize=8)
l1 = summary.get("l1_pressure_error")
fig.suptitle(f"{summary['geometry']} charge, t = {summary['t_reached_s'] * 1e6:.3f} us"
             + (f", L1(p) = {l1:.4f}" if l1 is not None else ""))
fig.tight_layout()
fig.savefig(os.path.join(out, "profiles.png"), dpi=110)
print("wrote", os.path.join(out, "profiles.png"))
