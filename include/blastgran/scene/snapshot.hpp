#pragma once
// ParaView snapshots of a coupled scene: the grains (grains_K.vtp: positions, radius, velocity,
// speed, id) and the charge mesh (charge_K.vtu: element pressure), each frame added to its .pvd
// collection so that ParaView opens the whole series.
#include <blastgran/io/vtk.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <fmt/core.h>

#include <cstdint>
#include <filesystem>
#include <vector>

namespace blastgran::scene {

/// The snapshot file names of frame `index` in `folder`.
inline std::filesystem::path grains_frame(const std::filesystem::path& folder, int index) {
  return folder / fmt::format("grains_{:04d}.vtp", index);
}
inline std::filesystem::path charge_frame(const std::filesystem::path& folder, int index) {
  return folder / fmt::format("charge_{:04d}.vtu", index);
}

/// Writes frame `index` of `blast` into `folder` and adds it to both collections.
template <int D>
void write_snapshot(const BuriedBlast<D>& blast, const std::filesystem::path& folder, int index,
                    io::PvdCollection& grains, io::PvdCollection& charge) {
  namespace fs = std::filesystem;
  const auto& g = blast.dem().particles();
  std::vector<double> speed(g.size()), id(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    speed[i] = g.velocity[i].norm();
    id[i] = double(g.id[i]);
  }
  const std::vector<io::VtkField> fields{io::VtkField::vector<D>("velocity", g.velocity),
                                         io::VtkField::scalar("speed", speed),
                                         io::VtkField::scalar("id", id)};
  const auto grains_file = grains_frame(folder, index);
  io::write_grains_vtp<D>(grains_file, g.position, g.radius, fields);
  // Charge mesh with element pressure.
  const auto& fem = blast.charge();
  const auto& mesh = fem.mesh();
  std::vector<std::int64_t> connectivity;
  std::vector<double> pressure;
  for (int e = 0; e < fem.element_count(); ++e) {
    for (int n : mesh.elements[std::size_t(e)]) connectivity.push_back(n);
    pressure.push_back(fem.element_pressure(e));
  }
  const std::vector<io::VtkField> cells{io::VtkField::scalar("pressure_Pa", pressure)};
  const auto charge_file = charge_frame(folder, index);
  const auto positions = fem.positions();
  io::write_mesh_vtu<D>(charge_file, positions, connectivity,
                        D == 2 ? io::VtkCell::quad : io::VtkCell::hexahedron, {}, cells);
  // Absolute paths: the collections then name the files relative to themselves.
  grains.add(blast.time(), fs::absolute(grains_file));
  charge.add(blast.time(), fs::absolute(charge_file));
}

}  // namespace blastgran::scene
