#pragma once
// Small scenes shared by the DEM tests.
#include <blastgran/core/rng.hpp>
#include <blastgran/dem/engine.hpp>

#include <cmath>

namespace blastgran::test {

/// A jittered square/cubic lattice of grains in [0, n*spacing)^D whose neighbours overlap
/// slightly, with random velocities: a dense, jammed, agitated assembly.
template <int D>
dem::ParticleSet<D> dense_lattice(int n_per_side, double radius_m, double spacing_factor, double speed_m_s,
                                  std::uint64_t seed, double size_spread = 0.1, double jitter = 0.02) {
  Rng rng(seed);
  dem::ParticleSet<D> p;
  const double spacing = 2.0 * radius_m * spacing_factor;
  const int total = D == 2 ? n_per_side * n_per_side : n_per_side * n_per_side * n_per_side;
  for (int k = 0; k < total; ++k) {
    Vec<D> x, v;
    int c = k;
    for (int d = 0; d < D; ++d) {
      x[d] = (double(c % n_per_side) + 0.5) * spacing + rng.uniform(-jitter, jitter) * spacing;
      c /= n_per_side;
      v[d] = rng.uniform(-speed_m_s, speed_m_s);
    }
    const double r = radius_m * (1.0 + rng.uniform(-size_spread, size_spread));
    p.add(x, v, r, dem::grain_mass<D>(r, 2700.0));
  }
  return p;
}

template <int D>
dem::LinearSpringDashpot<D> paper_law(double xi = 0.2, double mu = 0.7) {
  dem::LinearContactParams params;  // Y = 78 GPa, G = 32.5 GPa (paper, section 2)
  params.damping_ratio = xi;
  params.friction = mu;
  return dem::LinearSpringDashpot<D>(params);
}

}  // namespace blastgran::test
