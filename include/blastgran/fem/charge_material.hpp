#pragma once
// The charge material shared by the 1D radial charge and the 2D/3D mesh solver: JWL products,
// the unreacted solid ahead of the front, programmed burn, and von Neumann-Richtmyer artificial
// bulk viscosity with the stable time step that goes with it. Kernels are stateless functions
// of one zone (element), so both solvers use the same physics line for line.
#include <blastgran/core/error.hpp>
#include <blastgran/fem/jwl.hpp>
#include <blastgran/fem/solid_strength.hpp>

#include <algorithm>
#include <cmath>

namespace blastgran::fem {

/// Unreacted explosive ahead of the detonation front: a linear elastic bulk response
/// p = K (1 - V) and, in the 2D/3D mesh solver, optional Mohr-Coulomb ideal elastic-plastic
/// deviatoric strength (fem/solid_strength.hpp; off by default because the paper's solid
/// parameters are not available; the 1D radial charge is bulk-only). The solid ahead of a CJ front
/// is at rest and unloaded, so only its bulk stiffness (which keeps smeared-front zones from
/// collapsing) enters the verification problems. The strength of a zone is scaled by (1 - F) and
/// vanishes when it has burnt.
struct UnreactedSolid {
  /// Bulk sound speed of cast TNT. 2.4 km/s is the order of the Us-up intercept of cast TNT
  /// (LASL Shock Hugoniot Data, Marsh 1980; value quoted from memory, not verified). Only the
  /// few zones inside the smeared front feel it.
  double bulk_sound_speed_m_s = 2400.0;
  MohrCoulombStrength strength{};

  double bulk_modulus_Pa(double rho0_kg_m3) const {
    return rho0_kg_m3 * bulk_sound_speed_m_s * bulk_sound_speed_m_s;
  }
};

/// Programmed burn (M. L. Wilkins, "Calculation of elastic-plastic flow", UCRL-7322, 1963;
/// also "Computer Simulation of Dynamic Phenomena", Springer 1999, ch. 5): a zone is lit at
/// t_b = (distance of its centre from the detonation point) / D and its burn fraction is
///   F = max(F1, F2),  F1 = (t - t_b) D / (burn_width l0),  F2 = (1 - V) / (1 - V_CJ),
/// clamped to [0, 1] and never decreasing. l0 is the zone's initial size along the front, so the
/// front spreads over about `burn_width_zones` zones (Wilkins uses 1.5).
struct BurnParameters {
  double burn_width_zones = 1.5;  ///< width of the F1 ramp in zones [-]
  bool beta_burn = true;          ///< use the compression term F2 as well

  void validate() const {
    require(burn_width_zones > 0.0 && burn_width_zones <= 20.0, "burn width = {} zones must lie in (0, 20]",
            burn_width_zones);
  }
};

/// Artificial bulk viscosity (J. von Neumann and R. D. Richtmyer, J. Appl. Phys. 21, 232 (1950),
/// quadratic term; linear term after Landshoff 1955) in the form
///   q = rho l |e| (quadratic^2 l |e| + linear c)   for e = (dVol/dt)/Vol < 0, else q = 0,
/// with l the zone length and c the sound speed. Defaults quadratic = 1.5, linear = 0.06 are the
/// LS-DYNA *CONTROL_BULK_VISCOSITY defaults (Q1 = 1.5, Q2 = 0.06).
struct ViscosityParameters {
  double quadratic = 1.5;  ///< Q1 [-]
  double linear = 0.06;    ///< Q2 [-]

  void validate() const {
    require(quadratic >= 0.0 && quadratic <= 10.0, "quadratic viscosity = {} must lie in [0, 10]", quadratic);
    require(linear >= 0.0 && linear <= 10.0, "linear viscosity = {} must lie in [0, 10]", linear);
  }
};

/// Per-zone thermodynamic result of one EOS evaluation.
struct ZoneState {
  double pressure_Pa = 0.0;
  double sound_speed_m_s = 0.0;
};

/// JWL products + unreacted solid + programmed burn.
class ChargeMaterial {
 public:
  explicit ChargeMaterial(const JwlParameters& jwl = JwlParameters::llnl_tnt(), UnreactedSolid solid = {},
                          BurnParameters burn = {})
      : jwl_(jwl), cj_(jwl_.cj_state()), solid_(solid), burn_(burn) {
    burn_.validate();
    require(solid_.bulk_sound_speed_m_s > 0.0, "unreacted bulk sound speed = {} m/s must be > 0",
            solid_.bulk_sound_speed_m_s);
    solid_.strength.validate();
    bulk_modulus_Pa_ = solid_.bulk_modulus_Pa(jwl_.rho0());
  }

  const Jwl& jwl() const { return jwl_; }
  const CjState& cj() const { return cj_; }
  const BurnParameters& burn() const { return burn_; }
  const UnreactedSolid& solid() const { return solid_; }
  /// Pressure of the unreacted solid alone, K (1 - V) [Pa].
  double solid_pressure(double V) const { return bulk_modulus_Pa_ * (1.0 - V); }
  /// Detonation velocity used by the programmed burn: the library's own CJ velocity [m/s].
  double detonation_velocity() const { return cj_.D_m_s; }
  double rho0() const { return jwl_.rho0(); }

  /// Burn fraction update (monotone). `time_since_lighting` = t - t_b [s], `l0` initial zone size [m].
  double burn_fraction(double previous, double time_since_lighting_s, double l0_m, double V) const {
    double f = previous;
    if (time_since_lighting_s > 0.0)
      f = std::max(f, time_since_lighting_s * cj_.D_m_s / (burn_.burn_width_zones * l0_m));
    if (burn_.beta_burn) f = std::max(f, (1.0 - V) / (1.0 - cj_.V));
    return std::clamp(f, 0.0, 1.0);
  }

  /// Speed that limits the time step of a zone: its sound speed, and for a zone that is not yet
  /// fully burnt also the detonation velocity, so that the burn ramp (1.5 zones / D) spans more
  /// than one step and a zone cannot jump from solid to CJ pressure within one cycle.
  double signal_speed(double sound_speed_m_s, double F) const {
    return F < 1.0 ? std::max(sound_speed_m_s, cj_.D_m_s) : sound_speed_m_s;
  }

  /// p = F p_JWL(V, E) + (1 - F) K (1 - V); c^2 mixed the same way.
  ZoneState state(double V, double E_J_m3, double F) const {
    ZoneState s;
    const double c2_solid = bulk_modulus_Pa_ * V * V / jwl_.rho0();  // dp/drho of K(1 - rho0/rho)
    if (F <= 0.0) {
      s.pressure_Pa = bulk_modulus_Pa_ * (1.0 - V);
      s.sound_speed_m_s = std::sqrt(c2_solid);
      return s;
    }
    const double p_gas = jwl_.pressure(V, E_J_m3);
    const double c2_gas = std::max(jwl_.sound_speed_squared(V, E_J_m3), 0.0);
    if (F >= 1.0) {
      s.pressure_Pa = p_gas;
      s.sound_speed_m_s = std::sqrt(c2_gas);
      return s;
    }
    s.pressure_Pa = F * p_gas + (1.0 - F) * bulk_modulus_Pa_ * (1.0 - V);
    s.sound_speed_m_s = std::sqrt(F * c2_gas + (1.0 - F) * c2_solid);
    return s;
  }

 private:
  Jwl jwl_;
  CjState cj_;
  UnreactedSolid solid_;
  BurnParameters burn_;
  double bulk_modulus_Pa_ = 0.0;
};

/// Artificial viscosity q [Pa] for a zone of density rho, length l, sound speed c and
/// volumetric strain rate e = (dVol/dt)/Vol [1/s].
inline double artificial_viscosity(const ViscosityParameters& v, double rho, double l, double c, double e) {
  if (e >= 0.0) return 0.0;
  const double a = -e * l;  // compression speed across the zone [m/s]
  return rho * a * (v.quadratic * v.quadratic * a + v.linear * c);
}

/// Largest stable step of a zone (CFL = 1), including the viscous signal speed
/// (LS-DYNA theory manual form): dt = l / (Q + sqrt(Q^2 + c^2)), Q = linear c + quadratic^2 l |e|
/// in compression, Q = 0 in expansion.
inline double zone_stable_time_step(const ViscosityParameters& v, double l, double c, double e) {
  const double Q = e < 0.0 ? v.linear * c + v.quadratic * v.quadratic * l * (-e) : 0.0;
  return l / (Q + std::sqrt(Q * Q + c * c));
}

}  // namespace blastgran::fem
