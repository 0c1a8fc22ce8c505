#!/usr/bin/env python3
"""Every figure of the paper's study from sweep folders, in one command (issue 15):

    render_figures.py --out D [--bin BIN] [--note FILE] SWEEP_DIR [SWEEP_DIR ...]

- each wave study (examples fig07-fig16, table2_waves) with `--from-runs` every SWEEP_DIR: its
  PNG, its tables and the plot script's CSVs into D/wave_studies/<study>/ (the copied run files it
  reads are in a scratch folder D/wave_studies/.runs, removed at the end);
- fig17_durations and fig19_compaction on the sweeps' finished runs of their systems, into
  D/wave_studies/fig17_durations/ and D/wave_studies/fig19_compaction/;
- last, `blastgran report SWEEP_DIR... --out-dir D --studies D/wave_studies`: the merged Table 2,
  paper_comparison.md (the statements of Figs. 10-20 from the studies' per-run tables) and the
  sweep figures (D/figures/).

BIN is the build's bin/ folder (default: build/bin next to this script); the examples are in
BIN/../examples. Programs are started with argument vectors (no shell). A study that finds none of
its systems in the sweeps is reported and skipped; any other failure stops with its output.
fig15 (force chains) needs grain snapshots that a sweep's runs do not write: run it on its own.
"""
import argparse
import glob
import os
import shutil
import subprocess
import sys

WAVE_STUDIES = ("fig07_rt_diagram", "fig08_wave_system", "fig09_trajectories", "fig10_11_profiles",
                "fig12_peak_decay", "fig13_inner_surface", "fig14_front_width", "fig16_pressure_histories",
                "table2_waves")
# What a wave study writes that is worth keeping (its copied run files are not).
KEEP = ("table.csv", "table_stats.csv", "table_stats.md", "systems.csv", "trajectories.csv", "inner_surface.csv",
        "histories.csv", "durations.csv", "table2.md", "study.log", "peak_decay_metrics.csv",
        "inner_surface_metrics.csv", "front_width_metrics.csv", "profile_metrics.csv")
# The studies' per-run tables the report's statements of Figs. 10-20 read (report --studies).
METRICS = ("fig10_11_profiles/profile_metrics.csv", "fig12_peak_decay/peak_decay_metrics.csv",
           "fig13_inner_surface/inner_surface_metrics.csv", "fig14_front_width/front_width_metrics.csv",
           "fig17_durations/duration_metrics.csv", "fig19_compaction/compaction.csv")
# The runs fig17 and fig19 read (docs/results/wave_studies/fig17_durations, fig19_compaction): the
# paper's Fig. 17 systems (its S-12-X-0.69 shells: ours at the fraction the sweep packs them to).
FIG17_SYSTEMS = (["C-12-%d-0.84" % x for x in (50, 84, 118, 152, 186, 220)] + ["C-48-150-0.84", "C-48-150-0.52"]
                 + ["S-12-%d-%s" % (x, p) for x in (24, 36, 48, 60, 72, 84) for p in ("0.69", "0.61")])
FIG19_SYSTEMS = (["C-48-150-%s" % p for p in ("0.4", "0.52", "0.69", "0.84")]
                 + ["C-12-50-%s" % p for p in ("0.4", "0.52", "0.69", "0.84")] + ["C-12-220-0.84"])


def run(argv, log_path):
    """Runs argv, its output into log_path; returns the exit code."""
    with open(log_path, "w") as log:
        return subprocess.run(argv, stdout=log, stderr=subprocess.STDOUT, check=False).returncode


def complete(folder):
    """Whether a run finished: its summary.json exists (written last; the sweep's own test,
    study::job_state)."""
    return os.path.isfile(os.path.join(folder, "summary.json"))


def finished_runs(sweeps, systems):
    """The complete run folders of `systems` in the sweeps (each system from the first sweep holding it)."""
    folders = []
    for label in systems:
        for sweep in sweeps:
            held = sorted(glob.glob(os.path.join(sweep, "runs", label + "-s*")),
                          key=lambda p: int(p.rsplit("-s", 1)[1]) if p.rsplit("-s", 1)[1].isdigit() else 0)
            done = [f for f in held if complete(f)]
            if done:
                folders += done
                break
    return folders


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="+", help="sweep folders (blastgran sweep --out)")
    parser.add_argument("--out", required=True, help="output folder (created if absent)")
    parser.add_argument("--bin", default=os.path.join(here, "..", "build", "bin"), help="the build's bin/ folder")
    parser.add_argument("--note", help="provenance paragraph for paper_comparison.md (report --note)")
    a = parser.parse_args()
    exe = os.path.join(a.bin, "blastgran")
    examples = os.path.join(a.bin, "..", "examples")
    if not os.access(exe, os.X_OK):
        sys.exit("render_figures: no blastgran executable at %s (--bin)" % exe)
    for sweep in a.sweeps:
        if not os.path.isfile(os.path.join(sweep, "sweep.json")):
            sys.exit("render_figures: '%s' is not a sweep folder (no sweep.json)" % sweep)
    os.makedirs(a.out, exist_ok=True)

    studies_out = os.path.join(a.out, "wave_studies")
    scratch = os.path.join(studies_out, ".runs")
    if os.path.exists(scratch):
        sys.exit("render_figures: %s exists (an earlier render stopped?): remove it first" % scratch)
    os.makedirs(scratch)
    # Per-run tables of an earlier render would reach the report if their study is skipped now.
    for name in METRICS:
        stale = os.path.join(studies_out, name)
        if os.path.isfile(stale):
            os.remove(stale)
    try:
        for study in WAVE_STUDIES:
            program = os.path.join(examples, study)
            if not os.access(program, os.X_OK):
                print("%s: not built, skipped" % study)
                continue
            work = os.path.join(scratch, study)
            argv = [program, work]
            for sweep in a.sweeps:
                argv += ["--from-runs", sweep]
            log = os.path.join(scratch, study + ".log")
            code = run(argv, log)
            text = open(log).read()
            if code != 0 and "none of the study's systems" in text:
                print("%s: none of its systems in the sweeps, skipped" % study)
                continue
            if code != 0:
                sys.exit("render_figures: %s failed:\n%s" % (study, text))
            if not os.path.isfile(os.path.join(work, study + ".png")):  # the study warns and exits 0
                sys.exit("render_figures: %s drew no figure:\n%s" % (study, text))
            keep = os.path.join(studies_out, study)
            os.makedirs(keep, exist_ok=True)
            shutil.copyfile(log, os.path.join(work, "study.log"))
            for name in KEEP + (study + ".png",):
                if os.path.isfile(os.path.join(work, name)):
                    shutil.copyfile(os.path.join(work, name), os.path.join(keep, name))
            print("%s: %s" % (study, os.path.join(keep, study + ".png")))
    finally:
        shutil.rmtree(scratch)

    for study, systems in (("fig17_durations", FIG17_SYSTEMS), ("fig19_compaction", FIG19_SYSTEMS)):
        program = os.path.join(examples, study)
        folders = finished_runs(a.sweeps, systems)
        if not os.access(program, os.X_OK) or not folders:
            print("%s: %s, skipped" % (study, "not built" if folders else "no run of its systems"))
            continue
        target = os.path.join(studies_out, study)
        if run([program, target] + folders, os.path.join(a.out, study + ".log")) != 0:
            sys.exit("render_figures: %s failed:\n%s" % (study, open(os.path.join(a.out, study + ".log")).read()))
        print("%s: %s (%d runs)" % (study, target, len(folders)))

    # The report last: its statements of Figs. 10-20 read the studies' per-run tables.
    report = [exe, "report"] + a.sweeps + ["--out-dir", a.out] + (["--note", a.note] if a.note else [])
    if any(os.path.isfile(os.path.join(studies_out, name)) for name in METRICS):
        report += ["--studies", studies_out]
    if run(report, os.path.join(a.out, "report.log")) != 0:
        sys.exit("render_figures: report failed:\n" + open(os.path.join(a.out, "report.log")).read())
    print("report: %s" % os.path.join(a.out, "paper_comparison.md"))


if __name__ == "__main__":
    main()
