// Ghost images near symmetry boundaries (dem/ghosts.hpp): the images lie where the transform
// puts them, only grains within reach of a boundary get images, a grain on a mirror plane is
// not its own image, and an update moves the images with their owners.
#include <blastgran/dem/ghosts.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

using namespace blastgran;
using namespace blastgran::dem;

TEST_CASE("ghosts: a mirror wedge images the grains near its planes only", "[dem][ghosts]") {
  // Wedge 0 <= angle <= 45 degrees between two mirror lines: a group of 8 transforms.
  const auto wedge = Symmetry<2>::mirror_wedge(0.25 * std::numbers::pi);
  REQUIRE(wedge.size() == 8);
  const double reach = 1e-3;  // m
  const double a = std::numbers::pi / 8;
  const std::vector<Vec<2>> x{
      {1e-2, 4e-4},                              // 0.4 mm above the mirror y = 0
      {1e-2 * std::cos(a), 1e-2 * std::sin(a)},  // mid-angle, 3.8 mm from both planes
      {2e-4, 1e-4},                              // near the apex: close to every image
      {2e-2, 0.0},                               // on the mirror y = 0
  };
  const std::vector<Vec<2>> v{{1.0, 2.0}, {3.0, 4.0}, {5.0, 6.0}, {7.0, 8.0}};
  GhostImages<2> ghosts;
  ghosts.make(wedge, x, reach);

  auto images_of = [&](std::uint32_t owner) {
    std::vector<std::size_t> found;
    for (std::size_t g = 0; g < ghosts.size(); ++g)
      if (ghosts.owner[g] == owner) found.push_back(g);
    return found;
  };
  // Grain 0: only its reflection across y = 0 lands near the wedge.
  const auto g0 = images_of(0);
  REQUIRE(g0.size() == 1);
  CHECK(wedge.transforms()[std::size_t(ghosts.transform[g0[0]])].linear.isApprox(Mat<2>{{1, 0}, {0, -1}}));
  CHECK(ghosts.position_of(g0[0], wedge, x).isApprox(Vec<2>(1e-2, -4e-4), 1e-14));
  CHECK(ghosts.velocity_of(g0[0], wedge, v).isApprox(Vec<2>(1.0, -2.0), 1e-14));
  // Grain 1 is farther than reach from both planes.
  CHECK(images_of(1).empty());
  // Grain 2, 0.22 mm from the apex: all 7 images are within reach of the domain.
  CHECK(images_of(2).size() == 7);
  // Grain 3 lies on the plane y = 0: its reflection is itself (none); the reflection across
  // the 45-degree line is far, so no image at all.
  CHECK(images_of(3).empty());
  // Every image is T(x_owner), A_T v_owner.
  for (std::size_t g = 0; g < ghosts.size(); ++g) {
    const auto& t = wedge.transforms()[std::size_t(ghosts.transform[g])];
    CHECK(ghosts.transform[g] > 0);
    CHECK(ghosts.position_of(g, wedge, x) == t.apply(x[ghosts.owner[g]]));
    CHECK(ghosts.velocity_of(g, wedge, v) == t.linear * v[ghosts.owner[g]]);
  }
  // A reflection of a grain onto itself would be a self-mirror contact; of another, not.
  CHECK(ghosts.self_mirror(std::uint32_t(g0[0]), 0, wedge));
  CHECK(ghosts.weight(std::uint32_t(g0[0]), 0, wedge) == 0.5);
  CHECK_FALSE(ghosts.self_mirror(std::uint32_t(g0[0]), 2, wedge));
  CHECK(ghosts.weight(std::uint32_t(g0[0]), 2, wedge) == 1.0);
  CHECK(ghosts.valid(x.size(), wedge));
  CHECK_FALSE(ghosts.valid(0, wedge));  // owners beyond the grain count
}

TEMPLATE_TEST_CASE_SIG("ghosts: a rotational sector images a grain near a face across the other face",
                       "[dem][ghosts]", ((int D), D), 2, 3) {
  const double theta = std::numbers::pi / 3;  // 60-degree sector
  const auto sector = Symmetry<D>::rotational_sector(theta);
  const double reach = 5e-4, r = 1e-2, phi = 0.01;  // m, m, rad: 0.1 mm above the face angle 0
  Vec<D> x0 = Vec<D>::Zero(), x1 = Vec<D>::Zero(), v0 = Vec<D>::Zero();
  x0[0] = r * std::cos(phi);
  x0[1] = r * std::sin(phi);
  x1[0] = r * std::cos(theta / 2);  // mid-sector: far from both faces
  x1[1] = r * std::sin(theta / 2);
  v0[0] = 1.0;
  if constexpr (D == 3) {
    x0[2] = x1[2] = 3e-3;
    v0[2] = -2.0;
  }
  const std::vector<Vec<D>> x{x0, x1}, v{v0, Vec<D>::Zero()};
  GhostImages<D> ghosts;
  ghosts.make(sector, x, reach);
  // One image, rotated by +theta: just beyond the face at angle theta.
  REQUIRE(ghosts.size() == 1);
  CHECK(ghosts.owner[0] == 0);
  CHECK(ghosts.transform[0] == 1);
  CHECK(ghosts.position_of(0, sector, x)[0] == Approx(r * std::cos(theta + phi)).epsilon(1e-13));
  CHECK(ghosts.position_of(0, sector, x)[1] == Approx(r * std::sin(theta + phi)).epsilon(1e-13));
  CHECK(ghosts.velocity_of(0, sector, v)[0] == Approx(std::cos(theta)).epsilon(1e-13));
  CHECK(ghosts.velocity_of(0, sector, v)[1] == Approx(std::sin(theta)).epsilon(1e-13));
  if constexpr (D == 3) {
    CHECK(ghosts.position_of(0, sector, x)[2] == 3e-3);  // the axis is z: heights do not change
    CHECK(ghosts.velocity_of(0, sector, v)[2] == -2.0);
  }
  CHECK_FALSE(ghosts.self_mirror(0, 0, sector));  // a rotation is not its own inverse
  CHECK(ghosts.weight(0, 0, sector) == 1.0);
}

TEST_CASE("ghosts: the images move with their owners", "[dem][ghosts]") {
  const auto mirror = Symmetry<3>::octant();
  const double reach = 1e-3;
  std::vector<Vec<3>> x{{2e-4, 5e-3, 5e-3}, {5e-3, 5e-3, 5e-3}};
  std::vector<Vec<3>> v{{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}};
  GhostImages<3> ghosts;
  ghosts.make(mirror, x, reach);
  REQUIRE(ghosts.size() == 1);  // grain 0 across x = 0; grain 1 is 5 mm from every plane
  CHECK(ghosts.position_of(0, mirror, x) == Vec<3>(-2e-4, 5e-3, 5e-3));
  CHECK(ghosts.velocity_of(0, mirror, v) == Vec<3>(-1.0, 0.0, 0.0));
  // Owners move (grain 0 now 0.5 mm from the plane, moving away): same images, new places.
  x[0] = Vec<3>(5e-4, 4e-3, 6e-3);
  v[0] = Vec<3>(2.0, -1.0, 0.5);
  x[1] = Vec<3>(1e-4, 1e-4, 1e-4);  // moved near the corner: no image until the next make()
  REQUIRE(ghosts.size() == 1);
  CHECK(ghosts.owner[0] == 0);
  CHECK(ghosts.position_of(0, mirror, x) == Vec<3>(-5e-4, 4e-3, 6e-3));
  CHECK(ghosts.velocity_of(0, mirror, v) == Vec<3>(-2.0, -1.0, 0.5));
  // A new make() sees grain 1 at the corner: 7 images (every reflection of the octant group).
  ghosts.make(mirror, x, reach);
  std::size_t of_1 = 0;
  for (std::size_t g = 0; g < ghosts.size(); ++g) of_1 += ghosts.owner[g] == 1;
  CHECK(of_1 == 7);
  CHECK(ghosts.size() == 8);
}

TEST_CASE("ghosts: no symmetry, no images", "[dem][ghosts]") {
  const std::vector<Vec<2>> x{{0.0, 0.0}, {1e-4, 0.0}}, v{{0.0, 0.0}, {0.0, 0.0}};
  GhostImages<2> ghosts;
  ghosts.make(Symmetry<2>::none(), x, 1.0);
  CHECK(ghosts.size() == 0);
}
