#pragma once
// Tangential sub-model: a linear spring on the accumulated tangential displacement xi_t (the
// contact's history), F_t = -k_t xi_t, capped by Coulomb friction |F_t| <= mu |F_n| (Cundall &
// Strack 1979, eqs. 3-5; LAMMPS GRANULAR "linear_history"). k_t as k_n with the shear modulus G
// in place of Y (dem/contact/normal_hooke.hpp), so k_t / k_n = G / Y (0.417 for the paper's glass).
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/contact/params.hpp>

#include <cmath>

namespace blastgran::dem::contact {

struct CoulombHistoryTangential {
  template <int D>
  struct Result {
    Vec<D> force;                // on grain i [N]
    double friction_loss = 0.0;  // J released by Coulomb slip during this step (>= 0)
  };

  /// k_t of the pair [N/m; N/m per m of depth in 2D].
  template <int D>
  static double stiffness(const LinearContactParams& p, double r_i, double r_j) {
    if (p.stiffness == LinearContactParams::Stiffness::given) return p.k_t;
    return p.from_modulus<D>(p.shear_modulus, r_i, r_j);
  }

  /// Moves the spring by the step's slip (v_rel - v_n n) dt, keeps it in the current tangent plane,
  /// caps it at mu |f_n| / k_t (eq. 5: the spring is shortened to the cap, so it slides), and
  /// returns its force. `v_normal` = v_rel . n, f_n the signed normal force magnitude [N].
  /// `history` is a Vec<D> or a StoredHistory<D> (float): the new elongation is rounded to it
  /// first, and the force and the step's loss are those of the rounded spring.
  template <int D, class History>
  static Result<D> force(const LinearContactParams& p, double k_t, const Vec<D>& normal, const Vec<D>& v_rel,
                         double v_normal, double f_n, History& history, double dt) {
    const Vec<D> slip = (v_rel - v_normal * normal) * dt;
    const Vec<D> start = history.template cast<double>();
    Vec<D> xi = start + slip;
    xi -= xi.dot(normal) * normal;
    const double cap = p.friction * std::abs(f_n);
    const double f_t2 = k_t * k_t * xi.squaredNorm();
    if (f_t2 > cap * cap) xi *= cap / std::sqrt(f_t2);
    history = xi.template cast<typename History::Scalar>();
    xi = history.template cast<double>();
    // Energy lost in the step: work done on the spring over the slip (trapezoidal in the
    // elongation) minus the change of its stored energy; exactly 0 while it sticks (up to the
    // rounding to the stored precision, which it books).
    const double loss = 0.5 * k_t * ((start + xi).dot(slip) - (xi.squaredNorm() - start.squaredNorm()));
    return {-k_t * xi, loss};
  }

  /// Stored energy k_t |xi_t|^2 / 2 [J; J per m in 2D].
  template <int D>
  static double energy(double k_t, const Vec<D>& history) {
    return 0.5 * k_t * history.squaredNorm();
  }
};

}  // namespace blastgran::dem::contact
