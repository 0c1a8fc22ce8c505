#!/usr/bin/python3
"""Is our TEW_t slower than the BW because of the tracker? (issue 15, the claim `tew-faster`).

The paper (Sec. 5, Fig. 16) marks the TEW_t's arrival in a band as the onset of the second, gradual
decrease of <P>(t) after the BW's peak. Our tracker (include/blastgran/diag/wave_tracking.hpp) puts it
where a line through the steep decline (its 75 % to 25 % crossings) meets the plateau level. This
script reads finished runs and times the TEW_t in every band three ways:
  tracker   the tracker's time (bands.csv, t_TEW_t);
  two-line  the break of a continuous two-segment least-squares fit of P(t) over the window after
            the peak (no level, no threshold);
  drop90    the first time P has fallen 90 % of the way from the window's highest to its lowest value;
all on the same bands: those in which the tracker found a TEW_t. For each estimator and run it
reports V~_TEW_t (the slope of r~ against t~ over those bands) beside the run's V~_BW, and the slope
of dt~_I = t~_TEW_t - t~_BW against r~. The paper's claim needs V~_TEW_t > V~_BW, i.e. dt~_I falling
with r~ (Eq. 15). It also reports the peak's excess over the plateau, 1 - P_TEW_t / P_peak (tracker),
at the inner and outer ends of those bands: a TEW_t that catches the BW wears the peak down to its
plateau (Fig. 12 c).

  tew_t_estimators.py --out OUT.csv RUN_OR_SWEEP_DIR...   (a run folder or a sweep folder's runs/)
"""
import argparse
import csv
import json
import math
import os
import sys

import numpy as np

MAX_FIELD_BYTES = 2 << 30  # a run's field.csv is tens of MB; refuse anything absurd
WINDOW_TAU = 1.5           # longest window after the peak [tau]
SMOOTH = 3                 # samples of the centred moving average (the tracker's)


def read_field(run):
    path = os.path.join(run, "field.csv")
    if os.path.getsize(path) > MAX_FIELD_BYTES:
        sys.exit("tew_t_estimators: %s is larger than %d bytes" % (path, MAX_FIELD_BYTES))
    bands = {}
    with open(path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            bands.setdefault(float(row["r_scaled"]), []).append((float(row["t_scaled"]), float(row["P_Pa"])))
    return {r: np.array(v) for r, v in bands.items()}


def smooth(p):
    h = SMOOTH // 2
    return np.array([p[max(0, i - h):i + h + 1].mean() for i in range(len(p))])


def two_line_break(t, p):
    """The break time of the best continuous two-segment least-squares fit."""
    best = (math.inf, math.nan)
    for k in range(3, len(t) - 3):
        x = np.column_stack([np.ones_like(t), np.minimum(t - t[k], 0.0), np.maximum(t - t[k], 0.0)])
        coef, *_ = np.linalg.lstsq(x, p, rcond=None)
        cost = float(np.sum((x @ coef - p) ** 2))
        if cost < best[0]:
            best = (cost, t[k])
    return best[1]


def drop90(t, p):
    low, high = p.min(), p.max()
    below = np.nonzero(p <= low + 0.1 * (high - low))[0]
    return t[below[0]] if len(below) else math.nan


def slope_and_count(r, t):
    ok = ~np.isnan(t)
    if ok.sum() < 3:
        return math.nan, int(ok.sum())
    return float(np.polyfit(r[ok], t[ok], 1)[0]), int(ok.sum())


def analyse(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    field = read_field(run)
    rows = []
    for b in csv.DictReader(open(os.path.join(run, "bands.csv"))):
        r, t_peak, t_tew = float(b["r_scaled"]), float(b["t_peak"]), float(b["t_TEW_t"])
        if math.isnan(t_tew) or math.isnan(t_peak) or r not in field:
            continue
        series = field[r]
        t, p = series[:, 0], smooth(np.nan_to_num(series[:, 1]))
        t_rw = float(b["t_RW"])
        end = min(t_peak + WINDOW_TAU, (t_rw - 0.1) if not math.isnan(t_rw) else t[-1])
        window = (t >= t_peak) & (t <= end)
        tw, pw = t[window], p[window]
        two = two_line_break(tw, pw) if len(tw) >= 8 else math.nan
        d90 = drop90(tw[tw <= t_peak + 1.0], pw[tw <= t_peak + 1.0]) if len(tw) >= 3 else math.nan
        excess = 1.0 - float(b["P_TEW_t_Pa"]) / float(b["P_peak_Pa"])
        rows.append((r, float(b["t_BW"]), t_tew, two, d90, excess))
    out = []
    if len(rows) < 3:
        return out
    a = np.array(rows)
    r, t_bw = a[:, 0], a[:, 1]
    inner, outer = np.argmin(r), np.argmax(r)
    for k, name in ((2, "tracker"), (3, "two-line"), (4, "drop90")):
        inv_v, n = slope_and_count(r, a[:, k])
        dt_slope, _ = slope_and_count(r, a[:, k] - t_bw)
        out.append({
            "label": summary["label"], "seed": summary["seed"], "estimator": name, "bands": n,
            "r_first": round(float(r.min()), 4), "r_last": round(float(r.max()), 4),
            "V_TEW_t": 1.0 / inv_v if inv_v and not math.isnan(inv_v) else math.nan,
            "V_BW": summary["V_BW"] if summary["V_BW"] is not None else math.nan,
            "dDt_I_dr": dt_slope,
            "excess_inner": a[inner, 5], "excess_outer": a[outer, 5],
        })
    for row in out:
        row["ratio"] = row["V_TEW_t"] / row["V_BW"]
    return out


def runs_of(paths):
    for path in paths:
        if os.path.isfile(os.path.join(path, "bands.csv")):
            yield path
        else:
            for name in sorted(os.listdir(path)):
                sub = os.path.join(path, name)
                if os.path.isfile(os.path.join(sub, "summary.json")) and os.path.isfile(os.path.join(sub, "bands.csv")):
                    yield sub


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("paths", nargs="+")
    args = parser.parse_args()
    rows = [row for run in runs_of(args.paths) for row in analyse(run)]
    if not rows:
        sys.exit("tew_t_estimators: no finished run with a tracked TEW_t in %s" % " ".join(args.paths))
    keys = ["label", "seed", "estimator", "bands", "r_first", "r_last", "V_TEW_t", "V_BW", "ratio", "dDt_I_dr",
            "excess_inner", "excess_outer"]
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for row in rows:
            w.writerow({k: ("%.4g" % v if isinstance(v, float) else v) for k, v in ((k, row[k]) for k in keys)})
    # Per system and estimator: mean (sd) over the runs.
    groups = {}
    for row in rows:
        groups.setdefault((row["label"], row["estimator"]), []).append(row)
    print("| system | estimator | runs | V~_TEW_t / V~_BW | d(dt~_I)/dr~ | peak excess inner -> outer |")
    print("|---|---|---|---|---|---|")
    for (label, name), g in groups.items():
        def ms(key):
            v = np.array([x[key] for x in g], float)
            v = v[~np.isnan(v)]
            return "%.2f (%.2f)" % (v.mean(), v.std(ddof=1)) if len(v) > 1 else ("%.2f" % v[0] if len(v) else "-")
        print("| %s | %s | %d | %s | %s | %s -> %s |" % (label, name, len(g), ms("ratio"), ms("dDt_I_dr"),
                                                        ms("excess_inner"), ms("excess_outer")))


if __name__ == "__main__":
    main()
