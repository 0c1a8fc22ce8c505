// Fig. 5 of the paper (section 4): mean ring/shell velocity histories V_mean(t) of blast-loaded
// grain rings (2D) and shells (3D), and the ratio of the converged mean velocity to the modified
// Gurney velocity of Eq. 2, V_mean,con / V_G,phi, against M/C for damping ratios xi = 0.1-0.4.
//
//   fig05_gurney [OUTDIR] [--small] [--seeds N] [--t-end TAU] [--xi LIST] [--systems LIST]
//                [--sector DEG] [--charge-cells N] [--friction MU] [--no-3d]
//     --charge-cells, --friction   diagnostics (charge resolution; dissipation split), not paper values
//     --small    one seed, a thin 2D ring and a thin 3D shell, xi = 0.1 and 0.4, t~ <= 15: seconds (CI)
//     --t-end    run length in tau (Eq. 5); V_mean only converges once the products have expanded
//                (R_in/R_in,0 of about 2-3, i.e. t of order 20-30 tau for C-12-50; see README)
//     LIST       comma separated, e.g. --xi 0.1,0.2 --systems C-12-50-0.84,S-12-18-0.62
//
// "Converged" (paper section 4: "after the initial acceleration phase V~_mean begins to converge
// due to the drastic drop in pressure in the detonation products"; no run length is printed). We
// record the whole history and report, per run: V_mean at t_end; the relative growth over the
// last tau, (dV/dt) tau / V, at t_end (below 1 % counts as converged); the first time t_1% after
// which that growth stays below 1 %; and the energy budget (grain kinetic, dissipated, products)
// as fractions of the chemical energy, with the velocity the classic Gurney balance gives for
// the energy the products have actually released, V_E = sqrt(2 E_released / C / (M/C + n/(n+2))).
//
// Writes OUTDIR/histories.csv (one row per sample and run), runs.csv (one row per run),
// systems.csv (index -> label), stats.csv (mean and sample standard deviation over seeds), and
// renders OUTDIR/fig05_gurney.png with scripts/plot_fig05_gurney.py.
#include <blastgran/core/process.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/model/gurney.hpp>
#include <blastgran/model/mass_ratio.hpp>
#include <blastgran/scene/run.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

struct Run {
  int system = 0, dimension = 2, seed = 1;
  double xi = 0.2;
};

/// Columns of histories.csv.
struct History {
  std::vector<double> system, xi, seed, t_over_tau, V_mean, V_ratio, R_in_ratio, V_gas, p_gas,
      f_grain_kinetic, f_dissipated, f_damping, f_products_internal, f_products_kinetic, f_elastic, V_E;
  void add(double s, double x, double k, double t, double v, double ratio, double r, double vg, double p,
           double a, double b, double bd, double c, double d, double e, double ve) {
    f_damping.push_back(bd);
    system.push_back(s), xi.push_back(x), seed.push_back(k), t_over_tau.push_back(t), V_mean.push_back(v);
    V_gas.push_back(vg);
    V_ratio.push_back(ratio), R_in_ratio.push_back(r), p_gas.push_back(p), f_grain_kinetic.push_back(a);
    f_dissipated.push_back(b), f_products_internal.push_back(c), f_products_kinetic.push_back(d);
    f_elastic.push_back(e), V_E.push_back(ve);
  }
};

/// One row of runs.csv.
struct RunResult {
  double system, dimension, xi, seed, particles, phi0_label, phi0_achieved, M_over_C, M_over_C_rho2500,
      V_G_phi, V_G_phi_rho2500, t_end_over_tau, V_mean_end, ratio_end, ratio_end_rho2500, growth_last_tau,
      t_converged_1pct, ratio_converged_1pct, ratio_at_V7, t_at_V7, R_in_ratio_end, V_gas_end,
      f_grain_kinetic, f_dissipated, f_damping, f_products_internal, f_products_kinetic, V_E_end, V_rms_end,
      energy_balance_error_max, completed, wall_s;
};

template <int D>
RunResult run_one(const std::string& label, const Run& run, double t_end_tau, double sector_deg,
                  int charge_cells, double friction, History& history, const fs::path& out) {
  WallTimer wall;
  scene::RunOptions ro;
  ro.out = (out / "runs" / fmt::format("{}_xi{:.2f}_seed{}", label, run.xi, run.seed)).string();
  ro.vtk_every_tau = 0.0;
  ro.checkpoint_every_tau = 0.0;
  ro.thermo_every = 0;
  ro.plot = false;
  auto& so = ro.scene;
  so.label = label;
  so.seed = std::uint64_t(run.seed);
  so.damping_ratio = run.xi;
  so.t_end_tau = t_end_tau;
  if (charge_cells > 0) so.charge_cells = charge_cells;
  if (friction >= 0.0) so.friction = friction;
  if constexpr (D == 2) so.sector_deg = sector_deg;
  // The history is recorded every tau/20 from the run protocol's observe hook (below).
  double next = 0.0, sample_dt = 0.0;
  std::function<void()> record;
  scene::RunHooks<D> hooks;
  hooks.print = [](const std::string&) {};
  hooks.observe = [&](const scene::BuriedBlast<D>& b) {
    if (b.time() < next) return;
    record();
    next += sample_dt;
  };
  scene::Run<D> coupled(ro, hooks);
  const auto& blast = coupled.scene();
  const auto& numbers = blast.numbers();
  const auto& system = blast.label();
  const double n_term = model::gurney_geometry_term(D);
  double grain_mass = 0.0;
  for (double m : blast.dem().particles().masses()) grain_mass += m;
  double charge_mass = 0.0;
  for (double m : blast.charge().node_masses()) charge_mass += m;
  const double chemical = blast.charge().initial_energy();
  auto charge_volume = [&] {
    double v = 0.0;
    for (int e = 0; e < blast.charge().element_count(); ++e) v += blast.charge().element_volume(e);
    return v;
  };
  const double volume0 = charge_volume();
  const double R0 = system.R_in_m;
  // Mass ratio of the run as built (realised packing, sector): the grains per charge in the domain.
  const double mc_run = grain_mass / charge_mass;
  sample_dt = blast.tau() / 20.0;
  double worst = 0.0;
  std::vector<double> ts, vs, gas;
  scene::Sample last{};
  double V_E = 0.0;
  record = [&] {
    last = blast.sample();
    worst = std::max(worst, last.energy_balance_error);
    const double released = chemical - last.products_internal_J;
    V_E = released > 0.0 ? std::sqrt(2.0 * released / charge_mass / (mc_run + n_term)) : 0.0;
    history.add(run.system, run.xi, run.seed, last.t_over_tau, last.mean_ring_velocity_m_s,
                last.mean_ring_velocity_m_s / numbers.V_G_phi_m_s, last.inner_radius_m / R0,
                charge_volume() / volume0, last.gas_pressure_Pa, last.grain_kinetic_J / chemical,
                last.dissipated_J / chemical, blast.dem().energy().dissipated_damping / chemical,
                last.products_internal_J / chemical, last.products_kinetic_J / chemical,
                last.elastic_J / chemical, V_E);
    ts.push_back(last.t_over_tau);
    vs.push_back(last.mean_ring_velocity_m_s);
    gas.push_back(charge_volume() / volume0);
  };
  // A run may end early when the charge has expanded so far that its few boundary facets no longer
  // hold the grains (penalty crossing) or an element inverts: keep the history up to there and
  // flag the run (completed = 0) instead of losing it.
  const auto outcome = coupled.execute();
  const bool completed = outcome.complete();
  if (!completed) fmt::print("  {} xi {:.2f} seed {}: {}\n", label, run.xi, run.seed, outcome.message);
  if (completed) record();
  // Relative growth of V_mean over the last tau, and the first time after which it stays < 1 %
  // (the run protocol's rule, diag/convergence.hpp).
  const auto con = diag::convergence(ts, vs, scene::converged_growth_per_tau);
  const double t_con = con.t_over_tau;
  // V_mean when the products have expanded to V = 7, where the JWL releases the paper's
  // E_G = 2.8 MJ/kg (reference README item 8), linear between samples.
  double v_at_7 = std::nan(""), t_at_7 = std::nan("");
  for (std::size_t k = 1; k < gas.size(); ++k)
    if (gas[k - 1] < 7.0 && gas[k] >= 7.0) {
      const double w = (7.0 - gas[k - 1]) / (gas[k] - gas[k - 1]);
      v_at_7 = vs[k - 1] + w * (vs[k] - vs[k - 1]);
      t_at_7 = ts[k - 1] + w * (ts[k] - ts[k - 1]);
      break;
    }
  const double v_con = con.value;
  const double mc2500 = model::mass_ratio(D, system.R_in_m, system.R_out_m, system.phi0, 2500.0, 1630.0);
  const double vg2500 = model::modified_gurney_velocity(D, mc2500, system.phi0, 2500.0, 2.8e6);
  RunResult r{};
  r.system = run.system;
  r.dimension = D;
  r.xi = run.xi;
  r.seed = run.seed;
  r.particles = double(blast.dem().particles().size());
  r.phi0_label = system.phi0;
  r.phi0_achieved = blast.packing().phi_achieved;
  r.M_over_C = numbers.mass_ratio;
  r.M_over_C_rho2500 = mc2500;
  r.V_G_phi = numbers.V_G_phi_m_s;
  r.V_G_phi_rho2500 = vg2500;
  r.t_end_over_tau = last.t_over_tau;
  r.V_mean_end = last.mean_ring_velocity_m_s;
  r.ratio_end = r.V_mean_end / r.V_G_phi;
  r.ratio_end_rho2500 = r.V_mean_end / vg2500;
  r.growth_last_tau = con.growth_at_end;
  r.t_converged_1pct = t_con;
  r.ratio_converged_1pct = v_con / r.V_G_phi;
  r.ratio_at_V7 = v_at_7 / r.V_G_phi;
  r.t_at_V7 = t_at_7;
  r.V_gas_end = gas.back();
  r.R_in_ratio_end = last.inner_radius_m / R0;
  r.f_grain_kinetic = last.grain_kinetic_J / chemical;
  r.f_dissipated = last.dissipated_J / chemical;
  r.f_damping = blast.dem().energy().dissipated_damping / chemical;
  r.f_products_internal = last.products_internal_J / chemical;
  r.f_products_kinetic = last.products_kinetic_J / chemical;
  r.V_E_end = V_E;
  r.V_rms_end = std::sqrt(2.0 * last.grain_kinetic_J / grain_mass);
  r.energy_balance_error_max = worst;
  r.completed = completed ? 1.0 : 0.0;
  r.wall_s = wall.seconds();
  fmt::print(
      "  {} xi {:.2f} seed {}: {} grains, phi0 {:.3f}, M/C {:.2f}, t_end {:.1f} tau: V_mean {:.1f} m/s, "
      "V/V_G,phi {:.3f} (at 1 %/tau: {:.3f}, t {:.1f}; at V_gas 7: {:.3f}, t {:.1f}), growth {:.2f} %/tau, "
      "V_gas {:.1f}, dissipated {:.1f} %, V_E {:.0f} m/s ({:.1f} s)\n",
      label, run.xi, run.seed, r.particles, r.phi0_achieved, r.M_over_C, r.t_end_over_tau, r.V_mean_end,
      r.ratio_end, r.ratio_converged_1pct, r.t_converged_1pct, r.ratio_at_V7, r.t_at_V7,
      100.0 * r.growth_last_tau, r.V_gas_end, 100.0 * r.f_dissipated, r.V_E_end, r.wall_s);
  std::fflush(stdout);
  return r;
}

}  // namespace

int main(int argc, char** argv) try {
  fs::path out = "fig05_gurney_out";
  bool small = false, three_d = true;
  int seeds = 1, charge_cells = 0;                      // 0: the scene's default
  double t_end = 30.0, sector = 45.0, friction = -1.0;  // friction < 0: the paper's mu = 0.7
  std::vector<double> xis{0.1, 0.2, 0.3, 0.4};
  // 2D: C-12-50-X and C-48-150-0.84 (paper systems), C-12-30-0.80 (0.84 jams) and C-12-84-0.84 for a spread
  // of M/C; 3D: the radius-expansion packer jams near phi0 = 0.617 in the octant of S-12-18 (0.68 is out of
  // reach), so the 3D shell uses 0.61.
  std::vector<std::string> systems{"C-12-30-0.80", "C-12-50-0.52",  "C-12-50-0.69", "C-12-50-0.84",
                                   "C-12-84-0.84", "C-48-150-0.84", "S-12-18-0.61"};
  bool systems_given = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--small")
      small = true;
    else if (a == "--no-3d")
      three_d = false;
    else if (a == "--seeds" && k + 1 < argc)
      seeds = std::atoi(argv[++k]);
    else if (a == "--t-end" && k + 1 < argc)
      t_end = std::atof(argv[++k]);
    else if (a == "--charge-cells" && k + 1 < argc)
      charge_cells = std::atoi(argv[++k]);
    else if (a == "--friction" && k + 1 < argc)  // diagnostic only
      friction = std::atof(argv[++k]);
    else if (a == "--sector" && k + 1 < argc)
      sector = std::atof(argv[++k]);
    else if (a == "--xi" && k + 1 < argc) {
      xis.clear();
      for (const auto& s : split(argv[++k])) xis.push_back(std::atof(s.c_str()));
    } else if (a == "--systems" && k + 1 < argc) {
      systems = split(argv[++k]);
      systems_given = true;
    } else if (!a.empty() && a[0] != '-')
      out = a;
    else {
      fmt::print(stderr,
                 "usage: fig05_gurney [OUTDIR] [--small] [--seeds N] [--t-end TAU] [--xi LIST] "
                 "[--systems LIST] [--sector DEG] [--charge-cells N] [--friction MU] [--no-3d]\n");
      return 2;
    }
  }
  if (std::getenv("BLASTGRAN_SMALL")) small = true;
  if (small) {
    seeds = 1;
    t_end = std::min(t_end, 15.0);
    if (!systems_given) systems = {"C-12-20-0.76", "S-12-15-0.60"};
    xis = {0.1, 0.4};
  }
  require(seeds >= 1 && seeds <= 50, "fig05_gurney: --seeds {} must lie in [1, 50]", seeds);
  require(!xis.empty(), "fig05_gurney: --xi needs at least one damping ratio");
  io::ensure_folder(out);
  History history;
  std::vector<RunResult> results;
  std::string index_text = "system_index,label\n";
  WallTimer total;
  for (std::size_t s = 0; s < systems.size(); ++s) {
    const auto label = model::parse_label(systems[s]);
    index_text += fmt::format("{},{}\n", s, systems[s]);
    if (label.dimension == 3 && !three_d) continue;
    for (double xi : xis)
      for (int seed = 1; seed <= seeds; ++seed) {
        const Run run{int(s), label.dimension, seed, xi};
        try {  // a scene that cannot be built (e.g. phi0 out of the packer's reach) is skipped
          if (label.dimension == 2)
            results.push_back(
                run_one<2>(systems[s], run, t_end, sector, charge_cells, friction, history, out));
          else
            results.push_back(
                run_one<3>(systems[s], run, t_end, sector, charge_cells, friction, history, out));
        } catch (const InputError& e) {
          fmt::print("  {} xi {:.2f} seed {}: skipped: {}\n", systems[s], xi, seed, e.what());
        }
      }
  }
  io::CsvTable h;
  h.add_column("system_index", history.system);
  h.add_column("xi", history.xi);
  h.add_column("seed", history.seed);
  h.add_column("t_over_tau", history.t_over_tau);
  h.add_column("V_mean_m_s", history.V_mean);
  h.add_column("V_mean_over_V_G_phi", history.V_ratio);
  h.add_column("R_in_over_R_in0", history.R_in_ratio);
  h.add_column("V_gas", history.V_gas);
  h.add_column("gas_pressure_Pa", history.p_gas);
  h.add_column("f_grain_kinetic", history.f_grain_kinetic);
  h.add_column("f_dissipated", history.f_dissipated);
  h.add_column("f_dissipated_damping", history.f_damping);
  h.add_column("f_products_internal", history.f_products_internal);
  h.add_column("f_products_kinetic", history.f_products_kinetic);
  h.add_column("f_elastic", history.f_elastic);
  h.add_column("V_E_m_s", history.V_E);
  io::write_csv(out / "histories.csv", h);
  io::CsvTable runs;
  const char* names[] = {"system_index",
                         "dimension",
                         "xi",
                         "seed",
                         "particles",
                         "phi0_label",
                         "phi0_achieved",
                         "M_over_C",
                         "M_over_C_rho2500",
                         "V_G_phi_m_s",
                         "V_G_phi_rho2500_m_s",
                         "t_end_over_tau",
                         "V_mean_end_m_s",
                         "V_mean_con_over_V_G_phi",
                         "ratio_rho2500",
                         "growth_last_tau",
                         "t_converged_1pct_over_tau",
                         "ratio_converged_1pct",
                         "ratio_at_V_gas_7",
                         "t_at_V_gas_7_over_tau",
                         "R_in_over_R_in0_end",
                         "V_gas_end",
                         "f_grain_kinetic",
                         "f_dissipated",
                         "f_dissipated_damping",
                         "f_products_internal",
                         "f_products_kinetic",
                         "V_E_m_s",
                         "V_rms_m_s",
                         "energy_balance_error_max",
                         "completed",
                         "wall_s"};
  constexpr std::size_t kColumns = std::size(names);
  static_assert(sizeof(RunResult) == kColumns * sizeof(double), "one column per RunResult field");
  for (std::size_t c = 0; c < kColumns; ++c) {
    std::vector<double> column;
    for (const auto& r : results) column.push_back(reinterpret_cast<const double*>(&r)[c]);
    runs.add_column(names[c], column);
  }
  io::write_csv(out / "runs.csv", runs);
  io::write_file_atomic(out / "systems.csv", index_text);
  // Mean and sample standard deviation of the ratios over seeds, per system and xi (NaN entries,
  // e.g. a run that never reached V_gas = 7, are left out and counted).
  std::map<std::pair<double, double>, std::vector<const RunResult*>> groups;
  for (const auto& r : results) groups[{r.system, r.xi}].push_back(&r);
  std::string stats = "system_index,label,dimension,M_over_C,xi,quantity,mean,std,found,runs\n";
  const std::pair<const char*, double RunResult::*> quantities[] = {
      {"ratio_end", &RunResult::ratio_end},
      {"ratio_converged_1pct", &RunResult::ratio_converged_1pct},
      {"ratio_at_V_gas_7", &RunResult::ratio_at_V7},
      {"t_converged_1pct_over_tau", &RunResult::t_converged_1pct},
      {"phi0_achieved", &RunResult::phi0_achieved}};
  for (const auto& [key, rows] : groups)
    for (const auto& [name, member] : quantities) {
      double sum = 0.0, sum2 = 0.0;
      int n = 0;
      for (const RunResult* r : rows)
        if (std::isfinite(r->*member)) sum += r->*member, sum2 += r->*member * (r->*member), ++n;
      const double mean = n ? sum / n : std::nan("");
      const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : std::nan("");
      stats += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", key.first, systems[std::size_t(key.first)],
                           rows.front()->dimension, rows.front()->M_over_C, key.second, name, mean, sd, n,
                           rows.size());
    }
  io::write_file_atomic(out / "stats.csv", stats);
  fmt::print("fig05_gurney: {} runs in {:.1f} s -> {}\n", results.size(), total.seconds(), out.string());
  const fs::path script = fs::weakly_canonical(fs::path(__FILE__)).parent_path().parent_path().parent_path() /
                          "scripts" / "plot_fig05_gurney.py";
  if (fs::exists(script) && run_program({"/usr/bin/python3", script.string(), out.string()}).ok())
    fmt::print("  plot: {}\n", (out / "fig05_gurney.png").string());
  else
    fmt::print("  (no plot: {} failed or matplotlib missing)\n", script.string());
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "fig05_gurney: {}\n", e.what());
  return 1;
}
