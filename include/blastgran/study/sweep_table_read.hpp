#pragma once
// Reading back the tables a sweep writes (study/sweep_table.hpp): table2.csv (one row per system)
// and the label and status columns of runs.csv. Both hold text cells (the label, the status) and
// empty cells (a quantity no run found), which io/csv.hpp's numeric reader refuses, so they have
// their own reader here. Bounded (a table is refused above max_sweep_table_bytes), and strict: a
// header that is not the writer's, a row of the wrong length, a label that does not parse, a
// repeated label or a cell that is not a number is a one-line InputError naming the file, the
// line, the column and the value.
#include <blastgran/core/error.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/study/sweep_table.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::study {

/// Largest table2.csv or runs.csv read [bytes]: a row of table2.csv takes about 600 bytes and one
/// of runs.csv about 300, so this holds some 25,000 systems or 50,000 runs.
inline constexpr std::uint64_t max_sweep_table_bytes = 16 * io::mib;

/// One line of a comma-separated text table, split, with its 1-based line number.
struct TextRow {
  std::vector<std::string> cells;
  std::size_t line = 0;
};

/// Splits `text` into a header and rows (blank lines skipped; no quoting: the sweep's cells hold
/// no commas). InputError on control bytes or a row whose length is not the header's.
inline std::vector<TextRow> split_text_table(std::string_view text, const std::string& source) {
  std::vector<TextRow> rows;
  std::size_t line_number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    require(!io::has_control_bytes(line), "table '{}', line {}: control bytes in '{}' (not a text table)",
            source, line_number, io::printable(line));
    TextRow row;
    row.line = line_number;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      row.cells.emplace_back(
          line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (!rows.empty())
      require(row.cells.size() == rows.front().cells.size(),
              "table '{}', line {}: {} fields where the header has {} (truncated or malformed row)", source,
              line_number, row.cells.size(), rows.front().cells.size());
    rows.push_back(std::move(row));
  }
  require(!rows.empty(), "table '{}' is empty (no header row)", source);
  return rows;
}

/// A cell of a sweep table as the writer makes it (sweep_table.hpp cell()): empty, "inf",
/// "-inf", or a number read whole.
inline std::optional<double> parse_cell(std::string_view cell, const std::string& source, std::size_t line,
                                        std::size_t column, std::string_view name) {
  if (cell.empty()) return std::nullopt;
  if (cell == "inf") return std::numeric_limits<double>::infinity();
  if (cell == "-inf") return -std::numeric_limits<double>::infinity();
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
  require(ec == std::errc() && ptr == cell.data() + cell.size() && std::isfinite(value),
          "table '{}', line {}, column {} ({}): '{}' is not a number", source, line, column, name,
          io::printable(cell));
  return value;
}

/// One system's row of table2.csv as read back: every column but the label, by name.
struct Table2Row {
  std::string label;  // canonical (model::format_label)
  model::SystemLabel system;
  std::size_t line = 0;
  std::map<std::string, std::optional<double>, std::less<>> cells;

  std::optional<double> get(std::string_view column) const {
    const auto it = cells.find(column);
    return it == cells.end() ? std::nullopt : it->second;
  }
  int count(std::string_view column) const { return int(get(column).value_or(0.0)); }
  int n_runs() const { return count("n_runs"); }
};

struct Table2 {
  std::string source;
  std::vector<Table2Row> rows;

  /// The row of `label` (any spelling model::parse_label accepts), or nullptr.
  const Table2Row* find(std::string_view label) const {
    const std::string canonical = model::format_label(model::parse_label(label));
    for (const auto& row : rows)
      if (row.label == canonical) return &row;
    return nullptr;
  }
};

/// The tables of a sweep made before the profile reading of the catch-up (before 5dd11ac) lack its
/// trailing columns: r_cr_profile in runs.csv, r_cr_profile_mean/_sd/_found/_judged in table2.csv.
/// Such a text is returned in today's layout, every row with those cells empty (runs.csv) or with
/// no run judged (table2.csv), so that an older sweep is reported, and merged with a newer one, as
/// it was; any other text is returned as it is (the parsers judge it).
inline std::string with_profile_columns(std::string_view text, bool table2) {
  const std::vector<std::string> now = table2 ? table_columns() : runs_columns();
  const std::size_t added = table2 ? 4 : 1;
  const std::string filler = table2 ? ",,,0,0" : ",";
  std::string before, after;
  for (std::size_t k = 0; k < now.size(); ++k) (k + added < now.size() ? before : after) += "," + now[k];
  const std::size_t end = text.find('\n');
  std::string_view head = text.substr(0, end);
  if (head.ends_with('\r')) head.remove_suffix(1);
  if (end == std::string_view::npos || head != std::string_view(before).substr(1)) return std::string(text);
  std::string out = std::string(head) + after + "\n";
  for (std::size_t at = end + 1; at < text.size();) {
    std::size_t next = text.find('\n', at);
    if (next == std::string_view::npos) next = text.size();
    std::string_view line = text.substr(at, next - at);
    if (line.ends_with('\r')) line.remove_suffix(1);
    if (!line.empty()) out += std::string(line) + filler + "\n";
    at = next + 1;
  }
  return out;
}

/// Parses table2.csv text: the header must be the writer's (table_columns(), in order), counts
/// (n_runs, n_incomplete, *_found, *_record_ended, *_absent) non-negative integers with
/// found + record_ended + absent = n_runs, each label once.
inline Table2 parse_table2(std::string_view text, const std::string& source) {
  const auto rows = split_text_table(text, source);
  const auto want = table_columns();
  const auto& header = rows.front().cells;
  for (std::size_t k = 0; k < std::max(header.size(), want.size()); ++k) {
    const std::string got = k < header.size() ? header[k] : std::string("(none)");
    const std::string expected = k < want.size() ? want[k] : std::string("(none)");
    require(got == expected,
            "table '{}', line {}: column {} is '{}' where a sweep's table2.csv has '{}' (not a table2.csv of "
            "this blastgran)",
            source, rows.front().line, k + 1, io::printable(got), expected);
  }
  Table2 table;
  table.source = source;
  std::set<std::string> seen;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    Table2Row out;
    out.line = row.line;
    try {
      out.system = model::parse_label(row.cells[0]);
    } catch (const InputError& error) {
      fail("table '{}', line {}, column 1 (label): {}", source, row.line, error.what());
    }
    out.label = model::format_label(out.system);
    require(seen.insert(out.label).second, "table '{}', line {}: system {} appears twice", source, row.line,
            out.label);
    for (std::size_t k = 1; k < header.size(); ++k) {
      const auto value = parse_cell(row.cells[k], source, row.line, k + 1, header[k]);
      const std::string_view name = header[k];
      const bool is_count = name == "n_runs" || name == "n_incomplete" || name.ends_with("_found") ||
                            name.ends_with("_record_ended") || name.ends_with("_absent") ||
                            name.ends_with("_judged");
      if (is_count)
        require(value && *value >= 0.0 && *value == std::floor(*value) && *value < 1e9,
                "table '{}', line {}, column {} ({}): '{}' is not a count (a non-negative integer)", source,
                row.line, k + 1, name, io::printable(row.cells[k]));
      out.cells.emplace(header[k], value);
    }
    for (auto q : table_quantities) {
      const std::string base(q);
      const int sum =
          out.count(base + "_found") + out.count(base + "_record_ended") + out.count(base + "_absent");
      require(
          sum == out.n_runs(),
          "table '{}', line {}: {}_found + _record_ended + _absent = {}, not n_runs = {} (a corrupted table)",
          source, row.line, base, sum, out.n_runs());
    }
    require(out.count("r_cr_profile_found") <= out.count("r_cr_profile_judged") &&
                out.count("r_cr_profile_judged") <= out.n_runs(),
            "table '{}', line {}: r_cr_profile_found {} <= _judged {} <= n_runs {} fails (a corrupted table)",
            source, row.line, out.count("r_cr_profile_found"), out.count("r_cr_profile_judged"),
            out.n_runs());
    table.rows.push_back(std::move(out));
  }
  return table;
}

inline Table2 read_table2(const std::filesystem::path& path) {
  return parse_table2(io::read_regular_file(path, max_sweep_table_bytes, "sweep table"), path.string());
}

/// How many runs of each system runs.csv shows in each status (complete, failed, ...).
using RunStatusCounts = std::map<std::string, std::map<std::string, int>>;

/// The label and status columns of runs.csv (the header must name them as runs_columns() does).
inline RunStatusCounts parse_run_statuses(std::string_view text, const std::string& source) {
  const auto rows = split_text_table(text, source);
  const auto& header = rows.front().cells;
  std::size_t label_column = header.size(), status_column = header.size();
  for (std::size_t k = 0; k < header.size(); ++k) {
    if (header[k] == "label") label_column = k;
    if (header[k] == "status") status_column = k;
  }
  require(label_column < header.size() && status_column < header.size(),
          "table '{}', line {}: no 'label' and 'status' columns (not a runs.csv of a sweep)", source,
          rows.front().line);
  RunStatusCounts counts;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const auto& status = rows[r].cells[status_column];
    require(status == "complete" || status == "failed" || status == "interrupted" || status == "pending",
            "table '{}', line {}, column {} (status): '{}' is not complete, failed, interrupted or pending",
            source, rows[r].line, status_column + 1, io::printable(status));
    std::string label;
    try {
      label = model::format_label(model::parse_label(rows[r].cells[label_column]));
    } catch (const InputError& error) {
      fail("table '{}', line {}, column {} (label): {}", source, rows[r].line, label_column + 1,
           error.what());
    }
    ++counts[label][status];
  }
  return counts;
}

inline RunStatusCounts read_run_statuses(const std::filesystem::path& path) {
  return parse_run_statuses(io::read_regular_file(path, max_sweep_table_bytes, "sweep table"), path.string());
}

}  // namespace blastgran::study
