#!/usr/bin/env python3
"""Figures of a sweep folder (`blastgran sweep --out DIR`) for `blastgran report DIR`.

Usage: plot_sweep.py DIR [SWEEP_DIR ...]. Reads DIR/table2.csv and, for the fig06-like panel, the time
series of the run folders DIR/runs/<label>-s<seed>/timeseries.csv (of each SWEEP_DIR instead, where
given: DIR is then the merged folder of `blastgran report SWEEP_DIR... --out-dir DIR`); writes DIR/figures/*.png (each written to a
temporary and renamed, so a killed script leaves no half figure under a figure's name). The captions
are in the report (include/blastgran/study/paper_comparison.hpp). matplotlib, Agg backend."""
import csv
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MAX_TABLE_BYTES = 16 << 20  # as study/sweep_table_read.hpp
MAX_SERIES_BYTES = 256 << 20  # one run's timeseries.csv
RHO_P, RHO_EXP = 2700.0, 1630.0  # grain and TNT density [kg/m^3] (paper Sec. 3, Table 1)
E_G, E_G_MO = 2.8e6, 5.0e6  # Gurney energy of the paper and of Mo et al. [J/kg] (Sec. 4, Eq. 4)
PAPER = {"mc_2d": 0.222, "mc_3d": 0.154, "phi_12": 0.426, "phi_48": 0.391}  # Sec. 5.1 drops


def bounded_open(path, limit):
    size = os.stat(path).st_size
    if size > limit:
        raise SystemExit("plot_sweep: %s holds %d bytes, more than the limit of %d" % (path, size, limit))
    return open(path, newline="")


def number(text):
    if text == "":
        return None
    return float(text)  # "inf" reads as infinity


def parse_label(label):
    geometry, r_in, r_out, phi = label.split("-")
    return {"dim": 2 if geometry == "C" else 3, "r_in": float(r_in), "r_out": float(r_out), "phi": float(phi)}


def mass_ratio(s):
    """Eq. 1: M/C of a ring (2D) or shell (3D) of fraction phi0 around a charge of radius R_in."""
    k = s["dim"]
    return RHO_P * s["phi"] * ((s["r_out"] / s["r_in"]) ** k - 1.0) / RHO_EXP


def read_table(folder):
    rows = list(csv.DictReader(bounded_open(os.path.join(folder, "table2.csv"), MAX_TABLE_BYTES)))
    for r in rows:
        r.update(parse_label(r["label"]))
        r["mc"] = mass_ratio(r)
    return rows


def value(row, q):
    mean, sd = number(row.get(q + "_mean", "")), number(row.get(q + "_sd", ""))
    return mean, (sd if sd is not None else 0.0)


def save(fig, folder, name):
    figures = os.path.join(folder, "figures")
    os.makedirs(figures, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + name + ".tmp.", dir=figures)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110, format="png")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; a figure is as readable as any file
        os.replace(tmp, os.path.join(figures, name))
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    plt.close(fig)


def note_absent(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, fontsize=9, color="grey")


def fig04(rows, folder):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    styles = {(2, 12.0): ("o", "C0"), (2, 48.0): ("s", "C1"), (2, 120.0): ("D", "C2"), (3, 12.0): ("^", "C3")}
    groups = {}
    for r in rows:
        groups.setdefault((r["dim"], r["r_in"]), []).append(r)
    for key, members in sorted(groups.items()):
        marker, color = styles.get(key, ("x", "k"))
        name = "%s R_in,0 = %g mm" % ("cylindrical" if key[0] == 2 else "spherical", key[1])
        ax.scatter([m["phi"] for m in members], [m["mc"] for m in members], marker=marker, color=color, label=name)
    ax.set_yscale("log")
    ax.set_xlabel("phi0")
    ax.set_ylabel("M/C (Eq. 1)")
    ax.set_title("systems of this sweep (%d)" % len(rows))
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, folder, "fig04_parameter_space.png")


def series(rows, dim, r_in, r_out=None, phi=None):
    out = [r for r in rows if r["dim"] == dim and r["r_in"] == r_in and (r_out is None or r["r_out"] == r_out)
           and (phi is None or abs(r["phi"] - phi) < 1e-9)]
    return sorted(out, key=lambda r: (r["phi"], r["r_out"]))


def errorbars(ax, xs, rows, q, **kw):
    pts = [(x, *value(r, q)) for x, r in zip(xs, rows) if value(r, q)[0] is not None]
    if pts:
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], capsize=3, **kw)
    return pts


def vbw_phi0(rows, folder):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    any_data = False
    for r_in, r_out, color, key in ((12.0, 50.0, "C0", "phi_12"), (48.0, 150.0, "C1", "phi_48")):
        s = series(rows, 2, r_in, r_out)
        pts = errorbars(ax, [r["phi"] for r in s], s, "V_BW", fmt="o-", color=color, label="C-%g-%g-X (ours)" % (r_in, r_out))
        any_data |= bool(pts)
        top = [p for p in pts if abs(p[0] - 0.84) < 1e-9]
        if top:
            v = top[0][1]
            ax.plot([0.84, 0.52], [v, v * (1 - PAPER[key])], "x--", color=color, alpha=0.7,
                    label="paper: -%.1f %% from 0.84 to 0.52" % (100 * PAPER[key]))
    if not any_data:
        note_absent(ax, "no C-12-50-X or C-48-150-X system with V~_BW in this sweep")
    ax.set_xlabel("phi0")
    ax.set_ylabel("V~_BW (mean +- sd)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, folder, "vbw_phi0.png")


def vbw_mc(rows, folder):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    any_data = False
    for dim, phi, color, key, name in ((2, 0.84, "C0", "mc_2d", "C-12-X-0.84"), (3, None, "C3", "mc_3d", "S-12-X")):
        s = sorted(series(rows, dim, 12.0, phi=phi), key=lambda r: r["mc"])
        pts = errorbars(ax, [r["mc"] for r in s], s, "V_BW", fmt="o-", color=color, label=name + " (ours)")
        any_data |= bool(pts)
        if len(pts) >= 2:
            v0 = pts[0][1]
            ax.plot([pts[0][0], pts[-1][0]], [v0, v0 * (1 - PAPER[key])], "x--", color=color, alpha=0.7,
                    label="paper: -%.1f %% over the series" % (100 * PAPER[key]))
    if not any_data:
        note_absent(ax, "no C-12-X-0.84 or S-12-X system with V~_BW in this sweep")
    ax.set_xscale("log")
    ax.set_xlabel("M/C")
    ax.set_ylabel("V~_BW (mean +- sd)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, folder, "vbw_mc.png")


def wave_speeds(rows, folder):
    fig, ax = plt.subplots(figsize=(max(6, 0.45 * len(rows) + 2), 4.5))
    x = list(range(len(rows)))
    for offset, q, color in ((-0.25, "V_BW", "k"), (0.0, "V_TEW_t", "C0"), (0.25, "V_RW", "C3")):
        pts = [(k + offset, *value(r, q)) for k, r in zip(x, rows) if value(r, q)[0] is not None]
        if pts:
            ax.bar([p[0] for p in pts], [p[1] for p in pts], width=0.25, yerr=[p[2] for p in pts], color=color,
                   capsize=2, label="V~_" + q[2:])
    ax.set_xticks(x)
    ax.set_xticklabels([r["label"] for r in rows], rotation=60, ha="right", fontsize=7)
    ax.set_ylabel("scaled velocity (mean +- sd)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, folder, "wave_speeds.png")


def thresholds(rows, folder):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5), sharey=True)
    for ax, column, name in ((axes[0], "R_out_th_I_m", "R_out,th^I"), (axes[1], "R_out_th_II_m", "R_out,th^II")):
        drawn = 0
        for (dim, r_in, r_out), color, marker in (((2, 12.0, 50.0), "C0", "o"), ((2, 48.0, 150.0), "C1", "s"),
                                                  ((2, 12.0, None), "C2", "v"), ((3, 12.0, None), "C3", "^")):
            s = series(rows, dim, r_in, r_out)
            if r_out is None and dim == 2:
                s = [r for r in s if r["r_out"] != 50.0]
            pts = [(r["phi"], number(r[column]) * 1e3 / r["r_in"]) for r in s if number(r[column]) is not None
                   and math.isfinite(number(r[column]))]
            infinite = sum(1 for r in s if number(r[column]) is not None and not math.isfinite(number(r[column])))
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], marker + "-" if r_out else marker, color=color,
                        label="%s-%g-%s%s" % ("C" if dim == 2 else "S", r_in, "%g-X" % r_out if r_out else "X",
                                              " (%d never)" % infinite if infinite else ""))
                drawn += len(pts)
            ax.scatter([r["phi"] for r in s], [r["r_out"] / r["r_in"] for r in s], marker="x", color=color, alpha=0.5)
        if not drawn:
            note_absent(ax, "no %s in this sweep" % name)
        ax.set_yscale("log")
        ax.set_xlabel("phi0")
        ax.set_title(name + " / R_in,0 (Eqs. 6-8); x: R_out,0 / R_in,0")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("R / R_in,0")
    fig.tight_layout()
    save(fig, folder, "fig17_thresholds.png")


def gurney(rows, folder):
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for dim, color, name in ((2, "C0", "cylindrical"), (3, "C3", "spherical")):
        s = [r for r in rows if r["dim"] == dim]
        errorbars(ax, [r["mc"] for r in s], s, "V_mean_over_V_G_phi", fmt="o", color=color, label=name)
    ax.axhspan(0.9, 1.1, color="grey", alpha=0.2, label="1 +- 10 %")
    ax.axhline(1.0, color="grey", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("M/C")
    ax.set_ylabel("V_mean / V_G,phi at the end of the run")
    ax.legend(fontsize=8)
    fig.tight_layout()
    save(fig, folder, "gurney_ratio.png")


RUN_FOLDERS = []  # the sweep folders whose runs/ hold the run folders (DIR, or the report's sources)


def run_folders(label):
    """The run folders <label>-s<seed> of every sweep folder in RUN_FOLDERS, sorted by name."""
    out = []
    for sweep in RUN_FOLDERS:
        runs_dir = os.path.join(sweep, "runs")
        for name in sorted(os.listdir(runs_dir)) if os.path.isdir(runs_dir) else []:
            if name.startswith(label + "-s"):
                out.append((name, os.path.join(runs_dir, name)))
    return out


def fig06(rows, folder):
    targets = (4.7, 13.0, 27.0)  # the paper's Fig. 6a-c
    fig, axes = plt.subplots(1, len(targets), figsize=(13, 4))
    scale_t, scale_v = math.sqrt(E_G / E_G_MO), math.sqrt(E_G_MO / E_G)
    for ax, target in zip(axes, targets):
        near = [r for r in rows if abs(math.log(r["mc"] / target)) < math.log(1.25)]
        drawn = 0
        for k, r in enumerate(near):
            for seed_dir, run in run_folders(r["label"]):
                path = os.path.join(run, "timeseries.csv")
                if not os.path.isfile(path):
                    continue
                t, v = [], []
                for line in csv.DictReader(bounded_open(path, MAX_SERIES_BYTES)):
                    t.append(float(line["t_s"]) * 1e6 * scale_t)
                    v.append(float(line["V_mean_m_s"]) * scale_v)
                ax.plot(t, v, color="C%d" % k, lw=0.8, label=r["label"] if drawn == 0 or seed_dir.endswith("-s1") else None)
                drawn += 1
        if not drawn:
            note_absent(ax, "no run with M/C near %g in this sweep" % target)
        ax.set_title("M/C about %g" % target)
        ax.set_xlabel("t sqrt(E_G/E_G^Mo) [us]")
        ax.set_ylabel("V_mean sqrt(E_G^Mo/E_G) [m/s]")
        if drawn:
            ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, folder, "fig06_scaled_vmean.png")


def main(folder, sources):
    RUN_FOLDERS[:] = sources or [folder]
    rows = read_table(folder)
    for plot in (fig04, vbw_phi0, vbw_mc, wave_speeds, thresholds, gurney, fig06):
        plot(rows, folder)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        raise SystemExit("usage: plot_sweep.py DIR [SWEEP_DIR ...] (DIR: a sweep folder, or the merged "
                         "folder of `blastgran report` whose runs are in the SWEEP_DIRs)")
    main(sys.argv[1], sys.argv[2:])
