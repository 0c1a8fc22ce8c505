// blastgran charge: detonate a bare (free surface) or rigidly cased charge from its centre and
// write the profiles at t-end, the outer-surface history and a summary with the Taylor-wave error.
//
// Models: "mesh" is the FEM on an O-grid mesh: 2D plane-strain quadrilaterals on a disc (or
// sector) for a cylinder, 3D hexahedra on a ball octant (or the full ball, --sector 360) for a
// sphere; "radial" is the 1D Lagrangian charge (cylinder or sphere). Files are written with simple
// local code (CSV, JSON) to keep the driver independent of io/.
#include <blastgran/core/error.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/core/units.hpp>
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/fem/taylor_wave.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/output_folder.hpp>

#include <fmt/core.h>
#include <fmt/os.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

using namespace blastgran;
using namespace blastgran::fem;
namespace fs = std::filesystem;

struct SurfaceSample {
  double t_s, r_m, u_m_s, p_Pa;
};

struct ChargeRun {
  std::vector<double> r, volume, p, u, rho;  // profile
  std::vector<SurfaceSample> surface;
  double energy_error = 0.0;
  long steps = 0;
  long zones = 0;
  double time_s = 0.0;
  std::string failure;  // NumericalError message, if the run broke down
};

struct Inputs {
  std::string geometry, model, boundary, out;
  double radius_m = 0, t_end_s = 0, cfl = 0.5, sector_deg = 90;
  double grading = 1.0, inner_fraction = 0.5;  // mesh: radial layer growth, core block size a/R
  int cells = 0;
  int threads = 1;
};

std::ofstream open_output(const fs::path& path) {
  std::ofstream file(path);
  if (!file) fail("cannot write '{}'", path.string());
  return file;
}

void write_profiles(const fs::path& dir, const ChargeRun& run) {
  std::vector<std::size_t> order(run.r.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return run.r[a] < run.r[b]; });
  auto file = open_output(dir / "profiles.csv");
  file << "r_m,p_Pa,u_m_s,rho_kg_m3\n";
  for (auto i : order)
    file << fmt::format("{:.9e},{:.9e},{:.9e},{:.9e}\n", run.r[i], run.p[i], run.u[i], run.rho[i]);
}

void write_surface(const fs::path& dir, const ChargeRun& run) {
  auto file = open_output(dir / "surface.csv");
  file << "t_s,r_m,u_m_s,p_Pa\n";
  for (const auto& s : run.surface)
    file << fmt::format("{:.9e},{:.9e},{:.9e},{:.9e}\n", s.t_s, s.r_m, s.u_m_s, s.p_Pa);
}

/// Sampling of the outer surface on a uniform time grid (about 1000 rows).
class SurfaceRecorder {
 public:
  explicit SurfaceRecorder(double t_end) : interval_(t_end / 1000.0) {}
  bool due(double t) {
    if (t + 1e-15 < next_) return false;
    next_ = t + interval_;
    return true;
  }

 private:
  double interval_, next_ = 0.0;
};

/// Runs any charge model (fem::ChargeModel) to the end time, sampling its outer surface on a
/// uniform time grid; a numerical breakdown ends the run with its state kept and the failure noted.
template <class Charge>
requires ChargeModel<Charge> ChargeRun run_model(Charge& charge, const Inputs& in) {
  ChargeRun run;
  SurfaceRecorder recorder(in.t_end_s);
  auto sample = [&](const Charge& c) {
    if (!recorder.due(c.time())) return;
    const ChargeSurface surface = c.surface();
    run.surface.push_back({c.time(), surface.r_m, surface.u_m_s, surface.p_Pa});
  };
  sample(charge);
  try {
    charge.advance_to(in.t_end_s, sample);
  } catch (const NumericalError& error) {
    run.failure = error.what();
  }
  const ChargeProfile p = charge.profile();
  run.r = p.r_m;
  run.volume = p.volume;
  run.p = p.p_Pa;
  run.u = p.u_m_s;
  run.rho = p.rho_kg_m3;
  run.energy_error = charge.total_energy() / charge.initial_energy() - 1.0;
  run.steps = charge.steps();
  run.zones = charge.cell_count();
  run.time_s = charge.time();
  return run;
}

ChargeRun run_radial(const Inputs& in) {
  RadialChargeOptions o;
  o.geometry = radial_geometry_from_string(in.geometry);
  o.radius_m = in.radius_m;
  o.cells = in.cells;
  o.boundary = outer_boundary_from_string(in.boundary);
  o.cfl = in.cfl;
  RadialCharge charge(o);
  return run_model(charge, in);
}

ChargeRun run_mesh(const Inputs& in) {
  if (in.geometry == "sphere") {
    require(in.sector_deg == 90.0 || in.sector_deg == 360.0,
            "--sector {} deg: a sphere mesh is an octant (90) or the full ball (360)", in.sector_deg);
    BallMeshOptions mo;
    mo.radius_m = in.radius_m;
    mo.cells_per_radius = in.cells;
    mo.octant = in.sector_deg == 90.0;
    mo.radial_grading = in.grading;
    mo.inner_fraction = in.inner_fraction;
    SolverOptions<3> so;
    so.cfl = in.cfl;
    so.threads = in.threads;
    so.boundary = outer_boundary_from_string(in.boundary);
    Solver3 solver(ball_mesh(mo), so);
    return run_model(solver, in);
  }
  DiscMeshOptions mo;
  mo.radius_m = in.radius_m;
  mo.cells_per_radius = in.cells;
  mo.sector_angle_deg = in.sector_deg;
  mo.radial_grading = in.grading;
  mo.inner_fraction = in.inner_fraction;
  SolverOptions<2> so;
  so.cfl = in.cfl;
  so.threads = in.threads;
  so.boundary = outer_boundary_from_string(in.boundary);
  Solver2 solver(disc_mesh(mo), so);
  return run_model(solver, in);
}

/// Cells per radius each model runs: the 1D radial model up to 1e5 zones; the 2D disc mesh up to
/// 2000 (about 3 million elements on a 90 deg wedge, 12 million on the full disc); the 3D ball
/// mesh up to 400 (about 50 million elements on the octant).
struct CellRange {
  int min = 4, max = 100000;
  const char* mesh = "the 1D radial model";
};

CellRange cell_range(const Inputs& in) {
  if (in.model == "radial") return {};
  if (in.geometry == "sphere") return {4, 400, "the 3D ball mesh"};
  return {4, 2000, "the 2D disc mesh"};
}

void check_cells(const Inputs& in) {
  const CellRange range = cell_range(in);
  require(in.cells >= range.min && in.cells <= range.max,
          "--cells {} must lie in [{}, {}] for {} (--model radial: [4, 100000]; mesh: disc [4, 2000], ball "
          "[4, 400])",
          in.cells, range.min, range.max, range.mesh);
}

int run_charge(const std::vector<std::string>& args) {
  namespace po = blastgran::cli::po;
  Inputs in;
  double radius_mm = 0, t_end_us = 0;
  double max_steps = 1e7;
  po::options_description options("charge options");
  options.add_options()("geometry", po::value(&in.geometry)->default_value("cylinder"), "cylinder | sphere")(
      "model", po::value(&in.model)->default_value("mesh"), "mesh (2D disc / 3D ball FEM) | radial (1D)")(
      "boundary", po::value(&in.boundary)->default_value("free"), "free | rigid outer surface")(
      "radius", po::value(&radius_mm)->default_value(12.0), "charge radius [mm]")(
      "cells", po::value(&in.cells)->default_value(100),
      "cells per radius: [4, 2000] disc mesh, [4, 400] ball mesh, [4, 100000] radial")(
      "t-end-us", po::value(&t_end_us),
      "end time [us] (default: the front at 0.9 R, where the Taylor wave applies)")(
      // The old spelling, refused: `run --t-end` is in tau, so an unmarked unit here misled.
      "t-end", po::value<std::string>(), "retired: use --t-end-us (microseconds)")(
      "grading", po::value(&in.grading)->default_value(1.0),
      "mesh: outermost / innermost radial layer outside the core block (1 uniform, > 1 coarser outside)")(
      "inner-fraction", po::value(&in.inner_fraction)->default_value(0.5),
      "mesh: core block size a/R (sets the tangential cell count, hence the surface facets)")(
      "cfl", po::value(&in.cfl)->default_value(0.5), "fraction of the stable time step")(
      "sector", po::value(&in.sector_deg)->default_value(90.0),
      "mesh sector [deg]: disc 360, 180 or 45-90; ball 90 (octant) or 360 (symmetric sectors are exact)")(
      "max-steps", po::value(&max_steps)->default_value(max_steps, "1e7"),
      "refuse a run estimated to need more steps than this")(
      "threads", po::value(&in.threads)->default_value(1),
      "OpenMP threads of the mesh solver (bitwise identical results)")("out", po::value(&in.out)->required(),
                                                                       "output folder");
  po::variables_map values;
  if (!cli::parse_options("charge", "--out DIR [options]", options, args, values)) return 0;
  require(
      values.count("t-end") == 0,
      "charge: --t-end was renamed --t-end-us (the charge's end time in microseconds; `run --t-end` is in "
      "tau)");
  require(in.geometry == "cylinder" || in.geometry == "sphere", "--geometry '{}' must be cylinder or sphere",
          in.geometry);
  require(in.model == "mesh" || in.model == "radial", "--model '{}' must be mesh or radial", in.model);
  require(in.boundary == "free" || in.boundary == "rigid", "--boundary '{}' must be free or rigid",
          in.boundary);
  require(radius_mm > 0.0 && radius_mm <= 1000.0, "--radius {} mm must lie in (0, 1000]", radius_mm);
  check_cells(in);
  require(in.cfl > 0.0 && in.cfl <= 1.0, "--cfl {} must lie in (0, 1]", in.cfl);
  require(in.threads >= 1 && in.threads <= 1024, "--threads {} must lie in [1, 1024]", in.threads);
  in.radius_m = radius_mm * units::mm;

  const Jwl jwl;
  const CjState cj = jwl.cj_state();
  if (values.count("t-end-us") == 0) t_end_us = 0.9 * in.radius_m / cj.D_m_s / units::us;
  require(t_end_us > 0.0 && t_end_us <= 1e4, "--t-end-us {} us must lie in (0, 1e4]", t_end_us);
  in.t_end_s = t_end_us * units::us;
  // Step count before the run: the stable step is about cfl * (R / N) / D (no wave in the
  // products outruns the detonation front, c + |u| <= D), so a run needs about this many.
  require(max_steps >= 1.0 && max_steps <= 1e15, "--max-steps {} must lie in [1, 1e15]", max_steps);
  const double steps = in.t_end_s * cj.D_m_s * double(in.cells) / (in.cfl * in.radius_m);
  require(
      steps <= max_steps,
      "charge: the run needs about {:.3g} steps (--t-end-us {}, --cells {}, --cfl {}, --radius {} mm), more "
      "than --max-steps {:.3g}; raise --max-steps to allow it",
      steps, t_end_us, in.cells, in.cfl, radius_mm, max_steps);

  const io::FolderLock lock(in.out);  // before the run: an unwritable or busy folder fails now

  WallTimer timer;
  const ChargeRun run = in.model == "mesh" ? run_mesh(in) : run_radial(in);
  const double wall_s = timer.seconds();

  // Taylor-wave error: meaningful while the front is inside the charge (D t <= R)
  const RadialGeometry g = radial_geometry_from_string(in.geometry);
  std::optional<TaylorComparison> cmp;
  const bool taylor_valid = cj.D_m_s * run.time_s <= in.radius_m && run.failure.empty() && run.time_s > 0;
  if (taylor_valid) {
    const TaylorWave wave(jwl, g);
    cmp = compare_with_taylor_wave(wave, run.time_s, run.r, run.volume, run.p, run.u, run.rho,
                                   in.radius_m / in.cells);
  }
  const fs::path dir(in.out);
  write_profiles(dir, run);
  write_surface(dir, run);
  // NaN and Inf are written as null (io::Json), so are the Taylor errors of a run past D t = R.
  const auto or_null = [&](double TaylorComparison::*member) {
    return cmp ? io::Json((*cmp).*member) : io::Json();
  };
  auto summary = io::Json::object();
  summary["command"] = "charge";
  summary["geometry"] = in.geometry;
  summary["model"] = in.model;
  summary["boundary"] = in.boundary;
  summary["radius_m"] = in.radius_m;
  summary["cells_per_radius"] = in.cells;
  summary["sector_deg"] = in.model == "mesh" ? in.sector_deg : 360.0;
  summary["radial_grading"] = in.grading;
  summary["inner_fraction"] = in.inner_fraction;
  summary["cfl"] = in.cfl;
  summary["threads"] = in.threads;
  summary["t_end_s"] = in.t_end_s;
  summary["t_reached_s"] = run.time_s;
  summary["eos"] = jwl.parameters().name;
  summary["p_cj_Pa"] = cj.P_Pa;
  summary["d_cj_m_s"] = cj.D_m_s;
  summary["v_cj"] = cj.V;
  summary["u_cj_m_s"] = cj.u_m_s;
  summary["energy_error"] = run.energy_error;
  summary["taylor_comparison_valid"] = taylor_valid;
  summary["l1_pressure_error"] = or_null(&TaylorComparison::l1_pressure);
  summary["l1_velocity_error"] = or_null(&TaylorComparison::l1_velocity);
  summary["l1_density_error"] = or_null(&TaylorComparison::l1_density);
  summary["core_pressure_error"] = or_null(&TaylorComparison::core_pressure_error);
  summary["front_radius_m"] = or_null(&TaylorComparison::front_radius_m);
  summary["peak_pressure_Pa"] = or_null(&TaylorComparison::peak_pressure_Pa);
  summary["zones"] = run.zones;
  summary["steps"] = run.steps;
  summary["zone_cycles_per_s"] = static_cast<double>(run.zones) * static_cast<double>(run.steps) / wall_s;
  summary["failure"] = run.failure.empty() ? io::Json() : io::Json(run.failure);
  summary["wall_s"] = wall_s;
  io::write_json_file(dir / "summary.json", summary);
  // a breakdown leaves its state written for inspection, then stops the run with one line
  if (!run.failure.empty())
    throw NumericalError(run.failure + fmt::format(" (state written to '{}')", in.out));
  fmt::print(
      "charge: {} {} ({}), {} zones, {} steps in {:.3f} s; P_CJ = {:.4f} GPa, D = {:.1f} m/s, energy error "
      "{:.2e}",
      in.geometry, in.model, in.boundary, run.zones, run.steps, wall_s, cj.P_Pa / units::GPa, cj.D_m_s,
      run.energy_error);
  if (cmp) fmt::print(", L1(p) vs Taylor wave {:.4f}", cmp->l1_pressure);
  fmt::print(" -> {}\n", in.out);
  return 0;
}

const bool registered = blastgran::cli::register_command(
    {"charge", "detonate a bare or cased TNT charge (FEM or 1D) and compare with the Taylor wave",
     run_charge});

}  // namespace
