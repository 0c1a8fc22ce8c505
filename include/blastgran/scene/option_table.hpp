#pragma once
// One description of an options struct (issue 11): a table of fields, each with its scene-file
// section and key, its command-line name, unit, default, range and help, and the member it
// binds. The table drives the checkpoint's options section (by name, fixed-width values), the
// echo of the inputs in summary.json, the scene file's text (TOML) and its manual; the driver
// builds its command-line table (boost program_options) and reads the TOML file from it too.
// Range checks of the whole struct stay in its validate(); Range here is what the scene file
// reader checks (and names the key for) and what the manual prints; a test keeps both equal.
#include <blastgran/core/error.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/printable.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

namespace blastgran::scene {

/// A numeric range: [lo, hi] with open ends where said; `or_zero`: 0 is allowed too (0 = auto).
struct Range {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false, or_zero = false;

  bool contains(double v) const {
    if (or_zero && v == 0.0) return true;
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi) && !std::isnan(v);
  }
  std::string text() const {
    if (!std::isfinite(lo) && !std::isfinite(hi)) return "any";
    std::string out = fmt::format("{}{:g}, {:g}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']');
    return or_zero ? "0 or " + out : out;
  }
};

/// Shorthands: open(lo, hi) = (lo, hi), closed = [lo, hi], and the two half-open ones.
inline Range open(double lo, double hi) {
  return {lo, hi, true, true};
}
inline Range closed(double lo, double hi) {
  return {lo, hi, false, false};
}
inline Range open_closed(double lo, double hi) {
  return {lo, hi, true, false};
}
inline Range closed_open(double lo, double hi) {
  return {lo, hi, false, true};
}

template <class O>
struct OptionField {
  using Member = std::variant<double O::*, int O::*, std::int64_t O::*, std::uint64_t O::*, bool O::*,
                              std::string O::*, std::vector<double> O::*>;
  std::string_view section;  // scene file section ("" = not in the scene file)
  std::string_view key;      // scene file key, with its unit where not SI base (charge_radius_mm)
  Member member;
  double scale = 1.0;     // member value = file value * scale (SI) ...
  double divisor = 0.0;   // ... or file value / divisor where set (the exact double of "50 um")
  std::string_view unit;  // of the file value ("" for dimensionless and strings)
  Range range;            // numbers (each entry of a list)
  std::vector<std::string_view> choices;  // strings: the allowed values (empty: any)
  std::string_view help;
  std::string_view cli;            // command-line / INI long name ("" = not on the command line)
  std::string_view json;           // flat summary.json echo key kept from before ("" = none)
  std::string_view shown_default;  // --help text for the default ("" = the value)
  bool echo = true;                // in the summary's "inputs" (not the output folder: where, not what)

  /// Unique name in the checkpoint and the summary's "inputs": "section.key".
  std::string name() const { return section.empty() ? std::string(key) : fmt::format("{}.{}", section, key); }
  /// A file value in SI.
  double to_si(double v) const { return divisor != 0.0 ? v / divisor : v * scale; }
};

template <class O>
using OptionTable = std::vector<OptionField<O>>;

namespace detail {

// Type tags of the checkpoint's options section.
enum class Tag : std::uint8_t { f64 = 1, i64 = 2, u64 = 3, flag = 4, text = 5, f64_list = 6 };

template <class T>
constexpr Tag tag_of() {
  if constexpr (std::is_same_v<T, double>) return Tag::f64;
  if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::int64_t>) return Tag::i64;
  if constexpr (std::is_same_v<T, std::uint64_t>) return Tag::u64;
  if constexpr (std::is_same_v<T, bool>) return Tag::flag;
  if constexpr (std::is_same_v<T, std::string>) return Tag::text;
  if constexpr (std::is_same_v<T, std::vector<double>>) return Tag::f64_list;
}

/// The file value (in f's unit) of the SI value x: the one of v and its two neighbours that
/// converts back to x exactly, so that its shortest decimal text reads back to x.
template <class F>
double file_value(double x, const F& f) {
  if (f.scale == 1.0 && f.divisor == 0.0) return x;
  const double v = f.divisor != 0.0 ? x * f.divisor : x / f.scale;
  for (double candidate : {v, std::nextafter(v, -INFINITY), std::nextafter(v, INFINITY)})
    if (f.to_si(candidate) == x) return candidate;
  return v;
}

/// The shortest decimal text of a file value that converts back to the SI value x exactly.
template <class F>
std::string scaled_text(double x, const F& f) {
  return fmt::format("{}", file_value(x, f));
}

}  // namespace detail

/// Writes every field of `o` as a named, sized section: its byte count, the field count, then per
/// field its name, type tag and value (integers as 64-bit, lists with their length).
template <class O>
void write_option_section(io::BinaryWriter& out, const OptionTable<O>& table, const O& o) {
  io::BinaryWriter section;
  section.value<std::uint32_t>(std::uint32_t(table.size()));
  for (const auto& f : table) {
    section.string(f.name());
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(o.*member)>;
          section.value(detail::tag_of<T>());
          if constexpr (std::is_same_v<T, std::string>)
            section.string(o.*member);
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            section.vector(o.*member);
          else if constexpr (std::is_same_v<T, int>)
            section.value<std::int64_t>(o.*member);
          else
            section.value(o.*member);
        },
        f.member);
  }
  out.string(section.bytes());
}

/// Reads what write_option_section wrote into `o`: every field of the table exactly once, by name
/// and type; an unknown, repeated or missing name is an InputError naming the checkpoint.
template <class O>
void read_option_section(io::BinaryReader& in, const OptionTable<O>& table, O& o, std::string_view what) {
  io::BinaryReader section(in.string(), in.source());
  std::map<std::string, const OptionField<O>*, std::less<>> by_name;
  for (const auto& f : table) by_name.emplace(f.name(), &f);
  const auto count = section.value<std::uint32_t>();
  std::map<std::string, bool, std::less<>> seen;
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::string name = section.string();
    const auto found = by_name.find(name);
    require(found != by_name.end(), "checkpoint '{}': unknown {} option '{}' (written by another blastgran?)",
            in.source(), what, io::printable(name));
    require(seen.emplace(name, true).second, "checkpoint '{}' is corrupt: {} option '{}' appears twice",
            in.source(), what, name);
    const auto tag = section.value<detail::Tag>();
    std::visit(
        [&](auto member) {
          using T = std::remove_cvref_t<decltype(o.*member)>;
          require(tag == detail::tag_of<T>(), "checkpoint '{}' is corrupt: {} option '{}' has type tag {}",
                  in.source(), what, name, int(tag));
          if constexpr (std::is_same_v<T, std::string>)
            o.*member = section.string();
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            section.vector(o.*member);
          else if constexpr (std::is_same_v<T, int>) {
            const auto v = section.value<std::int64_t>();
            require(v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max(),
                    "checkpoint '{}' is corrupt: {} option '{}' = {} is out of range", in.source(), what,
                    name, v);
            o.*member = int(v);
          } else
            o.*member = section.value<T>();
        },
        found->second->member);
  }
  for (const auto& f : table)
    require(seen.count(f.name()) == 1, "checkpoint '{}' lacks the {} option '{}'", in.source(), what,
            f.name());
  require(section.done(), "checkpoint '{}' is corrupt: unread bytes in the {} options", in.source(), what);
}

/// The value of a field as JSON (SI, as the member holds it).
template <class O>
io::Json option_json(const OptionField<O>& f, const O& o) {
  return std::visit([&](auto member) { return io::Json(o.*member); }, f.member);
}

/// A field's value as JSON in the unit its key names (d_mean_um in um): the scene file's value.
template <class O>
io::Json option_file_json(const OptionField<O>& f, const O& o) {
  return std::visit(
      [&](auto member) {
        using T = std::remove_cvref_t<decltype(o.*member)>;
        if constexpr (std::is_same_v<T, double>) {
          return io::Json(detail::file_value(o.*member, f));
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::vector<double> values;
          for (double x : o.*member) values.push_back(detail::file_value(x, f));
          return io::Json(values);
        } else {
          return io::Json(o.*member);
        }
      },
      f.member);
}

/// Every field with a section into `object`[section][key], in the key's unit (the values a scene
/// file would give): the inputs echo.
template <class O>
void echo_options(io::Json& object, const OptionTable<O>& table, const O& o) {
  for (const auto& f : table)
    if (!f.section.empty() && f.echo)
      object[f.section][f.name().substr(f.section.size() + 1)] = option_file_json(f, o);
}

/// The flat echo keys kept from before (OptionField::json) into `summary`.
template <class O>
void echo_legacy_keys(io::Json& summary, const OptionTable<O>& table, const O& o) {
  for (const auto& f : table)
    if (!f.json.empty()) summary[f.json] = option_json(f, o);
}

/// The field's value as scene-file (TOML) text, in the file's unit.
template <class O>
std::string option_toml(const OptionField<O>& f, const O& o) {
  return std::visit(
      [&](auto member) -> std::string {
        using T = std::remove_cvref_t<decltype(o.*member)>;
        const T& v = o.*member;
        if constexpr (std::is_same_v<T, std::string>) {
          std::string quoted = "\"";
          for (char c : v) {
            if (c == '"' || c == '\\') quoted += '\\';
            quoted += c;
          }
          return quoted + "\"";
        } else if constexpr (std::is_same_v<T, std::vector<double>>) {
          std::string list = "[";
          for (std::size_t i = 0; i < v.size(); ++i) list += (i ? ", " : "") + detail::scaled_text(v[i], f);
          return list + "]";
        } else if constexpr (std::is_same_v<T, bool>)
          return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, double>) {
          std::string text = detail::scaled_text(v, f);
          // TOML tells floats from integers by a '.', 'e', "inf" or "nan"
          if (text.find_first_of(".eni") == std::string::npos) text += ".0";
          return text;
        } else
          return fmt::format("{}", v);
      },
      f.member);
}

/// The sections of `tables`' fields in their first-appearance order.
template <class O>
void collect_sections(const OptionTable<O>& table, std::vector<std::string_view>& sections) {
  for (const auto& f : table)
    if (!f.section.empty() && std::find(sections.begin(), sections.end(), f.section) == sections.end())
      sections.push_back(f.section);
}

/// The `section`'s lines of a scene file holding `o`'s values, each with its unit and help.
template <class O>
std::string section_toml(std::string_view section, const OptionTable<O>& table, const O& o) {
  std::string out;
  for (const auto& f : table) {
    if (f.section != section) continue;
    const std::string line = fmt::format("{} = {}", f.key, option_toml(f, o));
    out += fmt::format("{:<40} # {}{}\n", line, f.unit.empty() ? "" : fmt::format("[{}] ", f.unit), f.help);
  }
  return out;
}

/// The default of a field as the manual shows it.
template <class O>
std::string option_default_text(const OptionField<O>& f, const O& defaults) {
  std::string text = option_toml(f, defaults);
  if (text == "\"\"") return "\"\" (none)";
  return text;
}

/// The allowed values of a field as the manual shows them.
template <class O>
std::string option_range_text(const OptionField<O>& f) {
  if (!f.choices.empty()) {
    std::string text;
    for (std::size_t i = 0; i < f.choices.size(); ++i)
      text += fmt::format("{}`{}`", i ? ", " : "", f.choices[i]);
    return text;
  }
  return std::visit(
      [&](auto member) -> std::string {
        using T = std::remove_cvref_t<decltype(std::declval<O>().*member)>;
        if constexpr (std::is_same_v<T, std::string>) return "text";
        if constexpr (std::is_same_v<T, bool>) return "true, false";
        const std::string r = f.range.text();
        if constexpr (std::is_same_v<T, std::vector<double>>) return "list, each " + r;
        if constexpr (std::is_same_v<T, double>) return r;
        return "integer " + r;
      },
      f.member);
}

/// `text` for a Markdown table cell ('|' escaped).
inline std::string markdown_cell(std::string_view text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

/// Markdown table of a section's fields: key, unit, default, range, command-line option, meaning.
template <class O>
std::string section_markdown(std::string_view section, const OptionTable<O>& table, const O& defaults) {
  std::string out;
  for (const auto& f : table) {
    if (f.section != section) continue;
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", f.key, f.unit.empty() ? "-" : f.unit,
                       markdown_cell(option_default_text(f, defaults)), markdown_cell(option_range_text(f)),
                       f.cli.empty() ? "-" : fmt::format("`--{}`", f.cli), markdown_cell(f.help));
  }
  return out;
}

}  // namespace blastgran::scene
