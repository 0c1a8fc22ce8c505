#pragma once
// System labels of the paper (section 3): "C-12-50-0.84" is a 2D cylindrical ring (C) with
// R_in,0 = 12 mm, R_out,0 = 50 mm and initial volume fraction phi0 = 0.84; "S-..." is a 3D
// spherical shell. Parsing is strict: anything that is not exactly G-Rin-Rout-phi0 with
// plain decimal numbers throws InputError with one line naming the label and the broken rule.
#include <blastgran/core/error.hpp>
#include <blastgran/core/units.hpp>
#include <blastgran/io/printable.hpp>

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::model {

struct SystemLabel {
  int dimension = 2;     // 2: cylinder (discs), 3: sphere
  double R_in_m = 0.0;   // inner radius of the ring/shell = charge radius [m]
  double R_out_m = 0.0;  // outer radius of the ring/shell [m]
  double phi0 = 0.0;     // initial solid volume fraction [-]

  double thickness_m() const { return R_out_m - R_in_m; }
  bool operator==(const SystemLabel&) const = default;
};

namespace detail {

inline std::vector<std::string_view> split_dashes(std::string_view text) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t dash = text.find('-', start);
    fields.push_back(
        text.substr(start, dash == std::string_view::npos ? std::string_view::npos : dash - start));
    if (dash == std::string_view::npos) break;
    start = dash + 1;
  }
  return fields;
}

/// A plain decimal number: digits with at most one '.', at least one digit, nothing else
/// (no sign, exponent, whitespace, "inf" or "nan").
inline bool is_plain_decimal(std::string_view token) {
  int digits = 0;
  int dots = 0;
  for (char c : token) {
    if (c >= '0' && c <= '9')
      ++digits;
    else if (c == '.')
      ++dots;
    else
      return false;
  }
  return digits > 0 && dots <= 1;
}

inline double parse_field(std::string_view label, std::string_view token, const char* what) {
  require(is_plain_decimal(token),
          "system label \"{}\": {} \"{}\" is not a plain decimal number (e.g. 12 or 0.84)", label, what,
          io::printable(token));
  double value = 0.0;
  const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
  require(error == std::errc() && end == token.data() + token.size() && std::isfinite(value),
          "system label \"{}\": {} \"{}\" is out of the range of a double", label, what,
          io::printable(token));
  return value;
}

}  // namespace detail

/// Parses "C-12-50-0.84" / "S-12-60-0.68" (radii in mm). Throws InputError on any deviation.
inline SystemLabel parse_label(std::string_view text) {
  const std::string label = io::printable(text, 80);  // as shown in messages
  const auto fields = detail::split_dashes(text);
  // "C-12-50--0.5": a '-' sign reads as an extra separator; name the negative value too.
  std::string negative;
  if (const std::size_t sign = text.find("--", 1); fields.size() > 4 && sign != std::string_view::npos) {
    const std::string_view rest = text.substr(sign + 1);
    negative = fmt::format(": negative value \"{}\" (R_in, R_out and phi0 must be positive)",
                           io::printable(rest.substr(0, rest.find('-', 1))));
  }
  require(
      fields.size() == 4,
      "system label \"{}\": expected 4 fields G-Rin-Rout-phi0 separated by '-' (e.g. C-12-50-0.84), found "
      "{}{}",
      label, fields.size(), negative);
  SystemLabel out;
  if (fields[0] == "C")
    out.dimension = 2;
  else if (fields[0] == "S")
    out.dimension = 3;
  else
    fail("system label \"{}\": geometry \"{}\" must be C (2D cylinder) or S (3D sphere)", label,
         io::printable(fields[0]));

  const double r_in_mm = detail::parse_field(label, fields[1], "inner radius R_in [mm]");
  const double r_out_mm = detail::parse_field(label, fields[2], "outer radius R_out [mm]");
  const double phi0 = detail::parse_field(label, fields[3], "volume fraction phi0");
  require(r_in_mm > 0.0, "system label \"{}\": inner radius {} mm must be > 0", label, r_in_mm);
  require(r_out_mm > r_in_mm, "system label \"{}\": outer radius {} mm must exceed the inner radius {} mm",
          label, r_out_mm, r_in_mm);
  require(phi0 > 0.0 && phi0 < 1.0, "system label \"{}\": volume fraction {} must lie in (0, 1)", label,
          phi0);
  out.R_in_m = r_in_mm * units::mm;
  out.R_out_m = r_out_mm * units::mm;
  out.phi0 = phi0;
  return out;
}

/// The canonical label: radii in mm and phi0 with up to 6 significant digits, no trailing
/// zeros ("C-12-50-0.84", "C-12-50-0.6"). parse_label(format_label(x)) == x up to that rounding.
inline std::string format_label(const SystemLabel& system) {
  require(system.dimension == 2 || system.dimension == 3, "system dimension {} must be 2 or 3",
          system.dimension);
  return fmt::format("{}-{:.6g}-{:.6g}-{:.6g}", system.dimension == 2 ? 'C' : 'S', system.R_in_m / units::mm,
                     system.R_out_m / units::mm, system.phi0);
}

}  // namespace blastgran::model
