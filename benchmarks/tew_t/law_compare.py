#!/usr/bin/python3
"""The TEW_t under two contact laws on the same packings (issue 15, docs/results/tew_t).

Each LEVEL is NAME=SWEEP_DIR:ESTIMATORS_CSV, a sweep folder (its runs.csv) and the per-run output of
tew_t_estimators.py for it. A system enters where at least two levels ran it; its runs are paired by
seed: only the seeds that every one of those levels completed are used, so the levels differ by the
law alone (the seed fixes the packing). For each system and level the script prints V~_BW,
V~_TEW_t / V~_BW under the three estimators (with "(n)" where fewer runs than paired had a TEW_t to
time), how many runs found r~_cr (the TEW_t caught the BW), and the peak's excess over its plateau
at the last band.

  law_compare.py --out OUT.csv NAME=SWEEP:EST.csv NAME=SWEEP:EST.csv ...
"""
import argparse
import csv
import math
import os
import statistics
import sys

MAX_BYTES = 64 << 20  # a runs.csv or an estimators CSV is kilobytes


def read_csv(path, columns):
    if not os.path.isfile(path):
        sys.exit("law_compare: %s is not a regular file" % path)
    if os.path.getsize(path) > MAX_BYTES:
        sys.exit("law_compare: %s is larger than %d bytes" % (path, MAX_BYTES))
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    missing = [c for c in columns if rows and c not in rows[0]]
    if missing:
        sys.exit("law_compare: %s lacks the column(s) %s" % (path, ", ".join(missing)))
    return rows


def index(rows, key, path):
    out = {}
    for r in rows:
        k = tuple(r[c] for c in key)
        if k in out:
            sys.exit("law_compare: %s holds %s twice" % (path, "/".join(k)))
        out[k] = r
    return out


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def mean_sd(values, paired=None):
    values = [v for v in values if v is not None]
    if not values:
        return "-"
    text = "%.3f" % values[0] if len(values) == 1 else "%.3f +- %.3f" % (statistics.mean(values),
                                                                      statistics.stdev(values))
    return text + (" (%d)" % len(values) if paired is not None and len(values) < paired else "")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("levels", nargs="+", help="NAME=SWEEP_DIR:ESTIMATORS_CSV")
    args = parser.parse_args()
    levels = []
    for spec in args.levels:
        name, _, rest = spec.partition("=")
        sweep, _, estimators = rest.partition(":")
        if not name or not sweep or not estimators:
            sys.exit("law_compare: level '%s' is not NAME=SWEEP_DIR:ESTIMATORS_CSV" % spec)
        runs_csv = os.path.join(sweep, "runs.csv")
        runs = index(read_csv(runs_csv, ["label", "seed", "V_BW", "r_cr"]), ("label", "seed"), runs_csv)
        est = index(read_csv(estimators, ["label", "seed", "estimator", "ratio", "excess_outer"]),
                    ("label", "seed", "estimator"), estimators)
        levels.append((name, runs, est))
    ran = lambda runs, system: any(k[0] == system and number(r["V_BW"]) is not None for k, r in runs.items())
    systems = sorted(s for s in set().union(*({k[0] for k in runs} for _, runs, _ in levels))
                     if sum(ran(runs, s) for _, runs, _ in levels) >= 2)
    rows = []
    print("| system | law | runs | V~_BW | V~_TEW_t / V~_BW: tracker | two-line | drop90 | r~_cr found | peak excess, last band |")
    print("|---|---|---|---|---|---|---|---|---|")
    for system in systems:
        present = [level for level in levels if ran(level[1], system)]
        seeds = sorted(set.intersection(*({k[1] for k, r in runs.items() if k[0] == system and number(r["V_BW"])}
                                          for _, runs, _ in present)), key=int)
        for name, runs, est in present:
            picked = [runs[(system, s)] for s in seeds]
            ratio = {e: [number(est[(system, s, e)]["ratio"]) if (system, s, e) in est else None for s in seeds]
                     for e in ("tracker", "two-line", "drop90")}
            excess = [number(est[(system, s, "tracker")]["excess_outer"]) if (system, s, "tracker") in est else None
                      for s in seeds]
            caught = sum(1 for r in picked if number(r["r_cr"]) is not None)
            n = len(seeds)
            row = {"label": system, "law": name, "runs": n, "V_BW": mean_sd([number(r["V_BW"]) for r in picked]),
                   "ratio_tracker": mean_sd(ratio["tracker"], n), "ratio_two_line": mean_sd(ratio["two-line"], n),
                   "ratio_drop90": mean_sd(ratio["drop90"], n), "r_cr_found": "%d of %d" % (caught, n),
                   "excess_outer": mean_sd(excess, n)}
            rows.append(row)
            print("| %s | %s | %d | %s | %s | %s | %s | %s | %s |" % tuple(row[k] for k in (
                "label", "law", "runs", "V_BW", "ratio_tracker", "ratio_two_line", "ratio_drop90", "r_cr_found",
                "excess_outer")))
    with open(args.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["label"])
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
