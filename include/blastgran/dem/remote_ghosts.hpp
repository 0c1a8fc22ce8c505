#pragma once
// RemoteGhosts<D>: copies of grains owned by another part of a decomposed scene (another MPI
// rank, or another engine in the same process), held by an engine after its own grains and its
// symmetry images (docs/design_mpi_scene.md).
//
// A pair of an owned grain and a remote ghost is evaluated on both sides ("newton off"): each
// side applies the force to its own grain and keeps its own copy of the tangential history, so no
// reaction travels back. The law is exactly antisymmetric (tests/test_dem_contact_law.cpp), so
// the two copies evolve as exact negatives of each other; each side counts half of the pair's
// energy and dissipation, and the sides' sums add up to the pair's.
//
// The set is chosen at a list rebuild (select_halo: the grains within reach of a neighbour's
// part) and refreshed every step with the same grains' positions and half-step velocities.
//
// Migrants<D>: grains that leave their part at a list rebuild for the part they moved into, with
// the contact histories they take along (Engine::emigrate / Engine::immigrate).
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/history_carry.hpp>
#include <blastgran/dem/particle_set.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace blastgran::dem {

template <int D>
struct RemoteGhosts {
  std::vector<Vec<D>> position;  // m
  std::vector<Vec<D>> velocity;  // m/s, at the half step (what the dashpot and the spring need)
  std::vector<double> radius;    // m
  std::vector<double> inv_mass;  // 1/kg (2D: per kg per metre of depth); 0 = fixed
  std::vector<std::int64_t> id;  // the grains' permanent identities (global over the scene)

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }
  std::size_t bytes() const {
    return position.capacity() * sizeof(Vec<D>) + velocity.capacity() * sizeof(Vec<D>) +
           radius.capacity() * sizeof(double) + inv_mass.capacity() * sizeof(double) +
           id.capacity() * sizeof(std::int64_t);
  }

  /// Appends `other`'s ghosts (the halos of several neighbours, one after another).
  void append(const RemoteGhosts& other) {
    position.insert(position.end(), other.position.begin(), other.position.end());
    velocity.insert(velocity.end(), other.velocity.begin(), other.velocity.end());
    radius.insert(radius.end(), other.radius.begin(), other.radius.end());
    inv_mass.insert(inv_mass.end(), other.inv_mass.begin(), other.inv_mass.end());
    id.insert(id.end(), other.id.begin(), other.id.end());
  }

  /// Whether the arrays agree in length and every ghost is a sane grain with an id below
  /// `id_count` (a received buffer or a checkpoint must not index out of range).
  bool valid(std::size_t id_count) const {
    const std::size_t n = size();
    bool ok = velocity.size() == n && radius.size() == n && inv_mass.size() == n && id.size() == n;
    for (std::size_t k = 0; ok && k < n; ++k)
      ok = id[k] >= 0 && std::size_t(id[k]) < id_count && radius[k] > 0.0 && std::isfinite(radius[k]) &&
           inv_mass[k] >= 0.0 && std::isfinite(inv_mass[k]) && position[k].allFinite() &&
           velocity[k].allFinite();
    return ok;
  }

  template <class Writer>
  void save(Writer& out) const {
    out.vector(position);
    out.vector(velocity);
    out.vector(radius);
    out.vector(inv_mass);
    out.vector(id);
  }
  template <class Reader>
  void load(Reader& in) {
    in.vector(position);
    in.vector(velocity);
    in.vector(radius);
    in.vector(inv_mass);
    in.vector(id);
  }
};

template <int D>
struct Migrants {
  ParticleSet<D> grains;                                   // their whole state, ids included
  std::vector<std::uint32_t> history_start{0};             // grain k's histories: [start[k], start[k + 1])
  std::vector<typename HistoryCarry<D>::Entry> histories;  // seen from the migrant (HistoryCarry::taken_by)

  std::size_t size() const { return grains.size(); }
  bool empty() const { return grains.empty(); }
  /// Whether the layout holds together: a start per grain, rising, ending at the entry count.
  bool valid() const {
    return history_start.size() == grains.size() + 1 && history_start.front() == 0 &&
           std::is_sorted(history_start.begin(), history_start.end()) &&
           history_start.back() == histories.size();
  }
};

/// The owned grains a neighbour needs as its remote ghosts: those whose distance from the
/// neighbour's part, `distance_m(x)` (negative inside it), is below `reach_m` = 2 r_max + skin
/// over the whole scene. A grain of this part and one of the neighbour's can come within the
/// list's cut r_i + r_j + skin only if each lies that close to the other's part.
template <int D>
std::vector<std::uint32_t> select_halo(const ParticleSet<D>& grains, double reach_m,
                                       const std::function<double(const Vec<D>&)>& distance_m) {
  std::vector<std::uint32_t> chosen;
  for (std::size_t i = 0; i < grains.size(); ++i)
    if (distance_m(grains.position[i]) < reach_m) chosen.push_back(std::uint32_t(i));
  return chosen;
}

/// The chosen grains as ghosts for the neighbour (what a rebuild sends).
template <int D>
RemoteGhosts<D> pack_halo(const ParticleSet<D>& grains, std::span<const std::uint32_t> chosen) {
  RemoteGhosts<D> out;
  for (const auto i : chosen) {
    out.position.push_back(grains.position[i]);
    out.velocity.push_back(grains.velocity[i]);
    out.radius.push_back(grains.radius[i]);
    out.inv_mass.push_back(grains.inv_mass[i]);
    out.id.push_back(grains.id[i]);
  }
  return out;
}

/// The chosen grains' positions and velocities (what every other step sends), into `x` and `v`.
template <int D>
void pack_halo_state(const ParticleSet<D>& grains, std::span<const std::uint32_t> chosen,
                     std::vector<Vec<D>>& x, std::vector<Vec<D>>& v) {
  x.resize(chosen.size());
  v.resize(chosen.size());
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    x[k] = grains.position[chosen[k]];
    v[k] = grains.velocity[chosen[k]];
  }
}

}  // namespace blastgran::dem
