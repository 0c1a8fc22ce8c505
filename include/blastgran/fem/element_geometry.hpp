#pragma once
// Geometry kernels of the one-point elements: volume (area in 2D) and its exact gradient with
// respect to the node positions, dV/dx_a, which is also the Flanagan-Belytschko mean-strain
// B-matrix times V (D. P. Flanagan and T. Belytschko, IJNME 17, 679 (1981)). Pressure corner
// forces are f_a = sigma dV/dx_a, and dV/dt = sum_a dV/dx_a . u_a exactly.
//
// Node order. Quad: counter-clockwise. Hex: 0-3 counter-clockwise seen from +z (bottom), 4-7 above
// them in the same order, i.e. the natural coordinates (xi, eta, zeta) of nodes 0..7 are
// (-,-,-) (+,-,-) (+,+,-) (-,+,-) (-,-,+) (+,-,+) (+,+,+) (-,+,+).
//
// Hex derivation (own): moving node a by delta moves the boundary by N_a delta, so
// dV/dx_a = sum over the 3 faces containing a of int N_a n dS. A bilinear face x(s, t) with corners
// p0 (0,0), p1 (1,0), p2 (1,1), p3 (0,1) has x_s = a + t g, x_t = c + s g with a = p1 - p0,
// c = p3 - p0, g = p0 - p1 + p2 - p3, so n = x_s x x_t = A + s B + t C (A = a x c, B = a x g,
// C = g x c) and the moments of the corner weights give
//   int N_0 n = A/4 + B/12 + C/12,  int N_1 n = A/4 + B/6 + C/12,
//   int N_2 n = A/4 + B/6 + C/6,    int N_3 n = A/4 + B/12 + C/6.
// V itself is (1/3) sum_a (x_a - x_c) . dV/dx_a (V is homogeneous of degree 3 and translation
// invariant).
#include <blastgran/core/vec.hpp>

#include <Eigen/Geometry>  // cross products

#include <algorithm>
#include <array>
#include <cmath>

namespace blastgran::fem {

template <int D>
struct ElementShape;

template <>
struct ElementShape<2> {
  static constexpr int nodes = 4;
  static constexpr int hourglass_modes = 1;
  /// Hourglass base vectors: products of natural coordinates not spanned by the linear field.
  static constexpr std::array<std::array<double, 4>, 1> hourglass{{{1.0, -1.0, 1.0, -1.0}}};
};

template <>
struct ElementShape<3> {
  static constexpr int nodes = 8;
  static constexpr int hourglass_modes = 4;
  // xi eta, eta zeta, zeta xi, xi eta zeta for xi = (-1,1,1,-1,-1,1,1,-1),
  // eta = (-1,-1,1,1,-1,-1,1,1), zeta = (-1,-1,-1,-1,1,1,1,1)
  static constexpr std::array<std::array<double, 8>, 4> hourglass{{{1, -1, 1, -1, 1, -1, 1, -1},
                                                                   {1, 1, -1, -1, -1, -1, 1, 1},
                                                                   {1, -1, -1, 1, -1, 1, 1, -1},
                                                                   {-1, 1, -1, 1, 1, -1, 1, -1}}};
  /// Faces with corner order counter-clockwise seen from outside (outward n = x_s x x_t).
  static constexpr std::array<std::array<int, 4>, 6> faces{
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
};

/// Volume, its gradient and the time-step length of one element.
template <int D>
struct ElementGeometry {
  double volume = 0.0;
  std::array<Vec<D>, ElementShape<D>::nodes> gradient;  ///< dV/dx_a
  double length = 0.0;  ///< V / (largest face area) in 3D, A / (longest edge) in 2D
};

inline ElementGeometry<2> element_geometry(const std::array<Vec<2>, 4>& x) {
  ElementGeometry<2> g;
  for (int a = 0; a < 4; ++a) {
    const Vec<2>& next = x[(a + 1) % 4];
    const Vec<2>& prev = x[(a + 3) % 4];
    g.gradient[a] = Vec<2>(0.5 * (next.y() - prev.y()), 0.5 * (prev.x() - next.x()));
  }
  const Vec<2> d1 = x[2] - x[0], d2 = x[3] - x[1];
  g.volume = 0.5 * (d1.x() * d2.y() - d1.y() * d2.x());
  const double longest = std::max({(x[1] - x[0]).squaredNorm(), (x[2] - x[1]).squaredNorm(),
                                   (x[3] - x[2]).squaredNorm(), (x[0] - x[3]).squaredNorm()});
  g.length = g.volume / std::sqrt(longest);
  return g;
}

/// The four subzones of a quad (E. J. Caramana and M. J. Shashkov, "Elimination of artificial grid
/// distortion and hourglass-type motions by means of Lagrangian subzonal masses and pressures",
/// J. Comput. Phys. 142, 521 (1998)): subzone a is the quadrilateral x_a, the midpoint of edge
/// a -> a+1, the centre (node average) and the midpoint of edge a-1 -> a. The four tile the quad
/// exactly, so their areas sum to the element area. gradient[a][b] = dA_a/dx_b.
struct SubzoneGeometry {
  std::array<double, 4> area{};                     ///< [m^2]
  std::array<std::array<Vec<2>, 4>, 4> gradient{};  ///< dA_subzone/dx_node [m]
};

/// Outward-normal gradient of a polygon's area with respect to vertex k: (1/2) perp(x_next - x_prev).
inline Vec<2> area_gradient(const Vec<2>& next, const Vec<2>& prev) {
  return Vec<2>(0.5 * (next.y() - prev.y()), 0.5 * (prev.x() - next.x()));
}

inline SubzoneGeometry subzone_geometry(const std::array<Vec<2>, 4>& x) {
  SubzoneGeometry s;
  const Vec<2> centre = 0.25 * (x[0] + x[1] + x[2] + x[3]);
  for (int a = 0; a < 4; ++a) {
    const int next = (a + 1) % 4, prev = (a + 3) % 4;
    // subzone corners v0..v3 (counter-clockwise) and their gradients dA/dv_k
    const std::array<Vec<2>, 4> v{x[a], Vec<2>(0.5 * (x[a] + x[next])), centre,
                                  Vec<2>(0.5 * (x[a] + x[prev]))};
    std::array<Vec<2>, 4> dv;
    for (int k = 0; k < 4; ++k) dv[k] = area_gradient(v[(k + 1) % 4], v[(k + 3) % 4]);
    const Vec<2> d1 = v[2] - v[0], d2 = v[3] - v[1];
    s.area[a] = 0.5 * (d1.x() * d2.y() - d1.y() * d2.x());
    // chain rule through v0 = x_a, v1 = (x_a + x_next)/2, v2 = sum x / 4, v3 = (x_a + x_prev)/2
    auto& g = s.gradient[a];
    for (int b = 0; b < 4; ++b) g[b] = 0.25 * dv[2];
    g[a] += dv[0] + 0.5 * (dv[1] + dv[3]);
    g[next] += 0.5 * dv[1];
    g[prev] += 0.5 * dv[3];
  }
  return s;
}

inline ElementGeometry<3> element_geometry(const std::array<Vec<3>, 8>& x) {
  ElementGeometry<3> g;
  for (auto& v : g.gradient) v.setZero();
  Vec<3> center = Vec<3>::Zero();
  for (const auto& p : x) center += p;
  center /= 8.0;
  double largest_face = 0.0;
  for (const auto& f : ElementShape<3>::faces) {
    const Vec<3> p0 = x[f[0]] - center, p1 = x[f[1]] - center, p2 = x[f[2]] - center, p3 = x[f[3]] - center;
    const Vec<3> a = p1 - p0, c = p3 - p0, gv = p0 - p1 + p2 - p3;
    const Vec<3> A = a.cross(c), B = a.cross(gv), C = gv.cross(c);
    const Vec<3> A4 = 0.25 * A, B12 = B / 12.0, C12 = C / 12.0;
    g.gradient[f[0]] += A4 + B12 + C12;
    g.gradient[f[1]] += A4 + 2.0 * B12 + C12;
    g.gradient[f[2]] += A4 + 2.0 * B12 + 2.0 * C12;
    g.gradient[f[3]] += A4 + B12 + 2.0 * C12;
    largest_face = std::max(largest_face, (A + 0.5 * B + 0.5 * C).squaredNorm());
  }
  double v = 0.0;
  for (int a = 0; a < 8; ++a) v += (x[a] - center).dot(g.gradient[a]);
  g.volume = v / 3.0;
  g.length = g.volume / std::sqrt(largest_face);
  return g;
}

}  // namespace blastgran::fem
