#pragma once
// Reader for LAMMPS data files of atom_style sphere (id type diameter density x y z), as the
// peers' DEM benchmark problems ship them (shared/peers/dem/PROBLEMS.md, section 6). Files
// ending in .gz are decompressed with zlib (io/gzip.hpp). Words are separated by spaces or tabs.
// Errors name the file and the line (and the atom, for a bad row).
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/io/gzip.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/io/read_file.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::io {

/// Largest LAMMPS data file read, compressed or decompressed [bytes]: the peers' files take
/// about 140 bytes per atom (Atoms and Velocities rows), so this is over 7 million atoms; their
/// largest problem (P3D-400k) is 57 MB.
inline constexpr std::uint64_t max_lammps_data_bytes = 1 * gib;

struct LammpsSphereData {
  std::array<double, 3> lo{}, hi{};  // box bounds [m]
  std::vector<std::int64_t> id;
  std::vector<double> diameter;                           // m
  std::vector<double> density;                            // kg/m^3
  std::vector<std::array<double, 3>> position, velocity;  // m, m/s
};

namespace detail {

inline bool ends_with_gz(const std::string& path) {
  return path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
}

/// A line without its '#' comment, its words separated by single spaces (LAMMPS takes any run of
/// spaces and tabs as one separator), trimmed: "0.0\t0.01  xlo\txhi\r" -> "0.0 0.01 xlo xhi".
inline std::string normalized_words(std::string_view line) {
  if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
  std::string out;
  bool gap = false;
  for (const char c : line) {
    if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
      gap = !out.empty();
      continue;
    }
    if (gap) out += ' ';
    gap = false;
    out += c;
  }
  return out;
}

/// The content lines (not blank, not only a comment) of a data file's text, numbered from 1.
class DataLines {
 public:
  explicit DataLines(std::string_view text) : rest_(text) {}
  /// The next line as it is (for the title line, which may hold anything).
  void skip_line() {
    const auto end = rest_.find('\n');
    rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end + 1);
    ++number_;
  }
  /// The next content line, normalized; false at the end of the text.
  bool next(std::string& content) {
    if (pushed_back_) {
      pushed_back_ = false;
      content = last_;
      return true;
    }
    while (!rest_.empty()) {
      const auto end = rest_.find('\n');
      last_ = normalized_words(rest_.substr(0, end));
      rest_.remove_prefix(end == std::string_view::npos ? rest_.size() : end + 1);
      ++number_;
      if (!last_.empty()) {
        content = last_;
        return true;
      }
    }
    return false;
  }
  /// Makes the next call of next() return the same line again.
  void put_back() { pushed_back_ = true; }
  long number() const { return number_; }  // of the last line read

 private:
  std::string_view rest_;
  std::string last_;
  long number_ = 0;
  bool pushed_back_ = false;
};

/// True for a line that starts like a row of numbers, not like a keyword or a section name.
inline bool starts_like_number(std::string_view content) {
  if (content.empty()) return false;
  const char c = content.front();
  return (c >= '0' && c <= '9') || c == '-' || c == '+' || c == '.';
}

/// Mass of a sphere [kg] of diameter `d_m` [m] and density `rho_kg_m3` [kg/m^3], in the order of
/// operations the DEM input uses (blastgran bench dem).
inline double sphere_mass_kg(double d_m, double rho_kg_m3) {
  return rho_kg_m3 * std::numbers::pi * d_m * d_m * d_m / 6.0;
}

/// Diameter and density of one atom: positive and finite, and a mass that is a normal positive
/// number (a diameter of 1e-300 m has a mass that underflows to 0).
inline void check_atom_material(double d_m, double rho_kg_m3, std::int64_t id, const std::string& path,
                                long line) {
  require(d_m > 0.0 && std::isfinite(d_m) && rho_kg_m3 > 0.0 && std::isfinite(rho_kg_m3),
          "{}:{}: diameter {} m and density {} kg/m^3 of atom {} must be positive and finite", path, line,
          d_m, rho_kg_m3, id);
  const double mass = sphere_mass_kg(d_m, rho_kg_m3);
  require(std::isnormal(mass),
          "{}:{}: atom {} of diameter {} m and density {} kg/m^3 has a mass of {} kg, not a normal positive "
          "number (limits {:g} to {:g} kg)",
          path, line, id, d_m, rho_kg_m3, mass, std::numeric_limits<double>::min(),
          std::numeric_limits<double>::max());
}

/// After the `rows` rows of a section: a further row of numbers means the header's atom count is
/// too small (the rows after it would otherwise be dropped silently).
inline void check_section_end(DataLines& lines, const char* section, long atoms, const std::string& path) {
  std::string content;
  if (!lines.next(content)) return;
  require(!starts_like_number(content), "{}:{}: more rows in '{}' than the {} atoms of the header (row '{}')",
          path, lines.number(), section, atoms, printable(content));
  lines.put_back();
}

}  // namespace detail

/// Parses the text of a LAMMPS data file; `path` names it in errors. Pure (no I/O).
inline LammpsSphereData parse_lammps_sphere_data(const std::string& text, const std::string& path) {
  detail::DataLines lines(text);
  LammpsSphereData data;
  long atoms = -1;
  std::array<bool, 3> have_bounds{};
  lines.skip_line();  // title
  std::string content;
  std::vector<long> slot_of_id;
  while (lines.next(content)) {
    const long line_no = lines.number();
    std::istringstream words(content);
    if (content.find("atoms") != std::string::npos && content.find("types") == std::string::npos) {
      if (!slot_of_id.empty())
        fail("{}:{}: atom count '{}' after the 'Atoms' section", path, line_no, printable(content));
      words >> atoms;
      if (!words || atoms <= 0)
        fail("{}:{}: cannot read the atom count from '{}'", path, line_no, printable(content));
      // Every atom needs a line of at least 14 bytes ("1 1 1 1 0 0 0\n"): a larger count cannot
      // be right, and must not allocate.
      if (atoms > long(text.size() / 14))
        fail("{}:{}: atom count {} exceeds what a file of {} bytes can hold", path, line_no, atoms,
             text.size());
      continue;
    }
    if (content.find("atom types") != std::string::npos) continue;
    for (int d = 0; d < 3; ++d) {
      static const char* names[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
      if (content.find(names[d]) != std::string::npos) {
        words >> data.lo[std::size_t(d)] >> data.hi[std::size_t(d)];
        if (!words || !(data.hi[std::size_t(d)] > data.lo[std::size_t(d)]) ||
            !std::isfinite(data.hi[std::size_t(d)] - data.lo[std::size_t(d)]))
          fail("{}:{}: bad box bounds '{}' (need finite lo < hi)", path, line_no, printable(content));
        if (have_bounds[std::size_t(d)]) fail("{}:{}: box bounds '{}' given twice", path, line_no, names[d]);
        have_bounds[std::size_t(d)] = true;
      }
    }
    if (content.rfind("Atoms", 0) == 0) {
      if (!slot_of_id.empty()) fail("{}:{}: a second 'Atoms' section", path, line_no);
      if (atoms <= 0 || !(have_bounds[0] && have_bounds[1] && have_bounds[2]))
        fail("{}:{}: 'Atoms' before the atom count and box bounds", path, line_no);
      data.id.resize(std::size_t(atoms));
      data.diameter.resize(std::size_t(atoms));
      data.density.resize(std::size_t(atoms));
      data.position.resize(std::size_t(atoms));
      data.velocity.assign(std::size_t(atoms), {0.0, 0.0, 0.0});
      slot_of_id.assign(std::size_t(atoms) + 1, -1);
      for (long k = 0; k < atoms; ++k) {
        if (!lines.next(content)) fail("{}: truncated: {} of {} atoms read", path, k, atoms);
        const long row_no = lines.number();
        std::istringstream row(content);
        long type;
        auto& x = data.position[std::size_t(k)];
        row >> data.id[std::size_t(k)] >> type >> data.diameter[std::size_t(k)] >>
            data.density[std::size_t(k)] >> x[0] >> x[1] >> x[2];
        if (!row)
          fail("{}:{}: expected 'id type diameter density x y z', got '{}'", path, row_no,
               printable(content));
        const auto id = data.id[std::size_t(k)];
        if (id < 1 || id > atoms || slot_of_id[std::size_t(id)] >= 0)
          fail("{}:{}: atom id {} is out of 1..{} or repeated", path, row_no, id, atoms);
        detail::check_atom_material(data.diameter[std::size_t(k)], data.density[std::size_t(k)], id, path,
                                    row_no);
        for (std::size_t d = 0; d < 3; ++d) {
          // Atoms may sit slightly outside a periodic box (LAMMPS wraps them); far outside is an error.
          const double length = data.hi[d] - data.lo[d];
          if (!(x[d] >= data.lo[d] - length && x[d] <= data.hi[d] + length))
            fail("{}:{}: atom {} lies at {} = {} m, more than a box length outside [{}, {}] m", path, row_no,
                 id, "xyz"[d], x[d], data.lo[d], data.hi[d]);
        }
        slot_of_id[std::size_t(id)] = k;
      }
      detail::check_section_end(lines, "Atoms", atoms, path);
      continue;
    }
    if (content.rfind("Velocities", 0) == 0) {
      if (slot_of_id.empty()) fail("{}:{}: 'Velocities' before 'Atoms'", path, line_no);
      std::vector<long> line_of_velocity(std::size_t(atoms) + 1, 0);  // 0: not given yet
      for (long k = 0; k < atoms; ++k) {
        if (!lines.next(content)) fail("{}: truncated: {} of {} velocities read", path, k, atoms);
        const long row_no = lines.number();
        std::istringstream row(content);
        long id;
        std::array<double, 3> v;
        row >> id >> v[0] >> v[1] >> v[2];
        if (!row || id < 1 || std::size_t(id) >= slot_of_id.size() || slot_of_id[std::size_t(id)] < 0)
          fail("{}:{}: expected 'id vx vy vz ...' for a known atom, got '{}'", path, row_no,
               printable(content));
        // Exactly one row per atom: a repeated id means another atom has none (it would stay at rest).
        if (line_of_velocity[std::size_t(id)] != 0)
          fail(
              "{}:{}: velocity of atom {} given twice (first on line {}); each of the {} atoms needs one row",
              path, row_no, id, line_of_velocity[std::size_t(id)], atoms);
        line_of_velocity[std::size_t(id)] = row_no;
        if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])))
          fail("{}:{}: velocity of atom {} is not finite", path, row_no, id);
        data.velocity[std::size_t(slot_of_id[std::size_t(id)])] = v;
      }
      detail::check_section_end(lines, "Velocities", atoms, path);
      continue;
    }
  }
  if (data.id.empty()) fail("{}: no 'Atoms' section found (not a LAMMPS data file?)", path);
  return data;
}

/// Reads a LAMMPS data file (atom_style sphere); InputError naming the file and line.
/// `max_bytes` bounds the file and, for .gz, what it decompresses to.
inline LammpsSphereData read_lammps_sphere_data(const std::string& path,
                                                std::uint64_t max_bytes = max_lammps_data_bytes) {
  const std::string text = detail::ends_with_gz(path)
                               ? read_gzip_file(path, max_bytes, "LAMMPS data file")
                               : read_regular_file(path, max_bytes, "LAMMPS data file");
  return parse_lammps_sphere_data(text, path);
}

}  // namespace blastgran::io
