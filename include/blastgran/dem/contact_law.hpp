#pragma once
// Linear spring-dashpot normal contact with a linear tangential spring that keeps its
// history and is capped by Coulomb friction (Cundall & Strack 1979). Translational degrees
// of freedom only, so the contact velocity is v_i - v_j.
//
// Stiffness conventions (one place, used everywhere):
//  * Given k_n, k_t directly [N/m] (3D) or [N/m per metre of depth] (2D).
//  * From moduli Y, G: each grain is a spring of stiffness 2 Y d_i (3D) or 2 Y (2D, per unit
//    depth, PFC2D's "A E / L" with A = 2 r t and L = 2 r), the pair is the two in series:
//      3D: k_n = 4 Y r_i r_j / (r_i + r_j)   (= Y d for equal grains)
//      2D: k_n = Y                            (per metre of depth, independent of size)
//    and k_t the same with G in place of Y, so k_t / k_n = G / Y (0.417 for the paper's glass).
//    See ../shared/reference/dem_timestep.md for the contact times this implies.
// Damping: the normal dashpot force is -c_n v_n with either
//  * c_n = 2 xi sqrt(m_eff k_n), xi the ratio to critical damping of the pair, so that the
//    restitution coefficient is e = exp(-pi xi / sqrt(1 - xi^2)) for every pair, or
//  * c_n = gamma_n m_eff with a fixed gamma_n [1/s] (LAMMPS gran/hooke/history, LIGGGHTS
//    hooke/stiffness), the convention of the peers' benchmark.
// The normal force is not clipped at zero (it may pull slightly at the end of a collision,
// as in the peers' codes); the Coulomb cap uses |F_n| including damping.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>

#include <cmath>

namespace blastgran::dem {

struct LinearContactParams {
  enum class Stiffness { given, from_moduli };
  enum class Damping { ratio_to_critical, per_unit_mass };

  Stiffness stiffness = Stiffness::from_moduli;
  double k_n = 0.0;               // N/m (3D) or N/m/m (2D), when stiffness == given
  double k_t = 0.0;               // N/m, when stiffness == given
  double youngs_modulus = 78e9;   // Pa (paper: glass beads)
  double shear_modulus = 32.5e9;  // Pa
  Damping damping = Damping::ratio_to_critical;
  double damping_ratio = 0.2;  // xi, dimensionless, in [0, 1)
  double gamma_n = 0.0;        // 1/s, when damping == per_unit_mass
  double friction = 0.7;       // mu, Coulomb coefficient

  /// The law of the peer benchmark problems (shared/peers/dem/PROBLEMS.md section 3), on which
  /// LAMMPS and LIGGGHTS were timed: k_n = 2e7 N/m, k_t = 0.417 k_n, damping per unit effective
  /// mass gamma_n = 5.216e6 1/s (ratio 0.2 for two mean grains), mu = 0.7.
  static LinearContactParams peer_benchmark() {
    LinearContactParams p;
    p.stiffness = Stiffness::given;
    p.k_n = 2.0e7;
    p.k_t = 8.34e6;
    p.damping = Damping::per_unit_mass;
    p.gamma_n = 5.216e6;
    p.friction = 0.7;
    return p;
  }

  void validate() const {
    if (stiffness == Stiffness::given) {
      require(k_n > 0.0 && std::isfinite(k_n), "contact k_n = {} N/m must be positive", k_n);
      require(k_t >= 0.0 && std::isfinite(k_t), "contact k_t = {} N/m must be >= 0", k_t);
    } else {
      require(youngs_modulus > 0.0, "Young's modulus Y = {} Pa must be positive", youngs_modulus);
      require(shear_modulus >= 0.0, "shear modulus G = {} Pa must be >= 0", shear_modulus);
    }
    if (damping == Damping::ratio_to_critical)
      require(damping_ratio >= 0.0 && damping_ratio < 1.0, "damping ratio xi = {} must lie in [0, 1)",
              damping_ratio);
    else
      require(gamma_n >= 0.0, "damping gamma_n = {} 1/s must be >= 0", gamma_n);
    require(friction >= 0.0 && std::isfinite(friction), "friction coefficient mu = {} must be >= 0",
            friction);
  }
};

/// What one contact evaluation returns besides the force.
template <int D>
struct ContactForce {
  Vec<D> force;                // on grain i, N
  double damping_power = 0.0;  // W dissipated by the normal dashpot (>= 0)
  double friction_loss = 0.0;  // J released by Coulomb slip during this step (>= 0)
};

/// The contact-law concept the engine is templated on: stiffness per pair, damping per pair,
/// and the force evaluation that updates the tangential history in place.
template <int D>
class LinearSpringDashpot {
 public:
  using Params = LinearContactParams;
  static constexpr bool has_history = true;

  LinearSpringDashpot() = default;
  explicit LinearSpringDashpot(const Params& params) : p_(params) { p_.validate(); }
  const Params& params() const { return p_; }

  double normal_stiffness(double r_i, double r_j) const {
    if (p_.stiffness == Params::Stiffness::given) return p_.k_n;
    if constexpr (D == 3)
      return 4.0 * p_.youngs_modulus * r_i * r_j / (r_i + r_j);
    else
      return p_.youngs_modulus;
  }
  double tangential_stiffness(double r_i, double r_j) const {
    if (p_.stiffness == Params::Stiffness::given) return p_.k_t;
    if constexpr (D == 3)
      return 4.0 * p_.shear_modulus * r_i * r_j / (r_i + r_j);
    else
      return p_.shear_modulus;
  }
  double damping_coefficient(double k_n, double m_eff) const {
    if (p_.damping == Params::Damping::per_unit_mass) return p_.gamma_n * m_eff;
    return 2.0 * p_.damping_ratio * std::sqrt(m_eff * k_n);
  }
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
  /// at 50 steps per contact). For the pair alone, v_n(t + dt) = v_n + (dt/2)(k_n delta - c_n
  /// v_n(t + dt)) / m_eff, solved here in closed form; the binary collision then reproduces
  /// e = exp(-pi xi / sqrt(1 - xi^2)) to second order in dt.
  ContactForce<D> evaluate(const Vec<D>& normal, double overlap, const Vec<D>& v_rel, double r_i, double r_j,
                           double inv_mass_sum, Vec<D>& history, double dt) const {
    // inv_mass_sum = 1/m_i + 1/m_j = 1/m_eff; written so that a contact costs one division.
    // Two fixed grains (both masses infinite, inv_mass_sum 0): no force, neither can move.
    if (inv_mass_sum <= 0.0) return {Vec<D>::Zero(), 0.0, 0.0};
    const double k_n = normal_stiffness(r_i, r_j);
    const double h = 0.5 * dt * inv_mass_sum;  // (dt/2) / m_eff [s/kg]
    const double m_eff = 1.0 / inv_mass_sum;   // kg
    double c_n, h_c;                           // N s/m, and (dt/2) c_n / m_eff
    if (p_.damping == Params::Damping::per_unit_mass) {
      c_n = p_.gamma_n * m_eff;
      h_c = 0.5 * dt * p_.gamma_n;
    } else {
      const double root = std::sqrt(k_n * inv_mass_sum);  // omega0 = sqrt(k_n / m_eff), 1/s
      c_n = 2.0 * p_.damping_ratio * root * m_eff;
      h_c = dt * p_.damping_ratio * root;
    }
    const double v_half = v_rel.dot(normal);
    const double v_n = (v_half + h * k_n * overlap) / (1.0 + h_c);
    const double f_n = k_n * overlap - c_n * v_n;  // signed magnitude along `normal`
    ContactForce<D> out;
    // Work of the dashpot over the step: velocity Verlet applies the mean of the forces at the
    // step's two ends over the displacement dt v_half, and that mean is -c_n v_half + O(dt^2).
    out.damping_power = c_n * v_half * v_half;
    out.force = f_n * normal;
    const double k_t = tangential_stiffness(r_i, r_j);
    if (k_t <= 0.0) return out;
    // Tangential spring: accumulate the step's slip, keep it in the current tangent plane.
    const Vec<D> slip = (v_rel - v_half * normal) * dt;
    const Vec<D> start = history;
    history += slip;
    history -= history.dot(normal) * normal;
    Vec<D> f_t = -k_t * history;
    const double cap = p_.friction * std::abs(f_n);
    const double f_t2 = f_t.squaredNorm();
    if (f_t2 > cap * cap) {
      const double scale = cap / std::sqrt(f_t2);
      f_t *= scale;
      history *= scale;
    }
    // Energy lost in the step: work done on the spring over the slip (trapezoidal in the
    // elongation) minus the change of its stored energy; exactly 0 while it sticks.
    out.friction_loss =
        0.5 * k_t * ((start + history).dot(slip) - (history.squaredNorm() - start.squaredNorm()));
    out.force += f_t;
    return out;
  }

  /// Elastic energy stored in a contact [J].
  double stored_energy(double overlap, const Vec<D>& history, double r_i, double r_j) const {
    return 0.5 * normal_stiffness(r_i, r_j) * overlap * overlap +
           0.5 * tangential_stiffness(r_i, r_j) * history.squaredNorm();
  }

 private:
  Params p_;
};

}  // namespace blastgran::dem
