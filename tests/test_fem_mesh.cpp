// O-grid ("butterfly") disc meshes: exact polygon areas, conformity (every interior edge shared
// by two elements, the unshared edges are exactly the outer boundary and the symmetry lines),
// boundary facets and symmetry entries, element quality.
#include <blastgran/core/rng.hpp>
#include <blastgran/fem/mesh_generators.hpp>

#include <Eigen/LU>  // determinant
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <utility>

using namespace blastgran::fem;
using blastgran::Vec;

namespace {

using Edge = std::pair<int, int>;

std::map<Edge, int> edge_use(const Mesh<2>& mesh) {
  std::map<Edge, int> use;
  for (const auto& q : mesh.elements)
    for (int a = 0; a < 4; ++a) ++use[std::minmax(q[a], q[(a + 1) % 4])];
  return use;
}

// area of the polygon inscribed in the arc: the boundary nodes lie on r = R, the straight edges
// between them cut off circular segments
double inscribed_area(double R, double angle, int arc_edges) {
  return 0.5 * arc_edges * R * R * std::sin(angle / arc_edges);
}

}  // namespace

TEST_CASE("Full butterfly disc is a conforming mesh of the inscribed polygon", "[fem][mesh]") {
  for (int N : {4, 10, 41}) {
    DiscMeshOptions o;
    o.radius_m = 0.012;
    o.cells_per_radius = N;
    const auto mesh = disc_mesh(o);
    const int nc = static_cast<int>(std::lround(0.5 * N)), nr = N - nc;
    CHECK(mesh.element_count() == 4 * (nc * nc + 2 * nc * nr));
    CHECK(static_cast<int>(mesh.outer_boundary.size()) == 8 * nc);
    CHECK(mesh.symmetry.empty());
    // area: exact to round-off (shoelace sums of a tiling of the polygon)
    CHECK(mesh_area(mesh) == Approx(inscribed_area(o.radius_m, 2 * std::numbers::pi, 8 * nc)).epsilon(1e-12));
    // conformity and Euler's formula for a disc: V - E + F = 1
    const auto use = edge_use(mesh);
    std::set<Edge> unshared;
    for (const auto& [edge, count] : use) {
      CHECK(count <= 2);
      if (count == 1) unshared.insert(edge);
    }
    std::set<Edge> boundary;
    for (const auto& f : mesh.outer_boundary) boundary.insert(std::minmax(f.nodes[0], f.nodes[1]));
    CHECK(unshared == boundary);
    CHECK(mesh.node_count() - static_cast<int>(use.size()) + mesh.element_count() == 1);
    // boundary facets: nodes on r = R, outward normal (t_y, -t_x), edge of its element
    for (const auto& f : mesh.outer_boundary) {
      const Vec<2> a = mesh.nodes[f.nodes[0]], b = mesh.nodes[f.nodes[1]];
      CHECK(a.norm() == Approx(o.radius_m).epsilon(1e-12));
      CHECK(b.norm() == Approx(o.radius_m).epsilon(1e-12));
      const Vec<2> t = b - a, n(t.y(), -t.x());
      CHECK(n.dot(0.5 * (a + b)) > 0.0);
      const auto& q = mesh.elements[f.element];
      bool found = false;
      for (int k = 0; k < 4; ++k) found = found || (q[k] == f.nodes[0] && q[(k + 1) % 4] == f.nodes[1]);
      CHECK(found);
    }
  }
}

TEST_CASE("Butterfly elements are well shaped and about h in size", "[fem][mesh]") {
  DiscMeshOptions o;
  o.cells_per_radius = 40;
  const auto mesh = disc_mesh(o);
  const double h = o.radius_m / o.cells_per_radius;
  double min_edge = 1e9, max_edge = 0, min_angle = 180, max_angle = 0;
  for (const auto& q : mesh.elements)
    for (int a = 0; a < 4; ++a) {
      const Vec<2> p = mesh.nodes[q[a]], prev = mesh.nodes[q[(a + 3) % 4]], next = mesh.nodes[q[(a + 1) % 4]];
      min_edge = std::min(min_edge, (next - p).norm());
      max_edge = std::max(max_edge, (next - p).norm());
      const double angle =
          std::acos((prev - p).normalized().dot((next - p).normalized())) * 180 / std::numbers::pi;
      min_angle = std::min(min_angle, angle);
      max_angle = std::max(max_angle, angle);
    }
  INFO("edges " << min_edge / h << " .. " << max_edge / h << " h, angles " << min_angle << " .. "
                << max_angle);
  // the layout: radial spacing on the diagonal (R - 1.18 a)/(N - nc) = 0.82 h, arc spacing pi R/(4 nc) = 1.57
  // h
  CHECK(min_edge > 0.75 * h);
  CHECK(max_edge < 1.7 * h);
  CHECK(min_angle > 50.0);   // measured 53 deg at the kite corner (blend 0.5)
  CHECK(max_angle < 135.0);  // measured 128 deg
}

TEST_CASE("Disc sectors carry symmetry rollers", "[fem][mesh]") {
  SECTION("quadrant") {
    DiscMeshOptions o;
    o.cells_per_radius = 12;
    o.sector_angle_deg = 90;
    const auto mesh = disc_mesh(o);
    CHECK(mesh_area(mesh) ==
          Approx(inscribed_area(o.radius_m, 0.5 * std::numbers::pi, 2 * 6)).epsilon(1e-12));
    // N + 1 nodes on each axis, the origin on both
    CHECK(mesh.symmetry.size() == 2u * (o.cells_per_radius + 1));
    std::map<int, int> per_node;
    for (const auto& s : mesh.symmetry) {
      const Vec<2> x = mesh.nodes[s.node];
      CHECK(std::abs(x.dot(s.normal)) < 1e-15);
      ++per_node[s.node];
    }
    int origin = -1;
    for (int i = 0; i < mesh.node_count(); ++i)
      if (mesh.nodes[i].norm() < 1e-15) origin = i;
    REQUIRE(origin >= 0);
    CHECK(per_node[origin] == 2);
    // the unshared edges are the outer arc plus the two symmetry rays
    int unshared = 0;
    for (const auto& [edge, count] : edge_use(mesh)) unshared += count == 1;
    CHECK(unshared == static_cast<int>(mesh.outer_boundary.size()) + 2 * o.cells_per_radius);
  }
  SECTION("half disc and a 60 degree wedge") {
    DiscMeshOptions o;
    o.cells_per_radius = 10;
    o.sector_angle_deg = 180;
    auto mesh = disc_mesh(o);
    CHECK(mesh_area(mesh) == Approx(inscribed_area(o.radius_m, std::numbers::pi, 4 * 5)).epsilon(1e-12));
    CHECK(mesh.symmetry.size() == 2u * o.cells_per_radius + 1);
    o.sector_angle_deg = 60;
    mesh = disc_mesh(o);
    CHECK(mesh_area(mesh) == Approx(inscribed_area(o.radius_m, std::numbers::pi / 3, 2 * 5)).epsilon(1e-12));
    const Vec<2> n1(-std::sin(std::numbers::pi / 3), std::cos(std::numbers::pi / 3));
    int on_second_ray = 0;
    for (const auto& s : mesh.symmetry) on_second_ray += (s.normal - n1).norm() < 1e-14;
    CHECK(on_second_ray == o.cells_per_radius + 1);
  }
}

TEST_CASE("Disc mesh options are checked", "[fem][mesh][input]") {
  DiscMeshOptions o;
  o.sector_angle_deg = 22.5;
  CHECK_THROWS_WITH(disc_mesh(o), Catch::Contains("sector angle = 22.5 deg"));
  o.sector_angle_deg = 90;
  o.cells_per_radius = 1;
  CHECK_THROWS_AS(disc_mesh(o), blastgran::InputError);
  Mesh<2> bad;
  bad.nodes = {Vec<2>(0, 0), Vec<2>(0, 1), Vec<2>(1, 1), Vec<2>(1, 0)};  // clockwise
  bad.elements = {{0, 1, 2, 3}};
  CHECK_THROWS_WITH(validate(bad), Catch::Contains("element 0") && Catch::Contains("area -1"));
}

// ---- 3D ------------------------------------------------------------------------------------

namespace {

// volume of the trilinear hex by 2x2x2 Gauss quadrature of det J (exact: det J has degree <= 2 in
// each natural coordinate), independent of the face-moment formula in element_geometry()
double hex_volume_by_quadrature(const std::array<Vec<3>, 8>& x) {
  const double xi_a[8] = {-1, 1, 1, -1, -1, 1, 1, -1}, eta_a[8] = {-1, -1, 1, 1, -1, -1, 1, 1},
               zeta_a[8] = {-1, -1, -1, -1, 1, 1, 1, 1};
  const double g = 1.0 / std::sqrt(3.0);
  double v = 0;
  for (double xi : {-g, g})
    for (double eta : {-g, g})
      for (double zeta : {-g, g}) {
        Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
        for (int a = 0; a < 8; ++a) {
          const double dxi = xi_a[a] * (1 + eta_a[a] * eta) * (1 + zeta_a[a] * zeta) / 8;
          const double deta = eta_a[a] * (1 + xi_a[a] * xi) * (1 + zeta_a[a] * zeta) / 8;
          const double dzeta = zeta_a[a] * (1 + xi_a[a] * xi) * (1 + eta_a[a] * eta) / 8;
          J.col(0) += dxi * x[a];
          J.col(1) += deta * x[a];
          J.col(2) += dzeta * x[a];
        }
        v += J.determinant();
      }
  return v;
}

}  // namespace

TEST_CASE("Hex volume and its gradient are exact", "[fem][mesh][hex]") {
  std::array<Vec<3>, 8> cube;
  const double xi_a[8] = {0, 1, 1, 0, 0, 1, 1, 0}, eta_a[8] = {0, 0, 1, 1, 0, 0, 1, 1},
               zeta_a[8] = {0, 0, 0, 0, 1, 1, 1, 1};
  for (int a = 0; a < 8; ++a) cube[a] = Vec<3>(xi_a[a], eta_a[a], zeta_a[a]);
  const auto g = element_geometry(cube);
  CHECK(g.volume == Approx(1.0).epsilon(1e-15));
  CHECK((g.gradient[0] - Vec<3>(-0.25, -0.25, -0.25)).norm() < 1e-15);  // quarter of 3 unit faces
  CHECK((g.gradient[6] - Vec<3>(0.25, 0.25, 0.25)).norm() < 1e-15);
  CHECK(g.length == Approx(1.0));
  // a distorted hex with warped faces
  blastgran::Rng rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    std::array<Vec<3>, 8> x;
    for (int a = 0; a < 8; ++a)
      x[a] = 1e-3 * (cube[a] + 0.2 * Vec<3>(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
    const auto gx = element_geometry(x);
    CHECK(gx.volume == Approx(hex_volume_by_quadrature(x)).epsilon(1e-12));
    // V is linear in each single coordinate, so a central difference is exact up to round-off
    for (int a = 0; a < 8; ++a)
      for (int d = 0; d < 3; ++d) {
        auto xp = x, xm = x;
        xp[a][d] += 1e-6;
        xm[a][d] -= 1e-6;
        const double fd = (element_geometry(xp).volume - element_geometry(xm).volume) / 2e-6;
        CHECK(gx.gradient[a][d] == Approx(fd).epsilon(1e-7).margin(1e-15));
      }
  }
}

TEST_CASE("O-grid ball is a conforming hex mesh", "[fem][mesh][ball]") {
  for (int N : {4, 9}) {
    BallMeshOptions o;
    o.cells_per_radius = N;
    const auto mesh = ball_mesh(o);
    const int nc = static_cast<int>(std::lround(0.5 * N)), nr = N - nc;
    CHECK(mesh.element_count() == 8 * (nc * nc * nc + 3 * nc * nc * nr));
    CHECK(static_cast<int>(mesh.outer_boundary.size()) == 24 * nc * nc);
    // faces: shared by at most two hexes; the unshared ones are exactly the outer boundary
    std::map<std::array<int, 4>, int> faces;
    std::set<std::pair<int, int>> edges;
    for (const auto& h : mesh.elements)
      for (const auto& f : ElementShape<3>::faces) {
        std::array<int, 4> key{h[f[0]], h[f[1]], h[f[2]], h[f[3]]};
        for (int k = 0; k < 4; ++k) edges.insert(std::minmax(key[k], key[(k + 1) % 4]));
        std::sort(key.begin(), key.end());
        ++faces[key];
      }
    std::set<std::array<int, 4>> unshared, boundary;
    for (const auto& [key, count] : faces) {
      CHECK(count <= 2);
      if (count == 1) unshared.insert(key);
    }
    for (const auto& f : mesh.outer_boundary) {
      auto key = f.nodes;
      std::sort(key.begin(), key.end());
      boundary.insert(key);
      const Vec<3> p0 = mesh.nodes[f.nodes[0]], p1 = mesh.nodes[f.nodes[1]], p2 = mesh.nodes[f.nodes[2]],
                   p3 = mesh.nodes[f.nodes[3]];
      for (const auto& p : {p0, p1, p2, p3}) CHECK(p.norm() == Approx(o.radius_m).epsilon(1e-12));
      CHECK((p2 - p0).cross(p3 - p1).dot(p0 + p2) > 0.0);  // outward
    }
    CHECK(unshared == boundary);
    // Euler characteristic of a ball: V - E + F - C = 1
    CHECK(mesh.node_count() - static_cast<long>(edges.size()) + static_cast<long>(faces.size()) -
              mesh.element_count() ==
          1);
    // volume: the boundary is made of bilinear patches inscribed in the sphere, so the volume
    // falls short by O(h^2); 8 % at N = 4 and 2 % at N = 9 bound it
    const double sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(o.radius_m, 3);
    const double deficit = 1.0 - mesh_volume(mesh) / sphere;
    INFO("N = " << N << ": volume deficit " << deficit);
    CHECK(deficit > 0.0);
    CHECK(deficit < (N == 4 ? 0.08 : 0.02));
  }
}

TEST_CASE("Ball octant carries rollers on its three planes", "[fem][mesh][ball]") {
  BallMeshOptions o;
  o.cells_per_radius = 6;
  o.octant = true;
  const auto mesh = ball_mesh(o);
  const auto full = ball_mesh(BallMeshOptions{o.radius_m, o.cells_per_radius, false, 0.5, 0.5});
  CHECK(8 * mesh.element_count() == full.element_count());
  CHECK(8.0 * mesh_volume(mesh) == Approx(mesh_volume(full)).epsilon(1e-12));
  std::map<int, int> per_node;
  for (const auto& s : mesh.symmetry) {
    CHECK(std::abs(mesh.nodes[s.node].dot(s.normal)) < 1e-15);
    ++per_node[s.node];
  }
  int on_three = 0;
  for (const auto& [node, count] : per_node) on_three += count == 3;
  CHECK(on_three == 1);  // only the origin lies on all three planes
}
