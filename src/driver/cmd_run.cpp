// blastgran run: one of the paper's systems end to end (packing, charge, coupled run), with a
// time series, ParaView output and a summary. With no options it runs the built-in default
// scene, a 90-degree wedge of C-12-50-0.84 (mirror lines), in well under a minute.
#include <blastgran/core/process.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/diag/run_observer.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/io/vtk.hpp>
#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/scene/motion_check.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <regex>
#include <string_view>

#include "cli.hpp"
#include "run_loop.hpp"
#include "run_options.hpp"
#include "stop_signals.hpp"

namespace {

using namespace blastgran;
using namespace blastgran::driver;
namespace fs = std::filesystem;

/// A plot script: installed next to the driver (PREFIX/bin/blastgran ->
/// PREFIX/share/blastgran/scripts), else in the source tree the driver was built from.
fs::path plot_script(const std::string& name) {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "blastgran" / "scripts" / name;
    if (fs::is_regular_file(installed, error)) return installed;
  }
  return fs::path(BLASTGRAN_SCRIPTS_DIR) / name;
}

/// The files a run writes into its folder (their atomic writes' temporaries are ours to remove).
bool is_run_output(std::string_view name) {
  static const std::regex outputs(
      R"((summary|status|analysis|waves)\.json|(timeseries|field|surfaces|surface|bands|fronts|peaks|profiles)\.csv|)"
      R"(checkpoint\.bin|run\.log|(grains|charge)\.pvd|grains_[0-9]{4,}\.vtp|charge_[0-9]{4,}\.vtu|run\.png)");
  return std::regex_match(name.begin(), name.end(), outputs);
}

/// A fresh run's identity (16 hex digits), kept in its checkpoint and its status.json, so that
/// `resume` never continues one run's checkpoint into another run's folder.
std::string new_run_id() {
  std::random_device entropy;
  const std::uint64_t id = (std::uint64_t(entropy()) << 32) ^ std::uint64_t(entropy());
  return fmt::format("{:016x}", id);
}

/// The run id recorded in `folder`/status.json, or "" when there is none.
std::string folder_run_id(const fs::path& folder) {
  const fs::path status = folder / "status.json";
  if (!fs::exists(status)) return {};
  const std::string text =
      io::read_regular_file(status, 1u << 20, "status file");  // ours: a few hundred bytes
  std::smatch match;
  static const std::regex id(R"re("run_id"\s*:\s*"([0-9a-f]{16})")re");
  return std::regex_search(text, match, id) ? match[1].str() : std::string();
}

// The last good state is also kept in memory every this many tau (a serialised copy, ~1.7 ms
// for the default scene, ~1 % of its loop): a numerical failure writes it as the checkpoint, so
// that at most 0.2 tau is lost whatever --checkpoint-every says.
constexpr double memory_snapshot_every_tau = 0.2;
// NaN / Inf scan of all state arrays every this many steps (and before every output): one pass
// over the arrays, ~3 % of a step when done every step.
constexpr std::int64_t finite_check_every = 10;

struct VtkEntry {
  double t_s;  // ParaView snapshot index k = position in the list: grains_k.vtp, charge_k.vtu
};

/// What the run loop carries besides the scene and the observer.
struct LoopState {
  std::vector<scene::Sample> samples;
  std::vector<VtkEntry> vtk;
  double next_sample = 0.0, next_vtk = 0.0, next_checkpoint = 0.0, next_memory = 0.0;
  double facet_ratio = 0.0;  // boundary facet / grain diameter of the initial charge (summary)

  void save(io::BinaryWriter& out) const {
    out.vector(samples);
    out.vector(vtk);
    for (double v : {next_sample, next_vtk, next_checkpoint, next_memory, facet_ratio}) out.value(v);
  }
  void load(io::BinaryReader& in) {
    in.vector(samples);
    in.vector(vtk);
    for (double* v : {&next_sample, &next_vtk, &next_checkpoint, &next_memory, &facet_ratio})
      *v = in.value<double>();
    require(in.done(), "checkpoint '{}' is corrupt: unread bytes after the run state", in.source());
  }
};

/// Steps a run from t/tau = `from_tau` to the options' end needs, estimated before packing from
/// the stiffest pair the size distribution allows (two grains of d_min); the packer's final
/// shrink can make a few grains smaller, so the real count may be somewhat higher.
double estimated_steps(const scene::SceneOptions& o, double from_tau = 0.0) {
  const auto label = scene::parse_label(o.label);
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

/// Refuses a run whose step count is beyond --max-steps (or not even finite), naming the options.
void check_step_count(const RunOptions& o, double from_tau = 0.0) {
  const double steps = estimated_steps(o.scene, from_tau);
  require(std::isfinite(steps) && steps <= o.max_steps,
          "the run needs about {:.3g} steps (t_end {} tau, --dt-fraction {}, --youngs-modulus {:.4g} Pa, "
          "--density {:.4g} kg/m^3), more than --max-steps {:.3g}; raise --max-steps to allow it",
          steps, o.scene.t_end_tau, o.scene.dt_fraction, o.scene.youngs_modulus, o.scene.grain_density,
          o.max_steps);
}

template <int D>
void write_snapshot(const scene::BuriedBlast<D>& blast, const fs::path& folder, int index,
                    io::PvdCollection& grains, io::PvdCollection& charge) {
  const auto& g = blast.dem().particles();
  std::vector<double> speed(g.size()), id(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    speed[i] = g.velocity[i].norm();
    id[i] = double(g.id[i]);
  }
  const std::vector<io::VtkField> fields{io::VtkField::vector<D>("velocity", g.velocity),
                                         io::VtkField::scalar("speed", speed),
                                         io::VtkField::scalar("id", id)};
  const auto grains_file = folder / fmt::format("grains_{:04d}.vtp", index);
  io::write_grains_vtp<D>(grains_file, g.position, g.radius, fields);
  // Charge mesh with element pressure.
  const auto& fem = blast.charge();
  const auto& mesh = fem.mesh();
  std::vector<std::int64_t> connectivity;
  std::vector<double> pressure;
  for (int e = 0; e < fem.element_count(); ++e) {
    for (int n : mesh.elements[std::size_t(e)]) connectivity.push_back(n);
    pressure.push_back(fem.element_pressure(e));
  }
  const std::vector<io::VtkField> cells{io::VtkField::scalar("pressure_Pa", pressure)};
  const auto charge_file = folder / fmt::format("charge_{:04d}.vtu", index);
  const auto positions = fem.positions();
  io::write_mesh_vtu<D>(charge_file, positions, connectivity,
                        D == 2 ? io::VtkCell::quad : io::VtkCell::hexahedron, {}, cells);
  // Absolute paths: the collections then name the files relative to themselves.
  grains.add(blast.time(), fs::absolute(grains_file));
  charge.add(blast.time(), fs::absolute(charge_file));
}

void progress_bar(double fraction, double t_over_tau, double rate, bool tty) {
  if (!tty) return;
  const int width = 30, filled = int(fraction * width);
  fmt::print(stderr, "\r  [{:<{}}] {:5.1f} %  t/tau = {:5.2f}  {:.3g} particle-steps/s ",
             std::string(filled, '#'), width, 100.0 * fraction, t_over_tau, rate);
}

/// timeseries.csv: one row per sample (every tau/50), SI. The energy columns add up to the
/// initial total (chemical energy of the charge) within energy_balance_error.
void write_timeseries(const fs::path& out, const std::vector<scene::Sample>& samples, double V_G_phi) {
  using Column = std::pair<const char*, double (*)(const scene::Sample&, double)>;
  static const Column columns[] = {
      {"t_s", [](const scene::Sample& s, double) { return s.t_s; }},
      {"t_over_tau", [](const scene::Sample& s, double) { return s.t_over_tau; }},
      {"V_mean_m_s", [](const scene::Sample& s, double) { return s.mean_ring_velocity_m_s; }},
      {"V_mean_over_V_G_phi",
       [](const scene::Sample& s, double v_g) { return s.mean_ring_velocity_m_s / v_g; }},
      {"R_in_m", [](const scene::Sample& s, double) { return s.inner_radius_m; }},
      {"V_in_m_s", [](const scene::Sample& s, double) { return s.inner_velocity_m_s; }},
      {"P_gas_in_Pa", [](const scene::Sample& s, double) { return s.gas_pressure_Pa; }},
      {"grain_kinetic_J", [](const scene::Sample& s, double) { return s.grain_kinetic_J; }},
      {"products_internal_J", [](const scene::Sample& s, double) { return s.products_internal_J; }},
      {"products_kinetic_J", [](const scene::Sample& s, double) { return s.products_kinetic_J; }},
      {"elastic_J", [](const scene::Sample& s, double) { return s.elastic_J; }},
      {"dissipated_J", [](const scene::Sample& s, double) { return s.dissipated_J; }},
      {"energy_balance_error", [](const scene::Sample& s, double) { return s.energy_balance_error; }}};
  io::CsvTable series;
  for (const auto& [name, value] : columns) {
    std::vector<double> column;
    column.reserve(samples.size());
    for (const auto& s : samples) column.push_back(value(s, V_G_phi));
    series.add_column(name, column);
  }
  io::write_file_atomic(out / "timeseries.csv", series.to_string());
}

/// The thermo table (like LAMMPS's thermo output): a header and one line per call, on stdout
/// and appended to OUT/run.log, whether or not a terminal is attached.
class ThermoLog {
 public:
  ThermoLog(const fs::path& file, bool fresh)
      : file_(std::fopen(file.c_str(), fresh ? "w" : "a"), &std::fclose) {
    require(file_ != nullptr, "cannot write '{}': {}", file.string(), std::strerror(errno));
  }
  /// `energy_unit`: "J" in 3D, "J/m" (per metre of depth) in 2D.
  void header(const std::string& title, const std::string& energy_unit) {
    const std::string e = "[" + energy_unit + "]";
    put(title);
    put(fmt::format("{:>9} {:>8} {:>10} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9} {:>7}", "step",
                    "t/tau", "V_mean", "P_gas_in", "E_grains", "E_gas_int", "E_gas_kin", "E_elastic",
                    "E_dissip", "balance", "p-steps/s", "ETA"));
    put(fmt::format("{:>9} {:>8} {:>10} {:>10} {:>11} {:>11} {:>11} {:>11} {:>11} {:>9} {:>9} {:>7}", "", "",
                    "[m/s]", "[Pa]", e, e, e, e, e, "", "", "[s]"));
  }
  void line(std::int64_t step, const scene::Sample& s, double rate, double eta_s) {
    put(
        fmt::format("{:>9} {:>8.4f} {:>10.4g} {:>10.4g} {:>11.5g} {:>11.5g} {:>11.5g} {:>11.5g} {:>11.5g} "
                    "{:>9.2e} {:>9.3g} {:>7.1f}",
                    step, s.t_over_tau, s.mean_ring_velocity_m_s, s.gas_pressure_Pa, s.grain_kinetic_J,
                    s.products_internal_J, s.products_kinetic_J, s.elastic_J, s.dissipated_J,
                    s.energy_balance_error, rate, eta_s));
  }
  void put(const std::string& text) {
    fmt::print("{}\n", text);
    std::fflush(stdout);
    fmt::print(file_.get(), "{}\n", text);
    std::fflush(file_.get());
  }

 private:
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
};

/// A saved state: its bytes and where in the run it was taken.
struct SavedState {
  io::BinaryWriter bytes;
  std::int64_t step = -1;
  double t_over_tau = 0.0;
};

/// One coupled run: the scene, its observer and the loop state, fresh or from a checkpoint.
///
/// Output protocol (README "Checkpoint and resume"): every file is written atomically;
/// status.json says "running", "interrupted", "failed" or "complete"; summary.json is written
/// last, only when the run completes, and is removed when a run (or a resume) starts, so a
/// folder with a summary.json holds a finished run.
template <int D>
class Run {
 public:
  /// A fresh run: packs and builds the scene.
  explicit Run(RunOptions options) : options_(std::move(options)), out_(options_.out) {
    prepare_folder(/*fresh=*/true);
    fmt::print("blastgran run: {} ({}D), seed {}\n", options_.scene.label, D, options_.scene.seed);
    try {
      blast_ = std::make_unique<scene::BuriedBlast<D>>(
          options_.scene, packing_progress("run", options_.scene.label, tty_,
                                           "no checkpoint yet (the run had not started): start it again"));
    } catch (const Interrupted& stop) {
      write_status("interrupted", stop.what());
      throw;
    } catch (const std::exception& error) {  // e.g. a phi0 the packer cannot reach
      write_status("failed", error.what());
      throw;
    }
    observer_ = std::make_unique<diag::RunObserver<D>>(*blast_);  // band fields every tau/50
    state_.facet_ratio = blast_->facet_to_grain_ratio();
    setup_s_ = wall_.seconds();
  }

  /// A resumed run: everything from the checkpoint (read past the run header and options).
  Run(RunOptions options, io::BinaryReader& in, int threads, std::optional<double> t_end_tau)
      : options_(std::move(options)), out_(options_.out) {
    blast_ = std::make_unique<scene::BuriedBlast<D>>(in, threads);
    observer_ = std::make_unique<diag::RunObserver<D>>(*blast_);
    observer_->load(in);
    state_.load(in);
    const double t_over_tau = blast_->time() / blast_->tau();
    if (t_end_tau) blast_->set_end_time_tau(*t_end_tau);
    const double steps_left = (blast_->end_time() - blast_->time()) / blast_->dt();
    require(steps_left <= options_.max_steps,
            "resume: reaching t_end {} tau takes {:.3g} more steps, more than the run's --max-steps {:.3g}",
            blast_->options().t_end_tau, steps_left, options_.max_steps);
    // A run killed after its loop's last checkpoint but before its summary has only its final
    // outputs to write: the resume writes them (zero steps), as the run would have.
    require(blast_->time() < blast_->end_time() || !fs::exists(out_ / "summary.json"),
            "resume: the run in '{}' is complete (t/tau = {:.6g} reached); give --t-end TAU > {:.6g} to "
            "extend it",
            out_.string(), t_over_tau, t_over_tau);
    fresh_ = false;
    prepare_folder(/*fresh=*/false);
    options_.scene = blast_->options();
    on_disk_ = {io::BinaryWriter(), blast_->steps(), t_over_tau};
    fmt::print("blastgran resume: {} ({}D), seed {}, from step {} (t/tau = {:.4g}) to t/tau = {:.4g}\n",
               options_.scene.label, D, options_.scene.seed, blast_->steps(), t_over_tau,
               options_.scene.t_end_tau);
    setup_s_ = wall_.seconds();
  }

  int execute() {
    print_setup();
    thermo_.emplace(out_ / "run.log", fresh_);
    thermo_->header(
        fmt::format("blastgran {} run {} of {} ({}D), seed {}, {} grains, dt = {:.4g} s, tau = {:.4g} s",
                    version_string, options_.run_id, options_.scene.label, D, options_.scene.seed,
                    blast().dem().particles().size(), blast().dt(), blast().tau()),
        D == 2 ? "J/m" : "J");
    for (std::size_t k = 0; k < state_.vtk.size(); ++k) {  // the collections as they were
      grains_pvd_.add(state_.vtk[k].t_s, fs::absolute(out_ / fmt::format("grains_{:04d}.vtp", k)));
      charge_pvd_.add(state_.vtk[k].t_s, fs::absolute(out_ / fmt::format("charge_{:04d}.vtu", k)));
    }
    write_status("running", "");
    loop_.restart();
    const double t_end = blast_->end_time();
    const auto steps_before = blast_->steps();
    loop_start_t_ = blast_->time();
    thermo(steps_before);
    try {
      while (blast_->time() < t_end) {
        if (stop_signal) return interrupted(int(stop_signal));
        save_if_due();
        iterate();
        if (blast_->steps() % 200 == 0) {
          const double rate = double(blast_->steps() - steps_before) *
                              double(blast_->dem().particles().size()) / loop_.seconds();
          progress_bar(blast_->time() / t_end, blast_->time() / blast_->tau(), rate, tty_);
        }
        if (options_.thermo_every > 0 && blast_->steps() % options_.thermo_every == 0) thermo(steps_before);
      }
      // The state at the loop's end, before the final samples: `resume --t-end` extends from it
      // exactly as a longer run would have gone on.
      if (options_.checkpoint_every_tau > 0.0) write_checkpoint_now();
      return complete(blast_->steps() - steps_before);
    } catch (const NumericalError& error) {
      return failed(error.what());
    } catch (const std::exception& error) {  // a full disk, an observer error: the folder says so
      write_status_best_effort("failed", error.what());
      throw;
    }
  }

 private:
  const scene::BuriedBlast<D>& blast() const { return *blast_; }
  fs::path checkpoint_path() const { return out_ / "checkpoint.bin"; }

  void prepare_folder(bool fresh) {
    io::ensure_folder(out_);
    // No stale result may pose as this run's: summary.json marks a finished run; a fresh run's
    // folder must not keep another run's checkpoint either.
    fs::remove(out_ / "summary.json");
    if (fresh) fs::remove(checkpoint_path());
    // Temporaries of our own atomic writes that a killed run left behind, by their exact names.
    io::remove_own_temporaries(out_, is_run_output);
    write_status(fresh ? "setting up" : "resuming", "");
  }

  void print_setup() {
    const auto& b = blast();
    const double ratio = state_.facet_ratio;
    fmt::print(
        "  {} grains (phi0 {:.4f}), {} charge elements, dt = {:.3g} s, tau = {:.4g} s, t_end = {:.4g} tau{}, "
        "setup {:.2f} s\n",
        b.dem().particles().size(), b.packing().phi_achieved, b.charge().element_count(), b.dt(), b.tau(),
        b.options().t_end_tau, b.options().t_end_auto ? " (auto)" : "", setup_s_);
    std::fflush(stdout);
    // A polar wedge has at least 2 cells across (fem/mesh_generators.hpp): its facets are at most
    // half its arc, R theta / 2, which for a narrow wedge of a small charge is below 3 d.
    const double widest = b.polar_mesh() ? 0.5 * b.label().R_in_m * b.options().sector_deg *
                                               std::numbers::pi / 180.0 / b.packing().d_mean_m
                                         : std::numeric_limits<double>::infinity();
    if (ratio < 3.0 && widest < 3.0)
      fmt::print(stderr,
                 "blastgran: warning: charge boundary elements are {:.2f} grain diameters, below the paper's "
                 "converged range 3-10: a {} deg polar wedge of a {} mm charge has at least 2 cells across, "
                 "so at most R theta / 2 = {:.2f} d (use a wider --sector)\n",
                 ratio, b.options().sector_deg, b.label().R_in_m * 1e3, widest);
    else if (ratio < 3.0 || ratio > 10.0)
      fmt::print(
          stderr,
          "blastgran: warning: charge boundary elements are {:.2f} grain diameters, outside the paper's "
          "converged range 3-10 (change --cells)\n",
          ratio);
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
      write_snapshot(b, out_, int(state_.vtk.size()), grains_pvd_, charge_pvd_);
      state_.vtk.push_back({b.time()});
      state_.next_vtk += options_.vtk_every_tau * b.tau();
    }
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
    blast().save(out);
    observer_->save(out);
    state_.save(out);
    return out;
  }

  void write_checkpoint_file(const io::BinaryWriter& payload) {
    WallTimer timer;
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

  int interrupted(int signal) {
    try {
      write_checkpoint_now();
    } catch (const NumericalError& error) {
      return failed(error.what());
    }
    write_timeseries(out_, state_.samples, blast().numbers().V_G_phi_m_s);
    write_status("interrupted", fmt::format("signal {}", signal));
    if (tty_) fmt::print(stderr, "\n");
    fmt::print(stderr,
               "interrupted at step {}, t/tau = {:.6g}; checkpoint {}; continue with: blastgran resume {}\n",
               blast().steps(), blast().time() / blast().tau(), checkpoint_path().string(), out_.string());
    return 128 + signal;
  }

  /// A numerical failure: the last good state (the newer of the periodic checkpoint and the
  /// in-memory copy) becomes checkpoint.bin; the time series so far (all checked) is written.
  int failed(const std::string& what) {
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
    if (tty_) fmt::print(stderr, "\n");
    if (on_disk_.step >= 0)
      fmt::print(stderr,
                 "blastgran: numerical failure: {}; last good state (step {}, t/tau = {:.6g}) in {}\n", what,
                 on_disk_.step, on_disk_.t_over_tau, checkpoint_path().string());
    else
      fmt::print(stderr, "blastgran: numerical failure: {}; no good state was saved\n", what);
    return 3;
  }

  int complete(std::int64_t steps_here) {
    auto& b = *blast_;
    auto& samples = state_.samples;
    const auto final_sample = b.sample();
    b.check_state(final_sample);
    observer_->sample_now(b);
    samples.push_back(final_sample);
    if (tty_) fmt::print(stderr, "\r{:60}\r", "");
    thermo_->line(b.steps(), final_sample,
                  double(steps_here) * double(b.dem().particles().size()) / loop_.seconds(), 0.0);
    if (options_.vtk_every_tau > 0.0) {
      write_snapshot(b, out_, int(state_.vtk.size()), grains_pvd_, charge_pvd_);
      state_.vtk.push_back({b.time()});
    }
    const double loop_s = loop_.seconds();
    const auto& numbers = b.numbers();
    write_timeseries(out_, samples, numbers.V_G_phi_m_s);
    // Summary.
    const auto& o = b.options();
    const auto& last = samples.back();
    double worst_balance = 0.0;
    for (const auto& s : samples) worst_balance = std::max(worst_balance, s.energy_balance_error);
    auto summary = io::Json::object();
    summary["blastgran_version"] = version_string;
    summary["run_id"] = options_.run_id;
    summary["label"] = o.label;
    summary["seed"] = o.seed;  // an integer: seeds above 2^53 must not round through a double
    summary["dimension"] = double(D);
    summary["sector_deg"] = D == 2 ? o.sector_deg : 0.0;
    summary["domain"] = D == 3 ? o.domain : std::string("sector");
    summary["damping_ratio"] = o.damping_ratio;
    summary["friction"] = o.friction;
    summary["grain_density_kg_m3"] = o.grain_density;
    summary["youngs_modulus_Pa"] = o.youngs_modulus;
    summary["shear_modulus_Pa"] = o.shear_modulus;
    summary["charge_cells_per_radius"] = double(b.charge_cells());
    summary["charge_inner_fraction"] = b.charge_inner_fraction();
    summary["charge_grading"] = o.charge_grading;
    summary["t_end_over_tau"] = o.t_end_tau;
    summary["t_end_auto"] = o.t_end_auto;  // chosen by scene::resolve_run_length (--t-end 0)
    summary["phi_tolerance"] = o.phi_tolerance;
    summary["M_over_C"] = numbers.mass_ratio;
    summary["tau_s"] = numbers.tau_s;
    summary["V_G_phi_m_s"] = numbers.V_G_phi_m_s;
    summary["V_mean_con_m_s"] = last.mean_ring_velocity_m_s;
    summary["V_mean_con_over_V_G_phi"] = last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s;
    summary["phi0_achieved"] = b.packing().phi_achieved;
    summary["particles"] = double(b.dem().particles().size());
    summary["elements"] = double(b.charge().element_count());
    summary["facet_over_grain_diameter"] = state_.facet_ratio;
    summary["steps"] = double(b.steps());
    summary["dt_s"] = b.dt();
    // Wall-clock keys (setup_s, wall_s, particle_steps_per_s) are the only ones that differ
    // between a resumed and an uninterrupted run; a resumed run reports its own leg.
    summary["setup_s"] = setup_s_;
    summary["wall_s"] = wall_.seconds();
    summary["particle_steps_per_s"] = double(steps_here) * double(b.dem().particles().size()) / loop_s;
    summary["energy_balance_error"] = last.energy_balance_error;
    summary["energy_balance_error_max"] = worst_balance;
    // Normal runs stay near 1e-3; above 1 % the step, the damping or the penalty is suspect even
    // though the run was not stopped (that takes SceneOptions::max_energy_error, 5 %).
    const bool balance_suspect = worst_balance > energy_balance_warning;
    summary["energy_balance_warning"] = balance_suspect;
    const auto motion = scene::grains_moved(samples, numbers.V_G_phi_m_s);
    summary["grains_moved"] = motion.moved;
    observer_->finish(out_, summary);  // field.csv, waves.json, ...; tracked waves into the summary
    write_status("complete", "");
    io::write_json_file(out_ / "summary.json", summary);  // last: its presence marks a finished run
    fmt::print(
        "  V_mean,con = {:.1f} m/s = {:.3f} V_G,phi ({:.1f} m/s), energy balance error {:.2e}, {:.1f} s\n",
        last.mean_ring_velocity_m_s, last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s, numbers.V_G_phi_m_s,
        last.energy_balance_error, wall_.seconds());
    std::fflush(stdout);
    if (balance_suspect)
      fmt::print(
          stderr,
          "blastgran: warning: energy balance error reached {:.3g}, above {} (normal runs: about 1e-3); "
          "lower --dt-fraction (the step), or check --xi and --penalty-factor\n",
          worst_balance, energy_balance_warning);
    if (!motion.moved)
      fmt::print(stderr,
                 "blastgran: warning: the grains of {} never moved (V_mean at most {:.3g} m/s, no charge "
                 "contact) by t_end = {:.4g} tau = {:.4g} us; the detonation reaches them at {:.4g} tau: "
                 "give a longer --t-end, or 0 for the automatic {:.4g} tau\n",
                 o.label, motion.max_V_mean_m_s, o.t_end_tau, o.t_end_tau * numbers.tau_s * 1e6,
                 numbers.t_DW_in_s / numbers.tau_s, scene::automatic_run_length(o).t_end_tau);
    if (options_.plot) plot();
    fmt::print("  results: {} (summary.json, timeseries.csv, field.csv{})\n", out_.string(),
               options_.vtk_every_tau > 0.0 ? ", grains.pvd, charge.pvd" : "");
    return 0;
  }

  /// run.png from the time series, by the plot script run without a shell (argument vector).
  void plot() const {
    const fs::path script = plot_script("plot_run.py");
    const auto result = run_program({BLASTGRAN_PYTHON, script.string(), out_.string()});
    if (result.ok())
      fmt::print("  plot: {}\n", (out_ / "run.png").string());
    else
      fmt::print(stderr, "blastgran: warning: no run.png: {} {} {} (exit {}); the results are complete\n",
                 BLASTGRAN_PYTHON, script.string(), result.started ? "failed" : "could not be started",
                 result.exit_code);
  }

  static constexpr double energy_balance_warning = 0.01;

  /// A thermo line of the current state, and timeseries.csv as far as the run has come.
  void thermo(std::int64_t steps_before) {
    const auto& b = blast();
    const double loop_s = loop_.seconds();
    const double rate =
        loop_s > 0.0 ? double(b.steps() - steps_before) * double(b.dem().particles().size()) / loop_s : 0.0;
    const double done = b.time() - loop_start_t_;
    const double eta_s = done > 0.0 ? loop_s / done * std::max(0.0, b.end_time() - b.time()) : 0.0;
    if (tty_) fmt::print(stderr, "\r{:60}\r", "");  // clear the progress bar
    thermo_->line(b.steps(), b.sample(), rate, eta_s);
    write_timeseries(out_, state_.samples, b.numbers().V_G_phi_m_s);
  }

  RunOptions options_;
  fs::path out_;
  WallTimer wall_;
  WallTimer loop_;
  bool tty_ = isatty(fileno(stderr)) != 0;
  bool fresh_ = true;  // a fresh run starts run.log anew, a resumed one appends to it
  std::optional<ThermoLog> thermo_;
  double loop_start_t_ = 0.0;
  std::unique_ptr<scene::BuriedBlast<D>> blast_;
  std::unique_ptr<diag::RunObserver<D>> observer_;
  LoopState state_;
  io::PvdCollection grains_pvd_{out_ / "grains.pvd"}, charge_pvd_{out_ / "charge.pvd"};
  double setup_s_ = 0.0, checkpoint_write_s_ = 0.0, check_s_ = 0.0, memory_s_ = 0.0;
  std::size_t checkpoint_bytes_ = 0;
  SavedState on_disk_, in_memory_;  // on_disk_.bytes stays empty: the file holds them
};

template <int D>
int run_scene(const RunOptions& options) {
  install_stop_handlers();
  const io::FolderLock lock(options.out);  // held until the run has written its last file
  try {
    Run<D> run(options);
    return run.execute();
  } catch (const Interrupted& stop) {  // during the packing: nothing to resume yet
    fmt::print(stderr, "{}\n", stop.what());
    return stop.exit_code();
  }
}

template <int D>
int resume_scene(RunOptions options, io::BinaryReader& in, const driver::ResumeRequest& request) {
  Run<D> run(std::move(options), in, request.threads, request.t_end_tau);
  return run.execute();
}

int run(const std::vector<std::string>& args) {
  namespace po = cli::po;
  RunOptions o;
  auto& s = o.scene;
  std::uint64_t seed = s.seed;
  po::options_description described("run");
  described.add_options()("system", cli::with_default(&s.label), "system label, e.g. C-12-50-0.84")(
      "seed", cli::with_default(&seed), "packing seed (a realization)")(
      "sector", cli::with_default(&s.sector_deg),
      "2D (C systems only): sector angle [deg]: 360 (full ring) or a mirror wedge 180/n, n = 2..64 (90, 60, "
      "45, "
      "36, 30, 22.5, ..., 2.8125; below 45 the charge mesh is polar and --charge-inner-fraction does not "
      "apply)")("domain", cli::with_default(&s.domain), "3D (S systems only): octant | 1/48 | full")(
      "t-end", cli::with_default(&s.t_end_tau),
      "run length in units of tau (Eq. 5); 0: automatic, past the BW's arrival at the outer surface and the "
      "RW's return to the inner one (see `blastgran systems`)")(
      "phi-tolerance", cli::with_default(&s.phi_tolerance),
      "accepted shortfall of the packing's fraction below phi0")("xi", cli::with_default(&s.damping_ratio),
                                                                 "damping ratio of the grain contacts")(
      "mu", cli::with_default(&s.friction), "friction coefficient")(
      "youngs-modulus", cli::with_default(&s.youngs_modulus), "grain Y [Pa]")(
      "shear-modulus", cli::with_default(&s.shear_modulus), "grain G [Pa]")(
      "density", cli::with_default(&s.grain_density), "grain density [kg/m^3]")(
      "cells", cli::with_default(&s.charge_cells),
      "charge cells per radius (0: about one grain diameter per layer)")(
      "charge-inner-fraction", cli::with_default(&s.charge_inner_fraction),
      "charge mesh core block a/R: fewer, longer surface facets when smaller (0: facets ~4 grain diameters)")(
      "charge-grading", cli::with_default(&s.charge_grading),
      "charge mesh: outermost / innermost radial layer outside the core (1: uniform)")(
      "dt-fraction", cli::with_default(&s.dt_fraction), "DEM step / shortest contact time")(
      "vtk-every", cli::with_default(&o.vtk_every_tau), "ParaView output interval [tau], 0: none")(
      "no-plot", po::bool_switch(), "do not render run.png")(
      "checkpoint-every", cli::with_default(&o.checkpoint_every_tau),
      "write OUT/checkpoint.bin every this many tau (0: only on SIGINT/SIGTERM and failures)")(
      "threads", cli::with_default(&s.threads),
      "OpenMP threads (0: default; results on 1 thread are the reference)")(
      "penalty-factor", cli::with_default(&s.penalty_factor),
      "charge-grain penalty stiffness / grain-wall stiffness")(
      "max-steps", po::value(&o.max_steps)->default_value(o.max_steps, "1e7"),
      "refuse a run estimated to need more steps than this")(
      "thermo", cli::with_default(&o.thermo_every),
      "a thermo line (stdout and OUT/run.log) every this many steps (0: first and last only)")(
      "out", cli::with_default(&o.out), "output folder");
  po::variables_map values;
  if (!cli::parse_options("run",
                          "[--system LABEL] [--config FILE] [--seed S] [--sector DEG | --domain D] "
                          "[--t-end TAU] [--checkpoint-every TAU] --out DIR",
                          described, args, values))
    return 0;
  s.seed = seed;
  o.plot = !values["no-plot"].as<bool>();
  o.run_id = new_run_id();
  o.validate();
  const auto label = scene::parse_label(s.label);
  // A --sector for a shell or a --domain for a ring would be ignored: refused instead.
  scene::check_domain_options(s, label, !values["sector"].defaulted(), !values["domain"].defaulted());
  s = scene::resolve_run_length(s);  // --t-end 0: from the system's wave timing
  // Found before the packing, not after the run: too short a record, too many steps.
  const double min_t_end_tau = 3.0 * diag::ObserverOptions{}.interval_tau;
  require(s.t_end_tau >= min_t_end_tau,
          "--t-end {} tau is too short: the wave analysis needs 3 field samples, t_end >= {} tau",
          s.t_end_tau, min_t_end_tau);
  check_step_count(o);
  return label.dimension == 2 ? run_scene<2>(o) : run_scene<3>(o);
}

const bool registered = cli::register_command(
    {"run", "run a system end to end (default: a 90-degree wedge of C-12-50-0.84)", run});

}  // namespace

namespace blastgran::driver {

int resume_run(const ResumeRequest& request) {
  const fs::path path = request.folder / "checkpoint.bin";
  require(fs::exists(path), "resume: no checkpoint in '{}' ({} not found)", request.folder.string(),
          path.string());
  const io::FolderLock lock(request.folder);  // held until the resumed run has written its last file
  auto in = io::read_checkpoint(path);
  const std::uint32_t dimension = read_run_header(in, path.string());
  RunOptions options;
  options.out = request.folder.string();
  read_run_options(in, options);
  options.plot = options.plot && request.plot;
  // The folder's frames and series must be this checkpoint's run: another run's checkpoint.bin
  // copied in would otherwise continue its frames after this folder's.
  const std::string folder_id = folder_run_id(request.folder);
  require(
      folder_id == options.run_id || (folder_id.empty() && !fs::exists(request.folder / "grains_0000.vtp") &&
                                      !fs::exists(request.folder / "timeseries.csv")),
      "resume: '{}' is the checkpoint of run {}, but the folder holds run {}; resume a run in its own "
      "folder (or copy the checkpoint alone into an empty folder)",
      path.string(), options.run_id,
      folder_id.empty() ? std::string("(unknown: no status.json)") : folder_id);
  install_stop_handlers();
  return dimension == 2 ? resume_scene<2>(std::move(options), in, request)
                        : resume_scene<3>(std::move(options), in, request);
}

}  // namespace blastgran::driver
