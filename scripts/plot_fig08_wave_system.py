#!/usr/bin/env python3
"""Fig. 8: tracked BW, TEW_t and RW arrivals with their fitted lines, every system and seed.
Usage: plot_fig08_wave_system.py OUTDIR"""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    colours = plt.cm.viridis([i / max(1, len(labels) - 1) for i in range(len(labels))])
    fig, ax = plt.subplots(figsize=(7, 5))
    styles = {"BW": "o", "TEW_t": "s", "RW": "v"}
    for label, colour in zip(labels, colours):
        for k, path in enumerate(sorted(glob.glob(os.path.join(out, label, "seed*", "waves.json")))):
            w = json.load(open(path))
            for wave, marker in styles.items():
                tr = w[wave]
                if tr["t_scaled"]:
                    ax.plot(tr["t_scaled"], tr["r_scaled"], marker, ms=3, color=colour, alpha=0.6,
                            label="%s %s" % (label, wave) if k == 0 else None)
    ax.set_xlabel("t~ = t / tau")
    ax.set_ylabel("r~")
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=6, ncol=2)
    ax.set_title("BW (o), TEW_t (s), RW (v)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig08_wave_system.png"), dpi=120)


if __name__ == "__main__":
    main(sys.argv[1])
