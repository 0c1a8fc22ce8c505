// Scene options (scene/buried_blast.hpp, scene/sector.hpp): every value is checked where it
// enters, and the message names the option, the value and the limit; options that do not apply
// to the system are refused, not ignored; what the scene reports is what its mesh uses.
#include <blastgran/scene/buried_blast.hpp>

#include <catch2/catch.hpp>

#include "input_error.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

using namespace blastgran;
using scene::SceneOptions;

namespace {

using blastgran::testing::error_of;

constexpr double inf = std::numeric_limits<double>::infinity();

}  // namespace

TEST_CASE("sector angles: 360 or 180/n for the scene, 360/n or 180/n for the packer", "[scene][sector]") {
  using scene::check_sector_angle;
  const auto& scene_rule = scene::scene_sector_rule;
  CHECK(check_sector_angle(360.0, scene_rule) == 1);
  CHECK(check_sector_angle(90.0, scene_rule) == 4);
  CHECK(check_sector_angle(22.5, scene_rule) == 16);
  CHECK(check_sector_angle(180.0 / 7.0, scene_rule) == 14);
  CHECK(check_sector_angle(2.8125, scene_rule) == 128);
  for (double bad : {720.0, inf, -inf, 1e308, 360.0001, 1.0, 180.0, 100.0, 0.0, -30.0, std::nan("")})
    CHECK_THROWS_AS(check_sector_angle(bad, scene_rule), InputError);
  CHECK_THAT(error_of([&] { check_sector_angle(1.0, scene_rule); }),
             Catch::EndsWith("nearest allowed: 2.8125 (180/64)"));
  CHECK_THAT(error_of([&] { check_sector_angle(inf, scene_rule); }),
             Catch::StartsWith("sector angle inf deg must be 360 (full ring) or 180/n (mirror wedge)"));
  const auto periodic = scene::pack_sector_rule(false), mirror = scene::pack_sector_rule(true);
  CHECK(check_sector_angle(360.0, periodic) == 1);
  CHECK(check_sector_angle(120.0, periodic) == 3);
  CHECK(check_sector_angle(7.2, periodic) == 50);
  CHECK(check_sector_angle(180.0, mirror) == 2);
  CHECK_THAT(
      error_of([&] { check_sector_angle(7.0, periodic, "pack: --sector"); }),
      Catch::StartsWith("pack: --sector 7 deg must be 360/n (periodic)") &&
          Catch::EndsWith("nearest allowed: 6.923076923076923 (360/52) or 7.0588235294117645 (360/51)"));
  CHECK_THROWS_AS(check_sector_angle(120.0, mirror), InputError);  // 180/1.5
}

TEST_CASE("SceneOptions::validate names the physical parameter and its range", "[scene][options]") {
  const auto message = [](auto change) {
    SceneOptions o;
    change(o);
    return error_of([&] { o.validate(); });
  };
  CHECK(message([](SceneOptions&) {}).empty());
  CHECK_THAT(message([](SceneOptions& o) { o.grain_density = 1e308; }),
             Catch::StartsWith("grain density 1e+308 kg/m^3") && Catch::Contains("(0, 1e5]"));
  CHECK_THAT(message([](SceneOptions& o) { o.youngs_modulus = inf; }),
             Catch::StartsWith("Young's modulus inf Pa") && Catch::Contains("(0, 1e13]"));
  CHECK_THAT(message([](SceneOptions& o) { o.shear_modulus = std::nan(""); }),
             Catch::StartsWith("shear modulus nan Pa"));
  CHECK_THAT(message([](SceneOptions& o) { o.friction = inf; }), Catch::StartsWith("friction mu = inf"));
  CHECK_THAT(message([](SceneOptions& o) { o.skin_m = inf; }), Catch::StartsWith("skin inf m"));
  CHECK_THAT(message([](SceneOptions& o) { o.penalty_factor = 1e9; }),
             Catch::StartsWith("penalty factor 1000000000"));
  CHECK_THAT(message([](SceneOptions& o) { o.psd_sigma_m = 1e-20; }),
             Catch::StartsWith("grain size sigma 1e-20 m"));
  CHECK_THAT(message([](SceneOptions& o) { o.max_energy_error = inf; }),
             Catch::StartsWith("energy balance limit inf"));
  CHECK_THAT(message([](SceneOptions& o) { o.sector_deg = 720.0; }),
             Catch::StartsWith("sector angle 720 deg"));
  CHECK_THAT(message([](SceneOptions& o) { o.domain = "quadrant"; }),
             Catch::StartsWith("3D domain 'quadrant'"));
}

TEST_CASE("domain options that do not apply to the system are refused", "[scene][options]") {
  SceneOptions c;
  c.label = "C-12-24-0.8";
  const auto ring = model::parse_label(c.label);
  SceneOptions s;
  s.label = "S-12-24-0.6";
  const auto shell = model::parse_label(s.label);
  CHECK_NOTHROW(scene::check_domain_options(c, ring, true, false));
  CHECK_NOTHROW(scene::check_domain_options(s, shell, false, true));
  CHECK_NOTHROW(scene::check_domain_options(s, shell, false, false));
  CHECK_THAT(error_of([&] { scene::check_domain_options(s, shell, true, false); }),
             Catch::StartsWith("--sector 90 deg applies to cylindrical (C) systems only"));
  CHECK_THAT(error_of([&] { scene::check_domain_options(c, ring, false, true); }),
             Catch::StartsWith("--domain 'octant' applies to spherical (S) systems only"));
  c.sector_deg = 22.5;
  c.charge_inner_fraction = 0.8;
  CHECK_THAT(
      error_of([&] { scene::check_domain_options(c, ring, true, false); }),
      Catch::StartsWith("charge inner fraction 0.8 is not used by the polar charge mesh of a 22.5 deg"));
  CHECK_THROWS_AS(scene::BuriedBlast<2>(c), InputError);  // the library refuses it too
  c.sector_deg = 45.0;                                    // a kite wedge: the core block sets the facets
  CHECK_NOTHROW(scene::check_domain_options(c, ring, true, false));
}

TEST_CASE("a polar wedge reports no core block; its facets follow the grains", "[scene][charge]") {
  SceneOptions o;
  o.label = "C-12-24-0.8";
  o.sector_deg = 22.5;
  const scene::BuriedBlast<2> polar(o);
  CHECK(polar.polar_mesh());
  CHECK(std::isnan(polar.charge_inner_fraction()));  // summary.json: null, not a fraction
  CHECK(polar.charge_polar_arc_width() >= 0.55);
  const double ratio = polar.facet_to_grain_ratio();
  INFO("polar facets / d_mean = " << ratio);
  CHECK(ratio >= 3.0);  // the paper's converged range 3-10
  CHECK(ratio <= 10.0);
  o.sector_deg = 45.0;
  const scene::BuriedBlast<2> kite(o);
  CHECK_FALSE(kite.polar_mesh());
  CHECK(kite.charge_inner_fraction() > 0.0);
  CHECK(std::isnan(kite.charge_polar_arc_width()));
}

TEST_CASE("the automatic polar mesh keeps the facets in 3-10 d where the arc allows (issue 12)",
          "[scene][charge]") {
  // C-20-60-0.7 at 22.5 deg: the arc R theta = 7.85 mm admits facets of R theta / (2 3^k): 7.14 d
  // (2 cells) or 2.38 d (6 cells); aiming the arc width at 4 d alone gave the 2.38.
  SceneOptions o;
  o.label = "C-20-60-0.7";
  o.sector_deg = 22.5;
  const scene::BuriedBlast<2> blast(o);
  REQUIRE(blast.polar_mesh());
  const double arc_over_d = 20e-3 * std::numbers::pi / 8.0 / blast.packing().d_mean_m;
  CHECK(blast.facet_to_grain_ratio() == Approx(arc_over_d / 2.0).epsilon(0.01));  // 2 cells across
  CHECK(blast.facet_to_grain_ratio() >= 3.0);
  CHECK(blast.facet_to_grain_ratio() <= 10.0);
}

TEST_CASE("mirror lines: the wall-layer allowance of a 2D wedge", "[pack][phi]") {
  // phi0 x 0.08 d x 2 (R_out - R_in) / area: C-12-50-0.84 on 22.5 deg, d = 0.55 mm:
  // 0.84 x 0.08 x 0.55 x 76 / (pi (50^2 - 12^2) / 16) [mm] = 0.006072.
  using blastgran::pack::Domain;
  const double theta = std::numbers::pi / 8.0;
  const auto wedge = Domain<2>::ring_sector(12e-3, 50e-3, theta, /*mirror=*/true);
  CHECK(blastgran::pack::mirror_wall_allowance(wedge, 0.84, 0.55e-3) ==
        Approx(0.84 * 0.08 * 0.55 * 76.0 / (std::numbers::pi * (2500.0 - 144.0) / 16.0)).epsilon(1e-12));
  CHECK(blastgran::pack::mirror_wall_allowance(wedge, 0.84, 0.55e-3) == Approx(0.006072).margin(1e-6));
  // A rotationally periodic sector and the full ring have no mirror lines.
  CHECK(blastgran::pack::mirror_wall_allowance(Domain<2>::ring_sector(12e-3, 50e-3, theta), 0.84, 0.55e-3) ==
        0.0);
  CHECK(blastgran::pack::mirror_wall_allowance(Domain<2>::annulus(12e-3, 50e-3), 0.84, 0.55e-3) == 0.0);
}
