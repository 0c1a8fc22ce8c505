#pragma once
// ParticleSet<D>: the grains, one array per property (structure of arrays), translational
// degrees of freedom only. Index i is a storage slot that may change when the engine
// reorders particles for locality; `id[i]` is the particle's permanent identity.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace blastgran::dem {

/// Mass of a grain of radius r [m] and material density rho [kg/m^3]. In 2D a disc of unit
/// depth (rho pi r^2 per metre) unless `sphere_mass_in_2d` (the peers' benchmark convention).
template <int D>
double grain_mass(double radius_m, double density_kg_m3, bool sphere_mass_in_2d = false) {
  if constexpr (D == 3) {
    return density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  } else {
    if (sphere_mass_in_2d)
      return density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
    return density_kg_m3 * std::numbers::pi * radius_m * radius_m;
  }
}

/// Grain "volume" in D dimensions: disc area (per unit depth) or sphere volume.
template <int D>
double grain_volume(double radius_m) {
  if constexpr (D == 3)
    return 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  else
    return std::numbers::pi * radius_m * radius_m;
}

template <int D>
struct ParticleSet {
  static_assert(D == 2 || D == 3, "ParticleSet<D>: D must be 2 (discs) or 3 (spheres)");
  using VecD = Vec<D>;

  std::vector<VecD> position;    // m
  std::vector<VecD> velocity;    // m/s
  std::vector<VecD> force;       // N (2D: N per metre of depth unless sphere masses are used)
  std::vector<double> radius;    // m
  std::vector<double> inv_mass;  // 1/kg (2D: per kg per metre of depth, see grain_mass); 0 = fixed
  std::vector<std::int64_t> id;  // permanent identity, unique

  std::size_t size() const { return position.size(); }
  bool empty() const { return position.empty(); }

  /// Mass of grain i [kg]: kept as its inverse only (what the kicks and contacts use; 8 bytes a
  /// grain saved), so it is 1 / inv_mass to within one rounding, +inf for a fixed grain.
  double mass(std::size_t i) const { return 1.0 / inv_mass[i]; }
  /// Every grain's mass [kg], for diagnostics that take a span of masses.
  std::vector<double> masses() const {
    std::vector<double> m(size());
    for (std::size_t i = 0; i < size(); ++i) m[i] = mass(i);
    return m;
  }

  void reserve(std::size_t n) {
    position.reserve(n);
    velocity.reserve(n);
    force.reserve(n);
    radius.reserve(n);
    inv_mass.reserve(n);
    id.reserve(n);
  }

  /// Appends a grain; returns its index. Mass must be positive (or +inf for a fixed grain: inverse
  /// mass 0, no gravity, never accelerated by a contact, so it keeps its velocity; at rest it stays
  /// exactly put, an obstacle for the others).
  std::size_t add(const VecD& x, const VecD& v, double radius_m, double mass_kg, std::int64_t identity = -1) {
    require(radius_m > 0.0 && std::isfinite(radius_m), "particle radius {} m must be positive and finite",
            radius_m);
    require(mass_kg > 0.0, "particle mass {} kg must be positive", mass_kg);
    position.push_back(x);
    velocity.push_back(v);
    force.push_back(VecD::Zero());
    radius.push_back(radius_m);
    inv_mass.push_back(std::isinf(mass_kg) ? 0.0 : 1.0 / mass_kg);
    id.push_back(identity >= 0 ? identity : static_cast<std::int64_t>(id.size()));
    return size() - 1;
  }

  /// Reorders every array so that new slot k holds old slot order[k].
  void permute(std::span<const std::uint32_t> order) {
    apply(position, order);
    apply(velocity, order);
    apply(force, order);
    apply(radius, order);
    apply(inv_mass, order);
    apply(id, order);
  }

  /// Keeps the grains `kept` (indices, in that order) and drops the others.
  void select(std::span<const std::uint32_t> kept) { permute(kept); }

  /// Appends `other`'s grains (arrivals from another part of a decomposed scene).
  void append(const ParticleSet& other) {
    position.insert(position.end(), other.position.begin(), other.position.end());
    velocity.insert(velocity.end(), other.velocity.begin(), other.velocity.end());
    force.insert(force.end(), other.force.begin(), other.force.end());
    radius.insert(radius.end(), other.radius.begin(), other.radius.end());
    inv_mass.insert(inv_mass.end(), other.inv_mass.begin(), other.inv_mass.end());
    id.insert(id.end(), other.id.begin(), other.id.end());
  }

  double kinetic_energy() const {
    double sum = 0.0;
    for (std::size_t i = 0; i < size(); ++i)
      if (inv_mass[i] > 0.0) sum += 0.5 * velocity[i].squaredNorm() / inv_mass[i];
    return sum;
  }

  VecD momentum() const {
    VecD sum = VecD::Zero();
    for (std::size_t i = 0; i < size(); ++i)
      if (inv_mass[i] > 0.0) sum += velocity[i] / inv_mass[i];
    return sum;
  }

  double max_radius() const {
    double r = 0.0;
    for (double value : radius) r = std::max(r, value);
    return r;
  }
  double min_radius() const {
    double r = std::numeric_limits<double>::infinity();
    for (double value : radius) r = std::min(r, value);
    return r;
  }

 private:
  template <class T>
  static void apply(std::vector<T>& values, std::span<const std::uint32_t> order) {
    std::vector<T> sorted(order.size());  // a permutation, or a selection
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
    values.swap(sorted);
  }
};

}  // namespace blastgran::dem
