// blastgran bench dem: the peers' DEM throughput problem (shared/peers/dem/PROBLEMS.md) on a
// LAMMPS data file, timed the same way (warm-up steps untimed, then the timed loop), printed
// as one JSON object.
#include <blastgran/core/timer.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/io/lammps_data.hpp>

#include <fmt/core.h>

#include <ctime>
#include <numbers>

#include "cli.hpp"

#ifdef BLASTGRAN_HAVE_OPENMP
#include <omp.h>
#endif

namespace {

using namespace blastgran;

struct BenchOptions {
  std::string data;
  long steps = 2000, warmup = 200;
  int threads = 1;
  double velocity_scale = 1.0;
  int dimension = 0;
  int reorder_every = 1;
};

/// The contact law of PROBLEMS.md section 3: k_n = 2e7 N/m, k_t = 0.417 k_n, damping per unit
/// effective mass gamma_n = 5.216e6 1/s (ratio 0.2 for two mean grains), mu = 0.7.
dem::LinearContactParams peer_contact_law() {
  dem::LinearContactParams p;
  p.stiffness = dem::LinearContactParams::Stiffness::given;
  p.k_n = 2.0e7;
  p.k_t = 8.34e6;
  p.damping = dem::LinearContactParams::Damping::per_unit_mass;
  p.gamma_n = 5.216e6;
  p.friction = 0.7;
  return p;
}

template <int D>
int run_problem(const io::LammpsSphereData& data, const BenchOptions& options) {
  dem::ParticleSet<D> grains;
  grains.reserve(data.id.size());
  for (std::size_t k = 0; k < data.id.size(); ++k) {
    Vec<D> x, v;
    for (int d = 0; d < D; ++d) {
      x[d] = data.position[k][std::size_t(d)];
      v[d] = options.velocity_scale * data.velocity[k][std::size_t(d)];
    }
    const double r = 0.5 * data.diameter[k];
    // Sphere masses in 2D too (PROBLEMS.md section 1).
    const double mass =
        data.density[k] * std::numbers::pi * data.diameter[k] * data.diameter[k] * data.diameter[k] / 6.0;
    grains.add(x, v, r, mass, data.id[k] - 1);
  }
  Vec<D> lo, hi;
  for (int d = 0; d < D; ++d) lo[d] = data.lo[std::size_t(d)], hi[d] = data.hi[std::size_t(d)];
  std::array<bool, D> periodic;
  periodic.fill(true);
  dem::EngineSettings settings;
  settings.dt_s = 5.0e-9;
  settings.skin_m = 1.0e-4;
  settings.threads = options.threads;
  settings.reorder_every = options.reorder_every;
  const dem::LinearSpringDashpot<D> law(peer_contact_law());
  WallTimer setup;
  dem::Engine<D> engine(std::move(grains), law, settings, dem::Symmetry<D>::periodic_box(lo, hi, periodic));
  const double setup_s = setup.seconds();
  engine.run(options.warmup);
  const auto builds_before = engine.list_builds();
  WallTimer timer;
  const std::clock_t cpu_start = std::clock();
  engine.run(options.steps);
  const double wall = timer.seconds();
  const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double n = double(engine.particles().size());
  fmt::print(
      "{{\"code\": \"blastgran\", \"dimension\": {}, \"particles\": {}, \"steps\": {}, \"warmup_steps\": {}, "
      "\"threads\": {}, \"velocity_scale\": {}, \"wall_s\": {:.6g}, \"cpu_s\": {:.6g}, \"setup_s\": {:.6g}, "
      "\"particle_steps_per_s\": {:.6g}, \"ns_per_particle_step\": {:.6g}, \"contacts_per_particle\": "
      "{:.6g}, "
      "\"rebuilds\": {}, \"neighbour_pairs_per_particle\": {:.6g}, \"bytes_per_particle\": {:.1f}, "
      "\"peak_rss_mb\": {:.1f}, \"kinetic_energy_J\": {:.8g}}}\n",
      D, engine.particles().size(), options.steps, options.warmup, options.threads, options.velocity_scale,
      wall, cpu, setup_s, n * double(options.steps) / wall, 1e9 * wall / (n * double(options.steps)),
      engine.coordination_number(), engine.list_builds() - builds_before,
      double(engine.neighbour_pairs()) / n, engine.bytes_per_particle(), peak_rss_mib(),
      engine.energy().kinetic);
  return 0;
}

int bench_dem(const std::vector<std::string>& args) {
  namespace po = cli::po;
  BenchOptions options;
  po::options_description described("bench dem");
  described.add_options()("lammps-data", po::value(&options.data)->required(),
                          "LAMMPS data file (atom_style sphere; .gz read through gzip)")(
      "steps", po::value(&options.steps)->default_value(2000), "timed steps")(
      "warmup", po::value(&options.warmup)->default_value(200), "untimed steps before")(
      "threads", po::value(&options.threads)->default_value(1), "OpenMP threads")(
      "velocity-scale", po::value(&options.velocity_scale)->default_value(1.0),
      "multiply the file's velocities (fast grains: frequent list rebuilds)")(
      "dimension", po::value(&options.dimension)->default_value(0), "2 or 3 (0: 2 if the z slab is thin)")(
      "reorder-every", po::value(&options.reorder_every)->default_value(1),
      "reorder grains along the cell grid every N list builds (0: never)");
  po::variables_map values;
  if (!cli::parse_options("bench dem", "--lammps-data FILE [--steps N] [--threads T]", described, args,
                          values))
    return 0;
  require(options.steps > 0, "--steps {} must be positive", options.steps);
  require(options.warmup >= 0, "--warmup {} must be >= 0", options.warmup);
  require(options.threads >= 1, "--threads {} must be >= 1", options.threads);
  require(options.dimension == 0 || options.dimension == 2 || options.dimension == 3,
          "--dimension {} must be 2 or 3", options.dimension);
#ifdef BLASTGRAN_HAVE_OPENMP
  omp_set_num_threads(options.threads);
#endif
  const auto data = io::read_lammps_sphere_data(options.data);
  int dimension = options.dimension;
  if (dimension == 0) dimension = (data.hi[2] - data.lo[2]) < 0.1 * (data.hi[0] - data.lo[0]) ? 2 : 3;
  return dimension == 2 ? run_problem<2>(data, options) : run_problem<3>(data, options);
}

int bench(const std::vector<std::string>& args) {
  if (!args.empty() && args[0] == "dem")
    return bench_dem(std::vector<std::string>(args.begin() + 1, args.end()));
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    fmt::print(
        "usage: blastgran bench dem --lammps-data FILE [--steps N] [--threads T]\n"
        "  times the DEM engine on the peers' benchmark problem and prints one JSON object\n");
    return args.empty() ? 2 : 0;
  }
  fail("bench: unknown benchmark '{}' (known: dem)", args[0]);
}

const bool registered =
    cli::register_command({"bench", "speed benchmarks (bench dem: the peers' DEM problem)", bench});

}  // namespace
