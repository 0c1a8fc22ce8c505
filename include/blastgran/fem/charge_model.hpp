#pragma once
// What every charge model offers (the 1D radial charge, fem/radial_charge.hpp, and the 2D/3D
// Lagrangian mesh, fem/solver.hpp): one profile type, one description of its outer surface, and
// the ChargeModel concept that code written for any charge (the `charge` command, studies,
// comparisons between the models) takes.
#include <concepts>
#include <vector>

namespace blastgran::fem {

/// The charge's state cell by cell (zones of the 1D model, elements of the mesh): centroid
/// distance from the detonation point r [m], current volume [m^3, m^2 per metre in 2D, or the 1D
/// model's zone volume per its geometry], pressure [Pa], radial velocity [m/s], density [kg/m^3].
struct ChargeProfile {
  std::vector<double> r_m, volume, p_Pa, u_m_s, rho_kg_m3;
};

/// The outer surface: mean radius [m], mean radial velocity [m/s] and mean pressure of the cells
/// on it [Pa] (the 1D model has one surface node and one outer zone).
struct ChargeSurface {
  double r_m = 0.0, u_m_s = 0.0, p_Pa = 0.0;
};

template <class C>
concept ChargeModel = requires(const C& c) {
  { c.time() } -> std::convertible_to<double>;
  { c.steps() } -> std::convertible_to<long>;
  { c.cell_count() } -> std::convertible_to<int>;
  { c.profile() } -> std::same_as<ChargeProfile>;
  { c.surface() } -> std::same_as<ChargeSurface>;
  { c.total_energy() } -> std::convertible_to<double>;
  { c.initial_energy() } -> std::convertible_to<double>;
};

}  // namespace blastgran::fem
