#pragma once
// Structure of a packing (paper Fig. 3): radial profile of the packing fraction, the size
// distribution f(d) and P(d) of the grains against the target, and bond-orientational order
// (psi_6 in 2D, Steinhardt Q_6 in 3D) to show the packing did not crystallise.
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/pack/domain.hpp>
#include <blastgran/pack/size_distribution.hpp>
#include <blastgran/pack/symmetry_images.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <span>
#include <vector>

namespace blastgran::diag {

struct RadialProfile {
  std::vector<double> r_m;    // bin centres [m]
  std::vector<double> phi;    // packing fraction in the bin
  std::vector<double> count;  // grains whose centre lies in the bin
};

/// Packing fraction in shells of width `bin_m` of the domain's radial coordinate, from r0_m to
/// r1_m. Each grain's volume is spread over the bins it spans by slicing it into `slices`
/// parallel layers along the radial direction (exact as slices -> infinity for flat bins; the
/// curvature of a ring bin over one grain, d/R < 5 %, is neglected). The bin volume is that of
/// the reduced domain (full shell volume / copies).
template <int D>
RadialProfile radial_profile(const pack::Domain<D>& domain, std::span<const Vec<D>> positions,
                             std::span<const double> radius, double r0_m, double r1_m, double bin_m,
                             int slices = 16) {
  const int bins = std::max(1, int(std::floor((r1_m - r0_m) / bin_m + 1e-9)));
  RadialProfile p;
  p.phi.assign(bins, 0.0);
  p.count.assign(bins, 0.0);
  for (int b = 0; b < bins; ++b) p.r_m.push_back(r0_m + (b + 0.5) * bin_m);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double rho = domain.radial_coordinate(positions[i]);
    const double r = radius[i];
    const int centre_bin = int(std::floor((rho - r0_m) / bin_m));
    if (centre_bin >= 0 && centre_bin < bins) p.count[centre_bin] += 1.0;
    // Slice the grain into layers of thickness 2r/slices; layer volume from the cross-section.
    for (int s = 0; s < slices; ++s) {
      const double t = -r + (s + 0.5) * 2.0 * r / slices;  // layer centre offset [m]
      const double half_chord2 = std::max(0.0, r * r - t * t);
      const double layer =
          (D == 2 ? 2.0 * std::sqrt(half_chord2) : std::numbers::pi * half_chord2) * 2.0 * r / slices;
      const int b = int(std::floor((rho + t - r0_m) / bin_m));
      if (b >= 0 && b < bins) p.phi[b] += layer;
    }
  }
  for (int b = 0; b < bins; ++b) {
    const double a = r0_m + b * bin_m, c = a + bin_m;
    double volume = 0.0;
    if (domain.shape() == pack::Domain<D>::Shape::annulus)
      volume = (D == 2 ? std::numbers::pi * (c * c - a * a)
                       : 4.0 / 3.0 * std::numbers::pi * (c * c * c - a * a * a)) /
               domain.copies();
    else if (domain.shape() == pack::Domain<D>::Shape::cylinder)
      volume = std::numbers::pi * (c * c - a * a) * domain.height();
    else
      volume = bin_m * (domain.hi() - domain.lo()).prod() / (domain.hi()[0] - domain.lo()[0]);
    p.phi[b] /= volume;
  }
  return p;
}

struct SizeHistogram {
  std::vector<double> d_m;       // bin centres [m]
  std::vector<double> f;         // sampled density [1/m]
  std::vector<double> f_target;  // target density at the bin centre [1/m]
  std::vector<double> P;         // sampled cumulative fraction at the bin's upper edge
  std::vector<double> P_target;  // target CDF there
  double ks_statistic = 0.0;     // sup |P_sampled - P_target| over the grains
};

/// f(d) and P(d) of the grain diameters against the target distribution.
inline SizeHistogram size_histogram(std::span<const double> radius, const pack::SizeDistribution& target,
                                    int bins = 40) {
  std::vector<double> d;
  for (double r : radius) d.push_back(2.0 * r);
  std::sort(d.begin(), d.end());
  SizeHistogram h;
  const double lo = target.d_min(), hi = target.d_max() > lo ? target.d_max() : lo * 1.01;
  const double width = (hi - lo) / bins;
  std::vector<double> counts(bins, 0.0);
  for (double x : d) counts[std::clamp(int((x - lo) / width), 0, bins - 1)] += 1.0;
  double cumulative = 0.0;
  const double n = double(d.size());
  for (int b = 0; b < bins; ++b) {
    const double centre = lo + (b + 0.5) * width;
    cumulative += counts[b];
    h.d_m.push_back(centre);
    h.f.push_back(counts[b] / (n * width));
    h.f_target.push_back(target.pdf(centre));
    h.P.push_back(cumulative / n);
    h.P_target.push_back(target.cdf(lo + (b + 1) * width));
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double F = target.cdf(d[i]);
    h.ks_statistic = std::max({h.ks_statistic, std::abs(double(i + 1) / n - F), std::abs(F - double(i) / n)});
  }
  return h;
}

struct OrderParameter {
  std::vector<double> local;  // |psi_6| (2D) or q_6 (3D) per grain; NaN without neighbours
  double mean_local = 0.0;    // mean of the local values (1 for a perfect crystal)
  double global = 0.0;        // |<psi_6>| (2D) or Q_6 (3D) over all bonds (crystal: 1 / 0.5745)
};

/// Bond-orientational order with neighbours closer than `cutoff` x (r_i + r_j) (1.2 takes the
/// first shell of a dense packing). Symmetry images count as neighbours. 2D: psi_6 =
/// (1/n) sum exp(6 i theta_ij). 3D: Steinhardt et al., PRB 28, 784 (1983): q_6m(i) = (1/n)
/// sum Y_6m(r_ij), q_6 = sqrt(4 pi / 13 sum_m |q_6m|^2), Q_6 from the bond-averaged Q_6m.
template <int D>
OrderParameter bond_order(const pack::Domain<D>& domain, std::span<const Vec<D>> positions,
                          std::span<const double> radius, double cutoff = 1.2) {
  double r_max = 0.0;
  for (double r : radius) r_max = std::max(r_max, r);
  const double reach = 2.0 * cutoff * r_max;
  const auto images = pack::symmetry_images(domain.symmetry(), positions, reach);
  std::vector<Vec<D>> points(positions.begin(), positions.end());
  std::vector<std::size_t> source(positions.size());
  for (std::size_t i = 0; i < source.size(); ++i) source[i] = i;
  for (const auto& image : images) {
    points.push_back(image.position);
    source.push_back(image.source);
  }
  dem::CellGrid<D> grid;
  pack::build_grid<D>(grid, points, reach);
  constexpr int modes = D == 2 ? 1 : 7;  // 2D: psi_6; 3D: m = 0..6 (m < 0 follow by symmetry)
  std::vector<std::complex<double>> total(modes, 0.0);
  double bonds = 0.0;
  OrderParameter order;
  order.local.assign(positions.size(), std::numeric_limits<double>::quiet_NaN());
  double sum_local = 0.0, counted = 0.0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    std::vector<std::complex<double>> q(modes, 0.0);
    int n = 0;
    grid.for_each_near(positions[i], [&](std::uint32_t p) {
      if (p == i) return;
      const Vec<D> bond = points[p] - positions[i];
      const double length = bond.norm();
      if (length == 0.0 || length > cutoff * (radius[i] + radius[source[p]])) return;
      ++n;
      if constexpr (D == 2) {
        q[0] += std::polar(1.0, 6.0 * std::atan2(bond[1], bond[0]));
      } else {
        const double theta = std::acos(std::clamp(bond[2] / length, -1.0, 1.0));
        const double phi = std::atan2(bond[1], bond[0]);
        for (int m = 0; m <= 6; ++m) q[m] += std::sph_legendre(6, m, theta) * std::polar(1.0, m * phi);
      }
    });
    if (n == 0) continue;
    for (int m = 0; m < modes; ++m) total[m] += q[m];
    bonds += n;
    double value;
    if constexpr (D == 2)
      value = std::abs(q[0]) / n;
    else {
      double s = std::norm(q[0]);
      for (int m = 1; m <= 6; ++m) s += 2.0 * std::norm(q[m]);
      value = std::sqrt(4.0 * std::numbers::pi / 13.0 * s) / n;
    }
    order.local[i] = value;
    sum_local += value;
    counted += 1.0;
  }
  order.mean_local = counted > 0 ? sum_local / counted : 0.0;
  if (bonds > 0) {
    if constexpr (D == 2)
      order.global = std::abs(total[0]) / bonds;
    else {
      double s = std::norm(total[0]);
      for (int m = 1; m <= 6; ++m) s += 2.0 * std::norm(total[m]);
      order.global = std::sqrt(4.0 * std::numbers::pi / 13.0 * s) / bonds;
    }
  }
  return order;
}

}  // namespace blastgran::diag
