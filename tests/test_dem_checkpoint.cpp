// Checkpoint and restart: a run resumed from a checkpoint continues bit for bit as the
// uninterrupted run; damaged files are refused with a clear message.
#include <blastgran/dem/engine.hpp>
#include <blastgran/io/checkpoint.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "dem_fixtures.hpp"
#include "scratch_folder.hpp"

using namespace blastgran;
using namespace blastgran::dem;
using blastgran::test::dense_lattice;
using blastgran::test::paper_law;

namespace {

// One scratch folder per test process, removed when it ends.
const testing::ScratchFolder scratch("checkpoint");

template <int D>
Engine<D> make(const ParticleSet<D>& grains, int threads = 1) {
  EngineSettings settings;
  settings.threads = threads;
  settings.min_grains_per_thread = 32;  // share these small scenes (their blocks split by work)
  return Engine<D>(grains, paper_law<D>(0.2, 0.7), settings, Symmetry<D>::mirror_wedge(std::numbers::pi / 2));
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("a resumed run is bit-identical to the uninterrupted one", "[dem][checkpoint]",
                       ((int D), D), 2, 3) {
  // Grains in the quadrant x, y > 0 (mirror lines x = 0, y = 0), shaken: contacts with history,
  // images, list rebuilds and reordering all happen before and after the checkpoint. On two
  // threads the row blocks are split by work at each list build: the resumed run splits alike.
  auto grains = dense_lattice<D>(D == 2 ? 12 : 5, 250e-6, 0.995, 3.0, 9, 0.05, 0.01);
  for (auto& x : grains.position) x.array() += 300e-6;
  const int threads = GENERATE(1, 2);
  INFO(threads << " thread(s)");
  auto reference = make<D>(grains, threads);
  reference.run(700);
  io::BinaryWriter out;
  reference.save(out);
  const auto path = scratch("engine.ckpt");
  io::write_checkpoint(path, out);
  reference.run(900);

  auto resumed = make<D>(grains, threads);
  auto in = io::read_checkpoint(path);
  resumed.load(in);
  CHECK(in.done());
  resumed.run(900);
  REQUIRE(resumed.steps() == reference.steps());
  CHECK(resumed.list_builds() == reference.list_builds());
  CHECK(resumed.particles().position == reference.particles().position);
  CHECK(resumed.particles().velocity == reference.particles().velocity);
  CHECK(resumed.energy().dissipated() == reference.energy().dissipated());
}

TEST_CASE("damaged checkpoints are refused", "[dem][checkpoint]") {
  auto grains = dense_lattice<2>(6, 250e-6, 1.0, 1.0, 9);
  for (auto& x : grains.position) x.array() += 300e-6;
  auto engine = make<2>(grains);
  engine.run(10);
  io::BinaryWriter out;
  engine.save(out);
  const auto path = scratch("damaged.ckpt");
  io::write_checkpoint(path, out);
  std::string bytes = io::read_file(path);

  auto expect = [&](const std::string& content, const std::string& message) {
    std::ofstream(path, std::ios::binary) << content;
    auto target = make<2>(grains);
    try {
      auto in = io::read_checkpoint(path);
      target.load(in);
      FAIL("accepted a damaged checkpoint");
    } catch (const InputError& error) {
      CHECK_THAT(error.what(), Catch::Contains(message));
    }
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;
  expect(flipped, "checksum mismatch");
  expect(bytes.substr(0, bytes.size() - 100), "truncated");
  expect("garbage that is not a checkpoint at all", "not a blastgran checkpoint");
  std::string newer = bytes;
  newer[io::checkpoint_magic.size()] = 7;  // format version 7
  expect(newer, "format version 7");
  // A valid file of a 3D run does not load into a 2D engine.
  auto spheres = dense_lattice<3>(3, 250e-6, 1.0, 1.0, 9);
  for (auto& x : spheres.position) x.array() += 300e-6;
  auto other = make<3>(spheres);
  io::BinaryWriter other_out;
  other.save(other_out);
  io::write_checkpoint(path, other_out);
  auto target = make<2>(grains);
  auto in = io::read_checkpoint(path);
  CHECK_THROWS_WITH(target.load(in), Catch::Contains("holds a 3-dimensional DEM state"));
}
