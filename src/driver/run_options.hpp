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
  std::string packing;  // a packing made elsewhere (CSV of `blastgran pack`, LAMMPS data); "" = pack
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

/// The one description of RunOptions (scene/option_table.hpp); the scene's is
/// scene::scene_option_table(). `plot` is --no-plot on the command line (a switch, inverted).
// Designated initializers leave the fields a row does not name at their defaults, on purpose.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
inline const scene::OptionTable<RunOptions>& run_option_table() {
  using O = RunOptions;
  using scene::closed, scene::open_closed;
  static const scene::OptionTable<O> table = {
      {.section = "run",
       .key = "out",
       .member = &O::out,
       .help = "output folder",
       .cli = "out",
       .echo = false},
      {.section = "grains",
       .key = "packing_file",
       .member = &O::packing,
       .help =
           "take this packing (packing.csv of `blastgran pack`, or a LAMMPS data file) instead of packing",
       .cli = "packing"},
      {.section = "run",
       .key = "vtk_every_tau",
       .member = &O::vtk_every_tau,
       .unit = "tau",
       .range = {min_output_interval_tau, 100, false, false, true},
       .help = "ParaView output interval [tau], 0: none",
       .cli = "vtk-every"},
      {.section = "run", .key = "plot", .member = &O::plot, .help = "render run.png (--no-plot: do not)"},
      {.section = "run",
       .key = "checkpoint_every_tau",
       .member = &O::checkpoint_every_tau,
       .unit = "tau",
       .range = {min_output_interval_tau, 100, false, false, true},
       .help = "write OUT/checkpoint.bin every this many tau (0: only on SIGINT/SIGTERM and failures)",
       .cli = "checkpoint-every"},
      {.section = "run",
       .key = "max_steps",
       .member = &O::max_steps,
       .range = closed(1, 1e15),
       .help = "refuse a run estimated to need more steps than this",
       .cli = "max-steps",
       .shown_default = "1e7"},
      {.section = "run",
       .key = "thermo_every",
       .member = &O::thermo_every,
       .unit = "steps",
       .range = closed(0, 1e9),
       .help = "a thermo line (stdout and OUT/run.log) every this many steps (0: first and last only)",
       .cli = "thermo"},
      {.section = "", .key = "run_id", .member = &O::run_id, .help = "the run's identity (checkpoint only)"},
  };
  return table;
}

#pragma GCC diagnostic pop

// Checkpoint payload: run tag | format | D | run options | scene | observer | loop state.
constexpr std::string_view run_tag = "blastgran-run";
// 2: run id and step limit in the run options; 3: run and scene options as named, sized
// sections (scene/option_table.hpp), with the scene's geometry, sizes and explosive.
constexpr std::uint32_t run_format = 3;
inline void write_run_options(io::BinaryWriter& out, const RunOptions& o) {
  write_option_section(out, run_option_table(), o);
}

inline void read_run_options(io::BinaryReader& in, RunOptions& o) {
  read_option_section(in, run_option_table(), o, "run");
  require(o.run_id.size() == 16 && o.run_id.find_first_not_of("0123456789abcdef") == std::string::npos,
          "checkpoint '{}' is corrupt: run id '{}'", in.source(), io::printable(o.run_id));
  o.validate();
}

/// Reads a run checkpoint's header up to the run options; returns the dimension. InputError
/// naming `path` for another program's checkpoint, another format or a corrupt dimension.
inline std::uint32_t read_run_header(io::BinaryReader& in, const std::string& path) {
  require(in.string() == run_tag, "resume: '{}' is not the checkpoint of a 'blastgran run'", path);
  const auto format = in.value<std::uint32_t>();
  require(
      format == run_format,
      "resume: '{}' holds run format {}; this blastgran reads format {} only (format 3 stores the options "
      "by name): finish that run with the blastgran that wrote it, or start it again",
      path, format, run_format);
  const auto dimension = in.value<std::uint32_t>();
  require(dimension == 2 || dimension == 3, "resume: '{}' is corrupt: dimension {}", path, dimension);
  return dimension;
}

}  // namespace blastgran::driver
