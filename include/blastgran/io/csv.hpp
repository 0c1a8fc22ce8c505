#pragma once
// Numeric CSV tables: one header row of column names, then rows of numbers, comma separated.
// Lines starting with '#' are comments (metadata such as units or the generating command).
// Numbers are written in the shortest form that reads back bit for bit; the reader is
// locale-independent (std::from_chars) and names the file, line and column of any bad field.
//
//   io::CsvTable table;
//   table.add_column("x_m", xs);
//   table.add_column("r_m", rs);
//   io::write_csv(out / "packing.csv", table);
//   const auto back = io::read_csv(out / "packing.csv");
//   std::span<const double> r = back.column("r_m");
#include <blastgran/core/error.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/io/read_file.hpp>

#include <fmt/core.h>

#include <charconv>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace blastgran::io {

/// A table of named numeric columns, all of the same length (column-major).
class CsvTable {
 public:
  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().size(); }
  std::size_t cols() const { return names_.size(); }
  const std::vector<std::string>& names() const { return names_; }

  /// Adds a column; its length must match the existing ones and its name must be new.
  void add_column(std::string name, std::vector<double> values) {
    require(!name.empty() && name.find_first_of(",\"\n\r") == std::string::npos,
            "csv: column name '{}' must be non-empty and free of commas, quotes and newlines", name);
    require(!has_column(name), "csv: duplicate column name '{}'", name);
    require(columns_.empty() || values.size() == rows(), "csv: column '{}' has {} rows, the table has {}",
            name, values.size(), rows());
    index_.emplace(name, names_.size());
    names_.push_back(std::move(name));
    columns_.push_back(std::move(values));
  }

  bool has_column(std::string_view name) const { return index_.count(std::string(name)) != 0; }

  /// The column called `name`; InputError listing the available names if absent.
  std::span<const double> column(std::string_view name) const {
    if (const auto it = index_.find(std::string(name)); it != index_.end()) return columns_[it->second];
    fail("csv{}: no column '{}' (columns: {})", source_.empty() ? "" : " '" + source_ + "'", name,
         joined_names());
  }
  std::span<const double> column(std::size_t k) const { return columns_.at(k); }

  /// Where the table was read from (empty if built in memory); used in error messages.
  const std::string& source() const { return source_; }
  void set_source(std::string source) { source_ = std::move(source); }
  /// The comment lines of a parsed table ('#' included, surrounding blanks trimmed), in file order,
  /// and the line number of its header row (1-based; 0 if built in memory).
  const std::vector<std::string>& comments() const { return comments_; }
  std::size_t header_line() const { return header_line_; }
  void set_read_metadata(std::vector<std::string> comments, std::size_t header_line) {
    comments_ = std::move(comments);
    header_line_ = header_line;
  }

  /// The whole table as CSV text; `comment` lines (without '#') go first.
  std::string to_string(std::span<const std::string> comments = {}) const {
    std::string out;
    for (const auto& c : comments) out += "# " + c + "\n";
    out += joined_names() + "\n";
    out.reserve(out.size() + rows() * cols() * 24);
    for (std::size_t i = 0; i < rows(); ++i) {
      for (std::size_t k = 0; k < cols(); ++k) {
        if (k) out += ',';
        fmt::format_to(std::back_inserter(out), "{}", columns_[k][i]);
      }
      out += '\n';
    }
    return out;
  }

 private:
  std::string joined_names() const {
    std::string joined;
    for (std::size_t k = 0; k < names_.size(); ++k) joined += (k ? "," : "") + names_[k];
    return joined;
  }

  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::unordered_map<std::string, std::size_t> index_;  // name -> column (O(1) lookups, wide tables)
  std::string source_;
  std::vector<std::string> comments_;
  std::size_t header_line_ = 0;
};

/// Writes `table` to `path` atomically.
inline void write_csv(const std::filesystem::path& path, const CsvTable& table,
                      std::span<const std::string> comments = {}) {
  write_file_atomic(path, table.to_string(comments));
}

namespace detail {

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

inline std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace detail

/// Parses CSV text; `source` names it in errors ("file 'a.csv', line 7, column 3 (r_m): ...").
inline CsvTable parse_csv(std::string_view text, const std::string& source = "<memory>") {
  std::vector<std::string> names;
  std::unordered_set<std::string_view> seen;  // header names (a set: a header of 100k names is linear)
  std::vector<std::vector<double>> columns;
  std::size_t line_number = 0, header_line = 0;
  std::vector<std::string> comments;
  bool header_seen = false;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    // A last line without a newline is accepted (hand-written files); a row cut short in the
    // middle is caught by its field count or by a field that is not a number.
    const std::string_view line = text.substr(0, end);
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_number;
    const std::string_view content = detail::trim(line);
    if (content.empty()) continue;
    if (content.front() == '#') {
      comments.emplace_back(content);
      continue;
    }
    const auto fields = detail::split_fields(content);
    require(!has_control_bytes(content),
            "csv file '{}', line {}: control bytes in '{}' (not a text CSV file)", source, line_number,
            printable(content));
    if (!header_seen) {
      for (std::size_t k = 0; k < fields.size(); ++k) {
        require(!fields[k].empty(), "csv file '{}', line {}, column {}: empty column name in the header",
                source, line_number, k + 1);
        require(seen.insert(fields[k]).second, "csv file '{}', line {}: duplicate column name '{}'", source,
                line_number, printable(fields[k]));
        names.emplace_back(fields[k]);
      }
      columns.resize(names.size());
      header_seen = true;
      header_line = line_number;
      continue;
    }
    require(fields.size() == names.size(),
            "csv file '{}', line {}: {} fields where the header has {} (truncated or malformed row)", source,
            line_number, fields.size(), names.size());
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string_view field = fields[k];
      double value = 0.0;
      const char* first = field.data();
      const char* last = field.data() + field.size();
      if (!field.empty() && *first == '+') ++first;  // from_chars rejects a leading '+'
      const auto [ptr, ec] = std::from_chars(first, last, value);
      require(!field.empty() && ec == std::errc() && ptr == last && (first == field.data() || *first != '-'),
              "csv file '{}', line {}, column {} ({}): '{}' is not a number", source, line_number, k + 1,
              printable(names[k]), printable(field));
      columns[k].push_back(value);
    }
  }
  require(header_seen, "csv file '{}': no header row (the file is empty)", source);
  CsvTable table;
  for (std::size_t k = 0; k < names.size(); ++k) table.add_column(names[k], std::move(columns[k]));
  table.set_source(source);
  table.set_read_metadata(std::move(comments), header_line);
  return table;
}

/// Largest CSV file read [bytes]: a packing takes about 100 bytes per grain, so this is about
/// ten million grains.
inline constexpr std::uint64_t max_csv_bytes = 1 * gib;

/// Reads a CSV file (a regular file of at most `max_bytes`); InputError naming file, line and
/// column on any malformed field.
inline CsvTable read_csv(const std::filesystem::path& path, std::uint64_t max_bytes = max_csv_bytes) {
  return parse_csv(read_regular_file(path, max_bytes, "csv file"), path.string());
}

}  // namespace blastgran::io
