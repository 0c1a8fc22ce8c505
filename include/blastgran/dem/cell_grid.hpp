#pragma once
// Uniform cell grid with counting-sort binning (as Cabana's LinkedCellList): points are
// sorted by cell so that every cell is a contiguous range of `order`.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

namespace blastgran::dem {

template <int D>
class CellGrid {
 public:
  /// Bins `points` into cubic cells of edge >= `min_cell_m` covering their bounding box.
  /// The cell count is capped (`max_cells`) by growing the cells, so sparse scenes stay cheap.
  void build(std::span<const Vec<D>> points, double min_cell_m, std::size_t max_cells = 1u << 24) {
    require(min_cell_m > 0.0 && std::isfinite(min_cell_m), "cell size {} m must be positive", min_cell_m);
    lo_ = Vec<D>::Constant(std::numeric_limits<double>::infinity());
    Vec<D> hi = -lo_;
    for (const auto& x : points) {
      lo_ = lo_.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    if (points.empty()) lo_ = hi = Vec<D>::Zero();
    require((hi - lo_).allFinite(),
            "cell grid: the points' bounding box is not finite (a NaN or Inf position)");
    // Cells per axis are counted in double, so that a box of 1e200 m (a corrupt state) cannot
    // overflow the integer conversion; the loop grows the cells until their count fits.
    double cell = min_cell_m;
    for (;;) {
      double total = 1.0;
      for (int d = 0; d < D; ++d) total *= std::floor((hi[d] - lo_[d]) / cell) + 1.0;
      if (total <= double(max_cells)) break;
      cell *= 1.26;
    }
    for (int d = 0; d < D; ++d)
      dims_[d] = std::max<std::int64_t>(1, std::int64_t((hi[d] - lo_[d]) / cell) + 1);
    cell_ = cell;
    inv_cell_ = 1.0 / cell;
    std::size_t total = 1;
    for (int d = 0; d < D; ++d) total *= std::size_t(dims_[d]);
    start_.assign(total + 1, 0);
    cell_of_.resize(points.size());
    for (std::size_t p = 0; p < points.size(); ++p) {
      cell_of_[p] = cell_index(points[p]);
      ++start_[cell_of_[p] + 1];
    }
    for (std::size_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
    order_.resize(points.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t p = 0; p < points.size(); ++p) order_[fill[cell_of_[p]]++] = std::uint32_t(p);
  }

  std::array<std::int64_t, D> coords(const Vec<D>& x) const {
    std::array<std::int64_t, D> c{};
    for (int d = 0; d < D; ++d) {
      // Clamped before the conversion: a point far outside the box (or NaN) must not overflow it.
      const double v = (x[d] - lo_[d]) * inv_cell_;
      c[d] = v > 0.0 ? (v < double(dims_[d] - 1) ? std::int64_t(v) : dims_[d] - 1) : 0;
    }
    return c;
  }
  std::uint32_t cell_index(const Vec<D>& x) const { return flatten(coords(x)); }
  std::uint32_t flatten(const std::array<std::int64_t, D>& c) const {
    std::int64_t index = c[D - 1];
    for (int d = D - 2; d >= 0; --d) index = index * dims_[d] + c[d];
    return std::uint32_t(index);
  }

  /// Calls visit(point_index) for every point in the 3^D cells around x.
  template <class Visit>
  void for_each_near(const Vec<D>& x, Visit&& visit) const {
    const auto c = coords(x);
    std::array<std::int64_t, D> lo, hi;
    for (int d = 0; d < D; ++d) {
      lo[d] = std::max<std::int64_t>(0, c[d] - 1);
      hi[d] = std::min<std::int64_t>(dims_[d] - 1, c[d] + 1);
    }
    if constexpr (D == 2) {
      for (std::int64_t cy = lo[1]; cy <= hi[1]; ++cy) {
        const auto first = flatten({lo[0], cy}), last = flatten({hi[0], cy});
        for (std::uint32_t k = start_[first]; k < start_[last + 1]; ++k) visit(order_[k]);
      }
    } else {
      for (std::int64_t cz = lo[2]; cz <= hi[2]; ++cz)
        for (std::int64_t cy = lo[1]; cy <= hi[1]; ++cy) {
          const auto first = flatten({lo[0], cy, cz}), last = flatten({hi[0], cy, cz});
          for (std::uint32_t k = start_[first]; k < start_[last + 1]; ++k) visit(order_[k]);
        }
    }
  }

  /// Point indices sorted by cell (row-major, x fastest).
  std::span<const std::uint32_t> order() const { return order_; }
  std::span<const std::uint32_t> cell_of() const { return cell_of_; }
  double cell_size() const { return cell_; }
  std::size_t bytes() const {
    return (start_.capacity() + order_.capacity() + cell_of_.capacity()) * sizeof(std::uint32_t);
  }
  std::size_t cells() const { return start_.size() - 1; }

 private:
  Vec<D> lo_ = Vec<D>::Zero();
  double cell_ = 1.0, inv_cell_ = 1.0;
  std::array<std::int64_t, D> dims_{};
  std::vector<std::uint32_t> start_, order_, cell_of_;
};

}  // namespace blastgran::dem
