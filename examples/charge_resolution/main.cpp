// Coupled-scene charge-resolution study: how much charge mesh a buried-blast scene needs.
//
// The paper (section 2) wants the explosive elements in contact with grains 3-10 grain diameters
// long, which caps the tangential cell count of the charge's surface; the detonation inside wants
// small cells. The O-grid meshes separate the two: the core block size a/R (inner fraction) sets
// the tangential count n_c = round(f N), hence the surface facets (R theta / (2 n_c) on a kite
// wedge), while N and the radial grading set the radial layers. This driver runs one ring
// (default C-12-24-0.8, a 90-degree mirror wedge) with
//   uniform    f = 0.5, N = 5 .. 40: facets shrink with N (5.7 d at N = 5, 0.9 d at N = 40);
//   facets4    n_c = 4 fixed (facets 4.3 d at R = 12 mm), N = 5, 10, 20 via f = 4/N;
//   graded     n_c = 4, N = 10, radial grading 0.4 and 2.5 (finer / coarser toward the surface);
//   wedge      N = 5 and N = 20 (f = 0.5) on 22.5 and 45-degree wedges;
//   auto       the scene's default (N = round(R / d_mean), facets ~4 d) on 90, 45, 22.5 degrees;
// and writes the mean radial grain velocity at 1, 2, 3, 5 (and t-end) tau with the CPU time.
//
//   charge_resolution [OUT_DIR] [--system LABEL] [--t-end TAU] [--quick]
// writes OUT_DIR/charge_resolution.csv; plot with
//   /usr/bin/python3 scripts/plot_charge_resolution.py OUT_DIR
// --quick keeps N <= 20 (uniform) or 10 and the 90-degree wedge (a CI-sized run, about 3 s).
#include <blastgran/core/error.hpp>
#include <blastgran/scene/run.hpp>

#include <fmt/core.h>
#include <fmt/os.h>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

using namespace blastgran;

namespace {

struct Mesh {
  std::string series;
  int cells;
  double inner_fraction, grading, sector_deg;
};

struct Result {
  Mesh mesh{};
  int elements = 0;
  int cells = 0;  // N and a/R as built (the auto series resolves 0 to the default)
  double inner_fraction = 0;
  double facet_m = 0;         // mean length of the charge's outer edges at t = 0
  std::vector<double> V_m_s;  // mean radial grain velocity at the report times
  double cpu_s = 0;
  bool completed = true;
  std::string stop;
};

Result run(const Mesh& m, const std::string& label, double t_end_tau, const std::vector<double>& report_tau,
           const std::filesystem::path& folder) {
  scene::RunOptions ro;
  auto& o = ro.scene;
  o.label = label;
  o.sector_deg = m.sector_deg;
  o.charge_cells = m.cells;
  o.charge_inner_fraction = m.inner_fraction;
  o.charge_grading = m.grading;
  o.t_end_tau = t_end_tau;
  o.threads = 1;
  ro.out = folder.string();
  ro.vtk_every_tau = 0.0;
  ro.checkpoint_every_tau = 0.0;
  ro.thermo_every = 0;
  ro.plot = false;
  Result r;
  r.mesh = m;
  scene::RunHooks<2> hooks;
  hooks.print = [](const std::string&) {};
  hooks.warn = [](const std::string&) {};  // a coarse mesh outside 3-10 d is the point of the study
  // V_mean at the first state at or past each report time (the run's end gives the last one).
  hooks.observe = [&](const scene::BuriedBlast<2>& blast) {
    if (r.V_m_s.size() < report_tau.size() && blast.time() >= report_tau[r.V_m_s.size()] * blast.tau())
      r.V_m_s.push_back(blast.sample().mean_ring_velocity_m_s);
  };
  const std::clock_t start = std::clock();
  scene::Run<2> run(ro, hooks);
  const auto& blast = run.scene();
  r.elements = blast.charge().element_count();
  r.cells = blast.charge_cells();
  r.inner_fraction = blast.charge_inner_fraction();
  r.facet_m = blast.facet_to_grain_ratio() * blast.packing().d_mean_m;
  // A coarse mesh may fail where a fine one runs: keep what was reached.
  const auto outcome = run.execute();
  if (outcome.complete() && r.V_m_s.size() < report_tau.size()) r.V_m_s.push_back(run.samples().back().mean_ring_velocity_m_s);
  r.completed = outcome.complete();
  r.stop = outcome.message;
  while (r.V_m_s.size() < report_tau.size()) r.V_m_s.push_back(std::nan(""));
  r.cpu_s = double(std::clock() - start) / CLOCKS_PER_SEC;
  return r;
}

}  // namespace

int main(int argc, char** argv) try {
  std::filesystem::path out = "charge_resolution_out";
  std::string label = "C-12-24-0.8";
  double t_end_tau = 10.0;
  bool quick = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--system" && k + 1 < argc)
      label = argv[++k];
    else if (a == "--t-end" && k + 1 < argc)
      t_end_tau = std::stod(argv[++k]);
    else if (a == "--quick")
      quick = true;
    else if (a.rfind("--", 0) == 0) {
      fmt::print(stderr, "usage: charge_resolution [OUT_DIR] [--system LABEL] [--t-end TAU] [--quick]\n");
      return 2;
    } else
      out = a;
  }
  require(t_end_tau > 5.0 && t_end_tau <= 100.0, "--t-end {} tau must lie in (5, 100]", t_end_tau);
  std::vector<Mesh> meshes;
  for (int N : {5, 10, 20, 40})
    if (!quick || N <= 20) meshes.push_back({"uniform", N, 0.5, 1.0, 90.0});
  for (int N : {5, 10, 20})
    if (!quick || N <= 10) meshes.push_back({"facets4", N, 4.0 / N, 1.0, 90.0});
  for (double g : {0.4, 2.5}) meshes.push_back({"graded", 10, 0.4, g, 90.0});
  for (double sector : {90.0, 45.0, 22.5})
    if (!quick || sector == 90.0) meshes.push_back({"auto", 0, 0.0, 1.0, sector});
  if (!quick)
    for (int N : {5, 20})
      for (double sector : {22.5, 45.0})  // a polar wedge has no core block: no inner fraction
        meshes.push_back({"wedge", N, scene::polar_charge_wedge(sector) ? 0.0 : 0.5, 1.0, sector});

  const std::vector<double> report_tau{1.0, 2.0, 3.0, 5.0, t_end_tau};
  std::filesystem::create_directories(out);
  auto csv = fmt::output_file((out / "charge_resolution.csv").string());
  csv.print("# {} coupled scene, mean radial grain velocity V_mean at t/tau = 1, 2, 3, 5, {}\n", label,
            t_end_tau);
  csv.print(
      "series,cells,inner_fraction,grading,sector_deg,elements,facet_m,facet_over_d,V1,V2,V3,V5,"
      "V_end,cpu_s,completed\n");
  constexpr double grain_diameter_m = 550e-6;  // the paper's mean grain diameter
  for (const auto& m : meshes) {
    const auto folder = out / "runs" / fmt::format("{}_N{}_f{:.2f}_g{:.1f}_{:g}deg", m.series, m.cells,
                                                   m.inner_fraction, m.grading, m.sector_deg);
    const Result r = run(m, label, t_end_tau, report_tau, folder);
    fmt::print(
        "{:8s} N {:3d} f {:.2f} grading {:.1f} {:5.1f} deg: {:5d} elements, facets {:.2f} d, V(2, 5, "
        "{:g} tau) = {:.1f}, {:.1f}, {:.1f} m/s, {:.1f} s CPU{}\n",
        m.series, r.cells, r.inner_fraction, m.grading, m.sector_deg, r.elements,
        r.facet_m / grain_diameter_m, t_end_tau, r.V_m_s[1], r.V_m_s[3], r.V_m_s[4], r.cpu_s,
        r.completed ? "" : " (stopped: " + r.stop + ")");
    csv.print("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", m.series, r.cells, r.inner_fraction,
              m.grading, m.sector_deg, r.elements, r.facet_m, r.facet_m / grain_diameter_m, r.V_m_s[0],
              r.V_m_s[1], r.V_m_s[2], r.V_m_s[3], r.V_m_s[4], r.cpu_s, r.completed ? 1 : 0);
  }
  fmt::print("wrote {}\n", (out / "charge_resolution.csv").string());
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "charge_resolution: {}\n", e.what());
  return 1;
}
