// Remote ghosts (dem/remote_ghosts.hpp): a scene cut into two parts, each an engine holding the
// other's grains near the cut, steps as the whole scene does (docs/design_mpi_scene.md, step 2).
// The parts exchange through plain buffers in one process, as MPI ranks will through messages.
#include "two_parts.hpp"

#include <blastgran/dem/remote_ghosts.hpp>
#include <blastgran/io/checkpoint.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <map>
#include <span>
#include <utility>

using namespace blastgran;
using namespace blastgran::dem;
using blastgran::test::dense_lattice;
using blastgran::test::paper_law;

namespace {

using blastgran::test::Box;
using blastgran::test::box_walls;
using blastgran::test::radius_m;
using blastgran::test::TwoParts;

/// Grain id -> (position, force) of an engine's grains.
template <int D>
void by_id(const Engine<D>& engine, std::map<std::int64_t, std::pair<Vec<D>, Vec<D>>>& out) {
  const auto& p = engine.particles();
  for (std::size_t i = 0; i < p.size(); ++i) out[p.id[i]] = {p.position[i], p.force[i]};
}

/// Largest distance [m] between the same grain's positions in two engines' states, and the largest
/// force difference [N] relative to the largest force.
template <int D>
std::pair<double, double> worst_difference(const std::map<std::int64_t, std::pair<Vec<D>, Vec<D>>>& a,
                                           const std::map<std::int64_t, std::pair<Vec<D>, Vec<D>>>& b) {
  double dx = 0.0, df = 0.0, f_max = 0.0;
  for (const auto& [id, state] : a) {
    const auto& other = b.at(id);
    dx = std::max(dx, (state.first - other.first).norm());
    df = std::max(df, (state.second - other.second).norm());
    f_max = std::max(f_max, state.second.norm());
  }
  return {dx, df / f_max};
}

/// Sum of two parts' energy budgets.
EnergyBudget sum(const EnergyBudget& a, const EnergyBudget& b) {
  EnergyBudget s;
  s.kinetic = a.kinetic + b.kinetic;
  s.elastic_normal = a.elastic_normal + b.elastic_normal;
  s.elastic_tangential = a.elastic_tangential + b.elastic_tangential;
  s.potential = a.potential + b.potential;
  s.dissipated_damping = a.dissipated_damping + b.dissipated_damping;
  s.dissipated_friction = a.dissipated_friction + b.dissipated_friction;
  s.external_work = a.external_work + b.external_work;
  return s;
}

/// (owned id, remote id) -> tangential history of the remote pairs an engine holds.
template <int D>
std::map<std::pair<std::int64_t, std::int64_t>, Vec<D>> remote_histories(const Engine<D>& engine) {
  std::map<std::pair<std::int64_t, std::int64_t>, Vec<D>> out;
  const auto walls = std::int64_t(engine.walls().size());
  engine.for_each_contact([&](const ContactView<D>& c, const Vec<D>& history) {
    if (c.partner >= -walls) return;  // a grain pair or a wall
    const auto k = std::size_t(-1 - walls - c.partner);
    out[{engine.particles().id[c.i], engine.remote_ghosts().id[k]}] = history;
  });
  return out;
}

/// How far the cut may part from the whole after some steps: positions [radii], energies
/// [of the initial elastic energy].
struct Bound {
  int steps;
  double position_per_radius, energy_relative;
};

/// Steps the whole scene and its two parts side by side and compares them at each bound, beside
/// the yardstick of the whole scene with another grain order (no reordering), which differs from
/// it by the order of the sums alone.
template <int D>
void check_beside_whole(TwoParts<D>& scene, std::span<const Bound> bounds) {
  scene.start();
  const std::size_t n = scene.grains.size();
  REQUIRE(scene.lower.particles().size() + scene.upper.particles().size() == n);
  REQUIRE(!scene.lower.remote_ghosts().empty());
  REQUIRE(!scene.upper.remote_ghosts().empty());
  // At the start every grain's force is the whole scene's, up to the order of the sums (a
  // grain's contacts are added in another order: a few roundings of the largest force).
  std::map<std::int64_t, std::pair<Vec<D>, Vec<D>>> whole, parts;
  by_id(scene.whole, whole);
  by_id(scene.lower, parts);
  by_id(scene.upper, parts);
  REQUIRE(parts.size() == n);
  CHECK(worst_difference<D>(whole, parts).second < 1e-13);
  const auto e0 = scene.whole.energy(), e0_parts = sum(scene.lower.energy(), scene.upper.energy());
  CHECK(e0_parts.elastic() == Approx(e0.elastic()).epsilon(1e-13));
  CHECK(e0_parts.kinetic == Approx(e0.kinetic).epsilon(1e-13));
  const double energy_scale = std::max(e0.elastic(), e0.kinetic);

  EngineSettings unordered = scene.settings;
  unordered.reorder_every = 0;
  unordered.dt_s = scene.whole.dt();
  Engine<D> whole_unordered(scene.grains, paper_law<D>(0.2, 0.5), unordered, Symmetry<D>::none(),
                            box_walls<D>(scene.side_m, scene.box.flowing()));
  int done = 0;
  for (const auto& bound : bounds) {
    for (; done < bound.steps; ++done) {
      scene.whole.step();
      whole_unordered.step();
      scene.step();
    }
    whole.clear();
    parts.clear();
    std::map<std::int64_t, std::pair<Vec<D>, Vec<D>>> reordered;
    by_id(scene.whole, whole);
    by_id(whole_unordered, reordered);
    by_id(scene.lower, parts);
    by_id(scene.upper, parts);
    REQUIRE(parts.size() == n);  // every grain in exactly one part
    const auto [dx_order, df_order] = worst_difference<D>(whole, reordered);
    const auto [dx_parts, df_parts] = worst_difference<D>(whole, parts);
    const auto e = scene.whole.energy(), e_order = whole_unordered.energy();
    const auto e_parts = sum(scene.lower.energy(), scene.upper.energy());
    INFO("after " << bound.steps << " steps (" << scene.migrated
                  << " migrations): the grain order alone moves "
                  << "grains by " << dx_order << " m (forces " << df_order << " of the largest), the cut by "
                  << dx_parts << " m (" << df_parts << "); elastic energy " << e.elastic()
                  << " J: " << e_order.elastic() - e.elastic() << " / " << e_parts.elastic() - e.elastic()
                  << " J; kinetic " << e.kinetic << " J: " << e_order.kinetic - e.kinetic << " / "
                  << e_parts.kinetic - e.kinetic << " J; dissipated " << e.dissipated() << " J: "
                  << e_order.dissipated() - e.dissipated() << " / " << e_parts.dissipated() - e.dissipated());
    CHECK(dx_parts <= bound.position_per_radius * radius_m);
    const double energy_bound = bound.energy_relative * energy_scale;
    CHECK(std::abs(e_parts.elastic() - e.elastic()) <= energy_bound);
    CHECK(std::abs(e_parts.dissipated() - e.dissipated()) <= energy_bound);
    CHECK(std::abs(e_parts.kinetic - e.kinetic) <= energy_bound);
    CHECK(std::abs(e_parts.total() - e.total()) <= energy_bound);
  }
  CHECK(scene.lower.list_builds() > 3);
  CHECK(scene.lower.list_builds() == scene.upper.list_builds());
  CHECK(scene.whole.energy().dissipated() > 0.1 * energy_scale);  // the half shares are exercised

  // The two copies of every shared pair's history are exact negatives, bit for bit.
  const auto of_lower = remote_histories(scene.lower), of_upper = remote_histories(scene.upper);
  REQUIRE(of_lower.size() == of_upper.size());
  std::size_t sliding_or_stuck = 0;
  bool negated = true;
  for (const auto& [pair, history] : of_lower) {
    const auto other = of_upper.find({pair.second, pair.first});
    REQUIRE(other != of_upper.end());
    negated = negated && history == -other->second;
    sliding_or_stuck += history.squaredNorm() > 0.0;
  }
  CHECK(sliding_or_stuck > 0);
  CHECK(negated);
}

}  // namespace

// How far the cut may part from the whole: a few roundings at first (of a position, 1e-14 of a
// radius; of an energy summed over some 3,000 contacts in another order, 1e-12 of it). Contacts
// that open and close then amplify roundings: the grain order alone parts two whole runs of the
// jammed box by 2e-18 m at 1,000 steps and 1-3e-7 m at 10,000. The cut parts them by as much on
// one thread and by up to 15 times more on two (1.9e-6 m, 0.8 % of a radius: the order of every
// shared grain's sums changes), while the energies stay within 3.3e-7 of each other. A lost
// force, a history reset at a rebuild or a miscounted half share moves the energies by 1e-4 or
// more (checked by breaking each).
TEMPLATE_TEST_CASE_SIG("two parts with remote ghosts step as the whole scene", "[dem][remote]", ((int D), D),
                       2, 3) {
  const int part_threads = GENERATE(1, 2);
  INFO("the parts on " << part_threads << " thread(s)");
  TwoParts<D> scene(Box{part_threads});
  REQUIRE(scene.lower.threads() == part_threads);
  const std::array<Bound, 4> bounds{
      {{10, 1e-14, 1e-12}, {100, 1e-14, 1e-12}, {1000, 1e-10, 1e-10}, {10000, 2e-2, 3e-6}}};
  check_beside_whole(scene, std::span<const Bound>(bounds));
  CHECK(scene.migrated == 0);  // jammed: nobody crossed
}

TEMPLATE_TEST_CASE_SIG("grains that cross the cut migrate with their contact history", "[dem][remote]",
                       ((int D), D), 2, 3) {
  const int part_threads = GENERATE(1, 2);
  INFO("the parts on " << part_threads << " thread(s)");
  TwoParts<D> scene(Box{part_threads, 20.0});  // 200 um in 1e4 steps: the grains near the cut cross it
  // Drifting at 20 m/s the scene is more chaotic: the grain order alone parts two whole runs by
  // 7e-13 m at 1,000 steps (as the cut does), 5e-11 m at 3,000 and 3e-8 m at 5,000; the cut parts them by at
  // most 12 times more at 3,000 steps (2.2e-6 of a radius in 3D) and the energies by 1.3e-8.
  const std::array<Bound, 4> bounds{
      {{10, 1e-14, 1e-12}, {100, 1e-14, 1e-12}, {1000, 1e-8, 1e-9}, {3000, 1e-5, 1e-7}}};
  check_beside_whole(scene, std::span<const Bound>(bounds));
  CHECK(scene.migrated > 20);
}

TEST_CASE("a part with remote ghosts continues bit for bit from a checkpoint", "[dem][remote][checkpoint]") {
  // The drifting box: grains migrate before and after the checkpoint (the sanitizer pass's
  // run of the migration path, whose longer cases it skips).
  TwoParts<3> scene(Box{1, 20.0});
  scene.start();
  for (int k = 0; k < 500; ++k) scene.step();
  io::BinaryWriter lower_file, upper_file;
  scene.lower.save(lower_file);
  scene.upper.save(upper_file);
  TwoParts<3> resumed(Box{1, 20.0});  // built from the same inputs, then loaded
  io::BinaryReader lower_in(lower_file.bytes(), "lower"), upper_in(upper_file.bytes(), "upper");
  resumed.lower.load(lower_in);
  resumed.upper.load(upper_in);
  CHECK(lower_in.done());
  resumed.halo_lower = scene.halo_lower;  // the caller's halo lists are its own state
  resumed.halo_upper = scene.halo_upper;
  for (int k = 0; k < 1000; ++k) {
    scene.step();
    resumed.step();
  }
  CHECK(upper_in.done());
  for (const auto* part : {&scene.lower, &scene.upper}) {
    const auto& again = part == &scene.lower ? resumed.lower : resumed.upper;
    CHECK(part->particles().id == again.particles().id);
    CHECK(part->particles().position == again.particles().position);
    CHECK(part->particles().velocity == again.particles().velocity);
    CHECK(part->energy().total() == again.energy().total());
    CHECK(remote_histories(*part) == remote_histories(again));
  }
  CHECK(scene.migrated > 20);  // before the checkpoint and after it
  CHECK(resumed.migrated > 0);
}

TEST_CASE("remote ghosts: misuse and bad buffers are refused with one line", "[dem][remote]") {
  TwoParts<2> scene;
  RemoteGhosts<2> ghosts = pack_halo(scene.upper.particles(), std::vector<std::uint32_t>{0, 1});
  CHECK_THROWS_WITH(scene.lower.set_remote_ghosts(ghosts), Catch::Contains("outside a list rebuild"));
  scene.lower.prepare_rebuild();
  RemoteGhosts<2> bad = ghosts;
  bad.id[1] = std::int64_t(scene.grains.size());  // beyond the scene
  CHECK_THROWS_WITH(scene.lower.set_remote_ghosts(bad), Catch::Contains("not below the scene's"));
  bad = ghosts;
  bad.radius.pop_back();
  CHECK_THROWS_WITH(scene.lower.set_remote_ghosts(bad), Catch::Contains("different lengths"));
  scene.lower.set_remote_ghosts(ghosts);
  scene.lower.complete_rebuild();
  std::vector<Vec<2>> x(1, Vec<2>::Zero()), v(1, Vec<2>::Zero());
  CHECK_THROWS_WITH(scene.lower.update_remote_ghosts(x, v),
                    Catch::Contains("1 positions and 1 velocities for 2"));
  CHECK_THROWS_WITH(scene.lower.complete_rebuild(), Catch::Contains("without prepare_rebuild"));
  EngineSettings small = scene.part_settings;
  small.id_count = 3;
  CHECK_THROWS_WITH((Engine<2>(scene.grains, paper_law<2>(), small)), Catch::Contains("id_count 3 is below"));
  EngineSettings no_step = scene.part_settings;
  no_step.dt_s = 0.0;
  CHECK_THROWS_WITH((Engine<2>(scene.grains, paper_law<2>(), no_step)),
                    Catch::Contains("needs the scene's time step"));
  scene.whole.prepare_rebuild();
  CHECK_THROWS_WITH(scene.whole.set_remote_ghosts(ghosts), Catch::Contains("holds a whole scene"));
  CHECK_THROWS_WITH(scene.whole.begin_step(), Catch::Contains("half done"));
  CHECK_THROWS_WITH(scene.whole.end_step(false), Catch::Contains("end_step(false) after prepare_rebuild"));
  scene.whole.end_step(true);
  CHECK_THROWS_WITH(scene.whole.end_step(true), Catch::Contains("end_step(true) without prepare_rebuild"));
}

TEST_CASE("migration: misuse and bad arrivals are refused with one line", "[dem][remote]") {
  TwoParts<2> scene;
  const auto anywhere = [](const Vec<2>&) { return true; };
  CHECK_THROWS_WITH(scene.lower.emigrate(anywhere), Catch::Contains("only at a list rebuild"));
  CHECK_THROWS_WITH(scene.lower.immigrate(Migrants<2>{}), Catch::Contains("only at a list rebuild"));
  scene.lower.prepare_rebuild();
  scene.upper.prepare_rebuild();
  CHECK_THROWS_WITH(scene.lower.energy(), Catch::Contains("between prepare_rebuild and the end"));
  CHECK_THROWS_WITH(scene.lower.emigrate(anywhere),
                    Catch::Contains("all 288 grains of this part would leave"));
  // A grain the part already holds, arriving again.
  auto twice =
      scene.upper.emigrate([&](const Vec<2>& x) { return x == scene.upper.particles().position[0]; });
  REQUIRE(twice.size() == 1);
  scene.lower.immigrate(twice);
  CHECK_THROWS_WITH(scene.lower.immigrate(twice), Catch::Contains("is already in this part"));
  auto broken = twice;
  broken.history_start.push_back(0);
  CHECK_THROWS_WITH(scene.lower.immigrate(broken), Catch::Contains("history layout does not hold together"));
  broken = twice;
  broken.grains.radius[0] = -1.0;
  broken.grains.id[0] = scene.upper.particles().id[0];  // a fresh id, but a negative radius
  CHECK_THROWS_WITH(scene.lower.immigrate(broken), Catch::Contains("non-positive size or mass"));
}
