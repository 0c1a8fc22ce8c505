// A scene built around a packing made elsewhere (scene::BuriedBlast(options, packing), what
// `run --packing` uses): the scene's own packing given back gives the same run bit for bit, and a
// packing that does not fit the geometry is refused, naming the grain and the limit.
#include <blastgran/scene/buried_blast.hpp>

#include <catch2/catch.hpp>

#include "input_error.hpp"

#include <cmath>
#include <string>

using namespace blastgran;

namespace {

scene::SceneOptions tiny_wedge() {
  scene::SceneOptions o;
  o.label = "C-12-15-0.7";  // ~100 discs in a 10-degree wedge
  o.sector_deg = 10.0;
  o.threads = 1;
  return o;
}

using blastgran::testing::error_of;

}  // namespace

TEST_CASE("a scene around its own packing runs as the scene that packed it", "[scene][packing]") {
  const auto o = tiny_wedge();
  scene::BuriedBlast<2> packed(o);
  scene::BuriedBlast<2> given(o, packed.packing());
  CHECK(given.packing().phi_achieved == packed.packing().phi_achieved);
  CHECK(given.packing().d_mean_m == packed.packing().d_mean_m);
  CHECK(given.packing().d_std_m == packed.packing().d_std_m);
  CHECK(given.packing().max_overlap_m == packed.packing().max_overlap_m);
  CHECK(given.charge_contact_stiffness() == packed.charge_contact_stiffness());
  for (int k = 0; k < 300; ++k) {
    packed.step();
    given.step();
  }
  const auto a = packed.sample(), b = given.sample();
  CHECK(a.mean_ring_velocity_m_s == b.mean_ring_velocity_m_s);
  CHECK(a.gas_pressure_Pa == b.gas_pressure_Pa);
  CHECK(a.energy_balance_error == b.energy_balance_error);
}

TEST_CASE("a packing that does not fit the geometry is refused", "[scene][packing]") {
  const auto o = tiny_wedge();
  const scene::BuriedBlast<2> packed(o);
  using Blast = scene::BuriedBlast<2>;
  auto p = packed.packing();
  // One grain moved into the charge: the ring starts at 12 mm.
  p.position[0] = p.position[0].normalized() * 11e-3;
  CHECK_THAT(error_of([&] { Blast::check_packing_fits(o, p, "moved.csv"); }),
             Catch::StartsWith("packing 'moved.csv', grain 0 at radius 11 mm") &&
                 Catch::Contains("is outside the ring [12, 15] mm of C-12-15-0.7"));
  // A grain across the wedge's mirror line (negative angle).
  p = packed.packing();
  const double r = p.position[1].norm();
  p.position[1] = Vec<2>(r * std::cos(-0.1), r * std::sin(-0.1));
  CHECK_THAT(error_of([&] { Blast::check_packing_fits(o, p, "w.csv"); }),
             Catch::Contains("is outside the 10 deg wedge of the scene"));
  // A grain whose centre is inside but whose disc crosses the mirror line y = 0 by half its
  // radius (what a periodic-sector packing holds): it would overlap its own image.
  p = packed.packing();
  const double rho = p.position[2].norm(), r2 = p.radius[2];
  p.position[2] = Vec<2>(std::sqrt(rho * rho - 0.25 * r2 * r2), 0.5 * r2);
  CHECK_THAT(error_of([&] { Blast::check_packing_fits(o, p, "periodic.csv"); }),
             Catch::StartsWith("packing 'periodic.csv', grain 2 at") &&
                 Catch::Contains("crosses a mirror line of the 10 deg wedge by") &&
                 Catch::Contains("pack it with `blastgran pack --sector 10 --mirror`"));
  // Across by 0.05 d_mean: a self-image overlap of 0.1 d_mean, which the packer's overlap route
  // may leave (its bound goes up to 0.2 d_mean), fits.
  const double d_mean = packed.packing().d_mean_m;
  p.position[2] = Vec<2>(std::sqrt(rho * rho - std::pow(r2 - 0.05 * d_mean, 2)), r2 - 0.05 * d_mean);
  CHECK(error_of([&] { Blast::check_packing_fits(o, p, "overlap.csv"); }).empty());
  // Half the grains: a fraction far from phi0 (0.7, tolerance 0.02).
  p = packed.packing();
  p.position.resize(p.size() / 2);
  p.radius.resize(p.position.size());
  CHECK_THAT(error_of([&] { Blast::check_packing_fits(o, p, "half.csv"); }),
             Catch::Contains("of the 10 deg wedge, not phi0 = 0.7 of C-12-15-0.7 (tolerance 0.02)"));
  // The packing of another system: its grains lie outside this ring.
  auto other = o;
  other.label = "C-12-14-0.7";
  CHECK_THAT(error_of([&] { Blast::check_packing_fits(other, packed.packing(), "other.csv"); }),
             Catch::Contains("is outside the ring [12, 14] mm"));
}
