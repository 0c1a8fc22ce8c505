#!/usr/bin/python3
"""The TEW_t's catch-up under its two readings, per system of a sweep (docs/results/tew_t/profile).

For each system of SWEEP_DIR/table2.csv: how many runs found r~_cr from the band histories
(track_waves) and from the radial profiles (profile_catch_up.hpp), and, from each complete run's
waves.json, the profile reading's r~_cr and t~_cr (range over the runs that found it) and the share
of judged profiles caught up from there on. Writes a markdown table to stdout, or CSV with --csv.

  catch_up_readings.py SWEEP_DIR [--csv]
"""
import argparse
import csv
import json
import os
import sys

MAX_BYTES = 16 << 20  # a table2.csv or a waves.json is kilobytes


def read_text(path):
    if not os.path.isfile(path):
        sys.exit("catch_up_readings: %s is not a regular file" % path)
    if os.path.getsize(path) > MAX_BYTES:
        sys.exit("catch_up_readings: %s is larger than %d bytes" % (path, MAX_BYTES))
    with open(path, newline="") as f:
        return f.read()


def span(values, digits=2):
    if not values:
        return "-"
    lo, hi = min(values), max(values)
    return ("%.*f" % (digits, lo)) if lo == hi else ("%.*f-%.*f" % (digits, lo, digits, hi))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("sweep")
    p.add_argument("--csv", action="store_true")
    a = p.parse_args()
    table = list(csv.DictReader(read_text(os.path.join(a.sweep, "table2.csv")).splitlines()))
    need = ["label", "n_runs", "r_cr_found", "r_cr_profile_found", "r_cr_profile_judged"]
    if table and any(c not in table[0] for c in need):
        sys.exit("catch_up_readings: %s/table2.csv lacks the profile columns (a sweep before 5dd11ac)" % a.sweep)
    rows = []
    for t in table:
        label, r_cr, t_cr, share = t["label"], [], [], []
        runs = os.path.join(a.sweep, "runs")
        for name in sorted(os.listdir(runs)) if os.path.isdir(runs) else []:
            if not name.startswith(label + "-s"):
                continue
            folder = os.path.join(runs, name)
            if not os.path.isfile(os.path.join(folder, "summary.json")):
                continue
            w = json.loads(read_text(os.path.join(folder, "waves.json")))
            # As the sweep counts it: a reading that decides, and found the catch-up.
            if w.get("catch_up_decided") and w.get("r_cr_profile") is not None:
                r_cr.append(w["r_cr_profile"])
                t_cr.append(w["t_cr_profile"])
                share.append(w["caught_fraction_after_profile"])
        rows.append({"system": label, "runs": t["n_runs"],
                     "history_caught": "%s of %s" % (t["r_cr_found"], t["n_runs"]),
                     "profile_caught": "%s of %s" % (t["r_cr_profile_found"], t["r_cr_profile_judged"]),
                     "r_cr_profile": span(r_cr), "t_cr_profile": span(t_cr), "share_after": span(share)})
    columns = ["system", "runs", "history_caught", "profile_caught", "r_cr_profile", "t_cr_profile", "share_after"]
    if a.csv:
        w = csv.DictWriter(sys.stdout, fieldnames=columns, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
        return
    print("| system | runs | caught (band histories) | caught (profiles) | r~_cr,profile | t~_cr,profile | caught share after |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(str(r[c]) for c in columns) + " |")


if __name__ == "__main__":
    main()
