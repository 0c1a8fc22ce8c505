#pragma once
// Normal sub-model: a linear (Hooke) spring, F_n^el = k_n delta along n (Cundall & Strack 1979,
// eq. 1; LAMMPS GRANULAR "hooke"), stored energy k_n delta^2 / 2.
//
// Stiffness conventions (LinearContactParams::stiffness):
//  * given: k_n [N/m] (3D) or [N/m per metre of depth] (2D);
//  * from moduli: each grain is a spring of stiffness 2 Y d_i (3D) or 2 Y (2D, per unit depth,
//    PFC2D's "A E / L" with A = 2 r t and L = 2 r), the pair is the two in series:
//      3D: k_n = 4 Y r_i r_j / (r_i + r_j)   (= Y d for equal grains)
//      2D: k_n = Y                            (per metre of depth, independent of size)
//    or half of each (LinearContactParams::ModulusConvention::YR, Yade's k_n = Y R).
//    See ../shared/reference/dem_timestep.md for the contact times this implies.
#include <blastgran/dem/contact/params.hpp>

namespace blastgran::dem::contact {

struct HookeNormal {
  /// k_n of the pair [N/m; N/m per m of depth in 2D].
  template <int D>
  static double stiffness(const LinearContactParams& p, double r_i, double r_j) {
    if (p.stiffness == LinearContactParams::Stiffness::given) return p.k_n;
    return p.from_modulus<D>(p.youngs_modulus, r_i, r_j);
  }
  /// Secant F / delta and tangent dF / d delta stiffness at any overlap: k_n (the Normal interface
  /// of contact_law.hpp).
  static double secant(const LinearContactParams&, double k_n, double, double, double) { return k_n; }
  static double tangent(const LinearContactParams&, double k_n, double, double, double) { return k_n; }
  /// Elastic normal force k_n delta [N], signed along n (positive: repulsive).
  static double force(double k_n, double overlap_m) { return k_n * overlap_m; }
  /// Stored energy k_n delta^2 / 2 [J; J per m in 2D].
  static double energy(double k_n, double overlap_m) { return 0.5 * k_n * overlap_m * overlap_m; }
  static double energy(const LinearContactParams&, double k_n, double overlap_m, double, double) {
    return energy(k_n, overlap_m);
  }
};

}  // namespace blastgran::dem::contact
