#pragma once
// Deviatoric strength of the unreacted explosive: hypo-elastic Jaumann-rate deviatoric stress
// with an ideal (non-hardening) Mohr-Coulomb limit, the "Mohr-Coulomb ideal elastic-plastic"
// solid of the paper (section 2). Stateless kernels on a 3x3 deviatoric stress S (tension
// positive; in plane strain S_zz is carried, the out-of-plane velocity gradient is zero), so they
// can be tested against closed forms.
//
// Return mapping: a trial stress outside the Mohr-Coulomb surface
//   f = (s1 - s3)/2 + (s1 + s3)/2 sin(phi) - c cos(phi) <= 0      (principal sigma1 >= sigma3)
// is brought back by scaling S at fixed mean stress and fixed Lode angle (a radial return in the
// deviatoric plane, as in Wilkins' radial return with a pressure-dependent radius). Beyond the
// tensile apex (mean stress sin(phi) > c cos(phi)) no deviatoric stress can be carried.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace blastgran::fem {

struct MohrCoulombStrength {
  /// Shear modulus [Pa]; 0 (the default) switches strength off. The paper's solid parameters
  /// (its Table 1) are missing from the extracted text, so no TNT values are set here.
  double shear_modulus_Pa = 0.0;
  double cohesion_Pa = 0.0;         ///< c
  double friction_angle_deg = 0.0;  ///< phi

  bool enabled() const { return shear_modulus_Pa > 0.0; }
  void validate() const {
    require(shear_modulus_Pa >= 0.0, "shear modulus = {} Pa must be >= 0", shear_modulus_Pa);
    require(cohesion_Pa >= 0.0, "cohesion = {} Pa must be >= 0", cohesion_Pa);
    require(friction_angle_deg >= 0.0 && friction_angle_deg < 90.0,
            "friction angle = {} deg must lie in [0, 90)", friction_angle_deg);
  }
};

/// Deviatoric part of a 3x3 tensor.
inline Mat<3> deviator(const Mat<3>& A) {
  return A - A.trace() / 3.0 * Mat<3>::Identity();
}

/// Explicit Jaumann update of the deviatoric stress with velocity gradient L [1/s] over dt [s]:
///   S' = S + dt (2 G dev(sym L) + W S - S W),  W = skew(L).
inline Mat<3> jaumann_update(const Mat<3>& S, const Mat<3>& L, double G_Pa, double dt_s) {
  const Mat<3> D = 0.5 * (L + L.transpose());
  const Mat<3> W = 0.5 * (L - L.transpose());
  return S + dt_s * (2.0 * G_Pa * deviator(D) + W * S - S * W);
}

/// Mohr-Coulomb yield value of the stress sigma = mean I + S [Pa] (tension positive).
inline double mohr_coulomb_yield(const Mat<3>& S, double mean_stress_Pa, const MohrCoulombStrength& m) {
  Eigen::SelfAdjointEigenSolver<Mat<3>> eig;
  eig.computeDirect(S, Eigen::EigenvaluesOnly);
  const double s3 = eig.eigenvalues()(0) + mean_stress_Pa, s1 = eig.eigenvalues()(2) + mean_stress_Pa;
  const double phi = m.friction_angle_deg * std::numbers::pi / 180.0;
  return 0.5 * (s1 - s3) + 0.5 * (s1 + s3) * std::sin(phi) - m.cohesion_Pa * std::cos(phi);
}

/// Radial return of S onto the Mohr-Coulomb surface at fixed mean stress (see the file comment).
inline Mat<3> mohr_coulomb_return(const Mat<3>& S, double mean_stress_Pa, const MohrCoulombStrength& m) {
  Eigen::SelfAdjointEigenSolver<Mat<3>> eig;
  eig.computeDirect(S, Eigen::EigenvaluesOnly);
  const double d3 = eig.eigenvalues()(0), d1 = eig.eigenvalues()(2);  // principal deviators
  const double phi = m.friction_angle_deg * std::numbers::pi / 180.0;
  const double capacity = m.cohesion_Pa * std::cos(phi) - mean_stress_Pa * std::sin(phi);
  if (capacity <= 0.0) return Mat<3>::Zero();  // beyond the tensile apex
  const double demand = 0.5 * (d1 - d3) + 0.5 * (d1 + d3) * std::sin(phi);
  if (demand <= capacity) return S;
  return S * (capacity / demand);
}

}  // namespace blastgran::fem
