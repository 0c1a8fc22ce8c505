#pragma once
// scene::Run<D>: how a coupled run is run, the one protocol the driver, the examples and the
// tests share. It owns the scene, its observer and:
//  - the schedule: time-series samples every tau/50, band fields (RunObserver), ParaView frames
//    every vtk_every_tau, checkpoints every checkpoint_every_tau, an in-memory copy of the last
//    good state every memory_snapshot_every_tau, a thermo line every thermo_every steps;
//  - the health checks: NaN / Inf in any array (every finite_check_every steps and before every
//    output) and energy growing without a source (before every sample), so nothing goes out
//    unchecked and a failure leaves the last good state as checkpoint.bin;
//  - the folder: locked while the run works (io::FolderLock); every file written atomically;
//    status.json ("setting up", "running", "interrupted", "failed", "complete") at every change;
//    summary.json last, only when the run completes, removed when a run or a resume starts, so a
//    folder with a summary.json holds a finished run; run.log with the thermo table;
//  - the summary: one set of keys for every caller (summary()).
// What a caller shows (progress, lines on a terminal) and when it wants to stop come through
// RunHooks; the driver adds option parsing, signals and the plot.
#include <blastgran/core/error.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/diag/convergence.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/io/vtk.hpp>
#include <blastgran/pack/overlap_statistics.hpp>
#include <blastgran/pack/packing_file.hpp>
#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/scene/motion_check.hpp>
#include <blastgran/scene/run_observer.hpp>
#include <blastgran/scene/run_options.hpp>
#include <blastgran/scene/snapshot.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::scene {

/// What a run shows and asks for while it works; every hook is optional.
template <int D>
struct RunHooks {
  std::function<void(const std::string&)> print;  // a line for the user (setup, thermo); default: stdout
  std::function<void(const std::string&)> warn;   // a warning, without prefix; default: stderr
  // Every 200 steps: fraction of the run done, t/tau and particle-steps per second.
  std::function<void(double fraction, double t_over_tau, double rate)> progress;
  std::function<int()> stop_requested;  // > 0 (a signal number): stop with a checkpoint
  pack::PackProgressCallback packing;   // the packer's progress; may throw Interrupted
  // Called with the checked state at the top of every pass, after the run's own outputs: a
  // study's extra outputs (snapshots at given t~). It observes; it must not steer.
  std::function<void(const BuriedBlast<D>&)> observe;
};

/// How a run ended. exit_code is the process's: 0, 128 + signal, or 3 (numerical failure).
struct RunOutcome {
  enum class Status { complete, interrupted, failed };
  Status status = Status::complete;
  int exit_code = 0;
  std::string message;  // the one line for stderr when interrupted or failed
  bool complete() const { return status == Status::complete; }
};

/// The files a run writes into its folder (their atomic writes' temporaries are ours to remove).
inline bool is_run_output(std::string_view name) {
  static const std::regex outputs(
      R"((summary|status|analysis|waves)\.json|(timeseries|field|surfaces|surface|bands|fronts|peaks|profiles)\.csv|)"
      R"(checkpoint\.bin|run\.log|(grains|charge)\.pvd|grains_[0-9]{4,}\.vtp|charge_[0-9]{4,}\.vtu|run\.svg|)"
      R"(blast\.xmf|frame_[0-9]{4,}\.h5)");
  return std::regex_match(name.begin(), name.end(), outputs);
}

/// The run id recorded in `folder`/status.json, or "" when there is none.
inline std::string folder_run_id(const std::filesystem::path& folder) {
  const auto status = folder / "status.json";
  if (!std::filesystem::exists(status)) return {};
  const std::string text = io::read_regular_file(status, 1u << 20, "status file");  // a few hundred bytes
  std::smatch match;
  static const std::regex id(R"re("run_id"\s*:\s*"([0-9a-f]{16})")re");
  return std::regex_search(text, match, id) ? match[1].str() : std::string();
}

/// timeseries.csv: one row per sample (every tau/50), SI. The energy columns add up to the
/// initial total (chemical energy of the charge) within energy_balance_error.
inline void write_timeseries(const std::filesystem::path& out, const std::vector<Sample>& samples,
                             double V_G_phi) {
  using Column = std::pair<const char*, double (*)(const Sample&, double)>;
  static const Column columns[] = {
      {"t_s", [](const Sample& s, double) { return s.t_s; }},
      {"t_over_tau", [](const Sample& s, double) { return s.t_over_tau; }},
      {"V_mean_m_s", [](const Sample& s, double) { return s.mean_ring_velocity_m_s; }},
      {"V_mean_over_V_G_phi", [](const Sample& s, double v_g) { return s.mean_ring_velocity_m_s / v_g; }},
      {"R_in_m", [](const Sample& s, double) { return s.inner_radius_m; }},
      {"V_in_m_s", [](const Sample& s, double) { return s.inner_velocity_m_s; }},
      {"P_gas_in_Pa", [](const Sample& s, double) { return s.gas_pressure_Pa; }},
      {"grain_kinetic_J", [](const Sample& s, double) { return s.grain_kinetic_J; }},
      {"products_internal_J", [](const Sample& s, double) { return s.products_internal_J; }},
      {"products_kinetic_J", [](const Sample& s, double) { return s.products_kinetic_J; }},
      {"elastic_J", [](const Sample& s, double) { return s.elastic_J; }},
      {"dissipated_J", [](const Sample& s, double) { return s.dissipated_J; }},
      {"energy_balance_error", [](const Sample& s, double) { return s.energy_balance_error; }}};
  io::CsvTable series;
  for (const auto& [name, value] : columns) {
    std::vector<double> column;
    column.reserve(samples.size());
    for (const auto& s : samples) column.push_back(value(s, V_G_phi));
    series.add_column(name, column);
  }
  io::write_file_atomic(out / "timeseries.csv", series.to_string());
}

/// A run checkpoint opened for a resume: the folder's lock (held from before the read until the
/// resumed run has written its last file), the reader past the run header and options.
struct ResumeFile {
  std::unique_ptr<io::FolderLock> lock;
  io::BinaryReader reader;
  std::uint32_t dimension = 0;
  RunOptions options;
};

/// Locks `folder`, reads its checkpoint.bin up to the scene, and checks that the checkpoint is
/// this folder's run (another run's checkpoint copied in would continue its frames after this
/// folder's). InputError naming the file and the rule otherwise.
inline ResumeFile open_resume(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  const fs::path path = folder / "checkpoint.bin";
  require(fs::exists(path), "resume: no checkpoint in '{}' ({} not found)", folder.string(), path.string());
  auto lock = std::make_unique<io::FolderLock>(folder);
  ResumeFile file{std::move(lock), io::read_checkpoint(path), 0, {}};
  file.dimension = read_run_header(file.reader, path.string());
  read_run_options(file.reader, file.options);
  file.options.out = folder.string();  // the folder it is in now (the checkpoint names where it was)
  const std::string folder_id = folder_run_id(folder);
  require(folder_id == file.options.run_id ||
              (folder_id.empty() && !fs::exists(grains_frame(folder, 0)) &&
               !fs::exists(folder / frame_file(0)) && !fs::exists(folder / "timeseries.csv")),
          "resume: '{}' is the checkpoint of run {}, but the folder holds run {}; resume a run in its own "
          "folder (or copy the checkpoint alone into an empty folder)",
          path.string(), file.options.run_id,
          folder_id.empty() ? std::string("(unknown: no status.json)") : folder_id);
  return file;
}

// The last good state is also kept in memory every this many tau (a serialised copy, ~1.7 ms
// for the default scene, ~1 % of its loop): a numerical failure writes it as the checkpoint, so
// that at most 0.2 tau is lost whatever checkpoint_every_tau says.
inline constexpr double memory_snapshot_every_tau = 0.2;
// NaN / Inf scan of all state arrays every this many steps (and before every output): one pass
// over the arrays, ~3 % of a step when done every step.
inline constexpr std::int64_t finite_check_every = 10;
// Above this worst energy balance error the run completes with a warning (normal runs stay near
// 1e-3; SceneOptions::max_energy_error, 5 %, stops a run).
inline constexpr double energy_balance_warning = 0.01;
// Convergence of V_mean: relative growth below this per tau to the end of the record.
inline constexpr double converged_growth_per_tau = 0.01;

template <int D>
class Run {
 public:
  /// A fresh run: checks the length, locks and prepares the folder, packs and builds the scene.
  explicit Run(RunOptions options, RunHooks<D> hooks = {}, ObserverOptions observer = {})
      : options_(std::move(options)), out_(options_.out), hooks_(with_defaults(std::move(hooks))) {
    options_.validate();
    check_run_length(options_);
    if (options_.run_id.empty()) options_.run_id = new_run_id();
    lock_ = std::make_unique<io::FolderLock>(out_);
    prepare_folder(/*fresh=*/true);
    hooks_.print(fmt::format("blastgran run: {} ({}D), seed {}", options_.scene.system_name(), D,
                             options_.scene.seed));
    try {
      if (!options_.packing.empty()) {  // a packing made elsewhere, checked against the geometry
        auto packing = pack::read_packing_file<D>(options_.packing);
        BuriedBlast<D>::check_packing_fits(options_.scene, packing, options_.packing);
        blast_ = std::make_unique<BuriedBlast<D>>(options_.scene, std::move(packing));
      } else {
        blast_ = std::make_unique<BuriedBlast<D>>(options_.scene, hooks_.packing);
      }
      observer_ = std::make_unique<RunObserver<D>>(*blast_, observer);  // band fields every tau/50
    } catch (const Interrupted& stop) {
      write_status("interrupted", stop.what());
      throw;
    } catch (const std::exception& error) {  // e.g. a phi0 the packer cannot reach
      write_status("failed", error.what());
      throw;
    }
    state_.facet_ratio = blast_->facet_to_grain_ratio();
    setup_s_ = wall_.seconds();
  }

  /// A resumed run: everything from the checkpoint (`file` from open_resume), with `threads` >= 0
  /// replacing the stored thread count and `t_end_tau` extending (or setting) the end.
  Run(ResumeFile file, int threads, std::optional<double> t_end_tau, RunHooks<D> hooks = {})
      : options_(std::move(file.options)),
        out_(options_.out),
        hooks_(with_defaults(std::move(hooks))),
        lock_(std::move(file.lock)) {
    auto& in = file.reader;
    require(file.dimension == D, "resume: the checkpoint holds a {}D run, not {}D", file.dimension, D);
    in.section("scene", [&](io::BinaryReader& s) { blast_ = std::make_unique<BuriedBlast<D>>(s, threads); });
    observer_ = std::make_unique<RunObserver<D>>(*blast_);
    in.section("observer", [&](io::BinaryReader& s) { observer_->load(s); });
    in.section("loop", [&](io::BinaryReader& s) { state_.load(s); });
    const double t_over_tau = blast_->time() / blast_->tau();
    if (t_end_tau) blast_->set_end_time_tau(*t_end_tau);
    const double steps_left = (blast_->end_time() - blast_->time()) / blast_->dt();
    require(steps_left <= options_.max_steps,
            "resume: reaching t_end {} tau takes {:.3g} more steps, more than the run's --max-steps {:.3g}",
            blast_->options().t_end_tau, steps_left, options_.max_steps);
    // A run killed after its loop's last checkpoint but before its summary has only its final
    // outputs to write: the resume writes them (zero steps), as the run would have.
    require(blast_->time() < blast_->end_time() || !std::filesystem::exists(out_ / "summary.json"),
            "resume: the run in '{}' is complete (t/tau = {:.6g} reached); give --t-end TAU > {:.6g} to "
            "extend it",
            out_.string(), t_over_tau, t_over_tau);
    fresh_ = false;
    prepare_folder(/*fresh=*/false);
    options_.scene = blast_->options();
    on_disk_ = {io::BinaryWriter(), blast_->steps(), t_over_tau};
    hooks_.print(
        fmt::format("blastgran resume: {} ({}D), seed {}, from step {} (t/tau = {:.4g}) to t/tau = {:.4g}",
                    options_.scene.system_name(), D, options_.scene.seed, blast_->steps(), t_over_tau,
                    options_.scene.t_end_tau));
    setup_s_ = wall_.seconds();
  }

  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// Runs to the end (or to a stop or a failure) and writes the outputs. Errors other than
  /// numerical failures (a full disk, an observer error) leave status "failed" and propagate.
  RunOutcome execute() {
    print_setup();
    thermo_.emplace(out_ / "run.log", fresh_, hooks_.print);
    thermo_->header(
        fmt::format("blastgran {} run {} of {} ({}D), seed {}, {} grains, dt = {:.4g} s, tau = {:.4g} s",
                    version_string, options_.run_id, options_.scene.system_name(), D, options_.scene.seed,
                    blast().dem().particles().size(), blast().dt(), blast().tau()),
        D == 2 ? "J/m" : "J");
    std::vector<double> frame_times;  // the series as it was
    for (const auto& entry : state_.vtk) frame_times.push_back(entry.t_s);
    frames_.restore(frame_times, blast());
    write_status("running", "");
    loop_.restart();
    const double t_end = blast_->end_time();
    steps_before_ = blast_->steps();
    loop_start_t_ = blast_->time();
    thermo();
    try {
      while (blast_->time() < t_end) {
        if (const int signal = hooks_.stop_requested ? hooks_.stop_requested() : 0)
          return interrupted(signal);
        save_if_due();
        iterate();
        if (hooks_.progress && blast_->steps() % 200 == 0)
          hooks_.progress(blast_->time() / t_end, blast_->time() / blast_->tau(), rate());
        if (options_.thermo_every > 0 && blast_->steps() % options_.thermo_every == 0) thermo();
      }
      // The state at the loop's end, before the final samples: `resume --t-end` extends from it
      // exactly as a longer run would have gone on.
      if (options_.checkpoint_every_tau > 0.0) write_checkpoint_now();
      return complete();
    } catch (const NumericalError& error) {
      return failed(error.what());
    } catch (const std::exception& error) {
      write_status_best_effort("failed", error.what());
      throw;
    }
  }

  const BuriedBlast<D>& scene() const { return *blast_; }
  const RunObserver<D>& observer() const { return *observer_; }
  const RunOptions& options() const { return options_; }
  const std::vector<Sample>& samples() const { return state_.samples; }
  /// summary.json's content once the run has completed (empty before).
  const io::Json& summary() const { return summary_; }
  /// The wave analysis of the completed run.
  const std::optional<diag::RunAnalysis>& analysis() const { return analysis_; }

 private:
  struct VtkEntry {
    double t_s;  // ParaView snapshot index k = position in the list: grains_k.vtp, charge_k.vtu
  };

  /// What the loop carries besides the scene and the observer (checkpointed).
  struct LoopState {
    std::vector<Sample> samples;
    std::vector<VtkEntry> vtk;
    double next_sample = 0.0, next_vtk = 0.0, next_checkpoint = 0.0, next_memory = 0.0;
    double facet_ratio = 0.0;  // boundary facet / grain diameter of the initial charge (summary)
    // Wall time of the earlier legs of a resumed run, each up to the state it handed on [s]
    // (work redone after a kill counts once: in the leg that kept it).
    double earlier_legs_s = 0.0;

    /// Writes the state; leg_s is the wall time of the current leg so far [s].
    void save(io::BinaryWriter& out, double leg_s) const {
      out.vector(samples);
      out.vector(vtk);
      for (double v :
           {next_sample, next_vtk, next_checkpoint, next_memory, facet_ratio, earlier_legs_s + leg_s})
        out.value(v);
    }
    void load(io::BinaryReader& in) {
      in.vector(samples);
      in.vector(vtk);
      for (double* v :
           {&next_sample, &next_vtk, &next_checkpoint, &next_memory, &facet_ratio, &earlier_legs_s})
        *v = in.value<double>();
      require(std::isfinite(earlier_legs_s) && earlier_legs_s >= 0.0,
              "checkpoint '{}' is corrupt: earlier legs' wall time {} s", in.source(), earlier_legs_s);
      require(in.done(), "checkpoint '{}' is corrupt: unread bytes after the run state", in.source());
    }
  };

  /// A saved state: its bytes and where in the run it was taken.
  struct SavedState {
    io::BinaryWriter bytes;
    std::int64_t step = -1;
    double t_over_tau = 0.0;
  };

  /// The thermo table (like LAMMPS's thermo output): a header and one line per call, to the
  /// caller's print hook and appended to OUT/run.log.
  class ThermoLog {
   public:
    ThermoLog(const std::filesystem::path& file, bool fresh, std::function<void(const std::string&)> print)
        : file_(std::fopen(file.c_str(), fresh ? "w" : "a"), &std::fclose), print_(std::move(print)) {
      require(file_ != nullptr, "cannot write '{}': {}", file.string(), std::strerror(errno));
    }
    /// `energy_unit`: "J" in 3D, "J/m" (per metre of depth) in 2D.
    void header(const std::string& title, const std::string& energy_unit) {
      const std::string e = "[" + energy_unit + "]";
      put(title);
      put(fmt::format("{:>9} {:>8} {:>10} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9} {:>7}",
                      "step", "t/tau", "V_mean", "P_gas_in", "E_grains", "E_gas_int", "E_gas_kin",
                      "E_elastic", "E_dissip", "balance", "p-steps/s", "ETA"));
      put(fmt::format("{:>9} {:>8} {:>10} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9} {:>7}", "",
                      "", "[m/s]", "[Pa]", e, e, e, e, e, "", "", "[s]"));
    }
    void line(std::int64_t step, const Sample& s, double rate, double eta_s) {
      put(
          fmt::format("{:>9} {:>8.4f} {:>10.4g} {:>10.4g} {:>11.5g} {:>11.5g} {:>11.5g} {:>11.5g} {:>11.5g} "
                      "{:>9.2e} {:>9.3g} {:>7.1f}",
                      step, s.t_over_tau, s.mean_ring_velocity_m_s, s.gas_pressure_Pa, s.grain_kinetic_J,
                      s.products_internal_J, s.products_kinetic_J, s.elastic_J, s.dissipated_J,
                      s.energy_balance_error, rate, eta_s));
    }
    void put(const std::string& text) {
      print_(text);
      fmt::print(file_.get(), "{}\n", text);
      std::fflush(file_.get());
    }

   private:
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
    std::function<void(const std::string&)> print_;
  };

  static RunHooks<D> with_defaults(RunHooks<D> hooks) {
    if (!hooks.print)
      hooks.print = [](const std::string& line) {
        fmt::print("{}\n", line);
        std::fflush(stdout);
      };
    if (!hooks.warn)
      hooks.warn = [](const std::string& line) { fmt::print(stderr, "blastgran: warning: {}\n", line); };
    return hooks;
  }

  const BuriedBlast<D>& blast() const { return *blast_; }
  std::filesystem::path checkpoint_path() const { return out_ / "checkpoint.bin"; }

  /// Particle-steps per second of this leg's loop so far.
  double rate() const {
    const double loop_s = loop_.seconds();
    return loop_s > 0.0
               ? double(blast_->steps() - steps_before_) * double(blast_->dem().particles().size()) / loop_s
               : 0.0;
  }

  void prepare_folder(bool fresh) {
    io::ensure_folder(out_);
    // No stale result may pose as this run's: summary.json marks a finished run; a fresh run's
    // folder must not keep another run's checkpoint either.
    std::filesystem::remove(out_ / "summary.json");
    if (fresh) std::filesystem::remove(checkpoint_path());
    // Temporaries of our own atomic writes that a killed run left behind, by their exact names.
    io::remove_own_temporaries(out_, is_run_output);
    write_status(fresh ? "setting up" : "resuming", "");
  }

  void print_setup() {
    const auto& b = blast();
    const double ratio = state_.facet_ratio;
    hooks_.print(
        fmt::format("  {} grains (phi0 {:.4f}), {} {}, dt = {:.3g} s, tau = {:.4g} s, "
                    "t_end = {:.4g} tau{}, setup {:.2f} s",
                    b.dem().particles().size(), b.packing().phi_achieved, b.charge_cell_count(),
                    b.radial_charge_model() ? "zones of the radial charge" : "charge elements", b.dt(),
                    b.tau(), b.options().t_end_tau, b.options().t_end_auto ? " (auto)" : "", setup_s_));
    // A polar wedge has at least 2 cells across (fem/mesh_generators.hpp): its facets are at most
    // half its arc, R theta / 2, which for a narrow wedge of a small charge is below 3 d.
    const double widest = b.polar_mesh() ? 0.5 * b.label().R_in_m * b.options().sector_deg *
                                               std::numbers::pi / 180.0 / b.packing().d_mean_m
                                         : std::numeric_limits<double>::infinity();
    if (ratio < 3.0 && widest < 3.0)
      hooks_.warn(
          fmt::format("charge boundary elements are {:.2f} grain diameters, below the paper's "
                      "converged range 3-10: a {} deg polar wedge of a {} mm charge has at least 2 "
                      "cells across, so at most R theta / 2 = {:.2f} d (use a wider --sector)",
                      ratio, b.options().sector_deg, b.label().R_in_m * 1e3, widest));
    else if (ratio < 3.0 || ratio > 10.0)
      hooks_.warn(
          fmt::format("charge boundary elements are {:.2f} grain diameters, outside the paper's converged "
                      "range 3-10 (change --cells)",
                      ratio));
  }

  /// One pass of the loop: samples and snapshots of the current (checked) state, then a step.
  void iterate() {
    auto& b = *blast_;
    const bool series_due = b.time() >= state_.next_sample;
    const bool vtk_due = options_.vtk_every_tau > 0.0 && b.time() >= state_.next_vtk;
    // Nothing goes out unchecked: NaN / Inf anywhere, energy growing without a source.
    if (series_due) {
      const auto s = b.sample();
      const WallTimer timer;
      b.check_state(s);
      check_s_ += timer.seconds();
      state_.samples.push_back(s);
      state_.next_sample += b.tau() / 50.0;
    } else if (vtk_due || observer_->due(b)) {
      const WallTimer timer;
      b.check_finite();
      check_s_ += timer.seconds();
    }
    observer_->sample(b);
    if (vtk_due) {
      frames_.write(b);
      state_.vtk.push_back({b.time()});
      state_.next_vtk += options_.vtk_every_tau * b.tau();
    }
    if (hooks_.observe) hooks_.observe(b);
    b.step();
    if (b.steps() % finite_check_every == 0) {  // between outputs too, to name the first bad value
      const WallTimer timer;
      b.check_finite();
      check_s_ += timer.seconds();
    }
  }

  /// Periodic checkpoint to disk, and the in-memory copy of the last good state, both at the top
  /// of the loop (the state from which a resumed run re-enters it) and after a health check.
  void save_if_due() {
    const double t = blast().time(), tau = blast().tau();
    const bool to_disk = options_.checkpoint_every_tau > 0.0 && t >= state_.next_checkpoint;
    const bool to_memory = t >= state_.next_memory;
    if (!to_disk && !to_memory) return;
    const WallTimer timer;
    blast().check_state(blast().sample());
    // Advance the marks first: the saved state must not be due again when it is resumed.
    while (to_disk && state_.next_checkpoint <= t)
      state_.next_checkpoint += options_.checkpoint_every_tau * tau;
    while (to_memory && state_.next_memory <= t) state_.next_memory += memory_snapshot_every_tau * tau;
    SavedState saved{serialize(), blast().steps(), t / tau};
    if (!to_disk) memory_s_ += timer.seconds();  // check, sample and copy: the snapshot's whole cost
    if (to_disk) {
      write_checkpoint_file(saved.bytes);
      on_disk_ = {io::BinaryWriter(), saved.step, saved.t_over_tau};
      write_status("running", "");
    } else {
      in_memory_ = std::move(saved);
    }
  }

  io::BinaryWriter serialize() const {
    io::BinaryWriter out;
    out.string(run_tag);
    out.value(run_format);
    out.value<std::uint32_t>(D);
    write_run_options(out, options_);
    out.section("scene", [&](io::BinaryWriter& s) { blast().save(s); });
    out.section("observer", [&](io::BinaryWriter& s) { observer_->save(s); });
    out.section("loop", [&](io::BinaryWriter& s) { state_.save(s, wall_.seconds()); });
    return out;
  }

  void write_checkpoint_file(const io::BinaryWriter& payload) {
    const WallTimer timer;
    io::write_checkpoint(checkpoint_path(), payload);  // atomic: temporary file, fsync, rename
    checkpoint_write_s_ = timer.seconds();
    checkpoint_bytes_ = payload.bytes().size();
  }

  void write_checkpoint_now() {
    blast().check_state(blast().sample());
    write_checkpoint_file(serialize());
    on_disk_ = {io::BinaryWriter(), blast().steps(), blast().time() / blast().tau()};
  }

  /// write_status() on a path that is already failing (the disk may be full): never throws.
  void write_status_best_effort(const std::string& status, const std::string& message) const noexcept {
    try {
      write_status(status, message);
    } catch (...) {
    }
  }

  void write_status(const std::string& status, const std::string& message) const {
    auto j = io::Json::object();
    j["complete"] = status == "complete";
    j["status"] = status;
    j["run_id"] = options_.run_id;
    if (blast_) {
      j["step"] = blast_->steps();
      j["t_over_tau"] = blast_->time() / blast_->tau();
      j["t_end_over_tau"] = blast_->options().t_end_tau;
    }
    if (on_disk_.step >= 0) {
      j["checkpoint"] = checkpoint_path().string();
      j["checkpoint_step"] = on_disk_.step;
      j["checkpoint_t_over_tau"] = on_disk_.t_over_tau;
      j["checkpoint_bytes"] = checkpoint_bytes_;
      j["checkpoint_write_s"] = checkpoint_write_s_;
    }
    if (blast_) {  // the cost of the safety net, against the loop's wall time
      j["health_check_s"] = check_s_;
      j["memory_snapshot_s"] = memory_s_;
      j["loop_s"] = loop_.seconds();
    }
    if (!message.empty()) j["message"] = message;
    io::write_json_file(out_ / "status.json", j);
  }

  RunOutcome interrupted(int signal) {
    try {
      write_checkpoint_now();
    } catch (const NumericalError& error) {
      return failed(error.what());
    }
    write_timeseries(out_, state_.samples, blast().numbers().V_G_phi_m_s);
    write_status("interrupted", fmt::format("signal {}", signal));
    return {RunOutcome::Status::interrupted, 128 + signal,
            fmt::format(
                "interrupted at step {}, t/tau = {:.6g}; checkpoint {}; continue with: blastgran resume {}",
                blast().steps(), blast().time() / blast().tau(), checkpoint_path().string(), out_.string())};
  }

  /// A numerical failure: the last good state (the newer of the periodic checkpoint and the
  /// in-memory copy) becomes checkpoint.bin; the time series so far (all checked) is written.
  RunOutcome failed(const std::string& what) {
    try {
      if (in_memory_.step > on_disk_.step) {
        write_checkpoint_file(in_memory_.bytes);
        on_disk_ = {io::BinaryWriter(), in_memory_.step, in_memory_.t_over_tau};
      }
      write_timeseries(out_, state_.samples, blast().numbers().V_G_phi_m_s);
    } catch (const std::exception& error) {
      write_status_best_effort("failed", what + "; saving the last good state failed too: " + error.what());
      throw;
    }
    write_status("failed", what);
    const std::string message =
        on_disk_.step >= 0 ? fmt::format(
                                 "blastgran: numerical failure: {}; last good state (step {}, t/tau = "
                                 "{:.6g}) in {}",
                                 what, on_disk_.step, on_disk_.t_over_tau, checkpoint_path().string())
                           : fmt::format("blastgran: numerical failure: {}; no good state was saved", what);
    return {RunOutcome::Status::failed, 3, message};
  }

  RunOutcome complete() {
    auto& b = *blast_;
    auto& samples = state_.samples;
    const auto final_sample = b.sample();
    b.check_state(final_sample);
    observer_->sample_now(b);
    samples.push_back(final_sample);
    thermo_->line(b.steps(), final_sample, rate(), 0.0);
    if (options_.vtk_every_tau > 0.0) {
      frames_.write(b);
      state_.vtk.push_back({b.time()});
    }
    write_timeseries(out_, samples, b.numbers().V_G_phi_m_s);
    summary_ = make_summary();
    analysis_ = observer_->finish(out_, summary_);  // field.csv, waves.json, ...; waves into the summary
    write_status("complete", "");
    io::write_json_file(out_ / "summary.json", summary_);  // last: its presence marks a finished run
    const auto& numbers = b.numbers();
    const auto& last = samples.back();
    hooks_.print(fmt::format(
        "  V_mean = {:.1f} m/s = {:.3f} V_G,phi ({:.1f} m/s) at t/tau = {:.3g}{}, energy "
        "balance error {:.2e}, {:.1f} s",
        last.mean_ring_velocity_m_s, last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s, numbers.V_G_phi_m_s,
        last.t_over_tau, convergence_.converged ? " (converged)" : " (not converged)",
        last.energy_balance_error, wall_.seconds()));
    if (worst_balance_ > energy_balance_warning)
      hooks_.warn(
          fmt::format("energy balance error reached {:.3g}, above {} (normal runs: about 1e-3); lower "
                      "--dt-fraction (the step), or check --xi and --penalty-factor",
                      worst_balance_, energy_balance_warning));
    if (!motion_.moved) {
      const auto& o = b.options();
      hooks_.warn(
          fmt::format("the grains of {} never moved (V_mean at most {:.3g} m/s, no charge contact) by "
                      "t_end = {:.4g} tau = {:.4g} us; the detonation reaches them at {:.4g} tau: give "
                      "a longer --t-end, or 0 for the automatic {:.4g} tau",
                      o.system_name(), motion_.max_V_mean_m_s, o.t_end_tau, o.t_end_tau * numbers.tau_s * 1e6,
                      numbers.t_DW_in_s / numbers.tau_s, automatic_run_length(o).t_end_tau));
    }
    return {};
  }

  /// summary.json: the inputs, the system's numbers, the result at the end and, when detected,
  /// the converged mean velocity; the cost; the tracked waves are added by the observer.
  io::Json make_summary() {
    const auto& b = *blast_;
    const auto& samples = state_.samples;
    const auto& o = b.options();
    const auto& numbers = b.numbers();
    const auto& last = samples.back();
    std::vector<double> t, v;
    for (const auto& s : samples) {
      worst_balance_ = std::max(worst_balance_, s.energy_balance_error);
      t.push_back(s.t_over_tau);
      v.push_back(s.mean_ring_velocity_m_s);
    }
    convergence_ = diag::convergence(t, v, converged_growth_per_tau);
    const auto& con = convergence_;
    const double loop_s = loop_.seconds();
    auto summary = io::Json::object();
    summary["blastgran_version"] = version_string;
    summary["run_id"] = options_.run_id;
    summary["label"] = o.system_name();
    summary["seed"] = o.seed;  // an integer: seeds above 2^53 must not round through a double
    summary["dimension"] = double(D);
    summary["sector_deg"] = D == 2 ? o.sector_deg : 0.0;
    summary["domain"] = D == 3 ? o.domain : std::string("sector");
    echo_legacy_keys(summary, scene_option_table(), o);  // damping_ratio, friction, ..., t_end_over_tau
    summary["charge_cells_per_radius"] = double(b.charge_cells());
    summary["charge_inner_fraction"] = b.charge_inner_fraction();
    summary["M_over_C"] = numbers.mass_ratio;
    summary["tau_s"] = numbers.tau_s;
    summary["V_G_phi_m_s"] = numbers.V_G_phi_m_s;
    summary["velocity_scale_m_s"] = numbers.velocity_scale_m_s;  // R_out,0 - R_in,0 over tau
    // The mean ring velocity at the end of the record, always; the converged value only when the
    // record shows convergence (growth below 1 %/tau to its end), with the time it set in.
    summary["V_mean_m_s"] = last.mean_ring_velocity_m_s;
    summary["V_mean_over_V_G_phi"] = last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s;
    summary["V_mean_growth_per_tau"] = con.growth_at_end;
    summary["converged"] = con.converged;
    summary["V_mean_con_m_s"] = con.value;
    summary["V_mean_con_over_V_G_phi"] = con.value / numbers.V_G_phi_m_s;
    summary["t_con_over_tau"] = con.t_over_tau;
    summary["phi0_achieved"] = b.packing().phi_achieved;
    {  // what the packing leaves in contact (route overlap: the stored stress), at the scene's Y
      const dem::LinearContactParams law = o.contact_params();
      const auto c = pack::overlap_statistics<D>(BuriedBlast<D>::packing_domain(o), b.packing().position,
                                                 b.packing().radius, law);
      summary["packing_contacts_per_grain"] = c.contacts_per_grain;
      summary["packing_overlap_mean_d"] = c.mean_overlap_d;
      summary["packing_overlap_max_d"] = c.max_overlap_d;
      summary["packing_phi_union"] = c.phi_union;
      summary["packing_contact_pressure_Pa"] = c.mean_pressure_Pa;
    }
    summary["particles"] = double(b.dem().particles().size());
    summary["charge_model"] = o.charge_model;
    summary["elements"] = double(b.charge_cell_count());  // the radial model's zones
    // The radial charge substeps where its stable step is below the DEM's (BuriedBlast::step_radial).
    if (b.radial_charge_model()) summary["charge_steps"] = double(b.radial_charge().steps());
    summary["facet_over_grain_diameter"] = state_.facet_ratio;
    summary["steps"] = double(b.steps());
    summary["dt_s"] = b.dt();
    // Wall-clock keys (setup_s, wall_s, wall_total_s, particle_steps_per_s) are the only ones that
    // differ between a resumed and an uninterrupted run; a resumed run reports its own leg, and in
    // wall_total_s the whole run's cost (the earlier legs up to the checkpoints it went on from).
    const double leg_s = wall_.seconds();
    summary["setup_s"] = setup_s_;
    summary["wall_s"] = leg_s;
    summary["wall_total_s"] = state_.earlier_legs_s + leg_s;
    summary["particle_steps_per_s"] =
        loop_s > 0.0 ? double(b.steps() - steps_before_) * double(b.dem().particles().size()) / loop_s : 0.0;
    summary["energy_balance_error"] = last.energy_balance_error;
    summary["energy_balance_error_max"] = worst_balance_;
    summary["energy_balance_warning"] = worst_balance_ > energy_balance_warning;
    motion_ = grains_moved(samples, numbers.V_G_phi_m_s);
    summary["grains_moved"] = motion_.moved;
    // Every input, as the descriptions name it ([section] key, SI values).
    auto& inputs = summary["inputs"];
    echo_options(inputs, scene_option_table(), o);
    echo_options(inputs, run_option_table(), options_);
    return summary;
  }

  /// A thermo line of the current state, and timeseries.csv as far as the run has come.
  void thermo() {
    const auto& b = blast();
    const double loop_s = loop_.seconds();
    const double done = b.time() - loop_start_t_;
    const double eta_s = done > 0.0 ? loop_s / done * std::max(0.0, b.end_time() - b.time()) : 0.0;
    thermo_->line(b.steps(), b.sample(), rate(), eta_s);
    write_timeseries(out_, state_.samples, b.numbers().V_G_phi_m_s);
  }

  RunOptions options_;
  std::filesystem::path out_;
  RunHooks<D> hooks_;
  std::unique_ptr<io::FolderLock> lock_;  // held until the run has written its last file
  WallTimer wall_;
  WallTimer loop_;
  bool fresh_ = true;  // a fresh run starts run.log anew, a resumed one appends to it
  std::optional<ThermoLog> thermo_;
  double loop_start_t_ = 0.0;
  std::int64_t steps_before_ = 0;
  std::unique_ptr<BuriedBlast<D>> blast_;
  std::unique_ptr<RunObserver<D>> observer_;
  LoopState state_;
  SnapshotSeries<D> frames_{out_, options_.snapshot_format()};
  double setup_s_ = 0.0, checkpoint_write_s_ = 0.0, check_s_ = 0.0, memory_s_ = 0.0;
  std::size_t checkpoint_bytes_ = 0;
  SavedState on_disk_, in_memory_;  // on_disk_.bytes stays empty: the file holds them
  io::Json summary_ = io::Json::object();
  std::optional<diag::RunAnalysis> analysis_;
  diag::Convergence convergence_;
  double worst_balance_ = 0.0;
  MotionCheck motion_;  // did the grains move (make_summary)
};

}  // namespace blastgran::scene
