#pragma once
// Charge parameters used by the closed-form models. Values of the paper (TNT, section 4) and
// of the independent reference (shared/reference/README.md: P_CJ = 21 GPa, D = 6930 m/s). TNT's
// density, CJ pressure and detonation speed are those of the one TNT definition, the LLNL JWL
// set of fem/jwl.hpp.
#include <blastgran/fem/jwl.hpp>

namespace blastgran::model {

/// No defaults: take tnt() (or fill every field).
struct ChargeParameters {
  double density_kg_m3 = 0.0;         // rho_exp (paper Eq. 1)
  double cj_pressure_Pa = 0.0;        // P_CJ (Eq. 5)
  double mach_number = 0.0;           // M_exp of Eq. 5 as printed (see scaling.hpp)
  double gurney_energy_J_kg = 0.0;    // E_G (section 4)
  double detonation_speed_m_s = 0.0;  // D_CJ
};

/// TNT as used in the paper: rho 1630 kg/m^3, P_CJ 21 GPa, D 6930 m/s (LLNL), M_exp 3.22, E_G 2.8 MJ/kg.
inline ChargeParameters tnt() {
  const auto jwl = fem::JwlParameters::llnl_tnt();
  return ChargeParameters{jwl.rho0_kg_m3, jwl.P_cj_table_Pa, 3.22, 2.8e6, jwl.D_table_m_s};
}

}  // namespace blastgran::model
