#pragma once
// The options of a run (scene::Run, scene/run.hpp) that are not the scene's physics: the output
// folder and schedule, the step limit, the run's identity; and the run header of its checkpoint
// (tag, format, dimension, then these options), read by `resume` and the scene-checkpoint fuzzer.
#include <blastgran/core/error.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/scene/buried_blast.hpp>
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
  double vtk_every_tau = 0.5;
  SnapshotFormat vtk_format = SnapshotFormat::compressed;  // --vtk-format (scene/snapshot.hpp)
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

// Checkpoint payload: run tag | format | D, then the named, sized sections (io::BinaryWriter::
// section) "run options", "scene", "observer", "loop".
constexpr std::string_view run_tag = "blastgran-run";
// 2: run id and step limit; 3: named, sized sections; 4: the ParaView format (--vtk-format)
constexpr std::uint32_t run_format = 4;
inline void write_run_options(io::BinaryWriter& out, const RunOptions& o) {
  out.section("run options", [&](io::BinaryWriter& s) {
    s.value(o.vtk_every_tau);
    s.value(o.plot);
    s.value(o.checkpoint_every_tau);
    s.string(o.run_id);
    s.value(o.max_steps);
    s.value(o.thermo_every);
    s.string(std::string(snapshot_format_name(o.vtk_format)));
  });
}

inline void read_run_options(io::BinaryReader& in, RunOptions& o) {
  in.section("run options", [&](io::BinaryReader& s) {
    o.vtk_every_tau = s.value<double>();
    o.plot = s.value<bool>();
    o.checkpoint_every_tau = s.value<double>();
    o.run_id = s.string();
    o.max_steps = s.value<double>();
    o.thermo_every = s.value<std::int64_t>();
    o.vtk_format = parse_snapshot_format(s.string());
  });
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
  const auto label = model::parse_label(o.label);
  const auto numbers = model::system_numbers(label, o.grain_density);
  const double r_m = 0.5 * pack::SizeDistribution::paper(o.psd_sigma_m).d_min();
  dem::LinearContactParams params;
  params.youngs_modulus = o.youngs_modulus;
  params.shear_modulus = o.shear_modulus;
  params.damping_ratio = o.damping_ratio;
  params.friction = o.friction;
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
