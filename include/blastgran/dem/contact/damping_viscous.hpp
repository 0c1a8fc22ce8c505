#pragma once
// Damping sub-model: a normal dashpot F_n^d = -c_n v_n (Cundall & Strack 1979, eq. 2) with
//  * c_n = 2 xi sqrt(m_eff k_n), xi the ratio to critical damping of the pair, so that the
//    restitution coefficient is e = exp(-pi xi / sqrt(1 - xi^2)) for every pair
//    (LAMMPS GRANULAR "viscoelastic"-like per-pair ratio), or
//  * c_n = gamma_n m_eff with a fixed gamma_n [1/s] (LAMMPS "mass_velocity", gran/hooke/history;
//    LIGGGHTS hooke/stiffness), the convention of the peers' benchmark.
// The convention is LinearContactParams::damping (read at run time: one engine type serves both).
#include <blastgran/dem/contact/params.hpp>

#include <cmath>

namespace blastgran::dem::contact {

struct ViscousDamping {
  /// What the law's time-level solve needs: c_n [N s/m] and h_c = (dt/2) c_n / m_eff.
  struct Terms {
    double c_n, h_c;
  };
  /// inv_mass_sum = 1/m_eff [1/kg], m_eff its inverse (passed both: one division per contact).
  static Terms terms(const LinearContactParams& p, double k_n, double inv_mass_sum, double m_eff, double dt) {
    if (p.damping == LinearContactParams::Damping::per_unit_mass)
      return {p.gamma_n * m_eff, 0.5 * dt * p.gamma_n};
    const double root = std::sqrt(k_n * inv_mass_sum);  // omega0 = sqrt(k_n / m_eff), 1/s
    return {2.0 * p.damping_ratio * root * m_eff, dt * p.damping_ratio * root};
  }
  /// c_n [N s/m] (for stability limits; rounded differently from terms(), never mixed with it).
  static double coefficient(const LinearContactParams& p, double k_n, double m_eff) {
    if (p.damping == LinearContactParams::Damping::per_unit_mass) return p.gamma_n * m_eff;
    return 2.0 * p.damping_ratio * std::sqrt(m_eff * k_n);
  }
  /// Dissipated power c_n v^2 [W] at the relative normal velocity v [m/s].
  static double power(double c_n, double v_m_s) { return c_n * v_m_s * v_m_s; }
};

}  // namespace blastgran::dem::contact
