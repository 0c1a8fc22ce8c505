#pragma once
// A box of grains cut into two parts at x = side/2 (docs/design_mpi_scene.md): the whole scene on
// one engine, and the parts on two engines that exchange halos and migrants through plain buffers
// in one process. Shared by the in-process test (test_dem_remote_ghosts) and the MPI one
// (mpi/test_dem_mpi_slabs), which must step its ranks' parts to exactly these engines' bits.
#include "dem_fixtures.hpp"

#include <blastgran/dem/remote_ghosts.hpp>

#include <algorithm>
#include <limits>
#include <vector>

namespace blastgran::test {

using namespace blastgran::dem;

inline constexpr double radius_m = 250e-6;  // the lattice's grains

/// Walls on the faces of the cube [0, side)^D, facing in (not those across x when `open_along_x`).
template <int D>
std::vector<Wall<D>> box_walls(double side_m, bool open_along_x = false) {
  std::vector<Wall<D>> walls;
  for (int d = open_along_x ? 1 : 0; d < D; ++d) {
    const Vec<D> e = Vec<D>::Unit(d);
    walls.emplace_back(Vec<D>::Zero(), e);
    walls.emplace_back(side_m * e, -e);
  }
  return walls;
}

/// The grains of `all` with lo_m <= x < hi_m, with their ids and inverse masses to the bit
/// (1 / (1 / m) may round).
template <int D>
ParticleSet<D> slab(const ParticleSet<D>& all, double lo_m, double hi_m) {
  ParticleSet<D> part;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (all.position[i][0] >= lo_m && all.position[i][0] < hi_m) {
      part.add(all.position[i], all.velocity[i], all.radius[i], all.mass(i), all.id[i]);
      part.inv_mass.back() = all.inv_mass[i];
    }
  return part;
}

/// The box's grains: a jammed, shaken lattice, walled on every face and cut between two planes
/// of grains (none crosses the cut in 1e4 steps); or the same lattice drifting along x, open there
/// and cut through a plane of grains, which cross it while their contacts hold.
struct Box {
  int part_threads = 1;
  double drift_m_s = 0.0;  // along x, added to the shaking (0.5 m/s per component at most)
  bool flowing() const { return drift_m_s != 0.0; }
};

/// A lattice in a walled box, whole (on one thread) and cut at x = side/2 into two engines; at
/// each list rebuild the grains that crossed the cut migrate to the other part.
template <int D>
struct TwoParts {
  explicit TwoParts(Box box = {}) : box(box) {
    if (box.part_threads == 1) return;
    part_settings.threads = box.part_threads;
    part_settings.min_grains_per_thread = 50;  // the parts' 288 and 256 grains shared
    lower = part(true);
    upper = part(false);
  }
  Box box;
  int n_side = D == 2 ? 24 : 8;
  double spacing_m = 2.0 * radius_m * 0.99;
  double side_m = n_side * spacing_m;
  double cut_m = 0.5 * side_m + (box.flowing() ? 0.5 * spacing_m : 0.0);
  ParticleSet<D> grains = [this] {
    auto p = dense_lattice<D>(n_side, radius_m, 0.99, 0.5, 17, 0.05, 0.01);
    for (auto& v : p.velocity) v[0] += box.drift_m_s;
    return p;
  }();
  EngineSettings settings = [this] {
    EngineSettings s;
    s.skin_m = 0.1 * radius_m;
    s.threads = 1;
    return s;
  }();
  Engine<D> whole{grains, paper_law<D>(0.2, 0.5), settings, Symmetry<D>::none(),
                  box_walls<D>(side_m, box.flowing())};
  EngineSettings part_settings = [this] {
    EngineSettings s = settings;
    s.dt_s = whole.dt();  // one step for the scene (an MPI run agrees on it once)
    s.id_count = std::int64_t(grains.size());
    return s;
  }();
  Engine<D> lower = part(true), upper = part(false);
  std::vector<std::uint32_t> halo_lower, halo_upper;  // what each part sends the other
  std::size_t migrated = 0;                           // grains that changed part so far

  Engine<D> part(bool is_lower) const {
    const double inf = std::numeric_limits<double>::infinity();
    return Engine<D>(is_lower ? slab(grains, -inf, cut_m) : slab(grains, cut_m, inf), paper_law<D>(0.2, 0.5),
                     part_settings, Symmetry<D>::none(), box_walls<D>(side_m, box.flowing()));
  }
  double reach() const {
    return 2.0 * std::max(lower.particles().max_radius(), upper.particles().max_radius()) + settings.skin_m;
  }

  /// At a rebuild (both parts prepared): the grains that crossed the cut change part, then the
  /// new halos are chosen and exchanged.
  void migrate_and_exchange_halos() {
    const auto to_upper = lower.emigrate([this](const Vec<D>& x) { return x[0] >= cut_m; });
    const auto to_lower = upper.emigrate([this](const Vec<D>& x) { return x[0] < cut_m; });
    lower.immigrate(to_lower);
    upper.immigrate(to_upper);
    migrated += to_upper.size() + to_lower.size();
    halo_lower = select_halo<D>(lower.particles(), reach(), [this](const Vec<D>& x) { return cut_m - x[0]; });
    halo_upper = select_halo<D>(upper.particles(), reach(), [this](const Vec<D>& x) { return x[0] - cut_m; });
    lower.set_remote_ghosts(pack_halo(upper.particles(), halo_upper));
    upper.set_remote_ghosts(pack_halo(lower.particles(), halo_lower));
  }

  /// The first halos, after construction.
  void start() {
    lower.prepare_rebuild();
    upper.prepare_rebuild();
    migrate_and_exchange_halos();
    lower.complete_rebuild();
    upper.complete_rebuild();
    lower.refresh_forces();
    upper.refresh_forces();
  }

  /// One step of both parts, lists rebuilt on both when either asks.
  void step() {
    const bool a = lower.begin_step(), b = upper.begin_step();
    const bool rebuild = a || b;
    if (rebuild) {
      lower.prepare_rebuild();
      upper.prepare_rebuild();
      migrate_and_exchange_halos();
    } else {
      std::vector<Vec<D>> x, v;
      pack_halo_state(upper.particles(), halo_upper, x, v);
      lower.update_remote_ghosts(x, v);
      pack_halo_state(lower.particles(), halo_lower, x, v);
      upper.update_remote_ghosts(x, v);
    }
    lower.end_step(rebuild);
    upper.end_step(rebuild);
  }
};

}  // namespace blastgran::test
