#pragma once
// Reader for LAMMPS data files of atom_style sphere (id type diameter density x y z), as the
// peers' DEM benchmark problems ship them (shared/peers/dem/PROBLEMS.md, section 6). Files
// ending in .gz are read through `gzip -dc`. Errors name the file and the line.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/io/printable.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace blastgran::io {

struct LammpsSphereData {
  std::array<double, 3> lo{}, hi{};  // box bounds [m]
  std::vector<std::int64_t> id;
  std::vector<double> diameter;                           // m
  std::vector<double> density;                            // kg/m^3
  std::vector<std::array<double, 3>> position, velocity;  // m, m/s
};

namespace detail {

inline std::string read_all(const std::string& path) {
  const bool gz = path.size() > 3 && path.compare(path.size() - 3, 3, ".gz") == 0;
  std::string text;
  if (gz) {
    std::FILE* probe = std::fopen(path.c_str(), "rb");
    if (!probe) fail("cannot read LAMMPS data file '{}'", path);
    std::fclose(probe);
    std::string quoted = "'";  // single-quoted for the shell; a quote in the path becomes '\''
    for (char c : path) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    const std::string command = "gzip -dc " + quoted + "' 2>/dev/null";
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> pipe(popen(command.c_str(), "r"), pclose);
    if (!pipe) fail("cannot run gzip to read '{}'", path);
    char buffer[1 << 16];
    std::size_t got;
    while ((got = std::fread(buffer, 1, sizeof buffer, pipe.get())) > 0) text.append(buffer, got);
    if (pclose(pipe.release()) != 0) fail("LAMMPS data file '{}' is not a valid gzip file", path);
  } else {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), std::fclose);
    if (!file) fail("cannot read LAMMPS data file '{}'", path);
    char buffer[1 << 16];
    std::size_t got;
    while ((got = std::fread(buffer, 1, sizeof buffer, file.get())) > 0) text.append(buffer, got);
    if (std::ferror(file.get())) fail("cannot read LAMMPS data file '{}' (a folder?)", path);
  }
  return text;
}

}  // namespace detail

/// Parses the text of a LAMMPS data file; `path` names it in errors. Pure (no I/O).
inline LammpsSphereData parse_lammps_sphere_data(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  LammpsSphereData data;
  std::string line;
  long line_no = 0;
  long atoms = -1;
  std::array<bool, 3> have_bounds{};
  auto strip = [](std::string s) {
    if (auto hash = s.find('#'); hash != std::string::npos) s.resize(hash);
    const auto first = s.find_first_not_of(" \t\r");
    if (first == std::string::npos) return std::string();
    return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
  };
  auto next_content = [&](std::string& out) {
    while (std::getline(in, line)) {
      ++line_no;
      out = strip(line);
      if (!out.empty()) return true;
    }
    return false;
  };
  std::getline(in, line);  // title
  ++line_no;
  std::string content;
  std::vector<char> have_velocity;
  std::vector<long> slot_of_id;
  while (next_content(content)) {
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
        if (!next_content(content)) fail("{}: truncated: {} of {} atoms read", path, k, atoms);
        std::istringstream row(content);
        long type;
        auto& x = data.position[std::size_t(k)];
        row >> data.id[std::size_t(k)] >> type >> data.diameter[std::size_t(k)] >>
            data.density[std::size_t(k)] >> x[0] >> x[1] >> x[2];
        if (!row)
          fail("{}:{}: expected 'id type diameter density x y z', got '{}'", path, line_no,
               printable(content));
        const auto id = data.id[std::size_t(k)];
        if (id < 1 || id > atoms || slot_of_id[std::size_t(id)] >= 0)
          fail("{}:{}: atom id {} is out of 1..{} or repeated", path, line_no, id, atoms);
        if (!(data.diameter[std::size_t(k)] > 0.0) || !(data.density[std::size_t(k)] > 0.0))
          fail("{}:{}: diameter {} m and density {} kg/m^3 must be positive", path, line_no,
               data.diameter[std::size_t(k)], data.density[std::size_t(k)]);
        for (std::size_t d = 0; d < 3; ++d) {
          // Atoms may sit slightly outside a periodic box (LAMMPS wraps them); far outside is an error.
          const double length = data.hi[d] - data.lo[d];
          if (!(x[d] >= data.lo[d] - length && x[d] <= data.hi[d] + length))
            fail("{}:{}: atom {} lies at {} = {} m, more than a box length outside [{}, {}] m", path, line_no,
                 id, "xyz"[d], x[d], data.lo[d], data.hi[d]);
        }
        slot_of_id[std::size_t(id)] = k;
      }
      continue;
    }
    if (content.rfind("Velocities", 0) == 0) {
      if (slot_of_id.empty()) fail("{}:{}: 'Velocities' before 'Atoms'", path, line_no);
      for (long k = 0; k < atoms; ++k) {
        if (!next_content(content)) fail("{}: truncated: {} of {} velocities read", path, k, atoms);
        std::istringstream row(content);
        long id;
        std::array<double, 3> v;
        row >> id >> v[0] >> v[1] >> v[2];
        if (!row || id < 1 || std::size_t(id) >= slot_of_id.size() || slot_of_id[std::size_t(id)] < 0)
          fail("{}:{}: expected 'id vx vy vz ...' for a known atom, got '{}'", path, line_no,
               printable(content));
        if (!(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2])))
          fail("{}:{}: velocity of atom {} is not finite", path, line_no, id);
        data.velocity[std::size_t(slot_of_id[std::size_t(id)])] = v;
      }
      continue;
    }
  }
  if (data.id.empty()) fail("{}: no 'Atoms' section found (not a LAMMPS data file?)", path);
  return data;
}

/// Reads a LAMMPS data file (atom_style sphere); InputError naming the file and line.
inline LammpsSphereData read_lammps_sphere_data(const std::string& path) {
  return parse_lammps_sphere_data(detail::read_all(path), path);
}

}  // namespace blastgran::io
