#pragma once
// Parameters of the linear contact law (dem/contact_law.hpp), one struct read by all of its
// sub-models (dem/contact/*.hpp): stiffness convention, damping convention, friction.
#include <blastgran/core/error.hpp>

#include <cmath>

namespace blastgran::dem {

struct LinearContactParams {
  enum class Stiffness { given, from_moduli };
  enum class Damping { ratio_to_critical, per_unit_mass };
  /// How a pair's spring follows from a modulus M (Y for k_n, G for k_t) and the radii:
  ///  * Yd: each grain a spring of 2 M d_i (3D) or 2 M per unit depth (2D), the two in series:
  ///    k = 4 M r_i r_j / (r_i + r_j) (= M d for equal spheres), k = M in 2D (PFC2D's A E / L
  ///    for equal discs). The default.
  ///  * YR: half of that, k = 2 M r_i r_j / (r_i + r_j) (= M R for equal spheres: Yade's FrictPhys,
  ///    kn = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2) for one material), k = M / 2 in 2D by the same factor.
  /// The paper says only that k_n and k_t "are calculated from" Y and G (section 2).
  enum class ModulusConvention { Yd, YR };
  /// The elastic normal force (dem/contact/normal_elastic.hpp):
  ///  * hooke: F = k_n delta, the paper's linear spring. The default.
  ///  * hertz: F = k_n delta sqrt(delta / delta_ref), delta_ref = hertz_match_overlap R*
  ///    (R* = r_i r_j / (r_i + r_j)): Hertz's delta^(3/2), stiffening under load, equal to the
  ///    linear spring at delta_ref (and Hertz's sqrt(R*) for spheres with k_n from the moduli).
  ///    A sensitivity level (issue 15: can a stiffening contact let the release overtake the
  ///    blast wave?), not the paper's law.
  enum class NormalLaw { hooke, hertz };

  Stiffness stiffness = Stiffness::from_moduli;
  ModulusConvention modulus_convention = ModulusConvention::Yd;
  double k_n = 0.0;               // N/m (3D) or N/m/m (2D), when stiffness == given
  double k_t = 0.0;               // N/m, when stiffness == given
  double youngs_modulus = 78e9;   // Pa (paper: glass beads)
  double shear_modulus = 32.5e9;  // Pa
  Damping damping = Damping::ratio_to_critical;
  double damping_ratio = 0.2;  // xi, dimensionless, in [0, 1)
  double gamma_n = 0.0;        // 1/s, when damping == per_unit_mass
  double friction = 0.7;       // mu, Coulomb coefficient
  NormalLaw normal_law = NormalLaw::hooke;
  double hertz_match_overlap = 0.01;  // delta_ref / R* of the hertz law, in (0, 1]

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

  /// The pair spring [N/m; N/m per m of depth in 2D] from modulus M [Pa] by modulus_convention.
  template <int D>
  double from_modulus(double modulus_Pa, double r_i, double r_j) const {
    if constexpr (D == 3) {
      // r_i r_j first: the spring is then symmetric in i and j to the last bit, which makes the
      // law exactly antisymmetric (a halo evaluates a shared pair on both of its ranks).
      const double k = 4.0 * modulus_Pa * (r_i * r_j) / (r_i + r_j);
      return modulus_convention == ModulusConvention::Yd ? k : 0.5 * k;
    } else {
      return modulus_convention == ModulusConvention::Yd ? modulus_Pa : 0.5 * modulus_Pa;
    }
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
    require(hertz_match_overlap > 0.0 && hertz_match_overlap <= 1.0,
            "Hertz match overlap {} R* must lie in (0, 1]", hertz_match_overlap);
  }
};

}  // namespace blastgran::dem
