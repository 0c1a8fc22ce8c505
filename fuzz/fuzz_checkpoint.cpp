// libFuzzer target: the checkpoint container (io/checkpoint.hpp) and the DEM state reader behind
// it (dem::Engine::load). The first byte picks the mode: even - the input is a whole checkpoint
// file (magic, version, size, checksum); odd - the rest is a payload wrapped in a valid header,
// so that the fuzzer reaches Engine::load past the checksum. A state that loads is then stepped:
// garbage must end in an InputError or a NumericalError, never in a crash.
#include <blastgran/dem/engine.hpp>
#include <blastgran/io/checkpoint.hpp>

#include "fuzz_input.hpp"

#include <cstdint>
#include <cstdlib>
#include <string>

namespace {

using namespace blastgran;

/// The engine of tests/bad_input/data/good.data as `blastgran bench dem` builds it (the seed
/// corpus holds its checkpoints).
dem::Engine<3> make_engine() {
  dem::ParticleSet<3> grains;
  const double x[4][3] = {
      {0.002, 0.002, 0.002}, {0.00299, 0.002, 0.002}, {0.006, 0.006, 0.006}, {0.008, 0.003, 0.007}};
  const double v[4][3] = {{0.1, 0, 0}, {-0.1, 0, 0}, {0, 0, 0}, {0, 0.2, 0}};
  for (int k = 0; k < 4; ++k)
    grains.add(Vec<3>(x[k][0], x[k][1], x[k][2]), Vec<3>(v[k][0], v[k][1], v[k][2]), 0.0005,
               2500.0 * 3.141592653589793 * 1e-9 / 6.0, k);
  const auto p = dem::LinearContactParams::peer_benchmark();
  dem::EngineSettings settings;
  settings.dt_s = 5.0e-9;
  settings.skin_m = 1.0e-4;
  settings.threads = 1;
  return dem::Engine<3>(
      std::move(grains), dem::LinearSpringDashpot<3>(p), settings,
      dem::Symmetry<3>::periodic_box(Vec<3>::Zero(), Vec<3>::Constant(0.01), {true, true, true}));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string bytes = fuzz::checkpoint_file_from(data, size);
  try {
    auto in = io::parse_checkpoint(bytes, "fuzz.ckpt");
    dem::Engine<3> engine = make_engine();
    engine.load(in);
    engine.run(3);
    (void)engine.energy();
  } catch (const InputError&) {
  } catch (const NumericalError&) {
  }
  return 0;
}
