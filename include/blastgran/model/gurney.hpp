#pragma once
// Gurney velocities of a cylinder (n = 2) or sphere (n = 3) driven by a central charge.
//
// Classic Gurney: V = sqrt(2 E_G) (M/C + n/(n+2))^-1/2 (cylinder n/(n+2) = 1/2, sphere 3/5).
// Modified Gurney for granular shells (paper Eq. 2):
//   V_G,phi = sqrt(2 E_G) (M/C / alpha(rho_p) + n/(n+2))^-1/2 F(phi0, M/C),
//   alpha = a0 rho_p^a1,   F = 1 + [a2 exp(a3 phi0) - 0.5] log10(M/C).
// Reading used here: rho_p in kg/m^3 in alpha (alpha(2700) = 0.829; steel at 7800 gives about 1,
// i.e. the classic formula for a dense solid case, which is why this reading is plausible;
// with g/cm^3 velocities come out 40-50 % lower; reference README section 1 "Systems").
// Eq. 2 prints the same a0..a3 for cylinder and sphere; only n differs (README item 5).
#include <blastgran/core/error.hpp>

#include <cmath>

namespace blastgran::model {

/// n/(n+2) of the Gurney formulas: 1/2 for a cylinder (dimension 2), 3/5 for a sphere (3).
inline double gurney_geometry_term(int dimension) {
  require(dimension == 2 || dimension == 3, "Gurney: dimension {} must be 2 (cylinder) or 3 (sphere)",
          dimension);
  const double n = dimension;
  return n / (n + 2.0);
}

/// Classic Gurney velocity [m/s] for mass ratio M/C and Gurney energy E_G [J/kg].
inline double classic_gurney_velocity(int dimension, double mass_ratio, double gurney_energy_J_kg) {
  require(mass_ratio > 0.0, "Gurney: mass ratio M/C = {} must be positive", mass_ratio);
  require(gurney_energy_J_kg > 0.0, "Gurney: energy E_G = {} J/kg must be positive", gurney_energy_J_kg);
  return std::sqrt(2.0 * gurney_energy_J_kg) / std::sqrt(mass_ratio + gurney_geometry_term(dimension));
}

/// Constants of Eq. 2 (identical for both geometries as printed).
struct ModifiedGurneyCoefficients {
  double a0 = 0.2;
  double a1 = 0.18;  // alpha = a0 rho_p^a1 with rho_p in kg/m^3
  double a2 = 0.162;
  double a3 = 1.127;
};

/// alpha(rho_p) of Eq. 2, rho_p in kg/m^3.
inline double gurney_alpha(double grain_density_kg_m3, const ModifiedGurneyCoefficients& c = {}) {
  require(grain_density_kg_m3 > 0.0, "Gurney: grain density {} kg/m^3 must be positive", grain_density_kg_m3);
  return c.a0 * std::pow(grain_density_kg_m3, c.a1);
}

/// F(phi0, M/C) of Eq. 2.
inline double gurney_packing_factor(double phi0, double mass_ratio,
                                    const ModifiedGurneyCoefficients& c = {}) {
  require(phi0 > 0.0 && phi0 < 1.0, "Gurney: volume fraction {} must lie in (0, 1)", phi0);
  require(mass_ratio > 0.0, "Gurney: mass ratio M/C = {} must be positive", mass_ratio);
  return 1.0 + (c.a2 * std::exp(c.a3 * phi0) - 0.5) * std::log10(mass_ratio);
}

/// Eq. 2: modified Gurney velocity V_G,phi [m/s] of a granular ring/shell.
inline double modified_gurney_velocity(int dimension, double mass_ratio, double phi0,
                                       double grain_density_kg_m3, double gurney_energy_J_kg,
                                       const ModifiedGurneyCoefficients& c = {}) {
  require(gurney_energy_J_kg > 0.0, "Gurney: energy E_G = {} J/kg must be positive", gurney_energy_J_kg);
  const double alpha = gurney_alpha(grain_density_kg_m3, c);
  const double F = gurney_packing_factor(phi0, mass_ratio, c);
  return std::sqrt(2.0 * gurney_energy_J_kg) /
         std::sqrt(mass_ratio / alpha + gurney_geometry_term(dimension)) * F;
}

}  // namespace blastgran::model
