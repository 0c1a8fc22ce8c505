// Cost of the diagnostics on paper-sized inputs: Love-Weber stress and band averages for a
// C-12-50-0.84 ring (26 000 discs, ~2 contacts per disc as pairs), and wave tracking on a
// 35-band x 500-sample space-time field (a t~ = 5 run sampled every 0.01 tau).
#include <blastgran/core/rng.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/diag/radial_bands.hpp>
#include <blastgran/diag/wave_tracking.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using namespace blastgran;

struct Ring {
  std::vector<Vec<2>> x, v;
  std::vector<double> r, m;
  std::vector<diag::Contact<2>> contacts;
};

Ring make_ring(std::size_t n) {
  Ring ring;
  Rng rng(3);
  for (std::size_t i = 0; i < n; ++i) {
    const double R = std::sqrt(rng.uniform(0.012 * 0.012, 0.050 * 0.050));  // uniform in area, m
    const double a = rng.uniform(0.0, 2.0 * std::numbers::pi);
    ring.x.emplace_back(R * std::cos(a), R * std::sin(a));
    ring.v.emplace_back(rng.normal(0.0, 50.0), rng.normal(0.0, 50.0));
    ring.r.push_back(rng.uniform(200e-6, 400e-6));
    ring.m.push_back(dem::grain_mass<2>(ring.r.back(), 2700.0));
  }
  for (std::size_t c = 0; c < 2 * n; ++c) {  // synthetic contact list: pairs of random grains
    const auto i = static_cast<std::int64_t>(rng.next() % n), j = static_cast<std::int64_t>(rng.next() % n);
    const Vec<2> xc = 0.5 * (ring.x[i] + ring.x[j]);
    ring.contacts.push_back(
        diag::Contact<2>::pair(i, j, ring.x[i], ring.x[j], xc, Vec<2>(rng.normal(), rng.normal())));
  }
  return ring;
}

void BM_ParticlePressures(benchmark::State& state) {
  const auto ring = make_ring(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(diag::particle_pressures<2>(ring.contacts, ring.r));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ParticlePressures)->Arg(26000);

void BM_BandAverages(benchmark::State& state) {
  const auto ring = make_ring(static_cast<std::size_t>(state.range(0)));
  const std::vector<double> pressure(ring.r.size(), 1e6);
  const auto bands = diag::RadialBands::paper(0.012, 0.050, 550e-6);
  for (auto _ : state)
    benchmark::DoNotOptimize(diag::band_averages<2>({ring.x, ring.v, ring.r, ring.m, pressure}, bands));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_BandAverages)->Arg(26000);

void BM_TrackWaves(benchmark::State& state) {
  const std::size_t bands = 35, samples = 500;
  std::vector<double> r;
  for (std::size_t k = 0; k < bands; ++k) r.push_back((k + 0.5) / bands);
  diag::SpaceTimeField field(model::ScaledCoordinates::from_geometry(0.012, 0.050), r);
  Rng rng(5);
  for (std::size_t it = 0; it < samples; ++it) {
    const double t = 0.01 * double(it);
    std::vector<double> P(bands), zero(bands, 0.0);
    for (std::size_t k = 0; k < bands; ++k) {
      const double t_bw = 0.5 + 2.0 * r[k], t_rw = 2.5 + (1.0 - r[k]) / 0.6;  // planted BW and RW
      P[k] = (t > t_bw && t < t_rw ? 1e8 * (0.4 + 0.6 * std::exp(-(t - t_bw) / 0.2)) : 0.0) *
             (1 + 0.03 * rng.normal());
    }
    field.append_scaled(t, P, zero, zero, zero, 0.0, 1.0);
  }
  for (auto _ : state) benchmark::DoNotOptimize(diag::track_waves(field));
}
BENCHMARK(BM_TrackWaves);

}  // namespace
