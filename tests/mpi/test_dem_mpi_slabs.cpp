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

#include <limits>

using namespace blastgran;
using namespace blastgran::dem;
using blastgran::test::Box;
using blastgran::test::TwoParts;

TEMPLATE_TEST_CASE_SIG("a rank's slab steps as the same part in one process, bit for bit", "[mpi][dem]",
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
    REQUIRE(mine.particles().id == same.particles().id);
    REQUIRE(mine.particles().position == same.particles().position);
    REQUIRE(mine.particles().velocity == same.particles().velocity);
    REQUIRE(mine.remote_ghosts().id == same.remote_ghosts().id);
    REQUIRE(mine.list_builds() == same.list_builds());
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

TEST_CASE("mpi slabs: damaged messages and bad edges are refused with one line", "[mpi][dem]") {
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
