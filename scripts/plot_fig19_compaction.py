#!/usr/bin/env python3
"""Figs. 19-20 from examples/fig19_compaction OUT: per run, the inner and outer surfaces and the BW of
the run against the blast compaction model's R_in and R_BW (Fig. 19), and the model's dynamic pressure
at the BW (Eq. 28) against the run's <P_d> averaged over the blast front (Eq. 29, Fig. 20). Writes
OUT/fig19_compaction.png and OUT/fig20_dynamic_pressure.png (temporary files renamed)."""
import csv
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_BYTES = 64 << 20


def table(path):
    if os.stat(path).st_size > MAX_BYTES:
        raise SystemExit("plot_fig19_compaction: %s is larger than %d bytes" % (path, MAX_BYTES))
    rows = list(csv.DictReader(open(path, newline="")))
    return {k: [float(r[k]) for r in rows] for k in (rows[0].keys() if rows else [])}


def save(fig, out, name):
    fd, tmp = tempfile.mkstemp(dir=out, suffix=".png")
    os.close(fd)
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, os.path.join(out, name))
    plt.close(fig)


def main(out):
    runs = [r for r in csv.DictReader(open(os.path.join(out, "compaction.csv"))) if r["V_BW_model"] != ""]
    # One panel per system (its first seed), as the paper's three panels.
    seen, chosen = set(), []
    for r in runs:
        if r["label"] not in seen:
            seen.add(r["label"])
            chosen.append(r)
    if not chosen:
        raise SystemExit("plot_fig19_compaction: no run with a model trajectory in %s" % out)
    n = len(chosen)
    fig19, ax19 = plt.subplots(1, n, figsize=(4.2 * n, 3.8), squeeze=False)
    fig20, ax20 = plt.subplots(1, n, figsize=(4.2 * n, 3.8), squeeze=False)
    for k, r in enumerate(chosen):
        d = os.path.join(out, "%s-s%s" % (r["label"], r["seed"].split(".")[0]))
        m, s, bw, pd = (table(os.path.join(d, f)) for f in ("model.csv", "surfaces.csv", "bw.csv", "front_pd.csv"))
        ax = ax19[0][k]
        ax.plot(s["t_scaled"], s["r_in_scaled"], "k-", lw=1, label="R~_in (run)")
        ax.plot(s["t_scaled"], s["r_out_scaled"], "k--", lw=1, label="R~_out (run)")
        ax.plot(bw["t_scaled"], bw["r_scaled"], "o", ms=3, color="C0", label="BW (run)")
        ax.plot(m["t_scaled"], m["r_in_scaled"], "-", color="C3", lw=1.2, label="R~_in (model)")
        ax.plot(m["t_scaled"], m["r_BW_scaled"], "-", color="C1", lw=1.2, label="R~_BW (model)")
        ax.set_xlim(0, max(m["t_scaled"][-1], bw["t_scaled"][-1] if bw else 0) * 1.1)
        ax.set_ylim(-0.05, 1.1)
        ax.set_title("%s: V~_BW %.3f run, %.3f model" % (r["label"], float(r["V_BW_run"]), float(r["V_BW_model"])),
                     fontsize=9)
        ax.set_xlabel("t~")
        ax.set_ylabel("r~")
        ax.legend(fontsize=7)
        ax = ax20[0][k]
        ax.semilogy(m["r_BW_scaled"][1:], [p / 1e6 for p in m["P_d_BW_Pa"][1:]], "-", color="C1",
                    label="P_d,BW model (Eq. 28)")
        keep = [(x, p) for x, p in zip(pd.get("r_centre_scaled", []), pd.get("P_d_Pa", [])) if p > 0 and 0 <= x <= 1]
        if keep:
            ax.semilogy([x for x, _ in keep], [p / 1e6 for _, p in keep], ".", ms=3, color="C0",
                        label="<P_d> over the front (run, Eq. 29)")
        ax.set_xlim(0, 1)
        ax.set_title(r["label"], fontsize=9)
        ax.set_xlabel("r~ of the BW")
        ax.set_ylabel("dynamic pressure [MPa]")
        ax.legend(fontsize=7)
    fig19.tight_layout()
    fig20.tight_layout()
    save(fig19, out, "fig19_compaction.png")
    save(fig20, out, "fig20_dynamic_pressure.png")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: plot_fig19_compaction.py OUT (of examples/fig19_compaction)")
    main(sys.argv[1])
