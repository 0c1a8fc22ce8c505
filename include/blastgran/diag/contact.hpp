#pragma once
// The contact record the diagnostics read: plain data, so that a live engine, a saved
// snapshot or a synthetic test can all provide it.
#include <blastgran/core/vec.hpp>

#include <cstdint>

namespace blastgran::diag {

/// One contact. The force acts on grain i at the contact point; grain j (or nothing, for a wall,
/// the charge boundary or a symmetry image that is grain i itself) feels force_on_j. Branch
/// vectors run from each centre to the contact point. For a partner seen through a symmetry
/// image, branch_j and force_on_j must be expressed in grain j's own frame (rotated/mirrored
/// back by the inverse transform), so that each grain's stress is assembled in its own frame.
template <int D>
struct Contact {
  static constexpr std::int64_t none = -1;

  std::int64_t i = none;               // grain index
  std::int64_t j = none;               // partner grain index, or none (-1) for a wall / boundary
  Vec<D> branch_i = Vec<D>::Zero();    // contact point - centre of i [m]
  Vec<D> branch_j = Vec<D>::Zero();    // contact point - centre of j [m] (unused if j < 0)
  Vec<D> force_on_i = Vec<D>::Zero();  // total contact force on i (elastic + damping + friction) [N; 2D N/m]
  Vec<D> force_on_j = Vec<D>::Zero();  // force on j, -force_on_i for a direct pair

  bool has_partner() const { return j >= 0; }

  /// A direct grain-grain contact at point x_c (action = reaction).
  static Contact pair(std::int64_t i, std::int64_t j, const Vec<D>& x_i, const Vec<D>& x_j, const Vec<D>& x_c,
                      const Vec<D>& force_on_i) {
    return Contact{i, j, x_c - x_i, x_c - x_j, force_on_i, -force_on_i};
  }
  /// A grain against a wall or boundary at point x_c.
  static Contact boundary(std::int64_t i, const Vec<D>& x_i, const Vec<D>& x_c, const Vec<D>& force_on_i) {
    return Contact{i, none, x_c - x_i, Vec<D>::Zero(), force_on_i, Vec<D>::Zero()};
  }
};

}  // namespace blastgran::diag
