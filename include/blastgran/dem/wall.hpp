#pragma once
// Planar walls: rigid half-spaces n . (x - p) >= 0 that grains touch with the same contact
// law as a grain of infinite radius and mass. A wall may move at a prescribed velocity (a
// piston); the work it does on the grains enters the energy budget.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>

#include <cmath>

namespace blastgran::dem {

template <int D>
struct Wall {
  Vec<D> point;                      // m, a point on the wall plane
  Vec<D> normal;                     // unit, pointing into the granular domain
  Vec<D> velocity = Vec<D>::Zero();  // m/s, translation of the wall

  /// Effective radius of a wall in the stiffness formulas (a grain of infinite size).
  static constexpr double radius_m = 1e30;

  Wall(const Vec<D>& point_m, const Vec<D>& inward_normal, const Vec<D>& velocity_m_s = Vec<D>::Zero())
      : point(point_m), normal(inward_normal), velocity(velocity_m_s) {
    const double length = normal.norm();
    require(length > 0.0 && std::isfinite(length), "wall normal must be a non-zero finite vector (|n| = {})",
            length);
    normal /= length;
  }

  /// Distance of x from the wall plane (positive on the grain side) [m].
  double distance(const Vec<D>& x) const { return normal.dot(x - point); }
  void advance(double dt_s) { point += velocity * dt_s; }
};

}  // namespace blastgran::dem
