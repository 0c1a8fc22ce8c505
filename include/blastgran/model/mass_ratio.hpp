#pragma once
// Mass ratio M/C of the grains to the charge (paper Eq. 1).
//
// Note (reference README section 2, item 3): the M/C values quoted in the paper sit 5-8 % below
// Eq. 1 with rho_p = 2700 kg/m^3 and match rho_p = 2500 kg/m^3. We report Eq. 1 with the grain
// density of the run, whatever it is; the caller passes it explicitly.
#include <blastgran/core/error.hpp>

#include <cmath>

namespace blastgran::model {

/// Eq. 1: M/C = rho_p phi0 (R_out^n - R_in^n) / (rho_exp R_in^n), n = 2 (cylinder), 3 (sphere).
inline double mass_ratio(int dimension, double R_in_m, double R_out_m, double phi0,
                         double grain_density_kg_m3, double charge_density_kg_m3) {
  require(dimension == 2 || dimension == 3, "mass ratio: dimension {} must be 2 or 3", dimension);
  require(R_in_m > 0.0 && R_out_m > R_in_m,
          "mass ratio: radii R_in = {} m, R_out = {} m need 0 < R_in < R_out", R_in_m, R_out_m);
  require(phi0 > 0.0 && phi0 < 1.0, "mass ratio: volume fraction {} must lie in (0, 1)", phi0);
  require(grain_density_kg_m3 > 0.0 && charge_density_kg_m3 > 0.0,
          "mass ratio: densities rho_p = {} and rho_exp = {} kg/m^3 must be positive", grain_density_kg_m3,
          charge_density_kg_m3);
  const double outer = std::pow(R_out_m, dimension);
  const double inner = std::pow(R_in_m, dimension);
  return grain_density_kg_m3 * phi0 * (outer - inner) / (charge_density_kg_m3 * inner);
}

}  // namespace blastgran::model
