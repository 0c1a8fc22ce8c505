#pragma once
// Normal sub-model read at run time (LinearContactParams::normal_law), so that one engine type
// serves both, as the damping convention does:
//  * hooke: the linear spring of normal_hooke.hpp, F = k_n delta. The paper's law, the default.
//  * hertz: F = k_n delta sqrt(delta / delta_ref) with delta_ref = f R*, f = hertz_match_overlap,
//    R* = r_i r_j / (r_i + r_j). For spheres with k_n from the moduli (k_n ∝ R*, Yd or YR) that
//    is Hertz's F ∝ sqrt(R*) delta^(3/2) (Johnson, Contact Mechanics, 1985, eq. 4.22); with a
//    given k_n, or for discs (k_n = Y), F ∝ delta^(3/2) / sqrt(R*). The spring is matched to the
//    linear one at delta_ref instead of being set by the elastic moduli: Hertz's own spring for
//    glass (E* = Y / (2 (1 - nu^2)), nu = Y / 2G - 1 = 0.2) is 40 (tangent) to 60 (secant) times
//    softer at 1 % of R* than the paper's k_n = Y d. For discs a real line contact is nearly
//    linear; there the law is a stiffening model, no more.
// The law works with the secant stiffness k = F / delta: the force is k delta, the dashpot
// c = 2 xi sqrt(m_eff k) (for hertz a Tsuji-like delta^(1/4) growth), the stored energy
// k delta^2 / 2 (hooke) or 2 k delta^2 / 5 (hertz: the integral of k_n delta^(3/2) / sqrt(delta_ref)).
// The time step is set from k_n; its stability check takes the tangent stiffness 1.5 k at the
// engine's overlap limit (dem::Engine::stiffest_pair), which a small f or a large step fails.
#include <blastgran/dem/contact/normal_hooke.hpp>
#include <blastgran/dem/contact/params.hpp>

#include <cmath>

namespace blastgran::dem::contact {

struct ElasticNormal {
  /// k_n of the pair [N/m; N/m per m of depth in 2D]: the linear spring, or hertz's at delta_ref.
  template <int D>
  static double stiffness(const LinearContactParams& p, double r_i, double r_j) {
    return HookeNormal::stiffness<D>(p, r_i, r_j);
  }
  /// Secant stiffness F / delta at overlap delta [m]: k_n itself for hooke (bit for bit).
  static double secant(const LinearContactParams& p, double k_n, double overlap_m, double r_i, double r_j) {
    if (p.normal_law == LinearContactParams::NormalLaw::hooke) return k_n;
    const double reference_m = p.hertz_match_overlap * (r_i * r_j / (r_i + r_j));
    return k_n * std::sqrt(overlap_m / reference_m);
  }
  /// Tangent stiffness dF / d delta at overlap delta: k_n for hooke, 1.5 x the secant for hertz.
  static double tangent(const LinearContactParams& p, double k_n, double overlap_m, double r_i, double r_j) {
    if (p.normal_law == LinearContactParams::NormalLaw::hooke) return k_n;
    return 1.5 * secant(p, k_n, overlap_m, r_i, r_j);
  }
  /// Elastic normal force k delta [N], k the secant stiffness, signed along n (positive: repulsive).
  static double force(double k_secant, double overlap_m) { return k_secant * overlap_m; }
  /// Stored energy [J; J per m in 2D] at overlap delta.
  static double energy(const LinearContactParams& p, double k_n, double overlap_m, double r_i, double r_j) {
    if (p.normal_law == LinearContactParams::NormalLaw::hooke) return HookeNormal::energy(k_n, overlap_m);
    return 0.4 * secant(p, k_n, overlap_m, r_i, r_j) * overlap_m * overlap_m;
  }
};

}  // namespace blastgran::dem::contact
