#pragma once
// Charge parameters used by the closed-form models. Values of the paper (TNT, section 4) and
// of the independent reference (shared/reference/README.md: P_CJ = 21 GPa, D = 6930 m/s).
namespace blastgran::model {

struct ChargeParameters {
  double density_kg_m3 = 1630.0;         // rho_exp, TNT (paper Eq. 1)
  double cj_pressure_Pa = 21.0e9;        // P_CJ (Eq. 5; reference README: 21 GPa)
  double mach_number = 3.22;             // M_exp of Eq. 5 as printed (see scaling.hpp)
  double gurney_energy_J_kg = 2.8e6;     // E_G (section 4)
  double detonation_speed_m_s = 6930.0;  // D_CJ (tabulated LLNL TNT)
};

/// TNT as used in the paper.
inline ChargeParameters tnt() {
  return ChargeParameters{};
}

}  // namespace blastgran::model
