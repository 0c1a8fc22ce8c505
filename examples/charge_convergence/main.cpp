// Charge speed/accuracy chart: Taylor-wave L1 error of the pressure against wall time for element
// sizes from coarse (a few cells per radius, the size a FEM-DEM scene wants: boundary elements of
// 3-10 grain diameters) to fine, for the 1D radial charge (cylinder, sphere), the 2D O-grid FEM
// (cylinder quadrant) and the 3D O-grid FEM (ball octant).
//
//   charge_convergence [OUT_DIR] [MAX_2D_CELLS] [MAX_3D_CELLS]   (defaults: charge_convergence_out, 200, 25)
// writes OUT_DIR/charge_convergence.csv; plot with
//   /usr/bin/python3 examples/charge_convergence/plot_charge_convergence.py OUT_DIR
#include <blastgran/core/timer.hpp>
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/fem/taylor_wave.hpp>

#include <fmt/core.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

using namespace blastgran;
using namespace blastgran::fem;

namespace {

constexpr double kRadius_m = 0.012;          // the paper's 12 mm charge
constexpr double kGrainDiameter_m = 550e-6;  // mean grain diameter of the paper's sand

struct Row {
  std::string model, geometry;
  int cells;
  long zones, steps;
  double wall_s;
  TaylorComparison cmp;
  double energy_error;
};

template <class Run>
double timed(Run&& run) {
  // repeat short runs so that the time is not dominated by timer resolution and noise
  double best = 1e30;
  double spent = 0;
  for (int k = 0; k < 20 && (k < 1 || spent < 0.2); ++k) {
    WallTimer t;
    run();
    const double s = t.seconds();
    best = std::min(best, s);
    spent += s;
  }
  return best;
}

Row radial(RadialGeometry g, int cells) {
  RadialChargeOptions o;
  o.geometry = g;
  o.cells = cells;
  o.radius_m = kRadius_m;
  const double t = 0.9 * kRadius_m / RadialCharge(o).material().detonation_velocity();
  std::optional<RadialCharge> charge;
  const double wall = timed([&] {
    charge.emplace(o);
    charge->advance_to(t);
  });
  const auto p = charge->profile();
  const TaylorWave wave(Jwl{}, g);
  return {"radial",
          to_string(g),
          cells,
          charge->zones(),
          charge->steps(),
          wall,
          compare_with_taylor_wave(wave, t, p.r_m, p.volume, p.p_Pa, p.u_m_s, p.rho_kg_m3, kRadius_m / cells),
          charge->total_energy() / charge->initial_energy() - 1.0};
}

Row mesh3d(int cells) {
  BallMeshOptions mo;
  mo.radius_m = kRadius_m;
  mo.cells_per_radius = cells;
  mo.octant = true;
  const Mesh<3> mesh = ball_mesh(mo);
  std::optional<Solver3> solver;
  double t = 0;
  const double wall = timed([&] {
    solver.emplace(mesh, SolverOptions<3>{});
    t = 0.9 * kRadius_m / solver->material().detonation_velocity();
    solver->advance_to(t);
  });
  const auto p = solver->profile();
  const TaylorWave wave(Jwl{}, RadialGeometry::spherical);
  return {"mesh3d",
          "spherical",
          cells,
          solver->element_count(),
          solver->steps(),
          wall,
          compare_with_taylor_wave(wave, t, p.r_m, p.volume, p.p_Pa, p.u_m_s, p.rho_kg_m3, kRadius_m / cells),
          solver->total_energy() / solver->initial_energy() - 1.0};
}

Row mesh2d(int cells) {
  DiscMeshOptions mo;
  mo.radius_m = kRadius_m;
  mo.cells_per_radius = cells;
  mo.sector_angle_deg = 90;
  const Mesh<2> mesh = disc_mesh(mo);
  std::optional<Solver2> solver;
  double t = 0;
  const double wall = timed([&] {
    solver.emplace(mesh, SolverOptions<2>{});
    t = 0.9 * kRadius_m / solver->material().detonation_velocity();
    solver->advance_to(t);
  });
  const auto p = solver->profile();
  const TaylorWave wave(Jwl{}, RadialGeometry::cylindrical);
  return {"mesh2d",
          "cylindrical",
          cells,
          solver->element_count(),
          solver->steps(),
          wall,
          compare_with_taylor_wave(wave, t, p.r_m, p.volume, p.p_Pa, p.u_m_s, p.rho_kg_m3, kRadius_m / cells),
          solver->total_energy() / solver->initial_energy() - 1.0};
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "charge_convergence_out";
  const int max_2d = argc > 2 ? std::atoi(argv[2]) : 200;
  const int max_3d = argc > 3 ? std::atoi(argv[3]) : 25;
  std::filesystem::create_directories(out);
  std::ofstream csv(out / "charge_convergence.csv");
  csv << "model,geometry,cells_per_radius,h_m,h_over_grain,zones,steps,wall_s,l1_pressure,l1_velocity,l1_"
         "density,"
         "core_pressure_error,energy_error\n";
  auto emit = [&](const Row& r) {
    const double h = kRadius_m / r.cells;
    csv << fmt::format("{},{},{},{:.6e},{:.4f},{},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.3e}\n", r.model,
                       r.geometry, r.cells, h, h / kGrainDiameter_m, r.zones, r.steps, r.wall_s,
                       r.cmp.l1_pressure, r.cmp.l1_velocity, r.cmp.l1_density, r.cmp.core_pressure_error,
                       r.energy_error);
    csv.flush();
    fmt::print(
        "{:7s} {:12s} N = {:5d} (h = {:5.2f} grains)  zones {:7d} steps {:5d}  wall {:9.5f} s  L1(p) {:.4f}  "
        "L1(u) {:.4f}  dE {:+.1e}\n",
        r.model, r.geometry, r.cells, h / kGrainDiameter_m, r.zones, r.steps, r.wall_s, r.cmp.l1_pressure,
        r.cmp.l1_velocity, r.energy_error);
  };
  const int sizes[] = {4, 8, 16, 25, 50, 100, 200, 400, 800, 1600};
  for (auto g : {RadialGeometry::cylindrical, RadialGeometry::spherical})
    for (int n : sizes) emit(radial(g, n));
  for (int n : sizes)
    if (n <= max_2d) emit(mesh2d(n));
  for (int n : sizes)
    if (n <= max_3d) emit(mesh3d(n));
  fmt::print("wrote {}\n", (out / "charge_convergence.csv").string());
  return 0;
}
