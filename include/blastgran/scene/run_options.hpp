#pragma once
// The options of a run (scene::Run, scene/run.hpp) that are not the scene's physics: the output
// folder and schedule, the step limit, the run's identity; and the run header of its checkpoint
// (tag, format, dimension, then these options), read by `resume` and the scene-checkpoint fuzzer.
#include <blastgran/core/error.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/scene/option_table.hpp>
#include <blastgran/scene/run_observer.hpp>
#include <blastgran/scene/snapshot.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <string_view>

namespace blastgran::scene {

// Output intervals below this many tau are refused: a ParaView frame or a checkpoint every
// 1e-300 tau would mean one per step (or, added to the schedule's mark, no progress at all).
constexpr double min_output_interval_tau = 0.01;

struct RunOptions {
  SceneOptions scene;
  std::string out = "out/run";
  std::string packing;  // a packing made elsewhere (CSV of `blastgran pack`, LAMMPS data); "" = pack
  double vtk_every_tau = 0.5;
  std::string vtk_format = "compressed";  // --vtk-format: ascii | binary | compressed | xdmf
  bool plot = true;
  double checkpoint_every_tau = 1.0;  // periodic DIR/checkpoint.bin [tau]; 0 = none
  std::string run_id;                 // new_run_id() of the fresh run; a resume keeps it
  double max_steps = 1e7;             // refuse runs estimated to need more steps (--max-steps)
  std::int64_t thermo_every = 500;    // a thermo line every this many steps (0: only first and last)

  /// The ParaView frame format; refuses a name outside the four, and xdmf without HDF5.
  SnapshotFormat snapshot_format() const { return parse_snapshot_format(vtk_format); }

  void validate() const {
    snapshot_format();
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
inline const OptionTable<RunOptions>& run_option_table() {
  using O = RunOptions;

  static const OptionTable<O> table = {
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
      {.section = "run",
       .key = "vtk_format",
       .member = &O::vtk_format,
       .choices = {"compressed", "binary", "ascii", "xdmf"},
       .help = "ParaView frames: compressed | binary (VTK XML, appended float32) | ascii (full precision, "
               "for debugging) | xdmf (HDF5 + blast.xmf)",
       .cli = "vtk-format"},
      {.section = "run", .key = "plot", .member = &O::plot, .help = "draw run.svg (--no-plot: do not)"},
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

// Checkpoint payload: run tag | format | D, then the named, sized sections (io::BinaryWriter::
// section) "run options", "scene", "observer", "loop".
constexpr std::string_view run_tag = "blastgran-run";
// 2: run id and step limit; 3: named, sized sections; 4: the run and scene options by name
// (scene/option_table.hpp), with the scene's geometry, sizes and explosive; 5: the ParaView
// format (--vtk-format), the automatic run length and the packing tolerance; 6: the earlier legs'
// wall time (summary wall_total_s).
constexpr std::uint32_t run_format = 6;
inline void write_run_options(io::BinaryWriter& out, const RunOptions& o) {
  out.section("run options", [&](io::BinaryWriter& s) { write_option_section(s, run_option_table(), o); });
}

inline void read_run_options(io::BinaryReader& in, RunOptions& o) {
  in.section("run options",
             [&](io::BinaryReader& s) { read_option_section(s, run_option_table(), o, "run"); });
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
      "resume: '{}' holds run format {}; this blastgran reads format {} only (format 4 stores the options "
      "by name): finish that run with the blastgran that wrote it, or start it again",
      path, format, run_format);
  const auto dimension = in.value<std::uint32_t>();
  require(dimension == 2 || dimension == 3, "resume: '{}' is corrupt: dimension {}", path, dimension);
  return dimension;
}

/// A fresh run's identity (16 hex digits), kept in its checkpoint and its status.json, so that a
/// resume never continues one run's checkpoint into another run's folder.
inline std::string new_run_id() {
  std::random_device entropy;
  const std::uint64_t id = (std::uint64_t(entropy()) << 32) ^ std::uint64_t(entropy());
  return fmt::format("{:016x}", id);
}

/// Steps a run from t/tau = `from_tau` to the options' end needs, estimated before packing from
/// the stiffest pair the size distribution allows (two grains of d_min); the packer's final
/// shrink can make a few grains smaller, so the real count may be somewhat higher.
inline double estimated_steps(const SceneOptions& o, double from_tau = 0.0) {
  const auto label = o.geometry();
  const auto numbers = model::system_numbers(label, o.grain_density, o.charge_parameters());
  const double r_m = 0.5 * o.size_distribution().d_min();
  const dem::LinearContactParams params = o.contact_params();
  const double k_n = label.dimension == 2 ? dem::LinearSpringDashpot<2>(params).normal_stiffness(r_m, r_m)
                                          : dem::LinearSpringDashpot<3>(params).normal_stiffness(r_m, r_m);
  const double m_kg = label.dimension == 2 ? dem::grain_mass<2>(r_m, o.grain_density)
                                           : dem::grain_mass<3>(r_m, o.grain_density);
  const double omega = std::sqrt(k_n / (0.5 * m_kg));  // 1/s, equal grains: m_eff = m/2
  const double contact_s = std::numbers::pi / (omega * std::sqrt(1.0 - o.damping_ratio * o.damping_ratio));
  return (o.t_end_tau - from_tau) * numbers.tau_s / (o.dt_fraction * contact_s);
}

/// Refuses, before anything is packed or written, a run whose record is too short for the wave
/// analysis or whose step count is beyond --max-steps (or not even finite).
inline void check_run_length(const RunOptions& o) {
  const double min_t_end_tau = 3.0 * ObserverOptions{}.interval_tau;
  require(o.scene.t_end_tau >= min_t_end_tau,
          "--t-end {} tau is too short: the wave analysis needs 3 field samples, t_end >= {} tau",
          o.scene.t_end_tau, min_t_end_tau);
  const double steps = estimated_steps(o.scene);
  require(std::isfinite(steps) && steps <= o.max_steps,
          "the run needs about {:.3g} steps (t_end {} tau, --dt-fraction {}, --youngs-modulus {:.4g} Pa, "
          "--density {:.4g} kg/m^3), more than --max-steps {:.3g}; raise --max-steps to allow it",
          steps, o.scene.t_end_tau, o.scene.dt_fraction, o.scene.youngs_modulus, o.scene.grain_density,
          o.max_steps);
}

}  // namespace blastgran::scene
