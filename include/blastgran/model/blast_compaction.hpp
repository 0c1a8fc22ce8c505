#pragma once
// Blast compaction model (paper section 6, Eqs. 18-28; time marching of Appendix III, Eqs. 38-46),
// generalised from the printed cylinder (j = 1) to the sphere (j = 2), j = D - 1.
//
// A compacted band R_in < R < R_BW (solid fraction phi_comp, incompressible) is pushed by the gas
// overpressure P_in on the inner surface and accretes grains (phi0, at rest) at the BW.
//   mass in the band:  u(R) = V_in (R_in/R)^j                                     (Eq. 18)
//   acceleration:      Du/Dt = dV_in/dt (R_in/R)^j + j V_in^2 R_in^(j-1)/R^j
//                              - j V_in^2 R_in^(2j)/R^(2j+1)                       (Eq. 19)
//   at the BW (Eq. 21, fixed: the middle term is V_in^2/R_BW, not V_in^2/R_BW^2, for j = 1)
//   mass jump (Eq. 22): u(R_BW) = V_BW (1 - phi0/phi_comp)
//   momentum (Eq. 23) with the linear gas-pressure gradient (Eq. 24) plus the Darcy drag (Eq. 25):
//   the two body forces add up to the mixture force  P_in (R_BW^(j+1) - R_in^(j+1)) / ((j+1) L),
//   L = R_BW - R_in, per unit angle (j = 1) or solid angle (j = 2). Integrating gives
//     dV_in/dt L + V_in^2 [ j L/R_in - 1 + (R_in/R_BW)^j phi_comp/(phi_comp - phi0) ]
//       = P_in / (rho_p phi_comp) (R_BW^(j+1) - R_in^(j+1)) / ((j+1) L R_in^j),
//   which for j = 1 is exactly the printed Eq. 26 (Eq. 44 as printed has lost the fraction bar
//   in phi_comp/(phi_comp - phi0)).
// Initial state (Eqs. 38-41). With R_BW = R_in the bracket must balance the right-hand side:
//   V_in,0^2 = P (phi_comp - phi0)/(rho_p phi_comp phi0),   V_BW,0 = V_in,0 phi_comp/(phi_comp - phi0),
// i.e. the planar shock Hugoniot P = rho_p phi0 V_BW u. The printed Eq. 40 is this V_BW,0 (not
// V_in,0) and the printed Eq. 41 does not follow from Eq. 26.
// Eq. 45 integrates dV_in/dt (printed with V). We use classical RK4 instead of the explicit
// Euler of Eqs. 42-46.
// Dynamic pressure at the BW (Eqs. 27-28, as printed): P_d,BW = rho_p phi_comp V_BW u(R_BW). The
// momentum jump across the front would use the upstream density, rho_p phi0 V_BW u(R_BW)
// (README item 6); both are returned.
#include <blastgran/core/error.hpp>

#include <cmath>
#include <functional>
#include <vector>

namespace blastgran::model {

struct BlastCompactionInput {
  int dimension = 2;      // 2: cylinder (j = 1), 3: sphere (j = 2)
  double R_in0_m = 0.0;   // initial inner radius
  double R_out0_m = 0.0;  // the model stops when the BW reaches it
  double phi0 = 0.0;      // initial solid fraction
  double phi_comp = 0.0;  // band-average solid fraction behind the BW
  double grain_density_kg_m3 = 2700.0;
  /// Overpressure P_in - P_0 [Pa] on the inner surface as a function of (t [s], R_in [m]); the
  /// paper imposes simulation-derived P_in(R_in) curves.
  std::function<double(double, double)> inner_overpressure_Pa;
  double time_step_s = 1e-9;
  double max_time_s = 1e-3;  // safety stop
};

struct BlastCompactionSample {
  double t_s = 0.0;
  double R_in_m = 0.0;
  double R_BW_m = 0.0;
  double V_in_m_s = 0.0;
  double V_BW_m_s = 0.0;
  double u_BW_m_s = 0.0;              // grain velocity just behind the BW (Eq. 20)
  double P_d_BW_Pa = 0.0;             // Eq. 27/28 as printed (phi_comp)
  double shock_stress_jump_Pa = 0.0;  // rho_p phi0 V_BW u_BW (momentum jump)
  double momentum = 0.0;              // rho_p phi_comp int u R^j dR [kg/s per rad or sr]
  double impulse = 0.0;               // time integral of the driving force, same units
};

/// Initial inner-surface velocity [m/s] (corrected Eq. 40).
inline double initial_inner_velocity(double overpressure_Pa, double phi0, double phi_comp,
                                     double grain_density_kg_m3) {
  require(phi0 > 0.0 && phi_comp > phi0 && phi_comp < 1.0,
          "blast compaction: need 0 < phi0 ({}) < phi_comp ({}) < 1", phi0, phi_comp);
  require(overpressure_Pa >= 0.0 && grain_density_kg_m3 > 0.0,
          "blast compaction: overpressure {} Pa must be >= 0 and grain density {} kg/m^3 > 0",
          overpressure_Pa, grain_density_kg_m3);
  return std::sqrt(overpressure_Pa * (phi_comp - phi0) / (grain_density_kg_m3 * phi_comp * phi0));
}

/// Initial BW velocity [m/s] (corrected Eq. 41; equals the printed Eq. 40).
inline double initial_blast_wave_velocity(double overpressure_Pa, double phi0, double phi_comp,
                                          double grain_density_kg_m3) {
  return initial_inner_velocity(overpressure_Pa, phi0, phi_comp, grain_density_kg_m3) * phi_comp /
         (phi_comp - phi0);
}

namespace detail {

struct CompactionState {
  double R_in, R_BW, V_in, impulse;
};

struct CompactionRates {
  double dR_in, dR_BW, dV_in, force;
};

inline CompactionRates compaction_rates(const BlastCompactionInput& in, double t, const CompactionState& s) {
  const int j = in.dimension - 1;
  const double ratio = std::pow(s.R_in / s.R_BW, j);  // (R_in/R_BW)^j
  const double jump = in.phi_comp / (in.phi_comp - in.phi0);
  const double V_BW = s.V_in * ratio * jump;  // Eq. 22 generalised
  const double P = in.inner_overpressure_Pa(t, s.R_in);
  const double L = s.R_BW - s.R_in;
  const double rho_c = in.grain_density_kg_m3 * in.phi_comp;
  double force = P * std::pow(s.R_in, j);  // limit L -> 0 of the mixture force
  double dV = 0.0;                         // Eq. 39 at the singular start
  if (L > 1e-12 * s.R_in) {
    force = P * (std::pow(s.R_BW, j + 1) - std::pow(s.R_in, j + 1)) / ((j + 1) * L);
    const double bracket = j * L / s.R_in - 1.0 + ratio * jump;
    dV = (force / (rho_c * std::pow(s.R_in, j)) - s.V_in * s.V_in * bracket) / L;
  }
  return {s.V_in, V_BW, dV, force};
}

}  // namespace detail

/// Integrates the model from the BW's start at R_in,0 until the BW reaches R_out,0 (or
/// max_time_s); returns one sample per step, the first at t = 0.
inline std::vector<BlastCompactionSample> solve_blast_compaction(const BlastCompactionInput& in) {
  require(in.dimension == 2 || in.dimension == 3, "blast compaction: dimension {} must be 2 or 3",
          in.dimension);
  require(in.R_in0_m > 0.0 && in.R_out0_m > in.R_in0_m,
          "blast compaction: need 0 < R_in0 ({} m) < R_out0 ({} m)", in.R_in0_m, in.R_out0_m);
  require(static_cast<bool>(in.inner_overpressure_Pa),
          "blast compaction: the inner overpressure P_in(t, R_in) is not set");
  require(in.time_step_s > 0.0 && in.max_time_s > 0.0,
          "blast compaction: time step {} s and end {} s must be positive", in.time_step_s, in.max_time_s);
  const int j = in.dimension - 1;
  const double P0 = in.inner_overpressure_Pa(0.0, in.R_in0_m);
  detail::CompactionState s{in.R_in0_m, in.R_in0_m,
                            initial_inner_velocity(P0, in.phi0, in.phi_comp, in.grain_density_kg_m3), 0.0};

  auto sample = [&](double t) {
    BlastCompactionSample out;
    const auto rates = detail::compaction_rates(in, t, s);
    out.t_s = t;
    out.R_in_m = s.R_in;
    out.R_BW_m = s.R_BW;
    out.V_in_m_s = s.V_in;
    out.V_BW_m_s = rates.dR_BW;
    out.u_BW_m_s = s.V_in * std::pow(s.R_in / s.R_BW, j);
    out.P_d_BW_Pa = in.grain_density_kg_m3 * in.phi_comp * out.V_BW_m_s * out.u_BW_m_s;
    out.shock_stress_jump_Pa = in.grain_density_kg_m3 * in.phi0 * out.V_BW_m_s * out.u_BW_m_s;
    // int_{R_in}^{R_BW} u R^j dR = V_in R_in^j (R_BW - R_in)
    out.momentum = in.grain_density_kg_m3 * in.phi_comp * s.V_in * std::pow(s.R_in, j) * (s.R_BW - s.R_in);
    out.impulse = s.impulse;
    return out;
  };

  std::vector<BlastCompactionSample> history{sample(0.0)};
  const double h = in.time_step_s;
  double t = 0.0;
  auto advance = [](const detail::CompactionState& a, const detail::CompactionRates& k, double dt) {
    return detail::CompactionState{a.R_in + dt * k.dR_in, a.R_BW + dt * k.dR_BW, a.V_in + dt * k.dV_in,
                                   a.impulse + dt * k.force};
  };
  while (s.R_BW < in.R_out0_m && t < in.max_time_s) {
    const auto k1 = detail::compaction_rates(in, t, s);
    const auto k2 = detail::compaction_rates(in, t + 0.5 * h, advance(s, k1, 0.5 * h));
    const auto k3 = detail::compaction_rates(in, t + 0.5 * h, advance(s, k2, 0.5 * h));
    const auto k4 = detail::compaction_rates(in, t + h, advance(s, k3, h));
    s.R_in += h / 6.0 * (k1.dR_in + 2.0 * k2.dR_in + 2.0 * k3.dR_in + k4.dR_in);
    s.R_BW += h / 6.0 * (k1.dR_BW + 2.0 * k2.dR_BW + 2.0 * k3.dR_BW + k4.dR_BW);
    s.V_in += h / 6.0 * (k1.dV_in + 2.0 * k2.dV_in + 2.0 * k3.dV_in + k4.dV_in);
    s.impulse += h / 6.0 * (k1.force + 2.0 * k2.force + 2.0 * k3.force + k4.force);
    t += h;
    if (!std::isfinite(s.V_in) || !std::isfinite(s.R_BW))
      fail<NumericalError>(
          "blast compaction: state became non-finite at t = {} s (time step {} s too large?)", t, h);
    history.push_back(sample(t));
  }
  return history;
}

}  // namespace blastgran::model
