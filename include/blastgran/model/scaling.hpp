#pragma once
// The paper's time scale (Eq. 5) and scaled coordinates (section 5.1):
//   tau = (R_out,0 - R_in,0) / (M_exp sqrt(P_CJ / rho_exp)),   t~ = t / tau,
//   r~  = (R - R_in,0) / (R_out,0 - R_in,0),   V~ = V / varsigma.
//
// Eq. 5 is used as printed (M_exp = 3.22 gives 11 557.7 m/s and tau = 3.2878 us for 38 mm,
// which reproduces the paper's 3.28 us and "t~ = 1.7 is t = 15 us in C-48-150"). The velocity
// scale is NOT the detonation speed D (it is 1.668 D); see reference README section 2, item 1.
// The characteristic velocity after Eq. 5 is printed inverted ("M_exp^-1 sqrt(rho/P_CJ)"); the
// consistent one is varsigma = (R_out,0 - R_in,0)/tau = M_exp sqrt(P_CJ/rho_exp) (item 2).
#include <blastgran/core/error.hpp>
#include <blastgran/model/charge.hpp>

#include <cmath>

namespace blastgran::model {

/// varsigma = M_exp sqrt(P_CJ/rho_exp) [m/s] (Eq. 5 denominator; corrected characteristic velocity).
inline double characteristic_velocity(const ChargeParameters& charge = tnt()) {
  require(charge.cj_pressure_Pa > 0.0 && charge.density_kg_m3 > 0.0 && charge.mach_number > 0.0,
          "characteristic velocity: P_CJ = {} Pa, rho_exp = {} kg/m^3 and M_exp = {} must be positive",
          charge.cj_pressure_Pa, charge.density_kg_m3, charge.mach_number);
  return charge.mach_number * std::sqrt(charge.cj_pressure_Pa / charge.density_kg_m3);
}

/// Eq. 5: tau [s] for a ring/shell of the given thickness [m].
inline double time_scale(double thickness_m, const ChargeParameters& charge = tnt()) {
  require(thickness_m > 0.0, "time scale: ring thickness {} m must be positive", thickness_m);
  return thickness_m / characteristic_velocity(charge);
}

/// Conversion between physical (R [m], t [s], V [m/s]) and scaled (r~, t~, V~) coordinates.
struct ScaledCoordinates {
  double R_in0_m = 0.0;
  double R_out0_m = 1.0;
  double tau_s = 1.0;

  ScaledCoordinates() = default;
  ScaledCoordinates(double R_in0, double R_out0, double tau) : R_in0_m(R_in0), R_out0_m(R_out0), tau_s(tau) {
    require(R_in0 >= 0.0 && R_out0 > R_in0, "scaled coordinates: need 0 <= R_in0 ({} m) < R_out0 ({} m)",
            R_in0, R_out0);
    require(tau > 0.0, "scaled coordinates: time scale {} s must be positive", tau);
  }
  /// With tau from Eq. 5.
  static ScaledCoordinates from_geometry(double R_in0, double R_out0,
                                         const ChargeParameters& charge = tnt()) {
    return ScaledCoordinates(R_in0, R_out0, time_scale(R_out0 - R_in0, charge));
  }

  double thickness_m() const { return R_out0_m - R_in0_m; }
  double velocity_scale_m_s() const { return thickness_m() / tau_s; }
  double r_scaled(double R_m) const { return (R_m - R_in0_m) / thickness_m(); }
  double R_from_scaled(double r_scaled) const { return R_in0_m + r_scaled * thickness_m(); }
  double t_scaled(double t_s) const { return t_s / tau_s; }
  double t_from_scaled(double t_scaled) const { return t_scaled * tau_s; }
  double V_scaled(double V_m_s) const { return V_m_s / velocity_scale_m_s(); }
  double V_from_scaled(double V_scaled) const { return V_scaled * velocity_scale_m_s(); }
};

}  // namespace blastgran::model
