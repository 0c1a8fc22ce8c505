#!/usr/bin/env python3
"""Fig. 17 (a-c) from examples/fig17_durations OUT: Dt~_I, Dt~_II and Dt~_III against r~, measured on
the bands of each run (points) and by Eqs. 15-17 from the run's tracked waves (lines), one colour per
system. Writes OUT/fig17_durations.png (a temporary file renamed)."""
import csv
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    return float(text) if text != "" else None


def main(out):
    path = os.path.join(out, "durations.csv")
    if os.stat(path).st_size > (64 << 20):
        raise SystemExit("plot_fig17_durations: %s is too large" % path)
    rows = list(csv.DictReader(open(path, newline="")))
    labels = list(dict.fromkeys(r["label"] for r in rows))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for k, label in enumerate(labels):
        mine = [r for r in rows if r["label"] == label]
        for ax, q in zip(axes, ("dt_I", "dt_II", "dt_III")):
            pts = [(float(r["r_scaled"]), number(r[q + "_run"])) for r in mine if number(r[q + "_run"]) is not None]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", ms=2.5, color="C%d" % k,
                        label=label if q == "dt_I" else None)
            first_seed = mine[0]["seed"]
            line = sorted((float(r["r_scaled"]), number(r[q + "_model"])) for r in mine
                          if r["seed"] == first_seed and number(r[q + "_model"]) is not None)
            if line:
                ax.plot([p[0] for p in line], [p[1] for p in line], "-", lw=1.2, color="C%d" % k)
    for ax, name in zip(axes, ("Dt~_I (initial peak)", "Dt~_II (plateau)", "Dt~_III (single peak)")):
        ax.set_xlabel("r~")
        ax.set_ylabel(name)
        ax.set_xlim(0, 1)
        ax.set_ylim(bottom=0)
    axes[0].legend(fontsize=7, title="points: run; lines: Eqs. 15-17", title_fontsize=7)
    fig.tight_layout()
    fd, tmp = tempfile.mkstemp(dir=out, suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, os.path.join(out, "fig17_durations.png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: plot_fig17_durations.py OUT (of examples/fig17_durations)")
    main(sys.argv[1])
