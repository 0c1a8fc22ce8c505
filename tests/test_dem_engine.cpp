// Conservation laws, Coulomb friction, history across rebuilds, reproducibility, and the
// time-step guard of the DEM engine.
#include <blastgran/dem/engine.hpp>

#include <catch2/catch.hpp>

#include <optional>
#ifdef BLASTGRAN_HAVE_OPENMP
#include <omp.h>
#endif

#include "dem_fixtures.hpp"

using namespace blastgran;
using namespace blastgran::dem;
using blastgran::test::dense_lattice;
using blastgran::test::paper_law;

namespace {

template <int D>
Symmetry<D> periodic_cube(double length_m) {
  std::array<bool, D> all{};
  all.fill(true);
  return Symmetry<D>::periodic_box(Vec<D>::Zero(), Vec<D>::Constant(length_m), all);
}

/// Largest |v_a - v_b| [m/s] over the grains, matched by identity (engines may store them in
/// different orders).
template <int D>
double largest_velocity_gap(const Engine<D>& a, const Engine<D>& b) {
  const auto &pa = a.particles(), &pb = b.particles();
  std::vector<std::size_t> slot(pb.size());
  for (std::size_t i = 0; i < pb.size(); ++i) slot[std::size_t(pb.id[i])] = i;
  double worst = 0.0;
  for (std::size_t i = 0; i < pa.size(); ++i)
    worst = std::max(worst, (pa.velocity[i] - pb.velocity[slot[std::size_t(pa.id[i])]]).norm());
  return worst;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("elastic frictionless assembly conserves energy", "[dem][energy]", ((int D), D), 2,
                       3) {
  const int n = D == 2 ? 16 : 7;
  const double r = 250e-6;
  // A compressed, polydisperse (+-5 %) lattice, shaken: contacts open and close all the time.
  auto grains = dense_lattice<D>(n, r, 0.99, 0.5, 7, 0.05, 0.01);
  EngineSettings settings;
  settings.skin_m = 0.1 * r;
  // Velocity Verlet's energy error is bounded and O(dt^2) for springs, but every contact that
  // opens or closes inside a step adds a little: at t_c/50 the 2D case reaches 1.4e-4, at
  // t_c/100 both stay below 1e-4 (measured 9e-5 / 6e-5).
  settings.time_step_fraction = 1.0 / 100.0;
  Engine<D> engine(grains, paper_law<D>(0.0, 0.0), settings, periodic_cube<D>(n * 2.0 * r * 0.99));
  const double e0 = engine.energy().total();
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    engine.step();
    worst = std::max(worst, std::abs(engine.energy().total() - e0) / e0);
  }
  INFO("relative energy error over 1e4 steps: " << worst << ", list builds " << engine.list_builds());
  CHECK(engine.list_builds() > 2);            // grains moved: lists were rebuilt with history
  CHECK(engine.coordination_number() > 1.0);  // dense: many contacts open and close
  CHECK(worst < 1e-4);                        // issue 2: drift < 1e-4 over 1e4 steps
}

TEMPLATE_TEST_CASE_SIG("energy budget closes with damping and friction", "[dem][energy]", ((int D), D), 2,
                       3) {
  const int n = D == 2 ? 16 : 7;
  const double r = 250e-6;
  auto grains = dense_lattice<D>(n, r, 0.995, 2.0, 11);
  EngineSettings settings;
  settings.skin_m = 0.1 * r;
  settings.time_step_fraction = 1.0 / 50.0;
  Engine<D> engine(grains, paper_law<D>(0.2, 0.7), settings, periodic_cube<D>(n * 2.0 * r * 0.995));
  const auto start = engine.energy();
  engine.run(4000);
  const auto end = engine.energy();
  INFO("kinetic " << start.kinetic << " -> " << end.kinetic << ", dissipated " << end.dissipated());
  CHECK(end.dissipated_damping > 0.1 * start.kinetic);
  CHECK(end.dissipated_friction > 0.0);
  // Balance within 1 % of the energy that was dissipated (time-discretisation error of the
  // dissipation integrals, O(dt^2) at 50 steps per contact).
  CHECK(std::abs(end.total() - start.total()) < 0.01 * end.dissipated());
}

TEMPLATE_TEST_CASE_SIG("momentum is conserved to round-off in a periodic box with friction",
                       "[dem][momentum]", ((int D), D), 2, 3) {
  const int n = D == 2 ? 14 : 6;
  const double r = 250e-6;
  auto grains = dense_lattice<D>(n, r, 0.99, 3.0, 5);
  Engine<D> engine(grains, paper_law<D>(0.2, 0.7), {}, periodic_cube<D>(n * 2.0 * r * 0.99));
  const Vec<D> p0 = engine.particles().momentum();
  double scale = 0.0;
  for (std::size_t i = 0; i < engine.particles().size(); ++i)
    scale += engine.particles().mass(i) * engine.particles().velocity[i].norm();
  engine.run(3000);
  const Vec<D> p1 = engine.particles().momentum();
  INFO("momentum change " << (p1 - p0).norm() << " of sum |m v| " << scale);
  CHECK(engine.list_builds() > 1);
  CHECK((p1 - p0).norm() < 1e-12 * scale);
}

TEMPLATE_TEST_CASE_SIG("a grain sliding on a wall decelerates at mu g", "[dem][friction]", ((int D), D), 2,
                       3) {
  const double r = 300e-6, g = 9.81, mu = 0.3;
  const auto law = paper_law<D>(0.2, mu);
  ParticleSet<D> grain;
  const double m = grain_mass<D>(r, 2700.0);
  const double k = law.normal_stiffness(r, Wall<D>::radius_m);
  Vec<D> x = Vec<D>::Zero(), v = Vec<D>::Zero();
  x[1] = r - m * g / k;  // resting at its equilibrium overlap
  v[0] = 0.5;            // m/s along the wall
  grain.add(x, v, r, m);
  Vec<D> normal = Vec<D>::Zero();
  normal[1] = 1.0;
  Engine<D> engine(grain, law, {}, Symmetry<D>::none(), {Wall<D>(Vec<D>::Zero(), normal)});
  Vec<D> gravity = Vec<D>::Zero();
  gravity[1] = -g;
  engine.set_gravity(gravity);
  // Let the tangential spring load up (a few contact periods), then measure the deceleration.
  engine.run(2000);
  const double t0 = engine.time(), v0 = engine.particles().velocity[0][0];
  engine.run(20000);
  const double t1 = engine.time(), v1 = engine.particles().velocity[0][0];
  REQUIRE(v1 > 0.0);  // still sliding
  const double deceleration = (v0 - v1) / (t1 - t0);
  CHECK(deceleration == Approx(mu * g).epsilon(5e-3));
}

TEMPLATE_TEST_CASE_SIG("below the sliding threshold the tangential spring holds", "[dem][friction]",
                       ((int D), D), 2, 3) {
  // Gravity tilted by 10 deg on a wall with mu = 0.7 > tan(10 deg) = 0.18: the grain must stick,
  // held by a tangential spring stretched by m g sin(theta) / k_t.
  const double r = 300e-6, g = 9.81, theta = 10.0 * std::numbers::pi / 180.0;
  const auto law = paper_law<D>(0.3, 0.7);
  ParticleSet<D> grain;
  const double m = grain_mass<D>(r, 2700.0);
  Vec<D> x = Vec<D>::Zero();
  x[1] = r - m * g * std::cos(theta) / law.normal_stiffness(r, Wall<D>::radius_m);
  grain.add(x, Vec<D>::Zero(), r, m);
  Vec<D> normal = Vec<D>::Zero();
  normal[1] = 1.0;
  Engine<D> engine(grain, law, {}, Symmetry<D>::none(), {Wall<D>(Vec<D>::Zero(), normal)});
  Vec<D> gravity = Vec<D>::Zero();
  gravity[0] = g * std::sin(theta);
  gravity[1] = -g * std::cos(theta);
  engine.set_gravity(gravity);
  // There is no tangential dashpot, so the grain rocks about the stretched position: average
  // over many rocking periods (2 pi sqrt(m / k_t), about 300 steps). Released from rest, the
  // spring swings to twice its mean stretch: 2 sin(10 deg) = 0.35 stays below mu cos = 0.69.
  double mean_shift = 0.0, peak_speed = 0.0;
  const int steps = 30000;
  for (int k = 0; k < steps; ++k) {
    engine.step();
    mean_shift += engine.particles().position[0][0] / steps;
    peak_speed = std::max(peak_speed, std::abs(engine.particles().velocity[0][0]));
  }
  const double expected_shift = m * g * std::sin(theta) / law.tangential_stiffness(r, Wall<D>::radius_m);
  INFO("mean shift " << mean_shift << " m, expected " << expected_shift << " m, peak speed " << peak_speed);
  // Sliding at g (sin - mu cos) would have moved it by 0.5 a t^2, many orders above the spring's shift.
  CHECK(peak_speed < 1e-5);
  CHECK(mean_shift == Approx(expected_shift).epsilon(0.03));
}

TEMPLATE_TEST_CASE_SIG("contact history survives list rebuilds and reordering", "[dem][history]",
                       ((int D), D), 2, 3) {
  const int n = D == 2 ? 12 : 5;
  const double r = 250e-6;
  auto grains = dense_lattice<D>(n, r, 0.99, 1.0, 3);
  const auto box = periodic_cube<D>(n * 2.0 * r * 0.99);
  EngineSettings plain;
  plain.reorder_every = 0;
  Engine<D> reference(grains, paper_law<D>(0.2, 0.7), plain, box);
  Engine<D> rebuilt(grains, paper_law<D>(0.2, 0.7), plain, box);
  EngineSettings shuffled = plain;
  shuffled.reorder_every = 1;
  Engine<D> reordered(grains, paper_law<D>(0.2, 0.7), shuffled, box);
  for (int k = 0; k < 600; ++k) {
    reference.step();
    rebuilt.invalidate();
    rebuilt.step();
    reordered.invalidate();
    reordered.step();
  }
  REQUIRE(rebuilt.list_builds() > 500);
  // Without reordering the same pairs are summed in the same order: identical bits.
  bool identical = true;
  for (std::size_t i = 0; i < grains.size(); ++i)
    identical = identical && reference.particles().position[i] == rebuilt.particles().position[i] &&
                reference.particles().velocity[i] == rebuilt.particles().velocity[i];
  CHECK(identical);
  // Reordered: the same physics up to the summation order (round-off).
  CHECK(largest_velocity_gap(reference, reordered) < 1e-9);  // m/s, against speeds of order 1 m/s
}

TEST_CASE("same inputs give bit-identical results", "[dem][reproducible]") {
  auto run = [] {
    auto grains = dense_lattice<3>(5, 250e-6, 0.99, 1.0, 42);
    Engine<3> engine(grains, paper_law<3>(), {}, periodic_cube<3>(5 * 2.0 * 250e-6 * 0.99));
    engine.run(500);
    return engine.particles();
  };
  const auto a = run(), b = run();
  CHECK(a.position == b.position);
  CHECK(a.velocity == b.velocity);
}

TEMPLATE_TEST_CASE_SIG("two threads: deterministic, the lists of one thread, the physics of one thread",
                       "[dem][threads]", ((int D), D), 2, 3) {
  // A periodic box: grains near a face meet images whose owners sit across the box, at the far
  // end of the storage order (the reactions a thread's overflow buffer cannot hold: its spill).
  const int n = D == 2 ? 24 : 9;
  const double r = 250e-6;
  auto grains = dense_lattice<D>(n, r, 0.99, 2.0, 5);
  const auto box = periodic_cube<D>(n * 2.0 * r * 0.99);
  const auto engine = [&](int threads) {
    EngineSettings settings;
    settings.threads = threads;
    settings.min_grains_per_thread = 64;  // share this small scene (the default waits for 6,000)
    return Engine<D>(grains, paper_law<D>(0.2, 0.7), settings, box);
  };
  auto one = engine(1), two = engine(2), again = engine(2);
  // The lists are built row block by row block and joined: the same entries in the same order.
  REQUIRE(one.neighbour_pairs() == two.neighbour_pairs());
  // The energy's sums are taken in two blocks, added in order: equal to rounding.
  CHECK(two.energy().elastic_normal == Approx(one.energy().elastic_normal).epsilon(1e-13));
  double speed = 0.0;  // m/s
  for (const auto& v : grains.velocity) speed = std::max(speed, v.norm());
  for (int k = 0; k < 400; ++k) {
    if (k % 10 == 0) {  // rebuilds, with reordering and the history carried, on both
      one.invalidate();
      two.invalidate();
      again.invalidate();
    }
    one.step();
    two.step();
    again.step();
  }
  REQUIRE(two.list_builds() > 40);
  // Two threads sum a grain's forces in another order than one, but always the same order.
  CHECK(two.particles().position == again.particles().position);
  CHECK(two.particles().velocity == again.particles().velocity);
  // ... and the same physics: the orders differ by round-off, which the dense packing amplifies
  // over 400 steps to far below the velocities (as reordering does, in the test above).
  const double worst = largest_velocity_gap(one, two);
  INFO("largest velocity difference " << worst << " m/s of speeds up to " << speed << " m/s");
  CHECK(worst < 1e-9 * speed);
  const auto e1 = one.energy(), e2 = two.energy();
  CHECK(e2.total() == Approx(e1.total()).epsilon(1e-10));
  CHECK(e2.dissipated_friction == Approx(e1.dissipated_friction).epsilon(1e-8));
}

TEST_CASE("two threads granted a team of one: the forces of a full team, bit for bit", "[dem][threads]") {
  // A caller's parallel region without nesting (or OMP_THREAD_LIMIT) gives the engine's force
  // region one thread where it asked for two. That thread must then do both blocks: a block left
  // undone would leave its grains with last step's forces.
#ifndef BLASTGRAN_HAVE_OPENMP
  WARN("built without OpenMP: one thread, no team to test");
  return;
#else
  if (omp_get_thread_limit() < 2) {  // the reference itself would be a team of one
    WARN("OMP_THREAD_LIMIT below 2: no full team to compare with");
    return;
  }
  const double r = 250e-6;
  auto grains = dense_lattice<2>(24, r, 0.99, 2.0, 5);
  const auto box = periodic_cube<2>(24 * 2.0 * r * 0.99);
  EngineSettings settings;
  settings.threads = 2;
  settings.min_grains_per_thread = 64;
  Engine<2> full(grains, paper_law<2>(0.2, 0.7), settings, box);
  std::optional<Engine<2> > granted_one;
  const int levels = omp_get_max_active_levels();
  omp_set_max_active_levels(1);  // the engine's regions inside the one below get one thread
  int team_inside = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
#pragma omp parallel num_threads(2)
      if (omp_get_thread_num() == 0) team_inside = omp_get_num_threads();
      granted_one.emplace(grains, paper_law<2>(0.2, 0.7), settings, box);
      for (int k = 0; k < 200; ++k) granted_one->step();
    }
  }
  omp_set_max_active_levels(levels);
  REQUIRE(team_inside == 1);
  full.run(200);
  REQUIRE(granted_one->force_blocks().size() == 3);  // it planned two blocks, as the full team did
  CHECK(granted_one->particles().position == full.particles().position);
  CHECK(granted_one->particles().velocity == full.particles().velocity);
  CHECK(granted_one->energy().total() == full.energy().total());
#endif
}

TEST_CASE("two threads split the rows by work: the crowded grains get a block of fewer rows",
          "[dem][threads]") {
  // Two 20 x 20 lattices of discs in opposite quadrants: at x, y < 0 touching (spacing 0.98 d),
  // at x, y > 0 1.5 d apart (beyond the skin, no candidate pairs). In cell order the crowded
  // grains come first (either axis first) and each carries two touching pairs of the half list.
  // The split weighs a row at 1 + its candidates + 5 per touching pair: 13 crowded, 1 sparse.
#ifndef BLASTGRAN_HAVE_OPENMP
  WARN("built without OpenMP: one thread, no split to test");
  return;
#endif
  const double r = 250e-6, d = 2.0 * r;
  ParticleSet<2> grains;
  for (int a = 0; a < 20; ++a)
    for (int b = 0; b < 20; ++b) {
      grains.add(Vec<2>(-(a + 1) * 0.98 * d, -(b + 1) * 0.98 * d), Vec<2>::Zero(), r,
                 grain_mass<2>(r, 2700.0));
      grains.add(Vec<2>((a + 1) * 1.5 * d, (b + 1) * 1.5 * d), Vec<2>::Zero(), r, grain_mass<2>(r, 2700.0));
    }
  EngineSettings settings;
  settings.threads = 2;
  settings.min_grains_per_thread = 64;
  Engine<2> two(grains, paper_law<2>(), settings);
  settings.threads = 1;
  Engine<2> one(grains, paper_law<2>(), settings);
  const auto blocks = two.force_blocks();
  REQUIRE(blocks.size() == 3);
  CHECK(one.force_blocks().empty());
  // Work 400 x 13 (less the lattice's edges) + 400 x 1: half of it is ~210 crowded rows.
  INFO("block 0 holds rows [0, " << blocks[1] << ")");
  CHECK(blocks[1] > 180);
  CHECK(blocks[1] < 240);
  for (std::uint32_t i = 0; i < blocks[1]; ++i) CHECK(two.particles().position[i][0] < 0.0);
  // The split moves where the sums are taken, not what they are.
  for (std::size_t i = 0; i < grains.size(); ++i)
    CHECK((two.particles().force[i] - one.particles().force[i]).norm() <=
          1e-12 * one.particles().force[i].norm() + 1e-30);
}

TEST_CASE("a time step above the stable limit is refused with both numbers", "[dem][timestep]") {
  auto grains = dense_lattice<2>(4, 200e-6, 1.0, 0.0, 1);
  EngineSettings settings;
  settings.dt_s = 1e-6;  // far above the ~76 ns limit of two 400 um discs (dem_timestep.md)
  try {
    Engine<2> engine(grains, paper_law<2>(), settings);
    FAIL("no error");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK_THAT(message, Catch::Contains("1e-06 s exceeds the stable limit"));
    CHECK_THAT(message, Catch::Contains("allow_unstable_dt"));
  }
  settings.allow_unstable_dt = true;
  CHECK_NOTHROW(Engine<2>(grains, paper_law<2>(), settings));
}

TEST_CASE("the stable limit is the closed form for the stiffest pair", "[dem][timestep]") {
  // Two 400 um discs, k = Y per unit depth, xi = 0.2: dt_crit = 76.47 ns, t_c = 149.53 ns
  // (shared/reference/dem_timestep.md, class A).
  ParticleSet<2> grains;
  grains.add(Vec<2>(0, 0), Vec<2>::Zero(), 200e-6, grain_mass<2>(200e-6, 2700.0));
  grains.add(Vec<2>(1e-3, 0), Vec<2>::Zero(), 400e-6, grain_mass<2>(400e-6, 2700.0));
  Engine<2> engine(grains, paper_law<2>());
  CHECK(engine.critical_time_step() == Approx(76.47e-9).epsilon(1e-3));
  CHECK(engine.shortest_contact_time() == Approx(149.53e-9).epsilon(1e-3));
}

TEST_CASE("a stiffening spring's stable limit is taken at the overlap guard", "[dem][timestep][hertz]") {
  // The same pair with the Hertzian spring matched at 1 % of R*: the lightest pair (the 200 um
  // disc with its like, R* = 100 um) stiffens up to the guard's overlap 0.5 x 200 um = 100 delta_ref,
  // a tangent of 1.5 sqrt(100) k = 15 k: dt_crit = 76.47 ns / sqrt(15). The contact time, which
  // sets the default step, stays that of k.
  ParticleSet<2> grains;
  grains.add(Vec<2>(0, 0), Vec<2>::Zero(), 200e-6, grain_mass<2>(200e-6, 2700.0));
  grains.add(Vec<2>(1e-3, 0), Vec<2>::Zero(), 400e-6, grain_mass<2>(400e-6, 2700.0));
  LinearContactParams hertz;
  hertz.normal_law = LinearContactParams::NormalLaw::hertz;
  Engine<2> engine(grains, LinearSpringDashpot<2>(hertz));
  CHECK(engine.critical_time_step() == Approx(76.47e-9 / std::sqrt(15.0)).epsilon(1e-3));
  CHECK(engine.shortest_contact_time() == Approx(149.53e-9).epsilon(1e-3));
  // Matched at 1e-6 R*, the spring at the guard is 1500 k: the default step (0.02 t_c = 3.0 ns)
  // is above its limit (2.0 ns) and refused.
  hertz.hertz_match_overlap = 1e-6;
  CHECK_THROWS_WITH(Engine<2>(grains, LinearSpringDashpot<2>(hertz)),
                    Catch::Contains("exceeds the stable limit"));
}
