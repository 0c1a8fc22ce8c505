#pragma once
// Per-grain stress from contact forces (Love-Weber; paper Eq. 30), mean pressure (Eq. 31) and
// per-grain dynamic pressure (the per-grain term of Eqs. 29 and 33).
//
// Sign: the paper's l runs from the contact point to the centre, so sigma_ij = (1/V) sum_c l_i f_j
// is positive in compression. With our branch vectors b = contact point - centre this reads
// sigma = -(1/V) sum_c b (x) f. The mean pressure is tr(sigma)/D: tr/3 in 3D (Eq. 31), tr/2 for
// discs (a 2D stress state; the paper's tr/3 is the 3D invariant). In 2D, V is the disc area and
// forces are per unit depth, so stresses are in Pa either way.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/diag/contact.hpp>

#include <span>
#include <vector>

namespace blastgran::diag {

/// Love-Weber stress of every grain [Pa], compression positive; radii give the grain volumes.
template <int D>
std::vector<Mat<D>> particle_stress(std::span<const Contact<D>> contacts, std::span<const double> radii_m) {
  static_assert(D == 2 || D == 3, "particle_stress: D must be 2 or 3");
  const auto n = static_cast<std::int64_t>(radii_m.size());
  std::vector<Mat<D>> stress(radii_m.size(), Mat<D>::Zero());
  for (const auto& c : contacts) {
    require(c.i >= 0 && c.i < n, "contact grain index {} outside 0..{}", c.i, n - 1);
    stress[c.i] -= c.branch_i * c.force_on_i.transpose();
    if (c.has_partner()) {
      require(c.j < n, "contact partner index {} outside 0..{}", c.j, n - 1);
      stress[c.j] -= c.branch_j * c.force_on_j.transpose();
    }
  }
  for (std::size_t k = 0; k < stress.size(); ++k) {
    require(radii_m[k] > 0.0, "grain {} radius {} m must be positive", k, radii_m[k]);
    stress[k] /= dem::grain_volume<D>(radii_m[k]);
  }
  return stress;
}

/// Mean pressure tr(sigma)/D [Pa] (Eq. 31; tr/2 in 2D).
template <int D>
double mean_pressure(const Mat<D>& stress) {
  return stress.trace() / D;
}

template <int D>
std::vector<double> mean_pressures(std::span<const Mat<D>> stresses) {
  std::vector<double> out(stresses.size());
  for (std::size_t k = 0; k < stresses.size(); ++k) out[k] = mean_pressure<D>(stresses[k]);
  return out;
}

/// Quasistatic pressure of every grain [Pa] straight from the contacts.
template <int D>
std::vector<double> particle_pressures(std::span<const Contact<D>> contacts,
                                       std::span<const double> radii_m) {
  const auto stress = particle_stress<D>(contacts, radii_m);
  return mean_pressures<D>(stress);
}

/// Per-grain dynamic pressure m |v|^2 / V = rho_p |v|^2 [Pa] (the summand of Eqs. 29 and 33).
template <int D>
std::vector<double> particle_dynamic_pressures(std::span<const Vec<D>> velocities_m_s,
                                               std::span<const double> masses_kg,
                                               std::span<const double> radii_m) {
  require(velocities_m_s.size() == masses_kg.size() && masses_kg.size() == radii_m.size(),
          "dynamic pressure: {} velocities, {} masses and {} radii must match", velocities_m_s.size(),
          masses_kg.size(), radii_m.size());
  std::vector<double> out(radii_m.size());
  for (std::size_t k = 0; k < out.size(); ++k)
    out[k] = masses_kg[k] * velocities_m_s[k].squaredNorm() / dem::grain_volume<D>(radii_m[k]);
  return out;
}

}  // namespace blastgran::diag
