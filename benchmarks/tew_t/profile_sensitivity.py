#!/usr/bin/python3
"""How the profile reading of the TEW_t's catch-up depends on its settings (docs/results/tew_t/profile).

Re-reads every complete run of SWEEP_DIR (its field.csv) with `BLASTGRAN analyze --out TMP ...`
under each setting below, one changed from the defaults at a time, and tabulates per system how
many runs found the catch-up of how many whose reading decides, and the mean r~_cr,profile. The
sweep folder is only read. Markdown to stdout.

  profile_sensitivity.py BLASTGRAN SWEEP_DIR [--csv FILE]

--csv FILE also writes the table as CSV (one row per system and setting) to FILE.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

MAX_BYTES = 16 << 20  # an analysis.json is kilobytes

# (name, analyze options): the defaults, then one setting changed at a time.
SETTINGS = [
    ("default", []),
    ("cut 0.10", ["--distinct-peak-fraction", "0.10"]),
    ("cut 0.20", ["--distinct-peak-fraction", "0.20"]),
    ("flat 0.05", ["--profile-flatness", "0.05"]),
    ("flat 0.20", ["--profile-flatness", "0.20"]),
    ("stretch 0.3-0.9", ["--profile-plateau-from", "0.3"]),
    ("stretch 0.5-0.9", ["--profile-plateau-from", "0.5"]),
    ("stretch 0.4-0.8", ["--profile-plateau-to", "0.8"]),
    ("reach 0.50", ["--profile-min-reach", "0.5"]),
    ("reach 0.90", ["--profile-min-reach", "0.9"]),
]


def read_json(path):
    if not os.path.isfile(path) or os.path.getsize(path) > MAX_BYTES:
        sys.exit("profile_sensitivity: %s is not a regular file of at most %d bytes" % (path, MAX_BYTES))
    with open(path) as f:
        return json.load(f)


def complete_runs(sweep):
    runs = os.path.join(sweep, "runs")
    if not os.path.isdir(runs):
        sys.exit("profile_sensitivity: %s has no runs/ folder" % sweep)
    for name in sorted(os.listdir(runs)):
        folder = os.path.join(runs, name)
        if os.path.isfile(os.path.join(folder, "summary.json")) and os.path.isfile(os.path.join(folder, "field.csv")):
            label = read_json(os.path.join(folder, "summary.json")).get("label")
            if isinstance(label, str):
                yield label, folder


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("blastgran")
    p.add_argument("sweep")
    p.add_argument("--csv", metavar="FILE", help="also write the table as CSV to FILE")
    a = p.parse_args()
    runs = list(complete_runs(a.sweep))
    if not runs:
        sys.exit("profile_sensitivity: no complete run with field.csv in %s/runs" % a.sweep)
    labels = list(dict.fromkeys(label for label, _ in runs))
    cells = {}  # (label, setting) -> [found, decided, r_cr values]
    with tempfile.TemporaryDirectory(prefix="profile-sensitivity-") as scratch:
        for k, (name, options) in enumerate(SETTINGS):
            for j, (label, folder) in enumerate(runs):
                out = os.path.join(scratch, "%d-%d" % (k, j))
                done = subprocess.run([a.blastgran, "analyze", "--dir", folder, "--out", out] + options,
                                      stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
                if done.returncode != 0:
                    sys.exit("profile_sensitivity: analyze %s %s failed: %s" % (folder, " ".join(options), done.stderr.strip()))
                s = read_json(os.path.join(out, "analysis.json"))
                cell = cells.setdefault((label, name), [0, 0, []])
                if s.get("catch_up_decided"):
                    cell[1] += 1
                    if s.get("r_cr_profile") is not None:
                        cell[0] += 1
                        cell[2].append(s["r_cr_profile"])

    def text(label, name):
        found, decided, r = cells.get((label, name), [0, 0, []])
        return "%d/%d" % (found, decided) + (" (%.2f)" % (sum(r) / len(r)) if r else "")

    names = [name for name, _ in SETTINGS]
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["system", "setting", "found", "decided", "r_cr_profile_mean"])
            for label in labels:
                for name in names:
                    found, decided, r = cells.get((label, name), [0, 0, []])
                    w.writerow([label, name, found, decided, ("%.4g" % (sum(r) / len(r))) if r else ""])
    print("| system | " + " | ".join(names) + " |")
    print("|---|" + "---|" * len(names))
    for label in labels:
        print("| %s | " % label + " | ".join(text(label, name) for name in names) + " |")


if __name__ == "__main__":
    main()
