// The grains over MPI ranks, timed (dem/mpi_slabs.hpp): a jammed, shaken, walled lattice of
// n^3 spheres (default 40^3 = 64,000, about S-12-48-0.61 on the 1/48 domain), stepped on one
// rank as a whole scene (Engine::step) or cut into one slab per rank at equal grain counts.
// Prints ns per particle-step, the halo and the bytes a step each rank sends. Run it as
// `mpirun -np 1|2 mpi_slabs [n] [steps]` (benchmarks/mpi_slabs/run.sh interleaves both).
#include "../../tests/two_parts.hpp"

#include <blastgran/dem/mpi_slabs.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

using namespace blastgran;
using namespace blastgran::dem;

namespace {

int positive(const char* text, const char* what) {
  const long value = std::strtol(text, nullptr, 10);
  require(value > 0 && value < 1000000, "mpi_slabs: {} '{}' must be a positive integer below 10^6", what,
          text);
  return int(value);
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  try {
    const int n = argc > 1 ? positive(argv[1], "grains per side") : 40;
    const int steps = argc > 2 ? positive(argv[2], "steps") : 2000;
    const double radius_m = 250e-6, spacing = 0.99, side_m = n * 2.0 * radius_m * spacing;
    const auto grains = test::dense_lattice<3>(n, radius_m, spacing, 0.5, 17, 0.05, 0.01);
    EngineSettings settings;
    settings.skin_m = 0.1 * radius_m;
    settings.threads = 1;
    const auto law = test::paper_law<3>(0.2, 0.5);
    settings.dt_s = Engine<3>(grains, law, settings, Symmetry<3>::none(), test::box_walls<3>(side_m)).dt();
    settings.id_count = std::int64_t(grains.size());
    // Slab edges at equal grain counts along x.
    std::vector<double> x;
    for (const auto& p : grains.position) x.push_back(p[0]);
    std::sort(x.begin(), x.end());
    std::vector<double> edges{-std::numeric_limits<double>::infinity()};
    for (int r = 1; r < ranks; ++r) edges.push_back(x[x.size() * std::size_t(r) / std::size_t(ranks)]);
    edges.push_back(std::numeric_limits<double>::infinity());
    Engine<3> part(test::slab(grains, edges[std::size_t(rank)], edges[std::size_t(rank) + 1]), law, settings,
                   Symmetry<3>::none(), test::box_walls<3>(side_m));
    SlabChain<3> chain(edges);
    if (ranks > 1) chain.start(part);
    const auto advance = [&] { ranks > 1 ? chain.step(part) : part.step(); };
    for (int k = 0; k < 200; ++k) advance();  // warm-up: lists sized, caches filled
    const auto bytes_before = chain.bytes_sent();
    MPI_Barrier(MPI_COMM_WORLD);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < steps; ++k) advance();
    MPI_Barrier(MPI_COMM_WORLD);
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double bytes_per_step = double(chain.bytes_sent() - bytes_before) / steps, most_bytes = 0.0;
    MPI_Reduce(&bytes_per_step, &most_bytes, 1, MPI_DOUBLE, MPI_MAX, 0, MPI_COMM_WORLD);
    double energy = part.energy().total(), total = 0.0;
    MPI_Reduce(&energy, &total, 1, MPI_DOUBLE, MPI_SUM, 0, MPI_COMM_WORLD);
    if (rank == 0)
      fmt::print(
          "ranks={} grains={} steps={} wall_s={:.3f} ns_per_particle_step={:.1f} halo_grains_rank0={} "
          "bytes_per_step_rank_max={:.0f} list_builds={} energy_J={:.9e}\n",
          ranks, grains.size(), steps, wall_s, wall_s * 1e9 / (double(steps) * double(grains.size())),
          part.remote_ghosts().size(), most_bytes, part.list_builds(), total);
  } catch (const std::exception& e) {
    fmt::print(stderr, "mpi_slabs: {}\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  MPI_Finalize();
  return 0;
}
