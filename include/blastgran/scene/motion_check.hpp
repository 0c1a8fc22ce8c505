#pragma once
// Did the grains move? A run that ends before the detonation reaches its grains (a t_end shorter
// than R_in / D, which a fixed number of tau gives thin rings) completes with V_mean = 0 and
// looks like a result. grains_moved() tells it from the time series: the charge never touched a
// grain and the ring's mean radial velocity never reached a thousandth of its Gurney velocity
// V_G,phi (0.4 m/s for C-12-50-0.84; a moving ring reaches a tenth of it within 1 tau of the
// breakout). The packing itself is at rest (overlap-free to 1e-12 d_mean), so before the breakout
// V_mean is zero to round-off.
#include <blastgran/core/error.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace blastgran::scene {

/// What the time series says about the grains' motion.
struct MotionCheck {
  bool moved = false;
  double max_V_mean_m_s = 0.0;  // largest mean radial grain velocity of the record
  std::size_t max_charge_contacts = 0;
};

/// A ring whose V_mean stays below this fraction of V_G,phi and that no facet touched never moved.
inline constexpr double moved_velocity_fraction = 1e-3;

inline MotionCheck grains_moved(const std::vector<Sample>& samples, double V_G_phi_m_s) {
  require(V_G_phi_m_s > 0.0, "motion check: V_G,phi = {} m/s must be positive", V_G_phi_m_s);
  MotionCheck out;
  for (const auto& s : samples) {
    out.max_V_mean_m_s = std::max(out.max_V_mean_m_s, s.mean_ring_velocity_m_s);
    out.max_charge_contacts = std::max(out.max_charge_contacts, s.charge_contacts);
  }
  out.moved = out.max_charge_contacts > 0 || out.max_V_mean_m_s >= moved_velocity_fraction * V_G_phi_m_s;
  return out;
}

}  // namespace blastgran::scene
