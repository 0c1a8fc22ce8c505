#pragma once
// Command table and option parsing shared by the driver's subcommands.
// A subcommand lives in its own cmd_<name>.cpp and registers itself with
//   static const bool registered = blastgran::cli::register_command({...});
// Options come from the command line and, with --config FILE, from an INI file; the
// command line wins where both give a value. Unknown keys in either are errors.
#include <blastgran/core/error.hpp>
#include <blastgran/io/printable.hpp>

#include <fmt/core.h>
#include <boost/program_options.hpp>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

namespace blastgran::cli {

namespace po = boost::program_options;

struct Command {
  std::string name;
  std::string summary;
  std::function<int(const std::vector<std::string>& args)> run;
};

std::map<std::string, Command>& command_table();
bool register_command(Command command);

/// A value option whose default is `*target`, shown in --help as the shortest text that reads
/// back to the same number (0.2, not Boost's 0.20000000000000001).
template <class T>
po::typed_value<T>* with_default(T* target) {
  if constexpr (std::is_floating_point_v<T>)
    return po::value(target)->default_value(*target, fmt::format("{}", *target));
  else
    return po::value(target)->default_value(*target);
}

/// Parses `args` against `options` (plus --help and --config). Returns false if --help was
/// given (usage has then been printed); throws InputError with a one-line message otherwise.
bool parse_options(const std::string& command, const std::string& usage, po::options_description options,
                   const std::vector<std::string>& args, po::variables_map& values,
                   const po::positional_options_description* positional = nullptr);

/// One `key = value` line of an INI file.
struct ConfigEntry {
  std::string key, value;
  int line = 0;
};

/// Edit distance of two short option names (for "did you mean" hints).
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// The name in `known` nearest to `name` (at most 2 edits, or a third of its length), or "".
inline std::string nearest_name(std::string_view name, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& candidate : known) {
    if (candidate.empty()) continue;
    const std::size_t d = edit_distance(name, candidate);
    if (d < best_distance) best_distance = d, best = candidate;
  }
  return best;
}

/// " (did you mean '--xi'?)" for the option nearest to `name`, or "" if none is close.
inline std::string suggestion(std::string_view name, const po::options_description& options,
                              std::string_view prefix = "--") {
  std::vector<std::string> known;
  for (const auto& option : options.options()) known.push_back(option->long_name());
  const std::string best = nearest_name(name, known);
  return best.empty() ? std::string() : " (did you mean '" + std::string(prefix) + best + "'?)";
}

/// Boost.Program_options formats its messages by replacing placeholders such as %value% in a
/// loop that never ends when the replacement holds the placeholder again (Boost 1.74), so a
/// token like "--xi=%value%" would hang the driver. Such tokens are refused up front.
inline void check_placeholders(std::string_view token, const std::string& where) {
  for (const char* placeholder :
       {"%value%", "%canonical_option%", "%prefix_option%", "%option%", "%original_token%"})
    require(token.find(placeholder) == std::string_view::npos,
            "{}'{}' holds '{}', which is not allowed in options", where, io::printable(token), placeholder);
}

/// Refuses a negative number for an unsigned option (Boost would wrap "-3" to 2^64 - 3).
inline void check_unsigned(const po::parsed_options& parsed, const po::options_description& options,
                           const std::string& where) {
  for (const auto& option : parsed.options) {
    const po::option_description* known = options.find_nothrow(option.string_key, false);
    if (!known) continue;
    const auto* semantic = known->semantic().get();
    const bool is_unsigned = dynamic_cast<const po::typed_value<std::uint64_t>*>(semantic) ||
                             dynamic_cast<const po::typed_value<unsigned>*>(semantic) ||
                             dynamic_cast<const po::typed_value<unsigned long long>*>(semantic);
    if (!is_unsigned) continue;
    for (const auto& token : option.value) {
      const auto first = token.find_first_not_of(" \t");
      require(first == std::string::npos || token[first] != '-', "{}--{} {} must be a non-negative integer",
              where, option.string_key, token);
    }
  }
}

/// Splits INI text into entries: `key = value` lines, '#' or ';' comment lines, blank lines.
/// Sections, lines without '=', empty keys and repeated keys are InputErrors naming `source`
/// and the line. Pure (no I/O), so that it can be fuzzed.
inline std::vector<ConfigEntry> split_config(std::string_view text, const std::string& source) {
  const auto trim = [](std::string_view s) {
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
    return s;
  };
  std::vector<ConfigEntry> entries;
  std::unordered_map<std::string, int> line_of_key;
  int line_number = 0;
  while (!text.empty()) {
    const std::size_t end = text.find('\n');
    const std::string_view line = trim(text.substr(0, end));
    text.remove_prefix(end == std::string_view::npos ? text.size() : end + 1);
    ++line_number;
    if (line.empty() || line.front() == '#' || line.front() == ';') continue;
    require(line.find('\0') == std::string_view::npos, "config file '{}', line {}: NUL byte in the line",
            source, line_number);
    require(line.front() != '[', "config file '{}', line {}: sections such as '{}' are not supported", source,
            line_number, io::printable(line));
    const std::size_t equals = line.find('=');
    require(equals != std::string_view::npos, "config file '{}', line {}: expected 'key = value', got '{}'",
            source, line_number, io::printable(line));
    ConfigEntry entry{std::string(trim(line.substr(0, equals))), std::string(trim(line.substr(equals + 1))),
                      line_number};
    require(!entry.key.empty(), "config file '{}', line {}: empty key in '{}'", source, line_number,
            io::printable(line));
    // A hash map key -> line: linear in the number of keys (a scan of the earlier entries was
    // quadratic: 41 s for a file of 200,000 keys).
    const auto [first, fresh] = line_of_key.emplace(entry.key, line_number);
    require(fresh, "config file '{}', line {}: key '{}' repeats line {}", source, line_number, entry.key,
            first->second);
    entries.push_back(std::move(entry));
  }
  return entries;
}

/// Parses INI text against `options` into `values` (values already there, from the command
/// line, win). Unknown keys, values for switches and values that do not convert are InputErrors
/// naming the file, the line and the key; --config and --help are not allowed inside the file.
inline void store_config(std::string_view text, const std::string& source,
                         const po::options_description& options, po::variables_map& values) {
  for (const auto& entry : split_config(text, source)) {
    check_placeholders(entry.key, fmt::format("config file '{}', line {}: ", source, entry.line));
    check_placeholders(entry.value, fmt::format("config file '{}', line {}: ", source, entry.line));
    const po::option_description* known = options.find_nothrow(entry.key, /*approx=*/false);
    if (!known)
      fail("config file '{}', line {}: unknown key '{}'{}", source, entry.line, io::printable(entry.key),
           suggestion(entry.key, options, ""));
    const bool is_switch = known->semantic()->max_tokens() == 0;
    require(!is_switch || entry.value.empty() || entry.value == "true",
            "config file '{}', line {}: '{}' is a switch; write '{} =' or '{} = true', not '{}'", source,
            entry.line, entry.key, entry.key, entry.key, entry.value);
    po::parsed_options parsed(&options);
    po::option option;
    option.string_key = known->long_name();
    if (!is_switch) {
      require(!entry.value.empty(), "config file '{}', line {}: key '{}' has no value", source, entry.line,
              entry.key);
      option.value.push_back(entry.value);
    }
    option.original_tokens = {entry.key, entry.value};
    parsed.options.push_back(std::move(option));
    check_unsigned(parsed, options, fmt::format("config file '{}', line {}: ", source, entry.line));
    try {
      po::store(parsed, values);
    } catch (const po::error& error) {
      fail("config file '{}', line {}: {}", source, entry.line, error.what());
    }
  }
}

}  // namespace blastgran::cli
