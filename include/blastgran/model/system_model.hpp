#pragma once
// The closed-form numbers of one paper system (label + materials): M/C (Eq. 1), tau (Eq. 5),
// V_G,phi (Eq. 2) and the classic Gurney velocity, the quantities summary.json echoes.
#include <blastgran/model/charge.hpp>
#include <blastgran/model/gurney.hpp>
#include <blastgran/model/mass_ratio.hpp>
#include <blastgran/model/scaling.hpp>
#include <blastgran/model/label.hpp>

namespace blastgran::model {

struct SystemNumbers {
  double mass_ratio = 0.0;          // M/C, Eq. 1 with the run's grain density
  double thickness_m = 0.0;         // R_out,0 - R_in,0
  double tau_s = 0.0;               // Eq. 5
  double velocity_scale_m_s = 0.0;  // varsigma = thickness / tau
  double V_G_phi_m_s = 0.0;         // Eq. 2 (alpha with rho_p in kg/m^3)
  double V_G_classic_m_s = 0.0;     // classic Gurney with the same E_G
  double t_DW_in_s = 0.0;           // R_in,0 / D: detonation reaches the inner surface (centre initiation)
  ScaledCoordinates coordinates;    // r~, t~ of this system
};

inline SystemNumbers system_numbers(const model::SystemLabel& system, double grain_density_kg_m3 = 2700.0,
                                    const ChargeParameters& charge = tnt()) {
  SystemNumbers out;
  out.mass_ratio = mass_ratio(system.dimension, system.R_in_m, system.R_out_m, system.phi0,
                              grain_density_kg_m3, charge.density_kg_m3);
  out.thickness_m = system.thickness_m();
  out.tau_s = time_scale(out.thickness_m, charge);
  out.velocity_scale_m_s = characteristic_velocity(charge);
  out.V_G_phi_m_s = modified_gurney_velocity(system.dimension, out.mass_ratio, system.phi0,
                                             grain_density_kg_m3, charge.gurney_energy_J_kg);
  out.V_G_classic_m_s = classic_gurney_velocity(system.dimension, out.mass_ratio, charge.gurney_energy_J_kg);
  require(charge.detonation_speed_m_s > 0.0, "detonation speed {} m/s must be positive",
          charge.detonation_speed_m_s);
  out.t_DW_in_s = system.R_in_m / charge.detonation_speed_m_s;
  out.coordinates = ScaledCoordinates(system.R_in_m, system.R_out_m, out.tau_s);
  return out;
}

}  // namespace blastgran::model
