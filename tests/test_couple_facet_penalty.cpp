// The grain-facet penalty kernel (couple/facet_penalty.hpp) alone: the regions of a facet, action =
// reaction (forces and moments), and a grain seen through a mirror or rotation image of the charge.
// Tolerances: every quantity is a handful of roundings of numbers of order 1 (lengths in units of
// the facet size L, forces in units of k L), so 1e-14 relative is some 50 ulp; a wrong weight, a
// sign or a missing transpose is an error of order 1.
#include <blastgran/couple/facet_penalty.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <vector>

using namespace blastgran;
using namespace blastgran::couple;

namespace {

constexpr double L = 0.01;  // facet size [m]
constexpr double r = 1e-3;  // grain radius [m]
constexpr double k = 2e7;   // penalty stiffness [N/m]
constexpr double tol = 1e-14;

// 2D edge a -> b along +x; its outward normal (t_y, -t_x) points to -y.
const std::vector<Vec<2>> edge_nodes{Vec<2>(0.0, 0.0), Vec<2>(L, 0.0)};
const BoundaryFacet<2> edge{{0, 1}};

// 3D unit square in z = 0, corners counter-clockwise seen from +z: outward normal +z.
const std::vector<Vec<3>> quad_nodes{Vec<3>(0, 0, 0), Vec<3>(L, 0, 0), Vec<3>(L, L, 0), Vec<3>(0, L, 0)};
const BoundaryFacet<3> quad{{0, 1, 2, 3}};

template <int D>
FacetImageContact<D> direct(const Vec<D>& x, const BoundaryFacet<D>& f, const std::vector<Vec<D>>& nodes) {
  return facet_image_contact<D>(x, r, f, std::span<const Vec<D>>(nodes), dem::Transform<D>{}, k);
}

template <int D>
std::array<Vec<D>, BoundaryFacet<D>::nodes_per_facet> reactions(const FacetImageContact<D>& c,
                                                                const BoundaryFacet<D>& f) {
  std::array<Vec<D>, BoundaryFacet<D>::nodes_per_facet> node_force;
  node_force.fill(Vec<D>::Zero());
  add_reaction<D>(f, c.closest, c.penalty.force, node_force);
  return node_force;
}

double cross2(const Vec<2>& a, const Vec<2>& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

TEST_CASE("facet penalty 2D: interior, end points, behind, on the surface, out of reach") {
  SECTION("interior: the spring k delta along the edge normal, weights linear along the edge") {
    const auto c = direct<2>(Vec<2>(0.4 * L, -0.9 * r), edge, edge_nodes);
    CHECK(c.penalty.region == FacetRegion::interior);
    CHECK(c.closest.weight[0] == Approx(0.6).epsilon(tol));
    CHECK(c.closest.weight[1] == Approx(0.4).epsilon(tol));
    CHECK(c.penalty.overlap_m == Approx(0.1 * r).epsilon(1e-12));  // r - 0.9 r, cancellation 10x
    CHECK(std::abs(c.grain_force.x()) <= tol * k * r);
    CHECK(c.grain_force.y() == Approx(-k * 0.1 * r).epsilon(1e-12));
  }
  SECTION("end point: the normal points from the end point to the centre, in front of the plane or not") {
    for (const double side : {-1.0, 1.0}) {  // -1: in front of the edge's plane, +1: behind it
      const auto c = direct<2>(Vec<2>(-0.3 * r, side * 0.4 * r), edge, edge_nodes);
      CHECK(c.penalty.region == FacetRegion::end);
      CHECK(c.closest.weight[0] == 1.0);
      CHECK(c.penalty.overlap_m == Approx(0.5 * r).epsilon(tol));
      CHECK(c.penalty.normal.x() == Approx(-0.6).epsilon(tol));
      CHECK(c.penalty.normal.y() == Approx(side * 0.8).epsilon(tol));
      CHECK((c.grain_force - k * 0.5 * r * c.penalty.normal).norm() <= tol * k * r);
    }
  }
  SECTION("behind the edge, closest point inside: the grain went through the charge") {
    const auto c = direct<2>(Vec<2>(0.5 * L, 0.2 * r), edge, edge_nodes);
    CHECK(c.penalty.region == FacetRegion::behind);
    CHECK(c.penalty.has_force());
  }
  SECTION("centre on the edge: no normal, no force") {
    const auto c = direct<2>(Vec<2>(0.5 * L, 0.0), edge, edge_nodes);
    CHECK(c.penalty.region == FacetRegion::on_surface);
    CHECK_FALSE(c.penalty.has_force());
    CHECK(c.grain_force.isZero());
  }
  SECTION("out of reach: at exactly r and beyond") {
    for (const double gap : {1.0, 1.1}) {
      const auto c = direct<2>(Vec<2>(0.5 * L, -gap * r), edge, edge_nodes);
      CHECK(c.penalty.region == FacetRegion::out_of_reach);
      CHECK(c.grain_force.isZero());
    }
    CHECK(direct<2>(Vec<2>(L + 0.8 * r, -0.8 * r), edge, edge_nodes).penalty.region ==
          FacetRegion::out_of_reach);  // past the end point, 1.13 r from it
  }
}

TEST_CASE("facet penalty 3D: both triangles of the quad, edges, vertices, behind, out of reach") {
  const double h = 0.6 * r;  // height above the face: overlap 0.4 r
  SECTION("interior of triangle abc and of triangle acd: barycentric weights") {
    const auto c1 = direct<3>(Vec<3>(0.7 * L, 0.2 * L, h), quad, quad_nodes);
    CHECK(c1.penalty.region == FacetRegion::interior);
    const std::array<double, 4> w1{0.3, 0.5, 0.2, 0.0};
    for (int a = 0; a < 4; ++a) CHECK(c1.closest.weight[a] == Approx(w1[a]).margin(tol));
    const auto c2 = direct<3>(Vec<3>(0.2 * L, 0.7 * L, h), quad, quad_nodes);
    const std::array<double, 4> w2{0.3, 0.0, 0.2, 0.5};
    for (int a = 0; a < 4; ++a) CHECK(c2.closest.weight[a] == Approx(w2[a]).margin(tol));
    for (const auto* c : {&c1, &c2}) {
      CHECK(c->penalty.overlap_m == Approx(0.4 * r).epsilon(1e-13));
      CHECK((c->grain_force - Vec<3>(0, 0, k * 0.4 * r)).norm() <= 1e-13 * k * r);
    }
  }
  SECTION("edge: the normal from the edge point, two nodes share the reaction") {
    const auto c = direct<3>(Vec<3>(0.5 * L, -0.3 * r, 0.4 * r), quad, quad_nodes);
    CHECK(c.penalty.region == FacetRegion::interior);
    CHECK(c.closest.weight[0] == Approx(0.5).epsilon(tol));
    CHECK(c.closest.weight[1] == Approx(0.5).epsilon(tol));
    CHECK(c.penalty.overlap_m == Approx(0.5 * r).epsilon(tol));
    CHECK((c.penalty.normal - Vec<3>(0, -0.6, 0.8)).norm() <= tol);
  }
  SECTION("vertex: all the reaction on one node, any side of the plane") {
    for (const double side : {1.0, -1.0}) {
      const auto c = direct<3>(Vec<3>(-0.2 * r, -0.4 * r, side * 0.4 * r), quad, quad_nodes);
      CHECK(c.penalty.region == FacetRegion::end);
      CHECK(c.closest.weight[0] == 1.0);
      CHECK(c.penalty.overlap_m == Approx(0.4 * r).epsilon(tol));
    }
  }
  SECTION("behind the face, out of reach") {
    CHECK(direct<3>(Vec<3>(0.5 * L, 0.5 * L, -h), quad, quad_nodes).penalty.region == FacetRegion::behind);
    CHECK(direct<3>(Vec<3>(0.5 * L, 0.5 * L, r), quad, quad_nodes).penalty.region ==
          FacetRegion::out_of_reach);
    CHECK(direct<3>(Vec<3>(L + 0.6 * r, L + 0.6 * r, 0.6 * r), quad, quad_nodes).penalty.region ==
          FacetRegion::out_of_reach);  // 1.04 r from the corner c
  }
}

TEST_CASE("facet penalty: action = reaction, forces and moments, over a grid of grain positions") {
  // The nodal reactions -N_a F sum to -F, and with F applied at the closest point p = sum_a N_a x_a
  // their moment cancels F's (about any point; here the origin, lever arms <= 1.2 L).
  int contacts2 = 0, contacts3 = 0;
  for (int i = -2; i <= 12; ++i)
    for (int j = -2; j <= 2; ++j) {
      const Vec<2> x(0.1 * L * i, 0.45 * r * j + 0.05 * r);  // 0.05 r to 0.95 r from the edge
      const auto c = direct<2>(x, edge, edge_nodes);
      if (!c.penalty.has_force()) continue;
      ++contacts2;
      const auto f = reactions<2>(c, edge);
      const double F = c.grain_force.norm();
      CHECK((c.grain_force + f[0] + f[1]).norm() <= tol * F);
      const double moment =
          cross2(c.closest.point, c.grain_force) + cross2(edge_nodes[0], f[0]) + cross2(edge_nodes[1], f[1]);
      CHECK(std::abs(moment) <= tol * L * F);
    }
  for (int i = -2; i <= 12; ++i)
    for (int j = -2; j <= 12; ++j) {
      const Vec<3> x(0.1 * L * i, 0.1 * L * j, 0.3 * r);
      const auto c = direct<3>(x, quad, quad_nodes);
      if (!c.penalty.has_force()) continue;
      ++contacts3;
      const auto f = reactions<3>(c, quad);
      const double F = c.grain_force.norm();
      Vec<3> sum = c.grain_force, moment = c.closest.point.cross(c.grain_force);
      for (int a = 0; a < 4; ++a) {
        sum += f[a];
        moment += quad_nodes[a].cross(f[a]);
      }
      CHECK(sum.norm() <= tol * F);
      CHECK(moment.norm() <= tol * L * F);
    }
  CHECK(contacts2 == 55);   // 11 positions along the edge (0.1 L = r apart) x 5 heights
  CHECK(contacts3 == 121);  // 11 x 11 positions over the face
}

TEST_CASE("facet penalty through an image: as the contact with the image facet in the full geometry") {
  // A grain at x touching T(f) is evaluated as T^-1(x) against f. Independently, map f's nodes by T
  // and evaluate x against the image facet directly: same force on the grain, and the reaction on
  // f's nodes is the image facet's reaction carried back by A^T.
  auto check = [](const auto& T, const auto& x, const auto& f, const auto& nodes) {
    constexpr int D = std::decay_t<decltype(x)>::RowsAtCompileTime;
    const auto seen = facet_image_contact<D>(x, r, f, std::span<const Vec<D>>(nodes), T, k);
    std::vector<Vec<D>> image_nodes;
    for (const auto& n : nodes) image_nodes.push_back(T.apply(n));
    const auto full = direct<D>(x, f, image_nodes);
    REQUIRE(seen.penalty.has_force());
    REQUIRE(full.penalty.has_force());
    const double F = full.grain_force.norm();
    CHECK(seen.penalty.overlap_m == Approx(full.penalty.overlap_m).epsilon(1e-12));
    CHECK((seen.grain_force - full.grain_force).norm() <= 1e-12 * F);
    const auto back = reactions<D>(seen, f), there = reactions<D>(full, f);
    for (std::size_t a = 0; a < back.size(); ++a)
      CHECK((back[a] - T.linear.transpose() * there[a]).norm() <= 1e-12 * F);
  };
  SECTION("2D mirror x -> -x and rotation by 30 degrees about the origin") {
    dem::Transform<2> mirror;
    mirror.linear << -1, 0, 0, 1;
    check(mirror, Vec<2>(-0.3 * L, -0.5 * r), edge, edge_nodes);
    dem::Transform<2> rotation;
    const double a = std::numbers::pi / 6;
    rotation.linear << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    const Vec<2> x = rotation.apply(Vec<2>(0.7 * L, -0.6 * r));
    check(rotation, x, edge, edge_nodes);
    // and the kernel finds the contact in f's frame at the pre-image of x
    const auto c = facet_image_contact<2>(x, r, edge, std::span<const Vec<2>>(edge_nodes), rotation, k);
    CHECK((c.y - Vec<2>(0.7 * L, -0.6 * r)).norm() <= tol * L);
    CHECK(c.penalty.region == FacetRegion::interior);
  }
  SECTION("3D mirror z -> -z and rotation by 90 degrees about z with a shift") {
    dem::Transform<3> mirror;
    mirror.linear = Mat<3>::Identity();
    mirror.linear(2, 2) = -1;
    check(mirror, Vec<3>(0.3 * L, 0.6 * L, -0.5 * r), quad, quad_nodes);
    dem::Transform<3> rotation;
    rotation.linear << 0, -1, 0, 1, 0, 0, 0, 0, 1;
    rotation.shift = Vec<3>(0.0, 0.0, 2 * L);
    check(rotation, rotation.apply(Vec<3>(0.8 * L, 0.1 * L, 0.7 * r)), quad, quad_nodes);
  }
}
