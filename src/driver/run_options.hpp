#pragma once
// The options of `blastgran run` that are not the scene's, and the run header of its checkpoint
// (tag, format, dimension, then these options): shared by the driver (cmd_run.cpp) and the
// scene-checkpoint fuzzer (fuzz/fuzz_scene_checkpoint.cpp), so that both read one format.
#include <blastgran/core/error.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace blastgran::driver {

// Output intervals below this many tau are refused: a ParaView frame or a checkpoint every
// 1e-300 tau would mean one per step (or, added to the schedule's mark, no progress at all).
constexpr double min_output_interval_tau = 0.01;

struct RunOptions {
  scene::SceneOptions scene;
  std::string out = "out/run";
  double vtk_every_tau = 0.5;
  bool plot = true;
  double checkpoint_every_tau = 1.0;  // periodic DIR/checkpoint.bin [tau]; 0 = none
  std::string run_id;                 // new_run_id() of the fresh run; a resume keeps it
  double max_steps = 1e7;             // refuse runs estimated to need more steps (--max-steps)
  std::int64_t thermo_every = 500;    // a thermo line every this many steps (0: only first and last)

  void validate() const {
    require(vtk_every_tau == 0.0 || (vtk_every_tau >= min_output_interval_tau && vtk_every_tau <= 100.0),
            "--vtk-every {} tau must be 0 (none) or lie in [{}, 100]", vtk_every_tau,
            min_output_interval_tau);
    require(checkpoint_every_tau == 0.0 ||
                (checkpoint_every_tau >= min_output_interval_tau && checkpoint_every_tau <= 100.0),
            "--checkpoint-every {} tau must be 0 (no periodic checkpoints) or lie in [{}, 100]",
            checkpoint_every_tau, min_output_interval_tau);
    require(max_steps >= 1.0 && max_steps <= 1e15, "--max-steps {} must lie in [1, 1e15]", max_steps);
    require(thermo_every >= 0 && thermo_every <= 1000000000, "--thermo {} steps must lie in [0, 1e9]",
            thermo_every);
  }
};

// Checkpoint payload: run tag | format | D | run options | scene | observer | loop state.
constexpr std::string_view run_tag = "blastgran-run";
constexpr std::uint32_t run_format = 3;  // 2: run id and step limit; 3: t_end_auto, phi_tolerance (scene)
void write_run_options(io::BinaryWriter& out, const RunOptions& o) {
  out.value(o.vtk_every_tau);
  out.value(o.plot);
  out.value(o.checkpoint_every_tau);
  out.string(o.run_id);
  out.value(o.max_steps);
  out.value(o.thermo_every);
}

void read_run_options(io::BinaryReader& in, RunOptions& o) {
  o.vtk_every_tau = in.value<double>();
  o.plot = in.value<bool>();
  o.checkpoint_every_tau = in.value<double>();
  o.run_id = in.string();
  o.max_steps = in.value<double>();
  o.thermo_every = in.value<std::int64_t>();
  require(o.run_id.size() == 16 && o.run_id.find_first_not_of("0123456789abcdef") == std::string::npos,
          "checkpoint '{}' is corrupt: run id '{}'", in.source(), io::printable(o.run_id));
  o.validate();
}

/// Reads a run checkpoint's header up to the run options; returns the dimension. InputError
/// naming `path` for another program's checkpoint, another format or a corrupt dimension.
inline std::uint32_t read_run_header(io::BinaryReader& in, const std::string& path) {
  require(in.string() == run_tag, "resume: '{}' is not the checkpoint of a 'blastgran run'", path);
  const auto format = in.value<std::uint32_t>();
  require(format == run_format, "resume: '{}' holds run format {}; this blastgran reads format {}", path,
          format, run_format);
  const auto dimension = in.value<std::uint32_t>();
  require(dimension == 2 || dimension == 3, "resume: '{}' is corrupt: dimension {}", path, dimension);
  return dimension;
}

}  // namespace blastgran::driver
