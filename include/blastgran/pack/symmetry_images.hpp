#pragma once
// Symmetry images ("ghosts") of the grains near the boundaries of a reduced domain: the packer,
// its overlap check and the diagnostics see periodic and mirror boundaries exactly as the DEM
// engine does. Neighbours are found with the engine's own cell grid (dem/cell_grid.hpp).
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/cell_grid.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace blastgran::pack {

/// Cell grid for the packer's point sets: at most about 4 cells per point, so a sparse set (the
/// small grains at the start of an expansion) does not pay for a fine empty grid.
template <int D>
void build_grid(dem::CellGrid<D>& grid, std::span<const Vec<D>> points, double cell_size_m) {
  grid.build(points, cell_size_m, 4 * points.size() + 64);
}

/// An image of grain `source` under symmetry transform `transform` (>= 1).
template <int D>
struct ImagePoint {
  Vec<D> position;  // m
  std::uint32_t source;
  std::uint32_t transform;
};

/// Images of the grains that land within `reach_m` of the reduced domain: the only ones a grain
/// inside can touch when reach >= the largest contact distance. In grain order, on `threads`
/// blocks of grains joined in block order: the same list on any thread count.
template <int D>
std::vector<ImagePoint<D>> symmetry_images(const dem::Symmetry<D>& symmetry,
                                           std::span<const Vec<D>> positions, double reach_m,
                                           int threads = 1) {
  const auto& table = symmetry.transforms();
  return joined(map_blocks<std::vector<ImagePoint<D>>>(
      positions.size(), threads, [&](std::size_t begin, std::size_t end) {
        std::vector<ImagePoint<D>> images;
        for (std::size_t j = begin; j < end; ++j) {
          // A grain deeper inside than the reach has no relevant image under any transform that
          // maps the domain to a disjoint copy, which is every transform here.
          if (symmetry.depth_inside(positions[j]) > reach_m) continue;
          for (std::size_t k = 1; k < table.size(); ++k) {
            const Vec<D> y = table[k].apply(positions[j]);
            if (symmetry.near_domain(y, reach_m)) images.push_back({y, std::uint32_t(j), std::uint32_t(k)});
          }
        }
        return images;
      }));
}

}  // namespace blastgran::pack
