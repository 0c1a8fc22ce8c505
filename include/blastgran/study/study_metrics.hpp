#pragma once
// Per-run numbers of the wave studies that table2.csv does not hold, as their plot scripts write
// them (one row per run: label, seed, then named quantities; an empty cell: the run has none):
//  * fig10_11_profiles/profile_metrics.csv (scripts/plot_fig10_11_profiles.py): the profiles' peak
//    pressure and amplitude, the compacted grains' speed and fraction at t~ = 1.7 and 2.6;
//  * fig12_peak_decay/peak_decay_metrics.csv (scripts/plot_fig12_peak_decay.py): the decay rates
//    of <P_peak> and <P_d,peak> with r~ and their ratio;
//  * fig13_inner_surface/inner_surface_metrics.csv (scripts/plot_fig13_inner_surface.py): the
//    largest V~_in and the half-time of P_in;
//  * fig14_front_width/front_width_metrics.csv (scripts/plot_fig14_front_width.py): how fast the
//    blast front widens with distance;
//  * fig17_durations/duration_metrics.csv (examples/fig17_durations): the bands' durations against
//    Eqs. 15-17;
//  * fig19_compaction/compaction.csv (examples/fig19_compaction): the blast compaction model against
//    the run up to mid-ring, and its P_d,BW (Figs. 19-20).
// The claims report (study/claims.hpp) summarises them per system. Bounded and strict as the sweep
// tables' reader (study/sweep_table_read.hpp), whose splitter and cell parser it shares.
#include <blastgran/model/label.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace blastgran::study {

/// The wave studies' per-run quantities: label (canonical) -> quantity -> the values of the runs
/// that have it, in file order.
struct StudyMetrics {
  std::map<std::string, std::map<std::string, std::vector<double>, std::less<>>, std::less<>> values;
  std::vector<std::string> sources;  // the files read

  /// The runs' values of `quantity` in system `label` (any spelling parse_label accepts); empty if none.
  std::vector<double> runs(std::string_view label, std::string_view quantity) const {
    const auto system = values.find(model::format_label(model::parse_label(label)));
    if (system == values.end()) return {};
    const auto q = system->second.find(quantity);
    return q == system->second.end() ? std::vector<double>{} : q->second;
  }
  /// The systems that have `quantity`, as parsed labels.
  std::vector<model::SystemLabel> systems_with(std::string_view quantity) const {
    std::vector<model::SystemLabel> out;
    for (const auto& [label, quantities] : values)
      if (const auto q = quantities.find(quantity); q != quantities.end() && !q->second.empty())
        out.push_back(model::parse_label(label));
    return out;
  }
  bool empty() const { return values.empty(); }
};

/// Adds the rows of one metrics file (header "label,seed,Q1,Q2,..."; with `columns` given, exactly
/// those, as the plot script writes them). InputError on a malformed table, another header, an
/// unknown label, a seed that is not a positive integer, a value that is not a finite number, a run
/// (label, seed) given twice, or a quantity `into` already holds for that system from another
/// file; `into` is then left as it was.
inline void parse_study_metrics(std::string_view text, const std::string& source, StudyMetrics& into,
                                const std::vector<std::string>& columns = {}) {
  const auto rows = split_text_table(text, source);
  const auto& header = rows.front().cells;
  require(header.size() >= 3 && header[0] == "label" && header[1] == "seed",
          "table '{}', line {}: a study metrics table starts 'label,seed,' and names a quantity", source,
          rows.front().line);
  if (!columns.empty()) {
    std::string want = "label,seed", got;
    for (const auto& c : columns) want += "," + c;
    for (const auto& c : header) got += (got.empty() ? "" : ",") + c;
    require(got == want, "table '{}', line {}: header '{}' where the study writes '{}'", source,
            rows.front().line, io::printable(got), want);
  }
  std::set<std::string> names;
  for (std::size_t k = 2; k < header.size(); ++k)
    require(!header[k].empty() && names.insert(header[k]).second,
            "table '{}', line {}: column {} ('{}') is empty or repeated", source, rows.front().line, k + 1,
            io::printable(header[k]));
  std::set<std::pair<std::string, std::string>> seen;
  StudyMetrics file;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    std::string label;
    try {
      label = model::format_label(model::parse_label(row.cells[0]));
    } catch (const InputError& error) {
      fail("table '{}', line {}, column 1 (label): {}", source, row.line, error.what());
    }
    const auto seed = parse_cell(row.cells[1], source, row.line, 2, "seed");
    require(seed && std::isfinite(*seed) && *seed >= 1.0 && *seed == std::floor(*seed) && *seed < 1e9,
            "table '{}', line {}, column 2 (seed): '{}' is not a positive integer", source, row.line,
            io::printable(row.cells[1]));
    require(seen.emplace(label, fmt::format("{}", *seed)).second,
            "table '{}', line {}: run {} seed {} appears twice", source, row.line, label, *seed);
    auto& quantities = file.values[label];
    for (std::size_t k = 2; k < header.size(); ++k) {
      auto& list = quantities[header[k]];
      if (const auto value = parse_cell(row.cells[k], source, row.line, k + 1, header[k])) {
        require(std::isfinite(*value), "table '{}', line {}, column {} ({}): '{}' is not a finite number",
                source, row.line, k + 1, header[k], io::printable(row.cells[k]));
        list.push_back(*value);
      }
    }
  }
  for (const auto& [label, quantities] : file.values)
    if (const auto held = into.values.find(label); held != into.values.end())
      for (const auto& [quantity, runs] : quantities)
        require(held->second.find(quantity) == held->second.end(),
                "table '{}': {} of {} is given by another study metrics file too", source, quantity, label);
  for (auto& [label, quantities] : file.values)
    for (auto& [quantity, runs] : quantities) into.values[label][quantity] = std::move(runs);
  into.sources.push_back(source);
}

/// The columns of plot_fig10_11_profiles.py's profile_metrics.csv after label and seed.
inline std::vector<std::string> profile_metric_columns() {
  std::vector<std::string> out;
  for (const std::string t : {"t17", "t26"})
    for (const auto& q :
         {"P_peak_" + t + "_Pa", "P_amplitude_" + t + "_Pa", "u_p_peak_" + t + "_m_s", "phi_peak_" + t})
      out.push_back(q);
  return out;
}

/// The columns of fig17_durations' duration_metrics.csv after label and seed.
inline std::vector<std::string> duration_metric_columns() {
  std::vector<std::string> out;
  for (const char* d : {"dt_I", "dt_II", "dt_III"})
    for (const char* q : {"_bands", "_rel_q25", "_rel_median", "_rel_q75", "_resolution"})
      out.push_back(std::string(d) + q);
  return out;
}

/// The columns of fig19_compaction's compaction.csv after label and seed.
inline std::vector<std::string> compaction_metric_columns() {
  return {"phi0",
          "phi_comp",
          "t_start",
          "V_BW_run",
          "V_BW_model",
          "model_over_run_minus_1",
          "t_BW_out_run",
          "t_BW_out_model",
          "model_reached_outer",
          "mid_transit_run",
          "mid_transit_model",
          "mid_transit_model_over_run_minus_1",
          "mid_r_in_run",
          "mid_r_in_model",
          "mid_r_in_model_over_run_minus_1",
          "P_d_BW_mid_Pa",
          "P_d_BW_exponent",
          "P_d_BW_power_r2",
          "P_d_BW_exponential_r2",
          "P_d_momentum_mid_Pa",
          "mid_transit_resolution",
          "mid_r_in_resolution"};
}

/// The wave studies' per-run tables: each file under the studies folder and its writer's columns
/// after label and seed.
struct StudyMetricsFile {
  std::string path;  // relative to the studies folder
  std::vector<std::string> columns;
};
inline std::vector<StudyMetricsFile> study_metrics_files() {
  return {{"fig10_11_profiles/profile_metrics.csv", profile_metric_columns()},
          {"fig12_peak_decay/peak_decay_metrics.csv",
           {"P_peak_decay_rate", "Pd_peak_decay_rate", "P_peak_tempered_rate", "Pd_peak_tempered_rate",
            "Pd_over_P"}},
          {"fig13_inner_surface/inner_surface_metrics.csv", {"V_in_peak", "P_in_half_time"}},
          {"fig14_front_width/front_width_metrics.csv", {"front_widening"}},
          {"fig17_durations/duration_metrics.csv", duration_metric_columns()},
          {"fig19_compaction/compaction.csv", compaction_metric_columns()}};
}

/// "fig10_11_profiles/profile_metrics.csv, ...": the tables' paths, for messages.
inline std::string study_metrics_list() {
  std::string out;
  for (const auto& f : study_metrics_files()) out += (out.empty() ? "" : ", ") + f.path;
  return out;
}

/// The per-run tables under a wave-studies folder (render_figures.py's D/wave_studies) that exist;
/// none found gives empty metrics (the claims then stay "needs a study").
inline StudyMetrics read_study_metrics(const std::filesystem::path& studies) {
  StudyMetrics metrics;
  for (const auto& [file, columns] : study_metrics_files()) {
    const auto path = studies / file;
    if (std::filesystem::is_regular_file(path))
      parse_study_metrics(io::read_regular_file(path, max_sweep_table_bytes, "study metrics table"),
                          path.string(), metrics, columns);
  }
  return metrics;
}

}  // namespace blastgran::study
