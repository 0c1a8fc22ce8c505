#pragma once
// Jones-Wilkins-Lee (JWL) equation of state for detonation products, its Chapman-Jouguet
// (CJ) state and its principal (CJ) isentrope.
//
//   p(V, E) = A (1 - w/(R1 V)) exp(-R1 V) + B (1 - w/(R2 V)) exp(-R2 V) + w E / V
//
// with V = rho0/rho the relative volume and E the internal energy per unit INITIAL volume
// [J/m^3] (E = rho0 e). The paper's Eq. 3 prints "+ w E" and "V = rho/rho_exp"; both are
// typesetting slips (see shared/reference/README.md, section 2, item 4): with E per unit
// initial volume the last term is w E / V = w rho e, and V must be rho0/rho so that the
// exponentials decay on expansion.
#include <blastgran/core/error.hpp>

#include <cmath>
#include <string>

namespace blastgran::fem {

/// JWL constants (SI). E0 is the energy per unit initial volume released by the detonation.
struct JwlParameters {
  std::string name;
  double rho0_kg_m3 = 0.0;     ///< initial (unreacted) density
  double A_Pa = 0.0;           ///< first exponential coefficient
  double B_Pa = 0.0;           ///< second exponential coefficient
  double R1 = 0.0;             ///< first exponent [-]
  double R2 = 0.0;             ///< second exponent [-]
  double omega = 0.0;          ///< Grueneisen coefficient w [-]
  double E0_J_m3 = 0.0;        ///< detonation energy per unit initial volume
  double D_table_m_s = 0.0;    ///< tabulated detonation velocity (for comparison only)
  double P_cj_table_Pa = 0.0;  ///< tabulated CJ pressure (for comparison only)

  /// LLNL TNT: B. M. Dobratz and P. C. Crawford, LLNL Explosives Handbook, UCRL-52997 (1985);
  /// the same set as E. L. Lee, H. C. Hornig and J. W. Kury, UCRL-50422 (1968). Handbook units
  /// A = 3.712 Mbar, B = 0.03231 Mbar, E0 = 0.07 Mbar cc/cc (shared/reference/tnt_jwl.md).
  static JwlParameters llnl_tnt() {
    return {"TNT LLNL (Dobratz & Crawford 1985)",
            1630.0,
            371.2e9,
            3.231e9,
            4.15,
            0.95,
            0.30,
            7.0e9,
            6930.0,
            21.0e9};
  }

  void validate() const {
    require(rho0_kg_m3 > 0.0, "JWL rho0 = {} kg/m^3 must be > 0", rho0_kg_m3);
    require(A_Pa >= 0.0 && B_Pa >= 0.0, "JWL A = {} Pa and B = {} Pa must be >= 0", A_Pa, B_Pa);
    require(R1 > 0.0 && R2 > 0.0, "JWL R1 = {} and R2 = {} must be > 0", R1, R2);
    require(omega > 0.0 && omega < 1.0, "JWL omega = {} must lie in (0, 1)", omega);
    require(E0_J_m3 > 0.0, "JWL E0 = {} J/m^3 must be > 0", E0_J_m3);
  }
};

/// Chapman-Jouguet state of the products (all SI; E per unit initial volume).
struct CjState {
  double V = 0.0;  ///< relative volume rho0/rho_CJ
  double rho_kg_m3 = 0.0;
  double D_m_s = 0.0;   ///< detonation velocity
  double P_Pa = 0.0;    ///< CJ pressure
  double u_m_s = 0.0;   ///< particle velocity behind the front
  double c_m_s = 0.0;   ///< products sound speed at CJ (from the EOS)
  double E_J_m3 = 0.0;  ///< internal energy per unit initial volume
  double gamma = 0.0;   ///< rho0 D^2 / P - 1
};

/// Principal isentrope through a point (V_ref, p_ref):
///   p_s(V) = A exp(-R1 V) + B exp(-R2 V) + C V^-(1+w),
///   E_s(V) = A/R1 exp(-R1 V) + B/R2 exp(-R2 V) + C/w V^-w     (dE_s/dV = -p_s).
struct Isentrope {
  double A_Pa, B_Pa, R1, R2, omega, rho0_kg_m3;
  double C_Pa;  ///< isentrope constant

  double pressure(double V) const {
    return A_Pa * std::exp(-R1 * V) + B_Pa * std::exp(-R2 * V) + C_Pa * std::pow(V, -(1.0 + omega));
  }
  /// Internal energy per unit initial volume on the isentrope [J/m^3].
  double energy(double V) const {
    return A_Pa / R1 * std::exp(-R1 * V) + B_Pa / R2 * std::exp(-R2 * V) + C_Pa / omega * std::pow(V, -omega);
  }
  /// Sound speed along the isentrope, c^2 = -(V^2/rho0) dp_s/dV [m/s].
  double sound_speed(double V) const {
    const double dp_dV = -R1 * A_Pa * std::exp(-R1 * V) - R2 * B_Pa * std::exp(-R2 * V) -
                         (1.0 + omega) * C_Pa * std::pow(V, -(2.0 + omega));
    return std::sqrt(-V * V / rho0_kg_m3 * dp_dV);
  }
};

class Jwl {
 public:
  explicit Jwl(JwlParameters parameters = JwlParameters::llnl_tnt()) : p_(std::move(parameters)) {
    p_.validate();
  }

  const JwlParameters& parameters() const { return p_; }
  double rho0() const { return p_.rho0_kg_m3; }
  double E0() const { return p_.E0_J_m3; }

  /// The part of p that does not depend on E [Pa].
  double cold_pressure(double V) const {
    return p_.A_Pa * (1.0 - p_.omega / (p_.R1 * V)) * std::exp(-p_.R1 * V) +
           p_.B_Pa * (1.0 - p_.omega / (p_.R2 * V)) * std::exp(-p_.R2 * V);
  }

  /// p(V, E) [Pa]; V relative volume, E internal energy per unit initial volume [J/m^3].
  double pressure(double V, double E) const { return cold_pressure(V) + p_.omega * E / V; }

  /// dp/dV at constant E [Pa].
  double dp_dV(double V, double E) const {
    const double w = p_.omega;
    const double a = p_.A_Pa * std::exp(-p_.R1 * V) * (w / (p_.R1 * V * V) - p_.R1 * (1.0 - w / (p_.R1 * V)));
    const double b = p_.B_Pa * std::exp(-p_.R2 * V) * (w / (p_.R2 * V * V) - p_.R2 * (1.0 - w / (p_.R2 * V)));
    return a + b - w * E / (V * V);
  }

  /// dp/dE at constant V [-].
  double dp_dE(double V) const { return p_.omega / V; }

  /// Squared isentropic sound speed c^2 = dp/drho|_s = (V^2/rho0) (p dp/dE - dp/dV) [m^2/s^2]
  /// (dE = -p dV along an isentrope when E is per unit initial volume).
  double sound_speed_squared(double V, double E) const {
    return V * V / p_.rho0_kg_m3 * (pressure(V, E) * dp_dE(V) - dp_dV(V, E));
  }
  double sound_speed(double V, double E) const { return std::sqrt(std::max(sound_speed_squared(V, E), 0.0)); }

  /// Products Hugoniot centred on the unreacted state (V = 1, E = E0, p = 0):
  /// E - E0 = p (1 - V) / 2, solved for p with the linear-in-E JWL [Pa].
  double hugoniot_pressure(double V) const {
    return (cold_pressure(V) + p_.omega * p_.E0_J_m3 / V) / (1.0 - p_.omega * (1.0 - V) / (2.0 * V));
  }
  double hugoniot_energy(double V) const { return p_.E0_J_m3 + 0.5 * hugoniot_pressure(V) * (1.0 - V); }

  /// Detonation velocity of the Rayleigh line through (1, 0) and (V, p_H(V)) [m/s].
  double rayleigh_velocity(double V) const {
    return std::sqrt(hugoniot_pressure(V) / (p_.rho0_kg_m3 * (1.0 - V)));
  }

  /// CJ state: the point of the Hugoniot where the Rayleigh line is tangent to it, found as the
  /// sonic (Jouguet) condition c(V, E_H(V)) = D(V) - u(V) = D(V) V, which holds exactly at the
  /// tangency. Bisection on V in [0.4, 0.99] to machine precision: the flow behind the front is
  /// subsonic on the strong branch (small V) and supersonic on the weak branch.
  CjState cj_state() const {
    auto sonic_excess = [&](double V) {
      const double D = rayleigh_velocity(V);
      return sound_speed_squared(V, hugoniot_energy(V)) - D * D * V * V;
    };
    double lo = 0.4, hi = 0.99;
    double f_lo = sonic_excess(lo);
    if (!(f_lo > 0.0 && sonic_excess(hi) < 0.0))
      fail<NumericalError>("JWL '{}': no CJ point bracketed in V = [{}, {}]", p_.name, lo, hi);
    for (int iteration = 0; iteration < 200 && hi - lo > 1e-15; ++iteration) {
      const double mid = 0.5 * (lo + hi);
      const double f_mid = sonic_excess(mid);
      if (f_mid > 0.0) {
        lo = mid;
        f_lo = f_mid;
      } else {
        hi = mid;
      }
    }
    CjState cj;
    cj.V = 0.5 * (lo + hi);
    cj.rho_kg_m3 = p_.rho0_kg_m3 / cj.V;
    cj.D_m_s = rayleigh_velocity(cj.V);
    cj.P_Pa = hugoniot_pressure(cj.V);
    cj.u_m_s = cj.D_m_s * (1.0 - cj.V);
    cj.E_J_m3 = hugoniot_energy(cj.V);
    cj.c_m_s = sound_speed(cj.V, cj.E_J_m3);
    cj.gamma = p_.rho0_kg_m3 * cj.D_m_s * cj.D_m_s / cj.P_Pa - 1.0;
    return cj;
  }

  /// Isentrope through (V_ref, p_ref): C = (p_ref - A e^{-R1 V} - B e^{-R2 V}) V^{1+w}.
  Isentrope isentrope_through(double V_ref, double p_ref_Pa) const {
    const double C = (p_ref_Pa - p_.A_Pa * std::exp(-p_.R1 * V_ref) - p_.B_Pa * std::exp(-p_.R2 * V_ref)) *
                     std::pow(V_ref, 1.0 + p_.omega);
    return {p_.A_Pa, p_.B_Pa, p_.R1, p_.R2, p_.omega, p_.rho0_kg_m3, C};
  }

  /// The principal (CJ) isentrope, the one the products follow behind a steady CJ front.
  Isentrope principal_isentrope() const {
    const CjState cj = cj_state();
    return isentrope_through(cj.V, cj.P_Pa);
  }

 private:
  JwlParameters p_;
};

}  // namespace blastgran::fem
