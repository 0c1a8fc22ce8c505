// The DEM over MPI ranks (dem/mpi_slabs.hpp), run with `mpirun -np 2`: each rank steps one slab of
// the drifting two-part box of tests/two_parts.hpp (grains migrate across the cut while their
// contacts hold) and, beside it, the same scene's two parts in one process. The transport moves
// the very buffers the in-process parts hand each other, so the rank's part must stay the
// in-process part bit for bit; the in-process parts are checked against the whole scene in
// test_dem_remote_ghosts.
#define CATCH_CONFIG_RUNNER
#include "../two_parts.hpp"

#include <blastgran/dem/mpi_slabs.hpp>

#include <catch2/catch.hpp>

#include <fmt/core.h>

#include <cstring>
#include <limits>
#include <map>

using namespace blastgran;
using namespace blastgran::dem;
using blastgran::test::Box;
using blastgran::test::TwoParts;

namespace {

/// Whether `ok` holds on every rank (a check that fails on one rank must fail on all, or the
/// others would wait for it in the next collective).
bool on_all_ranks(bool ok) {
  int all = ok ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &all, 1, MPI_INT, MPI_LAND, MPI_COMM_WORLD);
  return all != 0;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("a rank's slab steps as the same part in one process, bit for bit", "[two]",
                       ((int D), D), 2, 3) {
  int rank = 0, ranks = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  REQUIRE(ranks == 2);
  TwoParts<D> local(Box{1, 20.0});
  const bool lower = rank == 0;
  Engine<D> mine = local.part(lower);
  const double inf = std::numeric_limits<double>::infinity();
  SlabChain<D> chain({-inf, local.cut_m, inf});
  local.start();
  chain.start(mine);
  const int steps = 3000;
  for (int k = 1; k <= steps; ++k) {
    local.step();
    chain.step(mine);
    if (k % 500 != 0) continue;
    const Engine<D>& same = lower ? local.lower : local.upper;
    INFO("rank " << rank << ", step " << k);
    const auto bits = [](const std::vector<Vec<D>>& a, const std::vector<Vec<D>>& b) {
      return a.size() == b.size() &&
             std::memcmp(static_cast<const void*>(a.data()), static_cast<const void*>(b.data()),
                         a.size() * sizeof(Vec<D>)) == 0;
    };
    const bool same_bits = mine.particles().id == same.particles().id &&
                           bits(mine.particles().position, same.particles().position) &&
                           bits(mine.particles().velocity, same.particles().velocity) &&
                           mine.remote_ghosts().id == same.remote_ghosts().id &&
                           mine.list_builds() == same.list_builds();
    REQUIRE(on_all_ranks(same_bits));
  }
  // The ranks' energies add up to the in-process parts' sum, bit for bit (two terms: one rounding).
  double mine_total = mine.energy().total(), total = 0.0;
  MPI_Allreduce(&mine_total, &total, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
  CHECK(total == local.lower.energy().total() + local.upper.energy().total());
  CHECK(local.migrated > 20);  // grains crossed the ranks' edge, with their histories
  std::uint64_t grains_sent = chain.grains_sent(), bytes = chain.bytes_sent(), all_grains = 0, all_bytes = 0;
  MPI_Allreduce(&grains_sent, &all_grains, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  MPI_Allreduce(&bytes, &all_bytes, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  CHECK(all_grains == local.migrated);
  if (rank == 0)
    fmt::print(
        "{}D: {} grains, {} steps, {} list builds, {} migrations; {:.0f} bytes a step between the two ranks "
        "({} halo grains a side)\n",
        D, local.grains.size(), steps, mine.list_builds(), all_grains, double(all_bytes) / steps,
        mine.remote_ghosts().size());
}

TEMPLATE_TEST_CASE_SIG("three ranks' slabs step as the whole scene", "[three]", ((int D), D), 2, 3) {
  // The middle rank has two neighbours: both shifts carry data, its ghosts come from both sides.
  int rank = 0, ranks = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  REQUIRE(ranks == 3);
  TwoParts<D> local(Box{1, 20.0});  // its whole scene is the reference
  const double s = local.spacing_m, inf = std::numeric_limits<double>::infinity();
  // Cuts through planes of grains (centres at (k + 1/2) s), so that grains cross them.
  const std::vector<double> edges{-inf, (local.n_side / 3 + 0.5) * s, (2 * local.n_side / 3 + 0.5) * s, inf};
  const auto& g = local.grains;
  Engine<D> mine(test::slab(g, edges[std::size_t(rank)], edges[std::size_t(rank) + 1]),
                 test::paper_law<D>(0.2, 0.5), local.part_settings, Symmetry<D>::none(),
                 test::box_walls<D>(local.side_m, true));
  SlabChain<D> chain(edges);
  chain.start(mine);
  const auto e0 = local.whole.energy();
  const double scale = std::max(e0.elastic(), e0.kinetic);
  // The bounds of the drifting two-part box (test_dem_remote_ghosts): a few roundings for 100
  // steps, then the grain order's amplification (7e-13 m at 1,000 steps).
  struct Bound {
    int steps;
    double position_per_radius, energy_relative;
  };
  int done = 0;
  for (const auto bound : {Bound{10, 1e-14, 1e-12}, Bound{100, 1e-14, 1e-12}, Bound{1000, 1e-8, 1e-9}}) {
    for (; done < bound.steps; ++done) {
      local.whole.step();
      chain.step(mine);
    }
    std::map<std::int64_t, Vec<D>> whole;
    for (std::size_t i = 0; i < local.whole.particles().size(); ++i)
      whole[local.whole.particles().id[i]] = local.whole.particles().position[i];
    double dx = 0.0, energy = mine.energy().total(), total = 0.0;
    for (std::size_t i = 0; i < mine.particles().size(); ++i)
      dx = std::max(dx, (mine.particles().position[i] - whole.at(mine.particles().id[i])).norm());
    MPI_Allreduce(MPI_IN_PLACE, &dx, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&energy, &total, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    std::uint64_t owned = mine.particles().size(), all = 0;
    MPI_Allreduce(&owned, &all, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    INFO("rank " << rank << " after " << bound.steps << " steps: grains " << dx
                 << " m from the whole's, energy " << total - local.whole.energy().total() << " J of "
                 << scale);
    CHECK(all == g.size());
    CHECK(dx <= bound.position_per_radius * test::radius_m);
    CHECK(std::abs(total - local.whole.energy().total()) <= bound.energy_relative * scale);
  }
  std::uint64_t sent = chain.grains_sent(), migrated = 0;
  MPI_Allreduce(&sent, &migrated, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
  CHECK(migrated > 10);
  if (rank == 1) CHECK(mine.remote_ghosts().size() > 0);  // from both sides
}

TEST_CASE("mpi slabs: damaged messages and bad edges are refused with one line", "[two]") {
  RemoteGhosts<2> ghosts;
  ghosts.position.assign(3, Vec<2>::Zero());
  auto bytes = to_bytes(ghosts);
  CHECK_THROWS_WITH(ghosts_from_bytes<2>(std::span<const char>(bytes).first(18)),  // inside the positions
                    Catch::Contains("announces 3 values"));
  bytes.push_back('x');
  CHECK_THROWS_WITH(ghosts_from_bytes<2>(bytes), Catch::Contains("1 bytes after the halo's arrays"));
  CHECK_THROWS_WITH(migrants_from_bytes<2>(std::span<const char>(bytes).first(4)),
                    Catch::Contains("ends inside an array's length"));
  CHECK_THROWS_WITH(SlabChain<2>({0.0, 1.0}), Catch::Contains("2 slab edges for 2 ranks"));
  CHECK_THROWS_WITH(SlabChain<2>({0.0, 1.0, 1.0}), Catch::Contains("do not rise"));
}

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  const int failed = Catch::Session().run(argc, argv);
  MPI_Finalize();
  return failed;
}
