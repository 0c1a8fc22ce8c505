// blastgran run: one of the paper's systems end to end (packing, charge, coupled run), with a
// time series, ParaView output and a summary. With no options it runs the built-in default
// scene, a 90-degree wedge of C-12-50-0.84 (mirror lines), in well under a minute. How a run is
// run (schedule, health checks, folder, summary) is the library's scene::Run (scene/run.hpp);
// this file parses the options, shows progress, handles signals and renders run.png.
#include <blastgran/core/process.hpp>
#include <blastgran/scene/run.hpp>

#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "run_loop.hpp"
#include "stop_signals.hpp"

namespace {

using namespace blastgran;
using namespace blastgran::driver;
using scene::RunOptions;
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

/// run.png from the time series, by the plot script run without a shell (argument vector).
void plot(const fs::path& out) {
  const fs::path script = plot_script("plot_run.py");
  const auto result = run_program({BLASTGRAN_PYTHON, script.string(), out.string()});
  if (result.ok())
    fmt::print("  plot: {}\n", (out / "run.png").string());
  else
    fmt::print(stderr, "blastgran: warning: no run.png: {} {} {} (exit {}); the results are complete\n",
               BLASTGRAN_PYTHON, script.string(), result.started ? "failed" : "could not be started",
               result.exit_code);
}

/// The terminal side of a run: a progress bar on stderr (a terminal only), lines on stdout (the
/// bar cleared first), warnings on stderr, stop signals.
template <int D>
scene::RunHooks<D> terminal_hooks(const std::string& label) {
  const bool tty = isatty(fileno(stderr)) != 0;
  scene::RunHooks<D> hooks;
  hooks.print = [tty](const std::string& line) {
    if (tty) fmt::print(stderr, "\r{:60}\r", "");
    fmt::print("{}\n", line);
    std::fflush(stdout);
  };
  hooks.warn = [tty](const std::string& line) {
    if (tty) fmt::print(stderr, "\r{:60}\r", "");
    std::fflush(stdout);
    fmt::print(stderr, "blastgran: warning: {}\n", line);
  };
  if (tty)
    hooks.progress = [](double fraction, double t_over_tau, double rate) {
      const int width = 30, filled = int(fraction * width);
      fmt::print(stderr, "\r  [{:<{}}] {:5.1f} %  t/tau = {:5.2f}  {:.3g} particle-steps/s ",
                 std::string(filled, '#'), width, 100.0 * fraction, t_over_tau, rate);
    };
  hooks.stop_requested = [] { return int(stop_signal); };
  hooks.packing =
      packing_progress("run", label, tty, "no checkpoint yet (the run had not started): start it again");
  return hooks;
}

/// The run's end on the terminal: the one stderr line of a stop or a failure, the plot and the
/// results line of a completed run; returns the exit code.
template <int D>
int finish(const scene::Run<D>& run, const scene::RunOutcome& outcome, bool plot_wanted) {
  std::fflush(stdout);
  if (isatty(fileno(stderr))) fmt::print(stderr, "\n");
  if (!outcome.complete()) {
    fmt::print(stderr, "{}\n", outcome.message);
    return outcome.exit_code;
  }
  const fs::path out = run.options().out;
  if (plot_wanted && run.options().plot) plot(out);
  fmt::print("  results: {} (summary.json, timeseries.csv, field.csv{})\n", out.string(),
             run.options().vtk_every_tau > 0.0
                 ? (run.options().vtk_format == scene::SnapshotFormat::xdmf ? ", blast.xmf"
                                                                            : ", grains.pvd, charge.pvd")
                 : "");
  return 0;
}

template <int D>
int run_scene(const RunOptions& options) {
  install_stop_handlers();
  try {
    scene::Run<D> run(options, terminal_hooks<D>(options.scene.label));
    const auto outcome = run.execute();
    return finish(run, outcome, true);
  } catch (const Interrupted& stop) {  // during the packing: nothing to resume yet
    fmt::print(stderr, "{}\n", stop.what());
    return stop.exit_code();
  }
}

template <int D>
int resume_scene(scene::ResumeFile file, const driver::ResumeRequest& request) {
  install_stop_handlers();
  const std::string label = file.options.scene.label;
  scene::Run<D> run(std::move(file), request.threads, request.t_end_tau, terminal_hooks<D>(label));
  const auto outcome = run.execute();
  return finish(run, outcome, request.plot);
}

int run(const std::vector<std::string>& args) {
  namespace po = cli::po;
  RunOptions o;
  auto& s = o.scene;
  std::uint64_t seed = s.seed;
  std::string vtk_format(scene::snapshot_format_name(o.vtk_format));
  po::options_description described("run");
  described.add_options()("system", cli::with_default(&s.label), "system label, e.g. C-12-50-0.84")(
      "seed", cli::with_default(&seed), "packing seed (a realization)")(
      "sector", cli::with_default(&s.sector_deg),
      "2D (C systems only): sector angle [deg]: 360 (full ring) or a mirror wedge 180/n, n = 2..64 (90, 60, "
      "45, "
      "36, 30, 22.5, ..., 2.8125; below 45 the charge mesh is polar and --charge-inner-fraction does not "
      "apply)")("domain", cli::with_default(&s.domain), "3D (S systems only): octant | 1/48 | full")(
      "t-end", cli::with_default(&s.t_end_tau), "run length in units of tau (Eq. 5)")(
      "xi", cli::with_default(&s.damping_ratio), "damping ratio of the grain contacts")(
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
      "vtk-format", cli::with_default(&vtk_format),
      "ParaView frames: compressed | binary (VTK XML, appended float32) | ascii (full precision, for "
      "debugging) | xdmf (HDF5 + blast.xmf)")("no-plot", po::bool_switch(), "do not render run.png")(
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
  o.vtk_format = scene::parse_snapshot_format(vtk_format);
  o.plot = !values["no-plot"].as<bool>();
  o.run_id = scene::new_run_id();
  o.validate();
  const auto label = model::parse_label(s.label);
  // A --sector for a shell or a --domain for a ring would be ignored: refused instead.
  scene::check_domain_options(s, label, !values["sector"].defaulted(), !values["domain"].defaulted());
  scene::check_run_length(o);  // before the packing, not after the run
  return label.dimension == 2 ? run_scene<2>(o) : run_scene<3>(o);
}

const bool registered = cli::register_command(
    {"run", "run a system end to end (default: a 90-degree wedge of C-12-50-0.84)", run});

}  // namespace

namespace blastgran::driver {

int resume_run(const ResumeRequest& request) {
  auto file = scene::open_resume(request.folder);
  return file.dimension == 2 ? resume_scene<2>(std::move(file), request)
                             : resume_scene<3>(std::move(file), request);
}

}  // namespace blastgran::driver
