#pragma once
// Per-run numbers of the wave studies that table2.csv does not hold, as their plot scripts write
// them (one row per run: label, seed, then named quantities; an empty cell: the run has none):
//  * fig12_peak_decay/peak_decay_metrics.csv (scripts/plot_fig12_peak_decay.py): the decay rates
//    of <P_peak> and <P_d,peak> with r~ and their ratio;
//  * fig13_inner_surface/inner_surface_metrics.csv (scripts/plot_fig13_inner_surface.py): the
//    largest V~_in and the half-time of P_in;
//  * fig14_front_width/front_width_metrics.csv (scripts/plot_fig14_front_width.py): how fast the
//    blast front widens with distance.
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

/// The per-run tables under a wave-studies folder (render_figures.py's D/wave_studies) that exist;
/// none found gives empty metrics (the claims then stay "needs a study").
inline StudyMetrics read_study_metrics(const std::filesystem::path& studies) {
  StudyMetrics metrics;
  const std::vector<std::pair<const char*, std::vector<std::string>>> files = {
      {"fig12_peak_decay/peak_decay_metrics.csv",
       {"P_peak_decay_rate", "Pd_peak_decay_rate", "P_peak_tempered_rate", "Pd_peak_tempered_rate",
        "Pd_over_P"}},
      {"fig13_inner_surface/inner_surface_metrics.csv", {"V_in_peak", "P_in_half_time"}},
      {"fig14_front_width/front_width_metrics.csv", {"front_widening"}}};
  for (const auto& [file, columns] : files) {
    const auto path = studies / file;
    if (std::filesystem::is_regular_file(path))
      parse_study_metrics(io::read_regular_file(path, max_sweep_table_bytes, "study metrics table"),
                          path.string(), metrics, columns);
  }
  return metrics;
}

}  // namespace blastgran::study
