#pragma once
// The grain-facet penalty law (paper section 2: a normal linear spring k_n,p-e between a grain
// and the charge's outer boundary), as one stateless kernel shared by the coupling
// (couple/penalty_contact.hpp) and the diagnostics (diag/contact_adapter.hpp).
//
// A grain of radius r with centre y (in the facet's own frame) touches facet f where the closest
// point p of f to y is nearer than r. The force on the grain is k delta n with delta = r - |y - p|
// and n = (y - p) / |y - p|; the facet's nodes receive -N_a k delta n, N_a the facet's shape
// functions at p (linear on an edge; on a quad, linear on the triangle of its split that holds
// p). Since sum_a N_a = 1 and sum_a N_a x_a = p, the nodal forces cancel the grain's force and,
// with the grain's force applied at p, its moment too (action = reaction to round-off).
//
// A grain near a symmetry boundary may touch the image T(f) of a facet (T x = A x + b): that is
// the contact of the virtual grain T^-1(x) with f, whose force is carried to the grain by A and
// whose reaction acts on f's nodes, exactly as in the full geometry.
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <Eigen/Geometry>  // cross product of the 3D facet normal
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>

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

/// Where a grain centre sits relative to the facet it is nearest to.
enum class FacetRegion {
  out_of_reach,  // |y - p| >= r: no contact
  on_surface,    // |y - p| <= 1e-12 r: the centre is on the facet, no normal
  behind,        // closest point inside the facet, centre behind its plane: the grain went through
  interior,      // closest point inside the facet, centre in front of it
  end,           // closest point at an end point (2D) or a vertex (3D): the plane test means
                 // nothing there (the grain may sit in front of the neighbouring facet or its image)
};

/// The penalty contact of one grain with one facet, in the facet's frame.
template <int D>
struct FacetPenalty {
  FacetRegion region = FacetRegion::out_of_reach;
  double overlap_m = 0.0;          // delta = r - |y - p|
  Vec<D> normal = Vec<D>::Zero();  // n, unit, from p to the centre
  Vec<D> force = Vec<D>::Zero();   // k delta n on the grain [N; N per m of depth in 2D]
  /// In contact with a normal: the force applies (interior, end; behind: the caller decides).
  bool has_force() const { return region != FacetRegion::out_of_reach && region != FacetRegion::on_surface; }
};

/// The law itself: grain centre y and radius r [m], closest point cp of the facet to y, the
/// facet's outward normal (any length), stiffness k [N/m; N/m per m of depth in 2D].
template <int D>
FacetPenalty<D> facet_penalty(const Vec<D>& y, double r, const ClosestPoint<D>& cp, const Vec<D>& outward,
                              double stiffness_N_m) {
  FacetPenalty<D> out;
  if (!(cp.distance2 < r * r)) return out;
  const double dist = std::sqrt(cp.distance2);
  if (dist <= 1e-12 * r) {
    out.region = FacetRegion::on_surface;
    return out;
  }
  const bool at_end = *std::max_element(cp.weight.begin(), cp.weight.end()) > 1.0 - 1e-12;
  out.region = at_end                              ? FacetRegion::end
               : (y - cp.point).dot(outward) < 0.0 ? FacetRegion::behind
                                                   : FacetRegion::interior;
  out.normal = (y - cp.point) / dist;
  out.overlap_m = r - dist;
  out.force = stiffness_N_m * out.overlap_m * out.normal;
  return out;
}

/// The facet's share of a contact force `force` (on the grain, in the facet's frame) at the
/// closest point with weights `weight`: node a of f receives -N_a force.
template <int D, class NodeForces>
void add_reaction(const BoundaryFacet<D>& f, const ClosestPoint<D>& cp, const Vec<D>& force,
                  NodeForces& node_force) {
  for (int a = 0; a < BoundaryFacet<D>::nodes_per_facet; ++a)
    node_force[std::size_t(f.nodes[std::size_t(a)])] -= cp.weight[std::size_t(a)] * force;
}

/// The whole contact of a grain at x (radius r) with the image T(f) of facet f (T the identity
/// for f itself): the closest point, the law in f's frame, and the force on the grain in its own
/// frame, A k delta n.
template <int D>
struct FacetImageContact {
  Vec<D> y = Vec<D>::Zero();  // T^-1(x), the virtual grain seen by f
  ClosestPoint<D> closest;
  FacetPenalty<D> penalty;
  Vec<D> grain_force = Vec<D>::Zero();  // on the grain, its own frame
};

template <int D>
FacetImageContact<D> facet_image_contact(const Vec<D>& x, double r, const BoundaryFacet<D>& f,
                                         std::span<const Vec<D>> nodes, const dem::Transform<D>& image,
                                         double stiffness_N_m) {
  FacetImageContact<D> c;
  c.y = image.linear.transpose() * (x - image.shift);  // T^-1(x)
  c.closest = closest_point<D>(c.y, f, nodes);
  c.penalty = facet_penalty<D>(c.y, r, c.closest, facet_normal<D>(f, nodes), stiffness_N_m);
  if (c.penalty.has_force()) c.grain_force = image.linear * c.penalty.force;
  return c;
}

}  // namespace blastgran::couple
