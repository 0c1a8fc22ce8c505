// Neighbour search for polydisperse grains: the engine's cell grid (counting-sort binning,
// 3^D stencil) against a nanoflann k-d tree radius search, both producing the same half list of
// pairs closer than r_i + r_j + skin. The engine uses what measures faster.
#include <benchmark/benchmark.h>
#include <blastgran/core/rng.hpp>
#include <blastgran/dem/cell_grid.hpp>

#include <nanoflann.hpp>

#include <vector>

using namespace blastgran;

namespace {

struct Cloud {
  std::vector<Vec<3>> x;
  std::vector<double> r;
  double r_max = 0.0;
};

/// Random grains (400-800 um) at a volume fraction of about 0.6 in a cube.
Cloud make_cloud(int n) {
  Rng rng(5);
  Cloud c;
  const double mean_volume = 4.0 / 3.0 * 3.14159265 * 2.75e-4 * 2.75e-4 * 2.75e-4;
  const double side = std::cbrt(n * mean_volume / 0.6);
  for (int i = 0; i < n; ++i) {
    c.x.emplace_back(rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, side));
    c.r.push_back(rng.uniform(2e-4, 4e-4));
    c.r_max = std::max(c.r_max, c.r.back());
  }
  return c;
}

struct CloudAdaptor {
  const Cloud& c;
  std::size_t kdtree_get_point_count() const { return c.x.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return c.x[i][int(d)]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};

constexpr double skin = 1e-4;

void cell_grid(benchmark::State& state) {
  const auto cloud = make_cloud(int(state.range(0)));
  std::vector<std::uint32_t> pairs;
  dem::CellGrid<3> grid;
  for (auto _ : state) {
    pairs.clear();
    grid.build(std::span<const Vec<3>>(cloud.x), 2.0 * cloud.r_max + skin);
    for (std::uint32_t i = 0; i < cloud.x.size(); ++i)
      grid.for_each_near(cloud.x[i], [&](std::uint32_t j) {
        if (j <= i) return;
        const double cut = cloud.r[i] + cloud.r[j] + skin;
        if ((cloud.x[i] - cloud.x[j]).squaredNorm() < cut * cut) pairs.push_back(j);
      });
    benchmark::DoNotOptimize(pairs.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_grain"] = double(pairs.size()) / double(cloud.x.size());
}

void kd_tree(benchmark::State& state) {
  const auto cloud = make_cloud(int(state.range(0)));
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>,
                                                   CloudAdaptor, 3>;
  std::vector<std::uint32_t> pairs;
  const CloudAdaptor adaptor{cloud};
  std::vector<std::pair<std::uint32_t, double>> found;
  for (auto _ : state) {
    pairs.clear();
    Tree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    tree.buildIndex();
    for (std::uint32_t i = 0; i < cloud.x.size(); ++i) {
      const double reach = cloud.r[i] + cloud.r_max + skin;
      found.clear();
      nanoflann::SearchParams params;
      params.sorted = false;
      tree.radiusSearch(cloud.x[i].data(), reach * reach, found, params);
      for (const auto& [j, d2] : found) {
        if (j <= i) continue;
        const double cut = cloud.r[i] + cloud.r[j] + skin;
        if (d2 < cut * cut) pairs.push_back(j);
      }
    }
    benchmark::DoNotOptimize(pairs.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs_per_grain"] = double(pairs.size()) / double(cloud.x.size());
}

}  // namespace

BENCHMARK(cell_grid)->Arg(25000)->Arg(100000)->Unit(benchmark::kMillisecond);
BENCHMARK(kd_tree)->Arg(25000)->Arg(100000)->Unit(benchmark::kMillisecond);
