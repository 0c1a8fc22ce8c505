#pragma once
// A uniform cell grid for neighbour search (counting sort of point indices by cell), and the
// symmetry images ("ghosts") of grains near the boundaries of a reduced domain. The packer, its
// overlap check and the diagnostics all find neighbours the same way.
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace blastgran::pack {

template <int D>
class CellGrid {
 public:
  /// Sorts `points` into cubic cells of edge >= `cell_size_m` covering their bounding box.
  /// The cell count is capped at about 4 per point (large cells only cost extra distance tests).
  void build(std::span<const Vec<D>> points, double cell_size_m) {
    lo_ = Vec<D>::Constant(std::numeric_limits<double>::infinity());
    Vec<D> hi = -lo_;
    for (const auto& p : points) {
      lo_ = lo_.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (points.empty()) lo_ = hi = Vec<D>::Zero();
    cell_ = cell_size_m;
    const double max_cells = 4.0 * double(points.size()) + 64.0;
    while (true) {
      double total = 1.0;
      for (int d = 0; d < D; ++d) {
        dims_[d] = std::max(1, int(std::floor((hi[d] - lo_[d]) / cell_)) + 1);
        total *= dims_[d];
      }
      if (total <= max_cells) break;
      cell_ *= 1.25;
    }
    std::size_t cells = 1;
    for (int d = 0; d < D; ++d) cells *= std::size_t(dims_[d]);
    start_.assign(cells + 1, 0);
    cell_of_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      cell_of_[i] = cell_index(points[i]);
      ++start_[cell_of_[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    items_.resize(points.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) items_[fill[cell_of_[i]]++] = std::uint32_t(i);
  }

  /// Calls f(index) for every point in the 3^D cells around x (a superset of those within
  /// one cell size of x), in a fixed order.
  template <class F>
  void for_each_near(const Vec<D>& x, F&& f) const {
    std::array<int, D> c;
    for (int d = 0; d < D; ++d) c[d] = coordinate(x, d);
    if constexpr (D == 2) {
      for (int i = std::max(0, c[0] - 1); i <= std::min(dims_[0] - 1, c[0] + 1); ++i)
        for (int j = std::max(0, c[1] - 1); j <= std::min(dims_[1] - 1, c[1] + 1); ++j)
          visit(std::size_t(i) * dims_[1] + j, f);
    } else {
      for (int i = std::max(0, c[0] - 1); i <= std::min(dims_[0] - 1, c[0] + 1); ++i)
        for (int j = std::max(0, c[1] - 1); j <= std::min(dims_[1] - 1, c[1] + 1); ++j)
          for (int k = std::max(0, c[2] - 1); k <= std::min(dims_[2] - 1, c[2] + 1); ++k)
            visit((std::size_t(i) * dims_[1] + j) * dims_[2] + k, f);
    }
  }

  /// Point indices in cell order (a locality-preserving ordering of the points).
  std::span<const std::uint32_t> cell_order() const { return items_; }
  double cell_size() const { return cell_; }

 private:
  int coordinate(const Vec<D>& x, int d) const {
    return std::clamp(int(std::floor((x[d] - lo_[d]) / cell_)), 0, dims_[d] - 1);
  }
  std::size_t cell_index(const Vec<D>& x) const {
    std::size_t index = 0;
    for (int d = 0; d < D; ++d) index = index * std::size_t(dims_[d]) + std::size_t(coordinate(x, d));
    return index;
  }
  template <class F>
  void visit(std::size_t cell, F& f) const {
    for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) f(items_[k]);
  }

  Vec<D> lo_ = Vec<D>::Zero();
  double cell_ = 1.0;
  std::array<int, D> dims_{};
  std::vector<std::uint32_t> start_, items_;
  std::vector<std::size_t> cell_of_;
};

/// An image of grain `source` under symmetry transform `transform` (>= 1).
template <int D>
struct ImagePoint {
  Vec<D> position;  // m
  std::uint32_t source;
  std::uint32_t transform;
};

/// Images of the grains that land within `reach_m` of the reduced domain: the only ones a grain
/// inside can touch when reach >= the largest contact distance.
template <int D>
std::vector<ImagePoint<D>> symmetry_images(const dem::Symmetry<D>& symmetry,
                                           std::span<const Vec<D>> positions, double reach_m) {
  std::vector<ImagePoint<D>> images;
  const auto& table = symmetry.transforms();
  for (std::size_t j = 0; j < positions.size(); ++j) {
    // A grain deeper inside than the reach has no relevant image under any transform that maps
    // the domain to a disjoint copy, which is every transform here.
    if (symmetry.depth_inside(positions[j]) > reach_m) continue;
    for (std::size_t k = 1; k < table.size(); ++k) {
      const Vec<D> y = table[k].apply(positions[j]);
      if (symmetry.near_domain(y, reach_m)) images.push_back({y, std::uint32_t(j), std::uint32_t(k)});
    }
  }
  return images;
}

}  // namespace blastgran::pack
