#pragma once
// Charge meshes without a degenerate element at the centre: the O-grid ("butterfly") disc.
//
// One wedge of opening angle theta (at most 90 deg) is three structured blocks:
//   * an inner "kite" with corners O, P1 = a e(0), P2 on the bisector, P3 = a e(theta), filled
//     by a Coons patch of its four sides. Its two outer sides blend a straight line (right angle
//     at P1 and P3) with the circle of radius a (blend = 0: a square for theta = 90 deg; blend = 1:
//     a circular sector, whose P2 corner degenerates to 180 deg);
//   * two outer blocks ruled between the kite sides and the arc r = R, radially uniform.
// With N cells per radius (h = R/N) the kite gets n_c = round(inner_fraction N) cells per side
// (a = n_c h) and the outer blocks N - n_c radial cells, so the spacing along the symmetry lines
// is exactly h. Full (360 deg) and half (180 deg) discs are rotated copies of the 90 deg wedge.
#include <blastgran/core/error.hpp>
#include <blastgran/fem/mesh.hpp>

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>
#include <vector>

namespace blastgran::fem {

struct DiscMeshOptions {
  double radius_m = 0.012;
  int cells_per_radius = 40;      ///< N: element size h = R/N along the symmetry lines
  double sector_angle_deg = 360;  ///< 360, 180, or a wedge in [45, 90]
  double inner_fraction = 0.5;    ///< kite size a/R
  double blend = 0.5;             ///< kite side shape: 0 straight, 1 circular

  void validate() const {
    require(radius_m > 0.0, "disc radius = {} m must be > 0", radius_m);
    require(cells_per_radius >= 2 && cells_per_radius <= 20000,
            "cells per radius = {} must lie in [2, 20000]", cells_per_radius);
    const bool whole = sector_angle_deg == 360.0 || sector_angle_deg == 180.0;
    require(whole || (sector_angle_deg >= 45.0 && sector_angle_deg <= 90.0),
            "sector angle = {} deg must be 360, 180 or lie in [45, 90] (narrower butterfly kites degenerate)",
            sector_angle_deg);
    require(inner_fraction >= 0.2 && inner_fraction <= 0.8, "inner fraction = {} must lie in [0.2, 0.8]",
            inner_fraction);
    require(blend >= 0.0 && blend <= 0.8, "kite blend = {} must lie in [0, 0.8]", blend);
  }
};

namespace detail {

/// Merges coincident nodes (within `tolerance`) while blocks are added.
template <int D>
class NodeMerger {
 public:
  NodeMerger(Mesh<D>& mesh, double tolerance) : mesh_(mesh), tol_(tolerance) {}
  int add(const Vec<D>& x) {
    std::array<long long, D> key;
    for (int d = 0; d < D; ++d) key[d] = std::llround(x[d] / tol_);
    // look in the 3^D neighbourhood of cells so that rounding at a cell edge cannot split a node
    for (int k = 0; k < (D == 2 ? 9 : 27); ++k) {
      std::array<long long, D> probe = key;
      int code = k;
      for (int d = 0; d < D; ++d, code /= 3) probe[d] += code % 3 - 1;
      auto it = index_.find(probe);
      if (it != index_.end() && (mesh_.nodes[it->second] - x).norm() < tol_) return it->second;
    }
    const int id = mesh_.node_count();
    mesh_.nodes.push_back(x);
    index_.emplace(key, id);
    return id;
  }

 private:
  Mesh<D>& mesh_;
  double tol_;
  std::map<std::array<long long, D>, int> index_;
};

inline Vec<2> polar(double r, double angle) {
  return {r * std::cos(angle), r * std::sin(angle)};
}

inline Vec<2> rotate(const Vec<2>& x, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * x.x() - s * x.y(), s * x.x() + c * x.y()};
}

/// Adds one butterfly wedge [rotation, rotation + theta] to the mesh.
inline void add_wedge(Mesh<2>& mesh, NodeMerger<2>& merger, const DiscMeshOptions& o, double theta,
                      double rotation, bool outer_boundary) {
  const int N = o.cells_per_radius;
  const int nc = std::max(1, static_cast<int>(std::lround(o.inner_fraction * N)));
  const int nr = std::max(1, N - nc);
  const double h = o.radius_m / N;
  const double a = nc * h;
  const double half = 0.5 * theta;
  const double lam = o.blend;
  const Vec<2> P1 = polar(a, 0.0), P3 = polar(a, theta);
  const Vec<2> P2_straight = polar(a / std::cos(half), half);
  auto side1 = [&](double eta) {  // P1 -> P2
    return Vec<2>((1 - lam) * (P1 + eta * (P2_straight - P1)) + lam * polar(a, eta * half));
  };
  auto mirror = [&](const Vec<2>& x) {  // reflection about the bisector
    const Vec<2> b = polar(1.0, half);
    return Vec<2>(2.0 * x.dot(b) * b - x);
  };
  auto side2 = [&](double xi) { return mirror(side1(xi)); };  // P3 -> P2
  const Vec<2> P2 = side1(1.0);
  auto kite = [&](double xi, double eta) {  // Coons patch
    const Vec<2> bottom = xi * P1, top = side2(xi), left = eta * P3, right = side1(eta);
    const Vec<2> corners = xi * (1 - eta) * P1 + (1 - xi) * eta * P3 + xi * eta * P2;
    return Vec<2>((1 - eta) * bottom + eta * top + (1 - xi) * left + xi * right - corners);
  };
  auto add_block = [&](int ni, int nj, auto&& point, bool outer_at_j_max) {
    std::vector<int> id((ni + 1) * (nj + 1));
    for (int j = 0; j <= nj; ++j)
      for (int i = 0; i <= ni; ++i)
        id[j * (ni + 1) + i] =
            merger.add(rotate(point(static_cast<double>(i) / ni, static_cast<double>(j) / nj), rotation));
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i) {
        std::array<int, 4> q{id[j * (ni + 1) + i], id[j * (ni + 1) + i + 1], id[(j + 1) * (ni + 1) + i + 1],
                             id[(j + 1) * (ni + 1) + i]};
        const bool flipped =
            quad_area(mesh.nodes[q[0]], mesh.nodes[q[1]], mesh.nodes[q[2]], mesh.nodes[q[3]]) < 0.0;
        if (flipped) std::swap(q[1], q[3]);
        const int e = mesh.element_count();
        mesh.elements.push_back(q);
        if (outer_at_j_max && j == nj - 1) {
          // edge (i+1, j+1) -> (i, j+1) in the unflipped counter-clockwise order
          std::array<int, 2> edge{id[(j + 1) * (ni + 1) + i + 1], id[(j + 1) * (ni + 1) + i]};
          if (flipped) std::swap(edge[0], edge[1]);
          mesh.outer_boundary.push_back({edge, e});
        }
      }
  };
  add_block(nc, nc, kite, false);
  // outer block 1: along side1 (i: eta in [0, 1]) and radially outward (j)
  add_block(
      nc, nr,
      [&](double eta, double s) { return Vec<2>((1 - s) * side1(eta) + s * polar(o.radius_m, eta * half)); },
      outer_boundary);
  // outer block 2: along side2 from P2 back to P3 (i), radially outward (j)
  add_block(
      nc, nr,
      [&](double t, double s) {
        const double xi = 1.0 - t;
        return Vec<2>((1 - s) * side2(xi) + s * polar(o.radius_m, theta - xi * half));
      },
      outer_boundary);
}

}  // namespace detail

/// O-grid disc of radius R (or a sector of it). Symmetry lines of a sector get roller entries;
/// the arc r = R is the outer boundary.
inline Mesh<2> disc_mesh(const DiscMeshOptions& o) {
  o.validate();
  Mesh<2> mesh;
  detail::NodeMerger<2> merger(mesh, 1e-9 * o.radius_m);
  const double quarter = 0.5 * std::numbers::pi;
  const double sector = o.sector_angle_deg * std::numbers::pi / 180.0;
  if (o.sector_angle_deg == 360.0 || o.sector_angle_deg == 180.0) {
    const int quadrants = static_cast<int>(std::lround(o.sector_angle_deg / 90.0));
    for (int k = 0; k < quadrants; ++k) detail::add_wedge(mesh, merger, o, quarter, k * quarter, true);
  } else {
    detail::add_wedge(mesh, merger, o, sector, 0.0, true);
  }
  if (o.sector_angle_deg < 360.0) {
    const double tol = 1e-9 * o.radius_m;
    const Vec<2> n0(0.0, 1.0);  // the line at angle 0 (both rays for a half disc)
    const Vec<2> n1(-std::sin(sector), std::cos(sector));
    for (int id = 0; id < mesh.node_count(); ++id) {
      const Vec<2>& x = mesh.nodes[id];
      if (std::abs(x.dot(n0)) < tol) mesh.symmetry.push_back({id, n0});
      if (o.sector_angle_deg < 180.0 && std::abs(x.dot(n1)) < tol && x.dot(Vec<2>(n1.y(), -n1.x())) > -tol)
        mesh.symmetry.push_back({id, n1});
    }
  }
  validate(mesh);
  return mesh;
}

// ---- 3D: O-grid ("cubed sphere") ball -------------------------------------------------------
//
// One octant is four structured blocks: an inner block, the image of the unit cube p in [0,1]^3
// under P(p) = a [(1 - blend) p + blend S(p)] with S(p) = p max_i(p_i) / |p| (the radial map that
// sends the faces max_i p_i = 1 onto the unit sphere and keeps the coordinate planes), and three
// outer blocks ruled radially between the inner block's faces p_i = 1 and their radial projection
// on r = R. Spacing along the axes is exactly h = R/N, as for the disc. The full ball is the eight
// mirrored octants.

struct BallMeshOptions {
  double radius_m = 0.012;
  int cells_per_radius = 20;    ///< N: element size h = R/N along the axes
  bool octant = false;          ///< true: the octant x, y, z >= 0 with symmetry rollers
  double inner_fraction = 0.5;  ///< inner block size a/R
  double blend = 0.5;           ///< inner block faces: 0 flat, 1 spherical

  void validate() const {
    require(radius_m > 0.0, "ball radius = {} m must be > 0", radius_m);
    require(cells_per_radius >= 2 && cells_per_radius <= 2000, "cells per radius = {} must lie in [2, 2000]",
            cells_per_radius);
    require(inner_fraction >= 0.2 && inner_fraction <= 0.8, "inner fraction = {} must lie in [0.2, 0.8]",
            inner_fraction);
    require(blend >= 0.0 && blend <= 0.8, "inner block blend = {} must lie in [0, 0.8]", blend);
  }
};

namespace detail {

inline void add_octant(Mesh<3>& mesh, NodeMerger<3>& merger, const BallMeshOptions& o, const Vec<3>& mirror) {
  const int N = o.cells_per_radius;
  const int nc = std::max(1, static_cast<int>(std::lround(o.inner_fraction * N)));
  const int nr = std::max(1, N - nc);
  const double a = nc * o.radius_m / N;
  auto inner = [&](const Vec<3>& p) {
    const double r = p.norm();
    const Vec<3> S = r > 0.0 ? Vec<3>(p * p.maxCoeff() / r) : Vec<3>::Zero();
    return Vec<3>(a * ((1.0 - o.blend) * p + o.blend * S));
  };
  // a structured block of ni x nj x nk cells; point(i, j, k) in logical indices
  auto add_block = [&](int ni, int nj, int nk, auto&& point, bool outer_at_k_max) {
    auto index = [&](int i, int j, int k) { return (k * (nj + 1) + j) * (ni + 1) + i; };
    std::vector<int> id((ni + 1) * (nj + 1) * (nk + 1));
    for (int k = 0; k <= nk; ++k)
      for (int j = 0; j <= nj; ++j)
        for (int i = 0; i <= ni; ++i) id[index(i, j, k)] = merger.add(point(i, j, k).cwiseProduct(mirror));
    for (int k = 0; k < nk; ++k)
      for (int j = 0; j < nj; ++j)
        for (int i = 0; i < ni; ++i) {
          std::array<int, 8> h{id[index(i, j, k)],
                               id[index(i + 1, j, k)],
                               id[index(i + 1, j + 1, k)],
                               id[index(i, j + 1, k)],
                               id[index(i, j, k + 1)],
                               id[index(i + 1, j, k + 1)],
                               id[index(i + 1, j + 1, k + 1)],
                               id[index(i, j + 1, k + 1)]};
          std::array<Vec<3>, 8> x;
          for (int c = 0; c < 8; ++c) x[c] = mesh.nodes[h[c]];
          if (element_geometry(x).volume < 0.0) std::swap_ranges(h.begin(), h.begin() + 4, h.begin() + 4);
          const int e = mesh.element_count();
          mesh.elements.push_back(h);
          if (outer_at_k_max && k == nk - 1) {
            std::array<int, 4> f{id[index(i, j, nk)], id[index(i + 1, j, nk)], id[index(i + 1, j + 1, nk)],
                                 id[index(i, j + 1, nk)]};
            const Vec<3> p0 = mesh.nodes[f[0]], p1 = mesh.nodes[f[1]], p2 = mesh.nodes[f[2]],
                         p3 = mesh.nodes[f[3]];
            const Vec<3> n = (p2 - p0).cross(p3 - p1);
            if (n.dot(p0 + p1 + p2 + p3) < 0.0) std::swap(f[1], f[3]);
            mesh.outer_boundary.push_back({f, e});
          }
        }
  };
  add_block(
      nc, nc, nc, [&](int i, int j, int k) { return inner(Vec<3>(i, j, k) / nc); }, false);
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    add_block(
        nc, nc, nr,
        [&](int i, int j, int k) {
          Vec<3> p;
          p[axis] = 1.0;
          p[u] = static_cast<double>(i) / nc;
          p[v] = static_cast<double>(j) / nc;
          const Vec<3> Q = inner(p);
          const double s = static_cast<double>(k) / nr;
          return Vec<3>((1 - s) * Q + s * o.radius_m * Q.normalized());
        },
        true);
  }
}

}  // namespace detail

/// O-grid ball of radius R, or its octant x, y, z >= 0 (symmetry planes get roller entries).
inline Mesh<3> ball_mesh(const BallMeshOptions& o) {
  o.validate();
  Mesh<3> mesh;
  detail::NodeMerger<3> merger(mesh, 1e-9 * o.radius_m);
  for (int m = 0; m < (o.octant ? 1 : 8); ++m)
    detail::add_octant(mesh, merger, o, Vec<3>(m & 1 ? -1.0 : 1.0, m & 2 ? -1.0 : 1.0, m & 4 ? -1.0 : 1.0));
  if (o.octant) {
    const double tol = 1e-9 * o.radius_m;
    for (int id = 0; id < mesh.node_count(); ++id)
      for (int d = 0; d < 3; ++d)
        if (std::abs(mesh.nodes[id][d]) < tol) mesh.symmetry.push_back({id, Vec<3>::Unit(d)});
  }
  validate(mesh);
  return mesh;
}

}  // namespace blastgran::fem
