#pragma once
// The grain contact law, composed of sub-models chosen at compile time (the organisation of
// LAMMPS's GRANULAR package, src/GRANULAR/gran_sub_mod_*.h, without its run-time dispatch):
//   Normal      the elastic normal force and its stiffness     (dem/contact/normal_elastic.hpp)
//   Damping     the normal dashpot                             (dem/contact/damping_viscous.hpp)
//   Tangential  the tangential spring with its Coulomb cap     (dem/contact/tangential_coulomb.hpp)
// The default, LinearSpringDashpot, is the paper's law: linear spring-dashpot normal contact with
// a linear tangential spring that keeps its history and is capped by Coulomb friction (Cundall &
// Strack 1979). Translational degrees of freedom only, so the contact velocity is v_i - v_j.
// The normal force is not clipped at zero (it may pull slightly at the end of a collision, as in
// the peers' codes); the Coulomb cap uses |F_n| including damping.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/contact/damping_viscous.hpp>
#include <blastgran/dem/contact/normal_elastic.hpp>
#include <blastgran/dem/contact/params.hpp>
#include <blastgran/dem/contact/tangential_coulomb.hpp>

#include <cmath>

namespace blastgran::dem {

/// What one contact evaluation returns besides the force.
template <int D>
struct ContactForce {
  Vec<D> force;                // on grain i, N
  double damping_power = 0.0;  // W dissipated by the normal dashpot (>= 0)
  double friction_loss = 0.0;  // J released by Coulomb slip during this step (>= 0)
};

/// The contact-law concept the engine is templated on: stiffness per pair, damping per pair,
/// and the force evaluation that updates the tangential history in place. The dashpot's
/// time-level solve below works with Normal's secant stiffness k = F_n^el / delta (k_n for a
/// linear spring), the force at the step's end.
template <int D, class Normal, class Damping, class Tangential>
class ComposedContactLaw {
 public:
  using Params = LinearContactParams;
  static constexpr bool has_history = true;

  ComposedContactLaw() = default;
  explicit ComposedContactLaw(const Params& params) : p_(params) { p_.validate(); }
  const Params& params() const { return p_; }

  double normal_stiffness(double r_i, double r_j) const {
    return Normal::template stiffness<D>(p_, r_i, r_j);
  }
  double tangential_stiffness(double r_i, double r_j) const {
    return Tangential::template stiffness<D>(p_, r_i, r_j);
  }
  double damping_coefficient(double k_n, double m_eff) const { return Damping::coefficient(p_, k_n, m_eff); }
  /// Ratio to critical damping that this law gives a pair (for stability limits).
  double damping_ratio(double k_n, double m_eff) const {
    return damping_coefficient(k_n, m_eff) / (2.0 * std::sqrt(m_eff * k_n));
  }

  /// Force on i from j. `normal` points from j to i, `overlap` > 0 [m], `v_rel` = v_i - v_j at
  /// the half step of velocity Verlet (it moves the tangential spring by exactly the step's
  /// displacement), `history` the tangential spring elongation [m] (updated), dt the step [s].
  ///
  /// The dashpot acts on the normal velocity at the force's own time level, v_n(t + dt), not on
  /// the half-step value (a dashpot lagging half a step shifts the restitution by O(dt), 1.2 %
  /// at 50 steps per contact). For the pair alone, v_n(t + dt) = v_n + (dt/2)(k delta - c_n
  /// v_n(t + dt)) / m_eff (k the secant stiffness at t + dt), solved here in closed form; with a
  /// linear spring the binary collision then reproduces e = exp(-pi xi / sqrt(1 - xi^2)) to
  /// second order in dt.
  /// `history` is a Vec<D> or the lists' StoredHistory<D> (single precision).
  template <class History>
  ContactForce<D> evaluate(const Vec<D>& normal, double overlap, const Vec<D>& v_rel, double r_i, double r_j,
                           double inv_mass_sum, History& history, double dt) const {
    // inv_mass_sum = 1/m_i + 1/m_j = 1/m_eff; written so that a contact costs one division.
    // Two fixed grains (both masses infinite, inv_mass_sum 0): no force, neither can move.
    if (inv_mass_sum <= 0.0) return {Vec<D>::Zero(), 0.0, 0.0};
    const double k = Normal::secant(p_, normal_stiffness(r_i, r_j), overlap, r_i, r_j);
    const double h = 0.5 * dt * inv_mass_sum;  // (dt/2) / m_eff [s/kg]
    const double m_eff = 1.0 / inv_mass_sum;   // kg
    const auto damping = Damping::terms(p_, k, inv_mass_sum, m_eff, dt);
    const double v_half = v_rel.dot(normal);
    const double v_n = (v_half + h * k * overlap) / (1.0 + damping.h_c);
    const double f_n = Normal::force(k, overlap) - damping.c_n * v_n;  // signed magnitude along `normal`
    ContactForce<D> out;
    // Work of the dashpot over the step: velocity Verlet applies the mean of the forces at the
    // step's two ends over the displacement dt v_half, and that mean is -c_n v_half + O(dt^2).
    out.damping_power = Damping::power(damping.c_n, v_half);
    out.force = f_n * normal;
    const double k_t = tangential_stiffness(r_i, r_j);
    if (k_t <= 0.0) return out;
    const auto tangential = Tangential::template force<D>(p_, k_t, normal, v_rel, v_half, f_n, history, dt);
    out.friction_loss = tangential.friction_loss;
    out.force += tangential.force;
    return out;
  }

  /// Tangent stiffness of the normal spring at `overlap` [N/m] (k_n for a linear spring).
  double normal_tangent_stiffness(double overlap, double r_i, double r_j) const {
    return Normal::tangent(p_, normal_stiffness(r_i, r_j), overlap, r_i, r_j);
  }
  /// Elastic energy of the normal spring at `overlap` [J; J per m in 2D].
  double normal_energy(double overlap, double r_i, double r_j) const {
    return Normal::energy(p_, normal_stiffness(r_i, r_j), overlap, r_i, r_j);
  }
  /// Elastic energy stored in a contact [J].
  double stored_energy(double overlap, const Vec<D>& history, double r_i, double r_j) const {
    return normal_energy(overlap, r_i, r_j) +
           Tangential::template energy<D>(tangential_stiffness(r_i, r_j), history);
  }

 private:
  Params p_;
};

/// The paper's law: Hooke normal spring, viscous normal dashpot, tangential spring with history
/// and a Coulomb cap. Its normal spring may be made Hertzian at run time (LinearContactParams::
/// normal_law, a sensitivity level); the default is the linear one, bit for bit.
template <int D>
using LinearSpringDashpot =
    ComposedContactLaw<D, contact::ElasticNormal, contact::ViscousDamping, contact::CoulombHistoryTangential>;

}  // namespace blastgran::dem
