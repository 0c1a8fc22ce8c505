// 1D radial charge: programmed-burn detonation against the exact Taylor wave (recipe of
// shared/reference/README.md), energy conservation, rest state, principal isentrope and the
// failure modes.
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/fem/taylor_wave.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <map>

using namespace blastgran::fem;
using blastgran::NumericalError;

namespace {

constexpr double kRadius_m = 0.012;  // 12 mm, the paper's inner charge radius

struct Run {
  TaylorComparison cmp;
  double energy_error;
  double h;
};

Run detonate(RadialGeometry g, int cells) {
  RadialChargeOptions o;
  o.geometry = g;
  o.cells = cells;
  o.radius_m = kRadius_m;
  RadialCharge charge(o);
  const double D = charge.material().detonation_velocity();
  const double t = 0.9 * kRadius_m / D;  // recipe: D t <= 0.9 R and >= 50 zones
  charge.advance_to(t);
  const auto p = charge.profile();
  const TaylorWave wave(Jwl{}, g);
  const double h = kRadius_m / cells;
  return {compare_with_taylor_wave(wave, t, p.r_m, p.volume, p.p_Pa, p.u_m_s, p.rho_kg_m3, h),
          charge.total_energy() / charge.initial_energy() - 1.0, h};
}

}  // namespace

TEST_CASE("Radial detonation converges to the Taylor wave", "[fem][radial][taylor]") {
  for (auto g : {RadialGeometry::planar, RadialGeometry::cylindrical, RadialGeometry::spherical}) {
    SECTION(to_string(g)) {
      std::map<int, Run> runs;
      for (int n : {50, 100, 200, 400}) runs[n] = detonate(g, n);
      for (const auto& [n, run] : runs) {
        INFO(to_string(g) << " " << n << " cells: L1(p) = " << run.cmp.l1_pressure
                          << " L1(u) = " << run.cmp.l1_velocity << " core = " << run.cmp.core_pressure_error
                          << " front - Dt = " << (run.cmp.front_radius_m - 0.9 * kRadius_m) / run.h << " h");
        // Total energy = E0 x volume (the charge does no work before the front reaches the surface);
        // the compatible update conserves it to round-off (1e-12 covers ~1000 cycles of 1e-16 errors).
        CHECK(std::abs(run.energy_error) < 1e-12);
        // core plateau within 2 % of the exact p_core (README recipe, step 4)
        CHECK(std::abs(run.cmp.core_pressure_error) < 0.02);
        // front (steepest drop) within 2 zones of D t
        CHECK(std::abs(run.cmp.front_radius_m - 0.9 * kRadius_m) <= 2.0 * run.h + 1e-12);
      }
      // README pass bar: L1(p) <= 5 % at 200 zones per radius and <= 2.5 % at 400.
      CHECK(runs[200].cmp.l1_pressure <= 0.05);
      CHECK(runs[400].cmp.l1_pressure <= 0.025);
      // decreasing with refinement at about first order (the front is a discontinuity): require
      // an observed order of at least 0.8 between each pair of resolutions
      for (int n : {50, 100, 200}) {
        const double order = std::log2(runs[n].cmp.l1_pressure / runs[2 * n].cmp.l1_pressure);
        INFO(to_string(g) << " observed order " << n << "->" << 2 * n << ": " << order);
        CHECK(order > 0.8);
        CHECK(order < 1.5);  // a higher order would mean the error is not front-dominated: suspicious
        CHECK(runs[2 * n].cmp.l1_velocity < runs[n].cmp.l1_velocity);
      }
      // README: the peak pressure should reach 0.9 P_CJ. For j > 0 the exact profile has an infinite
      // slope at the CJ point, so the zone-averaged peak converges slowly (measured at 400 zones:
      // 0.98 / 0.92 / 0.89 P_CJ planar / cylinder / sphere); an 800-zone run (50 ms) passes the bar.
      CHECK(detonate(g, 800).cmp.peak_pressure_Pa >= 0.9 * Jwl{}.cj_state().P_Pa);
    }
  }
}

TEST_CASE("Radial charge conserves energy through detonation and free expansion", "[fem][radial][energy]") {
  for (auto g : {RadialGeometry::cylindrical, RadialGeometry::spherical}) {
    for (auto boundary : {OuterBoundary::free, OuterBoundary::rigid}) {
      RadialChargeOptions o;
      o.geometry = g;
      o.cells = 200;
      o.radius_m = kRadius_m;
      o.boundary = boundary;
      RadialCharge charge(o);
      const double mass0 = charge.mass();
      // 5 R/D: detonation, reflection at the surface and a strong expansion (free) or
      // reverberation (rigid)
      charge.advance_to(5.0 * kRadius_m / charge.material().detonation_velocity());
      INFO(to_string(g) << " steps " << charge.steps());
      // issue bar 0.5 %; the scheme conserves to round-off, so assert 1e-11
      CHECK(std::abs(charge.total_energy() / charge.initial_energy() - 1.0) < 1e-11);
      CHECK(charge.mass() == mass0);
      if (boundary == OuterBoundary::free) {
        CHECK(charge.outer_radius() > 2.0 * kRadius_m);                  // it did expand
        CHECK(charge.kinetic_energy() > 0.5 * charge.initial_energy());  // and converted energy
      } else {
        CHECK(charge.outer_radius() == kRadius_m);
        CHECK(charge.outer_velocity() == 0.0);
      }
    }
  }
}

TEST_CASE("External pressure work closes the energy balance", "[fem][radial][energy]") {
  RadialChargeOptions o;
  o.geometry = RadialGeometry::cylindrical;
  o.cells = 100;
  RadialCharge charge(o);
  charge.set_outer_pressure(1e9);  // 1 GPa confinement
  charge.advance_to(3.0 * o.radius_m / charge.material().detonation_velocity());
  CHECK(charge.external_work() < 0.0);  // the products pushed the confinement outward
  CHECK(std::abs((charge.total_energy() - charge.initial_energy() - charge.external_work()) /
                 charge.initial_energy()) < 1e-12);
}

TEST_CASE("Uniform products in a rigid box stay at rest", "[fem][radial][rest]") {
  for (auto g : {RadialGeometry::planar, RadialGeometry::cylindrical, RadialGeometry::spherical}) {
    RadialChargeOptions o;
    o.geometry = g;
    o.cells = 64;
    o.boundary = OuterBoundary::rigid;
    auto box = RadialCharge::uniform_products(o, 1.0, 7.0e9);
    const double p0 = box.zone_pressure(10);
    for (int k = 0; k < 2000; ++k) box.step(o.cfl * box.stable_time_step());
    double u_max = 0;
    for (int i = 0; i <= box.zones(); ++i) u_max = std::max(u_max, std::abs(box.node_velocity(i)));
    // equal pressures on both sides of a node give an exactly zero force; allow 1e-9 m/s
    // (vs c ~ 4 km/s) for round-off in any geometry
    CHECK(u_max < 1e-9);
    CHECK(box.zone_pressure(10) == Approx(p0).epsilon(1e-13));
    CHECK(p0 == Approx(8.3841e9).epsilon(1e-4));
  }
}

TEST_CASE("Detonated and freely expanding products follow the principal isentrope",
          "[fem][radial][isentrope]") {
  // Behind a CJ front every particle leaves the CJ point and expands isentropically, so far from
  // the initiation point (where the smeared front is nearly planar: r0 > 0.4 R at 200 zones) the
  // products must sit on p_s(V) of the CJ isentrope. Zones near r = 0 are overheated by the
  // initiation transient (a known programmed-burn artefact), and are excluded.
  const auto s = Jwl{}.principal_isentrope();
  for (auto g : {RadialGeometry::cylindrical, RadialGeometry::spherical}) {
    RadialChargeOptions o;
    o.geometry = g;
    o.cells = 400;
    RadialCharge charge(o);
    charge.advance_to(6.0 * o.radius_m / charge.material().detonation_velocity());
    double worst = 0, V_min = 1e9, V_max = 0;
    for (int z = 160; z < charge.zones() - 2; ++z) {
      const double V = charge.zone_relative_volume(z);
      worst = std::max(worst, std::abs(charge.zone_pressure(z) / s.pressure(V) - 1.0));
      V_min = std::min(V_min, V);
      V_max = std::max(V_max, V);
    }
    INFO(to_string(g) << ": worst |p/p_s - 1| = " << worst << " over V in [" << V_min << ", " << V_max
                      << "]");
    CHECK(V_min > 4.0);  // a real expansion, well past the Gurney range V = 2-7
    CHECK(worst < 0.01);
  }
}

TEST_CASE("Radial charge stops on a step above the stable limit", "[fem][radial][failure]") {
  RadialChargeOptions o;
  o.cells = 50;
  RadialCharge charge(o);
  charge.advance_to(1e-6);
  const double limit = charge.stable_time_step();
  CHECK_THROWS_AS(charge.step(1.5 * limit), NumericalError);
  CHECK_THROWS_WITH(charge.step(1.5 * limit), Catch::Contains("exceeds the stable limit") &&
                                                  Catch::Contains("zone") && Catch::Contains("t = 1e-06 s"));
  CHECK_NOTHROW(charge.step(limit));
}

TEST_CASE("Radial charge stops on an inverted zone", "[fem][radial][failure]") {
  RadialChargeOptions o;
  o.cells = 50;
  o.geometry = RadialGeometry::spherical;
  auto charge = RadialCharge::uniform_products(o, 1.0, 7e9);
  // an absurd confining pressure crushes the outer zone within one step
  charge.set_outer_pressure(1e18);
  CHECK_THROWS_WITH(charge.step(0.5 * charge.stable_time_step()),
                    Catch::Contains("zone 49") && Catch::Contains("inverted") && Catch::Contains("r = "));
}

TEST_CASE("Radial charge stops on negative internal energy", "[fem][radial][failure]") {
  // cold products (E = 0) at V = 1 still have a positive cold pressure; expansion drives E < 0
  RadialChargeOptions o;
  o.cells = 50;
  auto charge = RadialCharge::uniform_products(o, 1.0, 0.0);
  CHECK_THROWS_WITH(charge.advance_to(1e-5), Catch::Contains("negative internal energy") &&
                                                 Catch::Contains("zone 49") && Catch::Contains("limit 0"));
  CHECK(charge.zone_energy(49) < 0.0);  // the failed state is kept for inspection
}

TEST_CASE("Radial charge rejects bad options with one line", "[fem][radial][input]") {
  RadialChargeOptions o;
  o.cells = 2;
  CHECK_THROWS_WITH(RadialCharge(o), Catch::Contains("cells = 2"));
  o.cells = 10;
  o.cfl = 1.5;
  CHECK_THROWS_WITH(RadialCharge(o), Catch::Contains("CFL = 1.5"));
}

TEST_CASE("one charge interface: the 1D and mesh charges share the profile and surface types",
          "[fem][charge-model]") {
  static_assert(ChargeModel<RadialCharge> && ChargeModel<Solver<2>> && ChargeModel<Solver<3>>);
  // Causality: before the detonation front reaches the surface (t = 0.5 R/D) neither surface
  // has moved or felt pressure: r = R (the mesh's surface nodes lie on the circle), u = p = 0.
  const double R_m = 0.012;
  RadialChargeOptions ro;
  ro.radius_m = R_m;
  ro.cells = 40;
  RadialCharge radial(ro);
  DiscMeshOptions mo;
  mo.radius_m = R_m;
  mo.cells_per_radius = 20;
  mo.sector_angle_deg = 90.0;
  Solver<2> mesh(disc_mesh(mo), SolverOptions<2>{});
  const double t_s = 0.5 * R_m / radial.material().detonation_velocity();
  radial.advance_to(t_s);
  mesh.advance_to(t_s);
  for (const ChargeSurface s : {radial.surface(), mesh.surface()}) {
    CHECK(s.r_m == Approx(R_m).epsilon(1e-12));
    CHECK(s.u_m_s == 0.0);
    CHECK(s.p_Pa == 0.0);
  }
  const ChargeProfile a = radial.profile(), b = mesh.profile();
  CHECK(a.r_m.size() == std::size_t(radial.cell_count()));
  CHECK(b.r_m.size() == std::size_t(mesh.cell_count()));
}
