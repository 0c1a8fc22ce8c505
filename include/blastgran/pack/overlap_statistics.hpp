#pragma once
// What a packing with residual overlaps (PackingRoute::overlap) leaves behind: how many grains
// touch, how deep (overlap delta over the pair's mean diameter r_i + r_j), the fraction of space
// the grains really fill (the nominal fraction counts every overlapped lens twice), and the
// contact stress the overlaps store with the scene's contact law (Love-Weber, Eq. 30).
//
// Contacts are those the DEM engine will see: every real pair once, every grain with every
// symmetry image (each side of an image pair carries its own half, as in the engine), and every
// wall. The normal force is k delta, k the secant stiffness of the scene's normal law
// (dem::contact::ElasticNormal: k_n of HookeNormal, 3D: 4 Y r_i r_j / (r_i + r_j), for the
// linear spring); a wall contact is a grain against a rigid wall, k_n = 2 Y d_i (the grain's own
// spring). The branch vector runs from the centre to the middle of the overlap.
#include <blastgran/dem/contact/normal_elastic.hpp>
#include <blastgran/dem/wall.hpp>
#include <blastgran/diag/contact.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/pack/domain.hpp>
#include <blastgran/pack/symmetry_images.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <vector>

namespace blastgran::pack {

struct OverlapStatistics {
  std::size_t contacts = 0;         // touching pairs (an image pair counts once per side, as 1/2)
  double contacts_per_grain = 0.0;  // 2 contacts / grains (coordination number z)
  double mean_overlap_d = 0.0;      // mean delta / (r_i + r_j) over the touching pairs
  double max_overlap_d = 0.0;       // largest delta / (r_i + r_j) (walls: delta / d_i)
  double phi_nominal = 0.0;         // sum of grain volumes / domain volume
  double phi_union = 0.0;           // ... minus the overlapped lenses (3D; pairwise, exact without triples)
  double mean_pressure_Pa = 0.0;    // grain-volume weighted Love-Weber pressure of the grains (phase average)
  double max_grain_pressure_Pa = 0.0;
};

/// Volume of the lens two spheres of radii a, b at centre distance s share (0 if apart) [m^3].
inline double sphere_lens_volume(double a, double b, double s) {
  const double h = a + b - s;
  if (h <= 0.0) return 0.0;
  if (s <= std::abs(a - b)) return 4.0 / 3.0 * std::numbers::pi * std::pow(std::min(a, b), 3);
  return std::numbers::pi * h * h * (s * s + 2.0 * s * (a + b) - 3.0 * (a - b) * (a - b)) / (12.0 * s);
}

/// Overlap area of two discs (2D lens) [m^2].
inline double disc_lens_area(double a, double b, double s) {
  if (a + b <= s) return 0.0;
  if (s <= std::abs(a - b)) return std::numbers::pi * std::pow(std::min(a, b), 2);
  const double ca = std::clamp((s * s + a * a - b * b) / (2.0 * s * a), -1.0, 1.0);
  const double cb = std::clamp((s * s + b * b - a * a) / (2.0 * s * b), -1.0, 1.0);
  const double k = std::sqrt(std::max(0.0, (-s + a + b) * (s + a - b) * (s - a + b) * (s + a + b)));
  return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * k;
}

template <int D>
OverlapStatistics overlap_statistics(const Domain<D>& domain, std::span<const Vec<D>> positions,
                                     std::span<const double> radius, const dem::LinearContactParams& law) {
  OverlapStatistics out;
  const std::size_t n = positions.size();
  if (n == 0) return out;
  double r_max = 0.0, volume = 0.0;
  for (double r : radius) {
    r_max = std::max(r_max, r);
    volume += dem::grain_volume<D>(r);
  }
  const double reach = 2.0 * r_max;
  const auto images = symmetry_images(domain.symmetry(), positions, reach);
  std::vector<Vec<D>> points(positions.begin(), positions.end());
  for (const auto& image : images) points.push_back(image.position);
  dem::CellGrid<D> grid;
  build_grid<D>(grid, points, reach);
  const auto lens = [](double a, double b, double s) {
    if constexpr (D == 3)
      return sphere_lens_volume(a, b, s);
    else
      return disc_lens_area(a, b, s);
  };
  std::vector<diag::Contact<D>> contacts;
  double overlap_sum = 0.0, pairs = 0.0, lenses = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<D>& xi = positions[i];
    domain.for_each_wall(xi, [&](double distance, const Vec<D>& inward) {
      const double delta = radius[i] - distance;
      if (delta <= 0.0) return;
      // A rigid wall: the grain's own spring, 2 Y d_i (3D) or 2 Y per depth (2D), for Yd; half for YR.
      const double k_n = 4.0 * law.youngs_modulus * radius[i];
      const double k =
          (D == 3 ? k_n : 2.0 * law.youngs_modulus) *
          (law.modulus_convention == dem::LinearContactParams::ModulusConvention::YR ? 0.5 : 1.0);
      out.max_overlap_d = std::max(out.max_overlap_d, delta / (2.0 * radius[i]));
      const double k_secant =
          dem::contact::ElasticNormal::secant(law, k, delta, radius[i], dem::Wall<D>::radius_m);
      contacts.push_back(diag::Contact<D>::boundary(
          std::int64_t(i), xi, xi - (distance + 0.5 * delta) * inward, k_secant * delta * inward));
    });
    grid.for_each_near(xi, [&](std::uint32_t p) {
      if (p < n && p <= i) return;  // each real pair once; an image pair from each side
      const std::size_t j = p < n ? p : images[p - n].source;
      const Vec<D> d = points[p] - xi;
      const double s = d.norm(), delta = radius[i] + radius[j] - s;
      if (delta <= 0.0) return;
      const double share = p < n ? 1.0 : 0.5;  // an image pair is met twice
      const Vec<D> normal = d / s;
      const double k_n = dem::contact::ElasticNormal::secant(
          law, dem::contact::HookeNormal::stiffness<D>(law, radius[i], radius[j]), delta, radius[i],
          radius[j]);
      const Vec<D> x_c = xi + (radius[i] - 0.5 * delta) * normal;
      const Vec<D> force_on_i = -k_n * delta * normal;
      if (p < n)
        contacts.push_back(
            diag::Contact<D>::pair(std::int64_t(i), std::int64_t(j), xi, points[p], x_c, force_on_i));
      else
        contacts.push_back(diag::Contact<D>::boundary(std::int64_t(i), xi, x_c, force_on_i));
      pairs += share;
      overlap_sum += share * delta / (radius[i] + radius[j]);
      lenses += share * lens(radius[i], radius[j], s);
      out.max_overlap_d = std::max(out.max_overlap_d, delta / (radius[i] + radius[j]));
    });
  }
  out.contacts = std::size_t(std::llround(pairs));
  out.contacts_per_grain = 2.0 * pairs / double(n);
  out.mean_overlap_d = pairs > 0.0 ? overlap_sum / pairs : 0.0;
  out.phi_nominal = volume / domain.volume();
  out.phi_union = (volume - lenses) / domain.volume();
  const auto pressure = diag::particle_pressures<D>(contacts, radius);
  double weighted = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    weighted += pressure[i] * dem::grain_volume<D>(radius[i]);
    out.max_grain_pressure_Pa = std::max(out.max_grain_pressure_Pa, pressure[i]);
  }
  out.mean_pressure_Pa = weighted / volume;
  return out;
}

}  // namespace blastgran::pack
