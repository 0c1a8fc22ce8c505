// blastgran run: one of the paper's systems end to end (packing, charge, coupled run), with a
// time series, ParaView output and a summary. With no options it runs the built-in default
// scene, a 90-degree wedge of C-12-50-0.84 (mirror lines), in well under a minute.
#include <blastgran/core/timer.hpp>
#include <blastgran/diag/run_observer.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/vtk.hpp>
#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "cli.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

struct RunOptions {
  scene::SceneOptions scene;
  std::string out = "out/run";
  double vtk_every_tau = 0.5;
  bool plot = true;
};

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
  grains.add(blast.time(), grains_file);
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
  charge.add(blast.time(), charge_file);
}

void progress_bar(double fraction, double t_over_tau, double rate, bool tty) {
  if (!tty) return;
  const int width = 30, filled = int(fraction * width);
  fmt::print(stderr, "\r  [{:<{}}] {:5.1f} %  t/tau = {:5.2f}  {:.3g} particle-steps/s ",
             std::string(filled, '#'), width, 100.0 * fraction, t_over_tau, rate);
}

template <int D>
int run_scene(const RunOptions& options) {
  const fs::path out = options.out;
  io::ensure_folder(out);
  WallTimer wall;
  const bool tty = isatty(fileno(stderr));
  fmt::print("blastgran run: {} ({}D), seed {}\n", options.scene.label, D, options.scene.seed);
  auto blast = std::make_unique<scene::BuriedBlast<D>>(options.scene);
  diag::RunObserver<D> observer(*blast);  // band fields <P>, <P_d>, <u_p>, <phi_p> every tau/50
  const double setup_s = wall.seconds();
  const auto& numbers = blast->numbers();
  const double ratio = blast->facet_to_grain_ratio();
  fmt::print("  {} grains (phi0 {:.4f}), {} charge elements, dt = {:.3g} s, tau = {:.4g} s, setup {:.2f} s\n",
             blast->dem().particles().size(), blast->packing().phi_achieved, blast->charge().element_count(),
             blast->dt(), blast->tau(), setup_s);
  std::fflush(stdout);
  if (ratio < 3.0 || ratio > 10.0)
    fmt::print(stderr,
               "blastgran: warning: charge boundary elements are {:.2f} grain diameters, outside the paper's "
               "converged "
               "range 3-10 (change --cells)\n",
               ratio);
  io::CsvTable series;
  std::vector<scene::Sample> samples;
  io::PvdCollection grains_pvd(out / "grains.pvd"), charge_pvd(out / "charge.pvd");
  const double t_end = blast->end_time();
  const double sample_dt = blast->tau() / 50.0;
  double next_sample = 0.0, next_vtk = 0.0;
  int snapshot = 0;
  WallTimer loop;
  while (blast->time() < t_end) {
    observer.sample(*blast);
    if (blast->time() >= next_sample) {
      samples.push_back(blast->sample());
      next_sample += sample_dt;
    }
    if (options.vtk_every_tau > 0.0 && blast->time() >= next_vtk) {
      write_snapshot(*blast, out, snapshot++, grains_pvd, charge_pvd);
      next_vtk += options.vtk_every_tau * blast->tau();
    }
    blast->step();
    if (blast->steps() % 200 == 0) {
      const double rate = double(blast->steps()) * double(blast->dem().particles().size()) / loop.seconds();
      progress_bar(blast->time() / t_end, blast->time() / blast->tau(), rate, tty);
    }
  }
  samples.push_back(blast->sample());
  observer.sample_now(*blast);
  if (options.vtk_every_tau > 0.0) write_snapshot(*blast, out, snapshot++, grains_pvd, charge_pvd);
  if (tty) fmt::print(stderr, "\n");
  const double loop_s = loop.seconds();
  // Time series.
  std::vector<double> cols[11];
  for (const auto& s : samples) {
    const double v[11] = {s.t_s,
                          s.t_over_tau,
                          s.mean_ring_velocity_m_s,
                          s.mean_ring_velocity_m_s / numbers.V_G_phi_m_s,
                          s.inner_radius_m,
                          s.inner_velocity_m_s,
                          s.gas_pressure_Pa,
                          s.grain_kinetic_J,
                          s.products_internal_J,
                          s.products_kinetic_J,
                          s.energy_balance_error};
    for (int k = 0; k < 11; ++k) cols[k].push_back(v[k]);
  }
  const char* names[11] = {"t_s",
                           "t_over_tau",
                           "V_mean_m_s",
                           "V_mean_over_V_G_phi",
                           "R_in_m",
                           "V_in_m_s",
                           "P_gas_in_Pa",
                           "grain_kinetic_J",
                           "products_internal_J",
                           "products_kinetic_J",
                           "energy_balance_error"};
  for (int k = 0; k < 11; ++k) series.add_column(names[k], cols[k]);
  io::write_file_atomic(out / "timeseries.csv", series.to_string());
  // Summary.
  const auto& last = samples.back();
  double worst_balance = 0.0;
  for (const auto& s : samples) worst_balance = std::max(worst_balance, s.energy_balance_error);
  auto summary = io::Json::object();
  summary["blastgran_version"] = version_string;
  summary["label"] = options.scene.label;
  summary["seed"] = double(options.scene.seed);
  summary["dimension"] = double(D);
  summary["sector_deg"] = D == 2 ? options.scene.sector_deg : 0.0;
  summary["domain"] = D == 3 ? options.scene.domain : std::string("sector");
  summary["damping_ratio"] = options.scene.damping_ratio;
  summary["friction"] = options.scene.friction;
  summary["grain_density_kg_m3"] = options.scene.grain_density;
  summary["youngs_modulus_Pa"] = options.scene.youngs_modulus;
  summary["shear_modulus_Pa"] = options.scene.shear_modulus;
  summary["charge_cells_per_radius"] = double(options.scene.charge_cells);
  summary["t_end_over_tau"] = options.scene.t_end_tau;
  summary["M_over_C"] = numbers.mass_ratio;
  summary["tau_s"] = numbers.tau_s;
  summary["V_G_phi_m_s"] = numbers.V_G_phi_m_s;
  summary["V_mean_con_m_s"] = last.mean_ring_velocity_m_s;
  summary["V_mean_con_over_V_G_phi"] = last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s;
  summary["phi0_achieved"] = blast->packing().phi_achieved;
  summary["particles"] = double(blast->dem().particles().size());
  summary["elements"] = double(blast->charge().element_count());
  summary["facet_over_grain_diameter"] = ratio;
  summary["steps"] = double(blast->steps());
  summary["dt_s"] = blast->dt();
  summary["setup_s"] = setup_s;
  summary["wall_s"] = wall.seconds();
  summary["particle_steps_per_s"] = double(blast->steps()) * double(blast->dem().particles().size()) / loop_s;
  summary["energy_balance_error"] = last.energy_balance_error;
  summary["energy_balance_error_max"] = worst_balance;
  observer.finish(out, summary);  // field.csv, waves.json, ...; tracked waves into the summary
  io::write_json_file(out / "summary.json", summary);
  fmt::print(
      "  V_mean,con = {:.1f} m/s = {:.3f} V_G,phi ({:.1f} m/s), energy balance error {:.2e}, {:.1f} s\n",
      last.mean_ring_velocity_m_s, last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s, numbers.V_G_phi_m_s,
      last.energy_balance_error, wall.seconds());
  // A picture, when matplotlib is there.
  if (options.plot) {
    const std::string command = fmt::format("'{}' '{}/plot_run.py' '{}' >/dev/null 2>&1", BLASTGRAN_PYTHON,
                                            BLASTGRAN_SCRIPTS_DIR, out.string());
    if (std::system(command.c_str()) == 0) fmt::print("  plot: {}\n", (out / "run.png").string());
  }
  fmt::print("  results: {} (summary.json, timeseries.csv, grains.pvd, charge.pvd)\n", out.string());
  return 0;
}

int run(const std::vector<std::string>& args) {
  namespace po = cli::po;
  RunOptions o;
  auto& s = o.scene;
  std::uint64_t seed = s.seed;
  po::options_description described("run");
  described.add_options()("system", po::value(&s.label)->default_value(s.label),
                          "system label, e.g. C-12-50-0.84")("seed", po::value(&seed)->default_value(seed),
                                                             "packing seed (a realization)")(
      "sector", po::value(&s.sector_deg)->default_value(s.sector_deg),
      "2D: sector angle in degrees (360: full ring)")("domain", po::value(&s.domain)->default_value(s.domain),
                                                      "3D: octant | full")(
      "t-end", po::value(&s.t_end_tau)->default_value(s.t_end_tau), "run length in units of tau (Eq. 5)")(
      "xi", po::value(&s.damping_ratio)->default_value(s.damping_ratio),
      "damping ratio of the grain contacts")("mu", po::value(&s.friction)->default_value(s.friction),
                                             "friction coefficient")(
      "youngs-modulus", po::value(&s.youngs_modulus)->default_value(s.youngs_modulus), "grain Y [Pa]")(
      "shear-modulus", po::value(&s.shear_modulus)->default_value(s.shear_modulus), "grain G [Pa]")(
      "density", po::value(&s.grain_density)->default_value(s.grain_density), "grain density [kg/m^3]")(
      "cells", po::value(&s.charge_cells)->default_value(s.charge_cells), "charge cells per radius")(
      "dt-fraction", po::value(&s.dt_fraction)->default_value(s.dt_fraction),
      "DEM step / shortest contact time")(
      "vtk-every", po::value(&o.vtk_every_tau)->default_value(o.vtk_every_tau),
      "ParaView output interval [tau], 0: none")("no-plot", po::bool_switch(), "do not render run.png")(
      "out", po::value(&o.out)->default_value(o.out), "output folder");
  po::variables_map values;
  if (!cli::parse_options("run",
                          "[--system LABEL] [--config FILE] [--seed S] [--sector DEG | --domain D] "
                          "[--t-end TAU] --out DIR",
                          described, args, values))
    return 0;
  s.seed = seed;
  o.plot = !values["no-plot"].as<bool>();
  const auto label = scene::parse_label(s.label);
  return label.dimension == 2 ? run_scene<2>(o) : run_scene<3>(o);
}

const bool registered = cli::register_command(
    {"run", "run a system end to end (default: a 90-degree wedge of C-12-50-0.84)", run});

}  // namespace
