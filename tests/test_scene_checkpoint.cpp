// Checkpoint and restart of the coupled scene and of the charge solver: a run resumed from a
// checkpoint continues bit for bit as the uninterrupted run (the reference is that run itself),
// the scene is rebuilt without packing again, and damaged or foreign checkpoints are refused.
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <catch2/catch.hpp>

#include "scratch_folder.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

using namespace blastgran;

namespace {

// One scratch folder per test process, removed when it ends.
const testing::ScratchFolder scratch("scene-ckpt");

scene::SceneOptions small_wedge() {
  scene::SceneOptions o;
  o.label = "C-12-24-0.8";  // ~560 discs in a 45-degree wedge
  o.sector_deg = 45.0;
  o.t_end_tau = 2.5;
  o.threads = 1;
  return o;
}

void run_to(scene::BuriedBlast<2>& blast, double t_over_tau) {
  while (blast.time() < t_over_tau * blast.tau()) blast.step();
}

/// Everything a later step or an output reads, compared bit for bit.
void require_same_state(const scene::BuriedBlast<2>& a, const scene::BuriedBlast<2>& b) {
  REQUIRE(a.steps() == b.steps());
  CHECK(a.time() == b.time());
  CHECK(a.dem().list_builds() == b.dem().list_builds());
  CHECK(a.dem().particles().id == b.dem().particles().id);
  CHECK(a.dem().particles().position == b.dem().particles().position);
  CHECK(a.dem().particles().velocity == b.dem().particles().velocity);
  CHECK(a.dem().particles().force == b.dem().particles().force);
  CHECK(a.dem().energy().dissipated() == b.dem().energy().dissipated());
  const auto xa = a.charge().positions(), xb = b.charge().positions();
  const auto ua = a.charge().velocities(), ub = b.charge().velocities();
  CHECK(std::equal(xa.begin(), xa.end(), xb.begin()));
  CHECK(std::equal(ua.begin(), ua.end(), ub.begin()));
  for (int e = 0; e < a.charge().element_count(); ++e) {
    CHECK(a.charge().element_energy(e) == b.charge().element_energy(e));
    CHECK(a.charge().element_burn_fraction(e) == b.charge().element_burn_fraction(e));
  }
  const auto sa = a.sample(), sb = b.sample();
  CHECK(sa.mean_ring_velocity_m_s == sb.mean_ring_velocity_m_s);
  CHECK(sa.gas_pressure_Pa == sb.gas_pressure_Pa);
  CHECK(sa.energy_balance_error == sb.energy_balance_error);
  CHECK(sa.charge_contacts == sb.charge_contacts);
}

fem::Solver2 small_charge() {
  fem::DiscMeshOptions m;
  m.radius_m = 5e-3;
  m.cells_per_radius = 6;
  m.sector_angle_deg = 90.0;
  return fem::Solver2(fem::disc_mesh(m), fem::SolverOptions<2>{});
}

}  // namespace

TEST_CASE("a resumed scene is bit-identical to the uninterrupted one", "[scene][checkpoint]") {
  scene::BuriedBlast<2> reference(small_wedge());
  // t/tau = 1.3: the charge surface is accelerating towards the grains; the second leg (to 1.8)
  // runs through the first charge-grain contacts, the blast wave's entry and list rebuilds.
  run_to(reference, 1.3);
  io::BinaryWriter out;
  reference.save(out);
  const auto path = scratch("scene.ckpt");
  io::write_checkpoint(path, out);
  run_to(reference, 1.8);
  REQUIRE(reference.sample().charge_contacts > 0);

  auto in = io::read_checkpoint(path);
  scene::BuriedBlast<2> resumed(in);
  CHECK(in.done());
  // The packing came from the file, not from the packer (whose wall time would differ).
  CHECK(resumed.packing().wall_s == reference.packing().wall_s);
  CHECK(resumed.packing().position == reference.packing().position);
  CHECK(resumed.options().label == reference.options().label);
  CHECK(resumed.options().t_end_tau == reference.options().t_end_tau);
  run_to(resumed, 1.8);
  require_same_state(resumed, reference);
}

TEST_CASE("a resumed charge solver is bit-identical to the uninterrupted one", "[fem][checkpoint]") {
  auto reference = small_charge();
  reference.advance_to(0.3e-6);
  // A pending external force (what the penalty contact leaves between steps) must survive too.
  for (auto& f : reference.external_force()) f = Vec<2>(1e3, -2e3);
  io::BinaryWriter out;
  reference.save(out);
  const auto path = scratch("charge.ckpt");
  io::write_checkpoint(path, out);
  reference.advance_to(0.8e-6);

  auto resumed = small_charge();
  auto in = io::read_checkpoint(path);
  resumed.load(in);
  CHECK(in.done());
  resumed.advance_to(0.8e-6);
  REQUIRE(resumed.steps() == reference.steps());
  CHECK(resumed.time() == reference.time());
  CHECK(std::equal(resumed.positions().begin(), resumed.positions().end(), reference.positions().begin()));
  CHECK(std::equal(resumed.velocities().begin(), resumed.velocities().end(), reference.velocities().begin()));
  CHECK(resumed.external_work() == reference.external_work());
  CHECK(resumed.total_energy() == reference.total_energy());
  CHECK(resumed.stable_time_step() == reference.stable_time_step());
  for (int e = 0; e < reference.element_count(); ++e) {
    CHECK(resumed.element_energy(e) == reference.element_energy(e));
    CHECK(resumed.element_burn_fraction(e) == reference.element_burn_fraction(e));
  }
}

TEST_CASE("the finite check names the first bad node", "[fem][checkpoint]") {
  auto charge = small_charge();
  charge.advance_to(0.1e-6);
  CHECK_NOTHROW(charge.check_finite());
  std::vector<Vec<2>> u(charge.velocities().begin(), charge.velocities().end());
  u[7] = Vec<2>(std::numeric_limits<double>::quiet_NaN(), 0.0);
  charge.set_velocities(u);
  CHECK_THROWS_WITH(charge.check_finite(), Catch::Contains("node 7") &&
                                               Catch::Contains("non-finite velocity") &&
                                               Catch::Contains("step"));
}

TEST_CASE("damaged or foreign scene checkpoints are refused", "[scene][checkpoint]") {
  auto options = small_wedge();
  scene::BuriedBlast<2> blast(options);
  for (int k = 0; k < 20; ++k) blast.step();
  io::BinaryWriter out;
  blast.save(out);
  const auto path = scratch("damaged.ckpt");
  io::write_checkpoint(path, out);
  const std::string bytes = io::read_file(path);

  auto expect = [&](const std::string& content, const std::string& message) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << content;
    try {
      auto in = io::read_checkpoint(path);
      scene::BuriedBlast<2> target(in);
      FAIL("accepted a damaged checkpoint");
    } catch (const InputError& error) {
      CHECK_THAT(error.what(), Catch::Contains(message));
    }
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  expect(flipped, "checksum mismatch");
  expect(bytes.substr(0, bytes.size() / 2), "truncated");
  expect(bytes.substr(0, 10), "not a blastgran checkpoint");

  // A valid checkpoint of something else: a charge state alone, and a 2D scene read as 3D.
  io::BinaryWriter charge_only;
  small_charge().save(charge_only);
  io::write_checkpoint(path, charge_only);
  expect(io::read_file(path), "corrupt");  // its first bytes are not a section tag
  io::write_checkpoint(path, out);
  auto in = io::read_checkpoint(path);
  CHECK_THROWS_WITH(scene::BuriedBlast<3>(in), Catch::Contains("holds a 2D scene, not 3D"));
  // A charge state of another mesh.
  fem::DiscMeshOptions m;
  m.radius_m = 5e-3;
  m.cells_per_radius = 7;
  m.sector_angle_deg = 90.0;
  fem::Solver2 other(fem::disc_mesh(m), fem::SolverOptions<2>{});
  io::BinaryWriter charge_out;
  small_charge().save(charge_out);
  io::write_checkpoint(path, charge_out);
  auto charge_in = io::read_checkpoint(path);
  CHECK_THROWS_WITH(other.load(charge_in), Catch::Contains("another mesh"));
}

/// Frames `payload` as a checkpoint file by hand (io/checkpoint.hpp's layout), so that a test can
/// plant a bad value in an otherwise valid state.
void write_raw_checkpoint(const std::filesystem::path& path, const std::string& payload) {
  io::BinaryWriter header;
  header.value(io::checkpoint_version);
  header.value<std::uint64_t>(payload.size());
  header.value(io::fnv1a64(payload));
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      << io::checkpoint_magic << header.bytes() << payload;
}

/// The payload of `blast`'s checkpoint with a NaN planted in the first entry of the array that
/// follows the one ending in `last` (dem::Engine and fem::Solver save velocities right after
/// positions, as length + values; the last position's bytes occur last in that array).
template <class V>
std::string with_nan_after(const scene::BuriedBlast<2>& blast, const V& last) {
  io::BinaryWriter out;
  blast.save(out);
  std::string payload = out.bytes();
  const auto at = payload.rfind(std::string(reinterpret_cast<const char*>(&last), sizeof(V)));
  REQUIRE(at != std::string::npos);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  payload.replace(at + sizeof(V) + sizeof(std::uint64_t), sizeof(double), reinterpret_cast<const char*>(&nan),
                  sizeof(double));
  return payload;
}

TEST_CASE("a checkpoint with a NaN is refused, naming the node", "[scene][checkpoint]") {
  scene::BuriedBlast<2> blast(small_wedge());
  run_to(blast, 0.2);
  CHECK_NOTHROW(blast.check_finite());
  const auto path = scratch("nan.ckpt");
  auto expect = [&](const std::string& payload, const std::string& message) {
    write_raw_checkpoint(path, payload);  // a valid frame and checksum around a bad state
    auto in = io::read_checkpoint(path);
    CHECK_THROWS_WITH(scene::BuriedBlast<2>(in), Catch::Contains("is corrupt") && Catch::Contains(message));
  };
  // A charge node's velocity: the scene's finite check names node 0, its position and the step.
  expect(with_nan_after(blast, blast.charge().positions().back()), "node 0 (initially at ");
  expect(with_nan_after(blast, blast.charge().positions().back()),
         fmt::format("non-finite velocity (limit: finite) at step {}", blast.steps()));
  // A grain's velocity (refused by the DEM engine's own check).
  expect(with_nan_after(blast, blast.dem().particles().position.back()), "non-finite");
}

TEST_CASE("the scene's health check stops on energy growth", "[scene][checkpoint]") {
  auto options = small_wedge();
  options.max_energy_error = 1e-12;  // far below what the run shows: the energy check must trip
  scene::BuriedBlast<2> blast(options);
  run_to(blast, 1.8);
  CHECK_NOTHROW(blast.check_finite());
  const auto s = blast.sample();
  REQUIRE(s.energy_balance_error > 1e-12);
  CHECK_THROWS_WITH(blast.check_state(s), Catch::Contains("energy balance error") &&
                                              Catch::Contains("limit 1e-12") && Catch::Contains("t/tau"));
}
