// blastgran bench dem: the peers' DEM throughput problem (shared/peers/dem/PROBLEMS.md) on a
// LAMMPS data file, timed the same way (warm-up steps untimed, then the timed loop), printed
// as one JSON object.
#include <blastgran/core/timer.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/lammps_data.hpp>
#include <blastgran/pack/packing_io.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <limits>
#include <numbers>

#include "cli.hpp"
#include "wait_policy.hpp"

#ifdef BLASTGRAN_HAVE_OPENMP
#include <omp.h>
#endif

namespace {

using namespace blastgran;

struct BenchOptions {
  std::string data, packing;  // input: a LAMMPS data file or a packing CSV
  std::string load_checkpoint, save_checkpoint;
  double density_kg_m3 = 2500.0;  // grains of a packing CSV
  long steps = 2000, warmup = 200;
  int threads = 1;
  double velocity_scale = 1.0;
  int dimension = 0;
  int reorder_every = 1;
};

template <int D>
int run_problem(const io::LammpsSphereData& data, const BenchOptions& options) {
  // Grid guard: the cell grid spans the box in cells of about a diameter; a box many orders
  // of magnitude larger than its grains is a broken file, not a benchmark.
  double d_max = 0.0;
  for (double d : data.diameter) d_max = std::max(d_max, d);
  // A grain wider than the periodic box would touch its own image; only the D axes in use are
  // boxes (a 2D file's z extent is a thin slab, narrower than its discs).
  for (int d = 0; d < D; ++d) {
    const double length_m = data.hi[std::size_t(d)] - data.lo[std::size_t(d)];
    require(length_m <= 1e6 * d_max,
            "bench dem: box length {} m along {} exceeds 1e6 times the largest diameter {} m", length_m,
            "xyz"[d], d_max);
    require(d_max <= length_m, "bench dem: the largest diameter {} m exceeds the box length {} m along {}",
            d_max, length_m, "xyz"[d]);
  }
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
  const dem::LinearSpringDashpot<D> law(dem::LinearContactParams::peer_benchmark());
  WallTimer setup;
  dem::Engine<D> engine(std::move(grains), law, settings, dem::Symmetry<D>::periodic_box(lo, hi, periodic));
  const double setup_s = setup.seconds();
  if (!options.load_checkpoint.empty()) {
    auto in = io::read_checkpoint(options.load_checkpoint);
    engine.load(in);
    require(in.done(), "checkpoint '{}' has trailing bytes after the DEM state", options.load_checkpoint);
    require(engine.particles().size() == data.id.size(), "checkpoint '{}' holds {} grains, the input {}",
            options.load_checkpoint, engine.particles().size(), data.id.size());
  }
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
      "\"peak_rss_mb\": {:.1f}, \"kinetic_energy_J\": {:.8g}, \"omp_wait_policy\": \"{}\"}}\n",
      D, engine.particles().size(), options.steps, options.warmup, options.threads, options.velocity_scale,
      wall, cpu, setup_s, n * double(options.steps) / wall, 1e9 * wall / (n * double(options.steps)),
      engine.coordination_number(), engine.list_builds() - builds_before,
      double(engine.neighbour_pairs()) / n, engine.bytes_per_particle(), peak_rss_mib(),
      engine.energy().kinetic, driver::omp_wait_policy());
  if (!options.save_checkpoint.empty()) {
    io::BinaryWriter out;
    engine.save(out);
    io::write_checkpoint(options.save_checkpoint, out);
  }
  return 0;
}

/// A packing CSV (blastgran pack) as benchmark input: grains at rest in a free box around them.
template <int D>
io::LammpsSphereData packing_as_data(const BenchOptions& options) {
  const auto set = pack::read_packing_csv<D>(options.packing, options.density_kg_m3);
  io::LammpsSphereData data;
  for (std::size_t d = 0; d < 3; ++d) data.lo[d] = 0.0, data.hi[d] = 1.0;
  for (int d = 0; d < D; ++d) {
    data.lo[std::size_t(d)] = std::numeric_limits<double>::infinity();
    data.hi[std::size_t(d)] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < set.size(); ++i) {
    data.id.push_back(set.id[i] + 1);  // LAMMPS ids count from 1
    data.diameter.push_back(2.0 * set.radius[i]);
    data.density.push_back(options.density_kg_m3);
    std::array<double, 3> x{0.0, 0.0, 0.5};
    for (int d = 0; d < D; ++d) {
      x[std::size_t(d)] = set.position[i][d];
      data.lo[std::size_t(d)] = std::min(data.lo[std::size_t(d)], x[std::size_t(d)] - 2.0 * set.radius[i]);
      data.hi[std::size_t(d)] = std::max(data.hi[std::size_t(d)], x[std::size_t(d)] + 2.0 * set.radius[i]);
    }
    data.position.push_back(x);
    data.velocity.push_back({0.0, 0.0, 0.0});
  }
  return data;
}

int bench_dem(const std::vector<std::string>& args) {
  namespace po = cli::po;
  BenchOptions options;
  po::options_description described("bench dem");
  described.add_options()("lammps-data", po::value(&options.data),
                          "LAMMPS data file (atom_style sphere; .gz decompressed with zlib, at most 1 GiB)")(
      "packing-csv", po::value(&options.packing),
      "or: a packing CSV of blastgran pack (grains at rest, free box; needs --dimension)")(
      "density", po::value(&options.density_kg_m3)->default_value(2500.0),
      "grain density of a --packing-csv [kg/m^3]")(
      "load-checkpoint", po::value(&options.load_checkpoint),
      "start from a DEM checkpoint written by --save-checkpoint on the same input")(
      "save-checkpoint", po::value(&options.save_checkpoint), "write a DEM checkpoint at the end")(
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
  require(options.steps <= 100000000 && options.warmup <= 100000000,
          "--steps {} and --warmup {} must be <= 1e8", options.steps, options.warmup);
  require(options.threads <= 1024, "--threads {} must be <= 1024", options.threads);
  require(std::isfinite(options.velocity_scale), "--velocity-scale {} must be finite",
          options.velocity_scale);
  require(options.reorder_every >= 0, "--reorder-every {} must be >= 0", options.reorder_every);
  require(options.data.empty() != options.packing.empty(),
          "bench dem: give exactly one input, --lammps-data FILE or --packing-csv FILE");
  if (!options.packing.empty()) {
    require(options.dimension != 0, "bench dem: --packing-csv needs --dimension 2 or 3");
    require(options.density_kg_m3 > 0.0 && std::isfinite(options.density_kg_m3),
            "--density {} kg/m^3 must be positive", options.density_kg_m3);
  }
  if (!options.save_checkpoint.empty()) {
    // fail now, not after the timed run, if the checkpoint cannot be written
    const auto folder = std::filesystem::path(options.save_checkpoint).parent_path();
    io::ensure_folder(folder.empty() ? std::filesystem::path(".") : folder);
  }
#ifdef BLASTGRAN_HAVE_OPENMP
  omp_set_num_threads(options.threads);
#endif
  if (!options.packing.empty())
    return options.dimension == 2 ? run_problem<2>(packing_as_data<2>(options), options)
                                  : run_problem<3>(packing_as_data<3>(options), options);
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
