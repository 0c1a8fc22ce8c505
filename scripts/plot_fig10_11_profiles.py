#!/usr/bin/env python3
"""Figs. 10-11: <P>, <u_p>, <phi_p> against r~ at t~ = 1.7, 2.6, 3.98 (mean over seeds); writes the
PNG and profile_metrics.csv, one row per run, from the run's profiles at the sample nearest the
paper's times t~ = 1.7 (Fig. 10) and 2.6 (Fig. 11), over the bands beyond the inner surface's
margin (r~ > r~_in + 0.05: the innermost, sparsely filled band can hold the largest <P> of the
profile; the compacted-fraction margin of diag/compaction_check.hpp):
  * P_peak: the largest <P>, the pressure peak at the BW;
  * P_amplitude: the peak's height above the lowest <P> behind it (between the margin and the peak:
    the drop the TEW_t makes behind the BW, or 0 where the pressure rises all the way to the peak);
  * u_p_peak: the largest <u_p>, the blast-compacted grains' speed;
  * phi_peak: the largest <phi_p>, the fraction the BW compacts the grains to;
empty where the record ends before that time or the BW has left the ring by then (t~ > t~_BW,out
of the run's waves.json: its profile is the unloading ring, not the BW's). The report's claims
peak-phi0 and peak-rin read the table.
Usage: plot_fig10_11_profiles.py OUTDIR"""
import csv
import glob
import json
import os
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

TIMES = (1.7, 2.6, 3.98)
METRIC_TIMES = ((1.7, "t17"), (2.6, "t26"))  # the paper's Fig. 10 and Fig. 11 times


def load_field(path):
    data = np.genfromtxt(path, delimiter=",", comments="#", skip_header=3)
    t = np.unique(data[:, 0])
    r = data[: len(data) // len(t), 1]
    shape = (len(t), len(r))
    return t, r, {k: data[:, c].reshape(shape) for k, c in (("P", 2), ("u", 4), ("phi", 5), ("r_inner", 6))}


def on_grid(r, r_seed, values):
    """values (at the band centres r_seed) at r by linear interpolation of the finite ones; NaN
    outside them or where none is finite (an empty band inside the pocket)."""
    ok = np.isfinite(values)
    if ok.sum() < 2:
        return np.full(len(r), np.nan)
    out = np.interp(r, r_seed[ok], values[ok])
    out[(r < r_seed[ok][0]) | (r > r_seed[ok][-1])] = np.nan
    return out


INNER_MARGIN = 0.05  # r~ beyond the inner surface where the profile's bands are read


def profile_metrics(t, r, field, time, t_bw_out):
    """P_peak, P_amplitude, u_p_peak, phi_peak of the profile nearest t~ = time, over the bands beyond
    the inner margin (nan past the record, once the BW has left the ring, or with no band)."""
    none = [float("nan")] * 4
    if t[-1] < time - 0.05 or not time <= t_bw_out:
        return none
    k = int(np.argmin(abs(t - time)))
    p, u, phi = field["P"][k], field["u"][k], field["phi"][k]
    beyond = r > field["r_inner"][k][0] + INNER_MARGIN
    bands = np.nonzero(beyond & np.isfinite(p))[0]
    if bands.size == 0:
        return none
    at = bands[int(np.argmax(p[bands]))]
    behind = p[bands[bands <= at]]
    with warnings.catch_warnings():  # a profile with no finite u_p or phi_p gives nan
        warnings.simplefilter("ignore", RuntimeWarning)
        return [float(p[at]), float(p[at] - behind.min()), float(np.nanmax(u[beyond])), float(np.nanmax(phi[beyond]))]


def t_bw_out(run_folder):
    """t~_BW,out of the run (its waves.json), inf where the BW never reached the outer surface."""
    value = json.load(open(os.path.join(run_folder, "waves.json"))).get("t_BW_out")
    return float(value) if value is not None else float("inf")


def write_metrics(out, rows):
    columns = ["label", "seed"]
    for _, tag in METRIC_TIMES:
        columns += ["P_peak_%s_Pa" % tag, "P_amplitude_%s_Pa" % tag, "u_p_peak_%s_m_s" % tag, "phi_peak_%s" % tag]
    with open(os.path.join(out, "profile_metrics.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        w.writerows([[x if isinstance(x, str) or np.isfinite(x) else "" for x in row] for row in rows])


def main(out):
    labels = [row["label"] for row in csv.DictReader(open(os.path.join(out, "systems.csv")))]
    fig, axes = plt.subplots(len(labels), 3, figsize=(12, 3.4 * len(labels)), squeeze=False)
    metrics = []
    for row, label in zip(axes, labels):
        paths = sorted(glob.glob(os.path.join(out, label, "seed*", "field.csv")))
        fields = [load_field(p) for p in paths]
        for path, (t, r, f) in zip(paths, fields):
            seed = os.path.basename(os.path.dirname(path))[len("seed"):]
            out_time = t_bw_out(os.path.dirname(path))
            metrics.append([label, seed] + [x for time, _ in METRIC_TIMES for x in profile_metrics(t, r, f, time, out_time)])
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
    write_metrics(out, metrics)


if __name__ == "__main__":
    main(sys.argv[1])
