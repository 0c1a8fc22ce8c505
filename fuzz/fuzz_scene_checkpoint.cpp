// libFuzzer target: the scene checkpoint, i.e. what `blastgran resume DIR` reads from
// DIR/checkpoint.bin, through the library's own readers: the container (io::parse_checkpoint, as
// io::read_checkpoint calls it), the run header, the scene (scene::BuriedBlast<D>(BinaryReader&,
// threads)) and the observer (scene::RunObserver<D>::load). The run header (tag, format,
// dimension, run options) comes from the driver's scene/run_options.hpp, as resume_run reads it. The
// first byte picks the mode, as in fuzz_checkpoint: even - the input is a whole checkpoint file; odd - the
// rest is a payload wrapped in a valid header, so that the fuzzer gets past the checksum. A scene that loads
// takes one step: garbage must end in an InputError or a NumericalError, never in a crash, a hang or an
// allocation beyond the input.
#include <blastgran/scene/run_observer.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include "fuzz_input.hpp"

#include <blastgran/scene/run_options.hpp>

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

namespace {

using namespace blastgran;

/// What scene::Run<D>'s resume constructor reads after the run options: the "scene" and
/// "observer" sections (its "loop" section, plain arrays of samples, is private to it).
template <int D>
void load_scene(io::BinaryReader& in) {
  std::unique_ptr<scene::BuriedBlast<D>> blast;
  in.section("scene", [&](io::BinaryReader& s) { blast = std::make_unique<scene::BuriedBlast<D>>(s, /*threads=*/1); });
  scene::RunObserver<D> observer(*blast);
  in.section("observer", [&](io::BinaryReader& s) { observer.load(s); });
  blast->step();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  std::string bytes = fuzz::checkpoint_file_from(data, size);
  try {
    auto in = io::parse_checkpoint(std::move(bytes), "fuzz-run/checkpoint.bin");
    // The run header and options, as resume_run reads them (the driver's own code).
    const std::uint32_t dimension = scene::read_run_header(in, "fuzz-run/checkpoint.bin");
    scene::RunOptions options;
    scene::read_run_options(in, options);
    if (dimension == 2)
      load_scene<2>(in);
    else
      load_scene<3>(in);
  } catch (const InputError&) {
  } catch (const NumericalError&) {
  }
  return 0;
}
