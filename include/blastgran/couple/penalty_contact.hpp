#pragma once
// Penalty contact between the charge's outer boundary (edges in 2D, quadrilateral faces in 3D)
// and the grains (paper section 2: a normal linear spring k_n,p-e; the force of every grain on a
// facet is interpolated to the facet's nodes, several grains per facet summed).
//
// Each grain touches the charge at most once: at the closest point of the nearest facet. The
// force on the grain is k delta n (n from the contact point to the grain centre, delta the
// overlap); the facet's nodes receive -N_a k delta n with N_a the facet's shape functions at the
// contact point (linear on an edge; on a face, linear on the triangle of the quad split that
// holds the point), so action equals reaction to round-off.
//
// In a reduced domain the charge has images too: a grain near a symmetry boundary may touch the
// image T(f) of a facet f. That is evaluated as the contact of the virtual grain T^-1(x) with f;
// the force is carried to the grain by A (the linear part of T) and its reaction acts on f's
// nodes, exactly as in the full geometry.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace blastgran::couple {

template <int D>
struct BoundaryFacet {
  static constexpr int nodes_per_facet = D == 2 ? 2 : 4;
  std::array<int, nodes_per_facet> nodes;  // ordered so that the normal points out of the charge
};

/// Closest point on a facet to x, with the nodal weights of that point (they sum to 1).
template <int D>
struct ClosestPoint {
  Vec<D> point = Vec<D>::Zero();
  std::array<double, BoundaryFacet<D>::nodes_per_facet> weight{};
  double distance2 = std::numeric_limits<double>::infinity();
};

inline ClosestPoint<2> closest_point(const Vec<2>& x, const Vec<2>& a, const Vec<2>& b) {
  const Vec<2> edge = b - a;
  const double length2 = edge.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((x - a).dot(edge) / length2, 0.0, 1.0) : 0.0;
  ClosestPoint<2> c;
  c.point = a + s * edge;
  c.weight = {1.0 - s, s};
  c.distance2 = (x - c.point).squaredNorm();
  return c;
}

/// Closest point on triangle abc with barycentric weights (region test as in Ericson,
/// "Real-Time Collision Detection", 2005, section 5.1.5).
inline std::pair<Vec<3>, std::array<double, 3>> closest_on_triangle(const Vec<3>& p, const Vec<3>& a,
                                                                    const Vec<3>& b, const Vec<3>& c) {
  const Vec<3> ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, {1, 0, 0}};
  const Vec<3> bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, {0, 1, 0}};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, {1 - v, v, 0}};
  }
  const Vec<3> cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, {0, 0, 1}};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, {1 - w, 0, w}};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), {0, 1 - w, w}};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, {1 - v - w, v, w}};
}

inline ClosestPoint<3> closest_point(const Vec<3>& x, const Vec<3>& a, const Vec<3>& b, const Vec<3>& c,
                                     const Vec<3>& d) {
  ClosestPoint<3> best;
  const auto [p1, w1] = closest_on_triangle(x, a, b, c);
  const auto [p2, w2] = closest_on_triangle(x, a, c, d);
  const double d1 = (x - p1).squaredNorm(), d2 = (x - p2).squaredNorm();
  if (d1 <= d2) {
    best.point = p1;
    best.weight = {w1[0], w1[1], w1[2], 0.0};
    best.distance2 = d1;
  } else {
    best.point = p2;
    best.weight = {w2[0], 0.0, w2[1], w2[2]};
    best.distance2 = d2;
  }
  return best;
}

template <int D>
ClosestPoint<D> closest_point(const Vec<D>& x, const BoundaryFacet<D>& f, std::span<const Vec<D>> nodes) {
  if constexpr (D == 2)
    return closest_point(x, nodes[std::size_t(f.nodes[0])], nodes[std::size_t(f.nodes[1])]);
  else
    return closest_point(x, nodes[std::size_t(f.nodes[0])], nodes[std::size_t(f.nodes[1])],
                         nodes[std::size_t(f.nodes[2])], nodes[std::size_t(f.nodes[3])]);
}

/// Outward normal of a facet (not normalised): 2D edge a->b turned clockwise; 3D quad
/// diagonals' cross product.
template <int D>
Vec<D> facet_normal(const BoundaryFacet<D>& f, std::span<const Vec<D>> nodes) {
  if constexpr (D == 2) {
    const Vec<2> e = nodes[std::size_t(f.nodes[1])] - nodes[std::size_t(f.nodes[0])];
    return Vec<2>(e.y(), -e.x());
  } else {
    const Vec<3> d1 = nodes[std::size_t(f.nodes[2])] - nodes[std::size_t(f.nodes[0])];
    const Vec<3> d2 = nodes[std::size_t(f.nodes[3])] - nodes[std::size_t(f.nodes[1])];
    return d1.cross(d2);
  }
}

struct PenaltyResult {
  double power_into_grains_W = 0.0;  // sum F_grain . v_grain
  double stored_energy_J = 0.0;      // sum k delta^2 / 2
  std::size_t contacts = 0;
  double max_overlap_m = 0.0;
};

template <int D>
class PenaltyContact {
 public:
  using VecD = Vec<D>;

  /// stiffness: k_n,p-e [N/m; N/m per metre of depth in 2D]; skin: search margin [m].
  PenaltyContact(double stiffness_N_m, double skin_m) : k_(stiffness_N_m), skin_(skin_m) {
    require(stiffness_N_m > 0.0 && std::isfinite(stiffness_N_m), "penalty stiffness {} N/m must be positive",
            stiffness_N_m);
    require(skin_m > 0.0, "penalty contact skin {} m must be positive", skin_m);
  }

  double stiffness() const { return k_; }

  /// Adds the contact forces to `grain_force` and `node_force` and reports the power and
  /// energy. The candidate (grain, facet) list is rebuilt when a grain or a node has moved more
  /// than skin/2 since it was built, or when `grain_epoch` changed (the grains were reordered:
  /// pass the DEM engine's list-build count).
  PenaltyResult apply(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
                      const dem::ParticleSet<D>& grains, std::span<VecD> grain_force,
                      std::span<VecD> node_force, std::int64_t grain_epoch = 0,
                      std::span<const dem::Transform<D>> images = {}) {
    const dem::Transform<D> identity;
    if (images.empty()) images = std::span<const dem::Transform<D>>(&identity, 1);
    if (grain_epoch != epoch_ || needs_rebuild(facets, nodes, grains)) rebuild(facets, nodes, grains, images);
    epoch_ = grain_epoch;
    PenaltyResult result;
    for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
      const std::uint32_t g = grain_of_row_[c];
      const VecD x = grains.position[g];
      const double r = grains.radius[g];
      // The nearest facet (or facet image) among the candidates.
      ClosestPoint<D> best;
      std::uint32_t best_facet = 0, best_image = 0;
      VecD best_y = x;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const auto& t = images[image_[k]];
        const VecD y = t.linear.transpose() * (x - t.shift);  // T^-1(x)
        const auto cp = closest_point<D>(y, facets[facet_[k]], nodes);
        if (cp.distance2 < best.distance2)
          best = cp, best_facet = facet_[k], best_image = image_[k], best_y = y;
      }
      if (best.distance2 >= r * r) continue;
      const double dist = std::sqrt(best.distance2);
      // A centre behind a facet's plane, with its closest point inside the facet, has gone
      // through the charge surface. (At a facet's end the plane test means nothing: the grain may
      // sit in front of the neighbouring facet, or of its image across a symmetry boundary.)
      const bool at_facet_end = *std::max_element(best.weight.begin(), best.weight.end()) > 1.0 - 1e-12;
      const VecD outward = facet_normal<D>(facets[best_facet], nodes);
      if (dist <= 1e-12 * r || (!at_facet_end && (best_y - best.point).dot(outward) < 0.0))
        fail<NumericalError>(
            "grain {} at ({:.6g}, {:.6g}) m has crossed the charge boundary (facet {}): the penalty "
            "stiffness "
            "{:.4g} N/m is too soft for the blast or the time step too large",
            grains.id[g], x[0], x[1], best_facet, k_);
      const VecD normal = (best_y - best.point) / dist;
      const double overlap = r - dist;
      const VecD force = k_ * overlap * normal;  // in the facet's frame
      const VecD grain_side = images[best_image].linear * force;
      grain_force[g] += grain_side;
      const auto& f = facets[best_facet];
      for (int a = 0; a < BoundaryFacet<D>::nodes_per_facet; ++a)
        node_force[std::size_t(f.nodes[std::size_t(a)])] -= best.weight[std::size_t(a)] * force;
      result.power_into_grains_W += grain_side.dot(grains.velocity[g]);
      result.stored_energy_J += 0.5 * k_ * overlap * overlap;
      result.max_overlap_m = std::max(result.max_overlap_m, overlap);
      ++result.contacts;
    }
    return result;
  }

  std::size_t candidate_grains() const { return grain_of_row_.size(); }
  std::int64_t rebuilds() const { return rebuilds_; }

 private:
  bool needs_rebuild(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
                     const dem::ParticleSet<D>& grains) const {
    if (built_nodes_.size() != nodes.size() || built_grains_.size() != grains.size() ||
        built_facets_ != facets.size())
      return true;
    const double limit2 = 0.25 * skin_ * skin_;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if ((nodes[i] - built_nodes_[i]).squaredNorm() > limit2) return true;
    for (std::size_t i = 0; i < grains.size(); ++i)
      if ((grains.position[i] - built_grains_[i]).squaredNorm() > limit2) return true;
    return false;
  }

  void rebuild(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
               const dem::ParticleSet<D>& grains, std::span<const dem::Transform<D>> images) {
    ++rebuilds_;
    built_nodes_.assign(nodes.begin(), nodes.end());
    built_grains_ = grains.position;
    built_facets_ = facets.size();
    // Box around the boundary nodes, grown by the largest reach of a grain.
    const double reach = 2.0 * grains.max_radius() + skin_;
    VecD lo = VecD::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& f : facets)
      for (int n : f.nodes) {
        lo = lo.cwiseMin(nodes[std::size_t(n)]);
        hi = hi.cwiseMax(nodes[std::size_t(n)]);
      }
    lo.array() -= reach;
    hi.array() += reach;
    start_.assign(1, 0);
    grain_of_row_.clear();
    facet_.clear();
    image_.clear();
    for (std::uint32_t g = 0; g < grains.size(); ++g) {
      const double cut = grains.radius[g] + skin_;
      const auto first = facet_.size();
      for (std::uint32_t t = 0; t < images.size(); ++t) {
        const VecD y = images[t].linear.transpose() * (grains.position[g] - images[t].shift);
        if ((y.array() < lo.array()).any() || (y.array() > hi.array()).any()) continue;
        for (std::uint32_t k = 0; k < facets.size(); ++k)
          if (closest_point<D>(y, facets[k], nodes).distance2 < cut * cut) {
            facet_.push_back(k);
            image_.push_back(t);
          }
      }
      if (facet_.size() == first) continue;
      grain_of_row_.push_back(g);
      start_.push_back(std::uint32_t(facet_.size()));
    }
  }

  double k_, skin_;
  std::vector<VecD> built_nodes_, built_grains_;
  std::size_t built_facets_ = 0;
  std::vector<std::uint32_t> start_{0}, grain_of_row_, facet_, image_;
  std::int64_t rebuilds_ = 0, epoch_ = -1;
};

}  // namespace blastgran::couple
