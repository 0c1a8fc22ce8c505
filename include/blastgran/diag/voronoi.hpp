#pragma once
// Local volume fraction per grain: grain area (2D) or volume (3D) over that of its Voronoi
// cell (paper Sec. 3, Fig. 3 insets).
//  * 2D: the exact Voronoi diagram of the grain centres from Boost.Polygon (header-only,
//    robust integer-input sweepline). Centres are quantised to a grid of extent/2^30 (about
//    0.1 um for a 0.1 m ring, 2e-4 of a grain), which moves cell areas by less than 1e-6.
//  * 3D: a voxel estimate of the same tessellation: a regular grid of sample points (spacing
//    d_min / resolution) is assigned to the nearest centre, and a cell's volume is its count
//    times the voxel volume. It converges to the exact cells as O(h/d) per cell (a sum over
//    all cells is exact to the voxel count of the domain), needs no compiled dependency, and the
//    tests bound its error against exact lattice cells. voro++ (Debian libvoro++-dev) would be
//    the exact alternative; it needs a link line in CMake, so it is left as an option for the lead.
// Boundaries: walls are handled by mirror "ghost" sites reflected across each wall (radially
// across the curved walls of a ring), so a cell ends at the wall instead of running to
// infinity; symmetry boundaries by the images of the sites under the symmetry transforms, so a
// reduced domain gives the cells of the full body (in 3D the samples owned by an image of grain j
// are credited to j: they are the part of j's cell beyond the symmetry boundary).
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/pack/domain.hpp>
#include <blastgran/pack/symmetry_images.hpp>

#include <boost/polygon/voronoi.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <vector>

namespace blastgran::diag {

namespace detail {

/// Grain centres plus ghost sites: reflections across walls within `reach`, then the symmetry
/// images of all of those within `reach` of the reduced domain. The first n entries are the
/// grains; `source` names the grain a site is an image of (-1 for a wall reflection and its images).
template <int D>
struct Sites {
  std::vector<Vec<D>> position;
  std::vector<std::int64_t> source;
};

template <int D>
Sites<D> sites_with_ghosts(const pack::Domain<D>& domain, std::span<const Vec<D>> positions, double reach) {
  Sites<D> sites;
  sites.position.assign(positions.begin(), positions.end());
  for (std::size_t i = 0; i < positions.size(); ++i) sites.source.push_back(std::int64_t(i));
  for (const auto& x : positions) {
    domain.for_each_wall(x, [&](double distance, const Vec<D>& inward) {
      if (distance >= reach) return;
      sites.position.push_back(x - 2.0 * distance * inward);  // mirror across the (tangent) wall
      sites.source.push_back(-1);
    });
  }
  const auto images = pack::symmetry_images(domain.symmetry(), std::span<const Vec<D>>(sites.position), reach);
  for (const auto& image : images) {
    sites.position.push_back(image.position);
    sites.source.push_back(sites.source[image.source]);
  }
  return sites;
}

}  // namespace detail

/// Voronoi cell area of every grain [m^2] (2D); NaN for a cell that is not closed (cannot
/// happen for grains inside a walled or symmetric domain).
inline std::vector<double> voronoi_cell_areas(const pack::Domain<2>& domain, std::span<const Vec<2>> positions,
                                              double reach_m) {
  namespace bp = boost::polygon;
  const auto sites = detail::sites_with_ghosts<2>(domain, positions, reach_m).position;
  Vec<2> lo = Vec<2>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& s : sites) {
    lo = lo.cwiseMin(s);
    hi = hi.cwiseMax(s);
  }
  const double quantum = std::max((hi - lo).maxCoeff(), 1e-300) / double(1 << 30);  // m per integer unit
  std::vector<bp::point_data<std::int32_t>> points;
  points.reserve(sites.size());
  for (const auto& s : sites)
    points.emplace_back(std::int32_t(std::llround((s[0] - lo[0]) / quantum)),
                        std::int32_t(std::llround((s[1] - lo[1]) / quantum)));
  bp::voronoi_diagram<double> diagram;
  bp::construct_voronoi(points.begin(), points.end(), &diagram);
  std::vector<double> area(positions.size(), std::numeric_limits<double>::quiet_NaN());
  for (const auto& cell : diagram.cells()) {
    const std::size_t site = cell.source_index();
    if (site >= positions.size()) continue;
    const auto* edge = cell.incident_edge();
    double twice_area = 0.0;
    bool closed = true;
    do {
      if (edge->is_infinite()) {
        closed = false;
        break;
      }
      const auto* a = edge->vertex0();
      const auto* b = edge->vertex1();
      twice_area += a->x() * b->y() - b->x() * a->y();  // shoelace, in integer units
      edge = edge->next();
    } while (edge != cell.incident_edge());
    if (closed) area[site] = 0.5 * std::abs(twice_area) * quantum * quantum;
  }
  return area;
}

/// Voronoi cell volume of every grain [m^3] (3D), voxel estimate with spacing h [m].
inline std::vector<double> voronoi_cell_volumes(const pack::Domain<3>& domain, std::span<const Vec<3>> positions,
                                                std::span<const double> radius, double reach_m, double h_m) {
  const auto [sites, source] = detail::sites_with_ghosts<3>(domain, positions, reach_m);
  // Cells of 3 r_max: the 3^3 stencil around a sample holds every site within 3 r_max of it,
  // and in a packing the nearest centre is closer than that (no hole is wider than a grain);
  // a sample whose nearest find is farther falls back to a full search.
  double r_max = 0.0;
  for (double r : radius) r_max = std::max(r_max, r);
  const double guaranteed = 3.0 * r_max;
  dem::CellGrid<3> grid;
  pack::build_grid<3>(grid, sites, guaranteed);
  Vec<3> lo = Vec<3>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& x : positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  lo.array() -= reach_m / 2.0;
  hi.array() += reach_m / 2.0;
  std::vector<double> count(positions.size(), 0.0);
  // The sample lattice is offset by an irrational fraction of h so no sample sits on a face of
  // a lattice packing's cells (ties would be broken by index order, biasing the test cells).
  const double offset = (std::numbers::sqrt2 - 1.0) * h_m;
  const int nx = int((hi[0] - lo[0]) / h_m) + 1, ny = int((hi[1] - lo[1]) / h_m) + 1,
            nz = int((hi[2] - lo[2]) / h_m) + 1;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Vec<3> p = lo + Vec<3>(i * h_m + offset, j * h_m + offset * 0.5, k * h_m + offset * 0.25);
        if (!domain.contains_point(p)) continue;
        double best = std::numeric_limits<double>::infinity();
        std::size_t owner = 0;
        grid.for_each_near(p, [&](std::uint32_t s) {
          const double d2 = (sites[s] - p).squaredNorm();
          if (d2 < best) {
            best = d2;
            owner = s;
          }
        });
        if (best > guaranteed * guaranteed)
          for (std::size_t s = 0; s < sites.size(); ++s)
            if ((sites[s] - p).squaredNorm() < best) {
              best = (sites[s] - p).squaredNorm();
              owner = s;
            }
        // A sample owned by the image of grain j lies in the part of j's full-body cell that
        // crosses a symmetry boundary: credit j (for a wall reflection, nobody).
        if (best < std::numeric_limits<double>::infinity() && source[owner] >= 0) count[source[owner]] += 1.0;
      }
  for (auto& c : count) c *= h_m * h_m * h_m;
  return count;
}

/// Local volume fraction phi_i = grain volume / Voronoi cell volume.
/// `resolution` (3D only): sample spacing d_min / resolution.
template <int D>
std::vector<double> local_volume_fraction(const pack::Domain<D>& domain, std::span<const Vec<D>> positions,
                                          std::span<const double> radius, int resolution = 12) {
  double r_max = 0.0, r_min = std::numeric_limits<double>::infinity();
  for (double r : radius) {
    r_max = std::max(r_max, r);
    r_min = std::min(r_min, r);
  }
  const double reach = 8.0 * r_max;  // a Voronoi cell of a dense packing spans about 2 diameters
  std::vector<double> cell;
  if constexpr (D == 2)
    cell = voronoi_cell_areas(domain, positions, reach);
  else
    cell = voronoi_cell_volumes(domain, positions, radius, reach, 2.0 * r_min / resolution);
  std::vector<double> phi(positions.size());
  for (std::size_t i = 0; i < phi.size(); ++i) phi[i] = dem::grain_volume<D>(radius[i]) / cell[i];
  return phi;
}

}  // namespace blastgran::diag
