#pragma once
// DIR/paper_comparison.md of `blastgran report DIR` (issue 15): the sweep it comes from, the
// claims table (study/claims.hpp), one row per system, and the figures with their captions. Pure
// (text in, text out), so that the numbers it prints are tested against table2.csv's.
#include <blastgran/model/system_model.hpp>
#include <blastgran/study/claims.hpp>
#include <blastgran/study/study_metrics.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <fmt/core.h>

#include <string>
#include <vector>

namespace blastgran::study {

/// What the report says about where its numbers come from (sweep.json and the command line).
struct SweepDescription {
  std::string folder;   // the sweep folder as given
  std::string systems;  // sweep.json "systems"
  std::string seeds, t_end_tau, sector_deg, domain, sweep_version;
  std::string report_version;  // this blastgran
  std::string note;            // `report --note FILE`: who made the sweep, on what machine, how long
  std::string scene_fnv1a;     // sweep.json "scene_fnv1a": the --scene file's hash ("" = none)
};

/// A figure of the report: its file (relative to the markdown), caption, and whether it exists.
struct ReportFigure {
  std::string file, caption;
  bool present = false;
};

/// The figures scripts/plot_sweep.py renders into DIR/figures/, with their captions.
inline std::vector<ReportFigure> report_figures() {
  return {
      {"figures/fig04_parameter_space.png",
       "Fig. 4-like parameter space: M/C against phi0 of the sweep's systems, marked by geometry and R_in,0 "
       "(from table2.csv labels; M/C by Eq. 1)",
       false},
      {"figures/vbw_phi0.png",
       "V~_BW against phi0 for R_in,0 = 12 mm (C-12-50-X) and 48 mm (C-48-150-X), mean +- sd over seeds "
       "(table2.csv), with the paper's endpoints of the 42.6 % and 39.1 % drops anchored at our phi0 = 0.84 "
       "value",
       false},
      {"figures/vbw_mc.png",
       "V~_BW against M/C for C-12-X-0.84 (2D) and S-12-X (3D, if present), mean +- sd (table2.csv), with "
       "the paper's 22.2 % and 15.4 % drops anchored at the thinnest ring",
       false},
      {"figures/wave_speeds.png",
       "V~_TEW_t and V~_RW beside V~_BW for every system, mean +- sd (table2.csv); a missing bar is a wave "
       "not found",
       false},
      {"figures/fig17_thresholds.png",
       "Fig. 17-like thresholds R_out,th^I and R_out,th^II (scaled by R_in,0) against phi0, from Eqs. 6-8 "
       "with each system's mean velocities (table2.csv); the systems' own R_out,0/R_in,0 as crosses",
       false},
      {"figures/gurney_ratio.png",
       "Fig. 5c-like Gurney ratio V_mean/V_G,phi per system at the end of each run, mean +- sd (table2.csv), "
       "the band of +-10 % around 1",
       false},
      {"figures/fig06_scaled_vmean.png",
       "Fig. 6-like V_mean(t) scaled by Eq. 4 (t sqrt(E_G/E_G^Mo), V_mean sqrt(E_G^Mo/E_G), E_G = 2.8 MJ/kg, "
       "E_G^Mo = 5 MJ/kg) for every run of the systems with M/C within 25 % of 4.7, 13 and 27 (Fig. 6a-c; "
       "runs/*/timeseries.csv)",
       false},
  };
}

/// "| a | b |" with '|' in the cells escaped.
inline std::string markdown_row(const std::vector<std::string>& cells) {
  std::string out = "|";
  for (const auto& c : cells) {
    std::string cell;
    for (char ch : c) cell += ch == '|' ? std::string("\\|") : std::string(1, ch);
    out += " " + cell + " |";
  }
  return out + "\n";
}

inline std::string markdown_rule(std::size_t columns) {
  std::string out = "|";
  for (std::size_t k = 0; k < columns; ++k) out += "---|";
  return out + "\n";
}

/// The whole of paper_comparison.md.
/// The report of one sweep folder (`blastgran report DIR`).
inline std::string comparison_markdown(const SweepDescription& sweep, const Table2& table,
                                       const RunStatusCounts& statuses,
                                       const std::vector<ReportFigure>& figures);

/// The report of several sweep folders merged into one table (`blastgran report DIR DIR...
/// --out-dir D`): one sentence per sweep; `note` as --note; `studies` the wave studies' per-run
/// tables (report --studies) for the statements about Figs. 10-20.
inline std::string comparison_markdown(const std::vector<SweepDescription>& sweeps, const std::string& note,
                                       const Table2& table, const RunStatusCounts& statuses,
                                       const std::vector<ReportFigure>& figures,
                                       const StudyMetrics& studies = {});

namespace detail {

inline std::string sweep_sentence(const SweepDescription& sweep) {
  return fmt::format(
      "Sweep `{}`: systems {}; {} seed(s) each; t_end {} tau (0: automatic per system); 2D sector {} deg; 3D "
      "domain {}{}. Sweep made by blastgran {} (sweep.json records the version, no commit)",
      sweep.folder, sweep.systems, sweep.seeds, sweep.t_end_tau, sweep.sector_deg, sweep.domain,
      sweep.scene_fnv1a.empty()
          ? std::string()
          : fmt::format("; every run with the scene file scene.toml (FNV-1a {})", sweep.scene_fnv1a),
      sweep.sweep_version);
}

inline std::string comparison_body(const Table2& table, const RunStatusCounts& statuses,
                                   const std::vector<ReportFigure>& figures, const StudyMetrics& studies);

}  // namespace detail

inline std::string comparison_markdown(const std::vector<SweepDescription>& sweeps, const std::string& note,
                                       const Table2& table, const RunStatusCounts& statuses,
                                       const std::vector<ReportFigure>& figures,
                                       const StudyMetrics& studies) {
  std::string md;
  md += sweeps.size() == 1 ? "# The paper's statements beside this sweep\n\n"
                           : "# The paper's statements beside these sweeps\n\n";
  for (const auto& sweep : sweeps) md += detail::sweep_sentence(sweep) + ". ";
  md += fmt::format(
      "Report by blastgran {} (`blastgran report`). Numbers from `table2.csv` (mean +- sample sd over the "
      "runs that found the quantity, n of them); paper numbers cite the paper's section, figure or "
      "table.\n\n",
      sweeps.empty() ? std::string("?") : sweeps.front().report_version);
  if (!note.empty()) md += note + (note.ends_with('\n') ? "\n" : "\n\n");
  if (!studies.empty())
    md +=
        "The statements about Figs. 10-20 are read off the wave studies' per-run tables (`blastgran report "
        "--studies`: " +
        study_metrics_list() + "), made from the same runs.\n\n";
  return md + detail::comparison_body(table, statuses, figures, studies);
}

inline std::string comparison_markdown(const SweepDescription& sweep, const Table2& table,
                                       const RunStatusCounts& statuses,
                                       const std::vector<ReportFigure>& figures) {
  return comparison_markdown(std::vector<SweepDescription>{sweep}, sweep.note, table, statuses, figures);
}

inline std::string detail::comparison_body(const Table2& table, const RunStatusCounts& statuses,
                                           const std::vector<ReportFigure>& figures,
                                           const StudyMetrics& studies) {
  std::string md;

  md += "## Claims\n\n";
  md += markdown_row({"id", "the paper says", "where", "paper", "ours", "verdict", "note"});
  md += markdown_rule(7);
  const auto claims = paper_claims(table, studies);
  int counts[7] = {};
  for (const auto& c : claims) {
    md += markdown_row({c.id, c.statement, c.source, c.paper, c.ours, verdict_name(c.verdict), c.note});
    ++counts[int(c.verdict)];
  }
  md += "\nVerdicts: ";
  for (int v = 0; v < 7; ++v)
    md += fmt::format("{}{} {}", v ? ", " : "", counts[v], verdict_name(Verdict(v)));
  md += ".\n\nRules:\n";
  for (const auto& rule : verdict_rules()) md += "- " + rule + "\n";

  md += "\n## Systems\n\n";
  md +=
      "Scaled velocities V~ = V / varsigma (Eq. 5), mean +- sd (n = runs that found it); thresholds from "
      "Eqs. 6-8 with the system's mean velocities, as R_out,th / R_in,0 (inf: never reached); Gurney ratio "
      "V_mean/V_G,phi at the end of the runs; runs: complete / failed / other.\n\n";
  md += markdown_row({"system", "M/C", "V~_BW", "V~_TEW_t", "V~_RW", "r~_cr", "R_out,th^I/R_in,0",
                      "R_out,th^II/R_in,0", "V_mean/V_G,phi", "runs"});
  md += markdown_rule(10);
  for (const auto& row : table.rows) {
    const auto numbers = model::system_numbers(row.system);
    int failed = 0, other = 0;
    if (const auto it = statuses.find(row.label); it != statuses.end())
      for (const auto& [status, n] : it->second) {
        if (status == "failed")
          failed += n;
        else if (status != "complete")
          other += n;
      }
    md += markdown_row({row.label, fmt::format("{:.3g}", numbers.mass_ratio),
                        format_estimate(estimate(row, "V_BW")), format_estimate(estimate(row, "V_TEW_t")),
                        format_estimate(estimate(row, "V_RW")), format_estimate(estimate(row, "r_cr")),
                        format_value(scaled_threshold(row, "I")), format_value(scaled_threshold(row, "II")),
                        format_estimate(estimate(row, "V_mean_over_V_G_phi")),
                        fmt::format("{} / {} / {}", row.n_runs(), failed, other)});
  }

  md += "\n## Figures\n\n";
  for (const auto& f : figures) {
    if (f.present)
      md += fmt::format("- [{}]({}): {}\n", f.file, f.file, f.caption);
    else
      md +=
          fmt::format("- {} (not rendered: see the warning of `blastgran report`): {}\n", f.file, f.caption);
  }
  return md;
}

}  // namespace blastgran::study
