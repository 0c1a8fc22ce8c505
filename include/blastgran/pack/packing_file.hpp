#pragma once
// `run --packing FILE`: a packing made elsewhere, as `blastgran pack` writes it (packing.csv:
// id,x_m,y_m[,z_m],r_m) or as a LAMMPS data file (atom_style sphere, io/lammps_data.hpp; a
// .data or .data.gz name). The grains keep the file's order (so `pack`'s CSV gives the same run
// as the packing inside `run`); scene::BuriedBlast checks that they fit the geometry.
#include <blastgran/core/error.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/lammps_data.hpp>
#include <blastgran/pack/radius_expansion.hpp>

#include <cmath>
#include <string>

namespace blastgran::pack {

inline bool is_lammps_data_name(const std::string& path) {
  const auto ends = [&](std::string_view tail) {
    return path.size() >= tail.size() && path.compare(path.size() - tail.size(), tail.size(), tail) == 0;
  };
  return ends(".data") || ends(".data.gz") || ends(".lmp");
}

template <int D>
Packing<D> read_packing_file(const std::string& path) {
  Packing<D> p;
  if (is_lammps_data_name(path)) {
    const auto data = io::read_lammps_sphere_data(path);
    for (std::size_t i = 0; i < data.position.size(); ++i) {
      Vec<D> x;
      for (int d = 0; d < D; ++d) x[d] = data.position[i][std::size_t(d)];
      if constexpr (D == 2)
        require(data.position[i][2] == 0.0, "packing '{}': atom {} has z = {} m; a 2D system needs z = 0",
                path, data.id[i], data.position[i][2]);
      p.position.push_back(x);
      p.radius.push_back(0.5 * data.diameter[i]);
    }
  } else {
    const auto table = io::read_csv(path);
    require(table.rows() > 0, "packing '{}' has no grains (header only)", path);
    require(D == 3 || !table.has_column("z_m"), "packing '{}' has a z_m column: a 3D packing for a 2D system",
            path);
    require(D == 2 || table.has_column("z_m"), "packing '{}' has no z_m column: a 2D packing for a 3D system",
            path);
    const char* axis[] = {"x_m", "y_m", "z_m"};
    for (std::size_t i = 0; i < table.rows(); ++i) {
      Vec<D> x;
      for (int d = 0; d < D; ++d) x[d] = table.column(axis[d])[i];
      p.position.push_back(x);
      p.radius.push_back(table.column("r_m")[i]);
    }
  }
  require(!p.position.empty(), "packing '{}' holds no grains", path);
  return p;
}

}  // namespace blastgran::pack
