// Packing speed and quality: radius expansion into the paper's rings and shells, scaling with
// N, and the diagnostics (Voronoi local fraction). Counters: particles, achieved phi0, relaxation
// steps and the cost per particle-step. The targets: C-12-50-0.84 (about 26 thousand
// discs) under 5 s. Run: bench_pack --benchmark_filter=... (the full-ring cases take minutes).
#include <benchmark/benchmark.h>
#include <blastgran/diag/structure.hpp>
#include <blastgran/diag/voronoi.hpp>
#include <blastgran/pack/radius_expansion.hpp>

#include <numbers>

using namespace blastgran;

namespace {

constexpr double mm = 1e-3;

template <int D>
void run(benchmark::State& state, const pack::Domain<D>& domain, double phi, int threads = 1) {
  pack::PackingOptions options;
  options.phi_target = phi;
  options.threads = threads;
  pack::Packing<D> p;
  for (auto _ : state) {
    try {
      p = pack::pack_radius_expansion<D>(domain, pack::SizeDistribution::paper(), options);
    } catch (const InputError& e) {  // e.g. 0.84 in a ring only ~15 grains thick
      state.SkipWithError(e.what());
      return;
    }
    benchmark::DoNotOptimize(p.position.data());
  }
  state.counters["particles"] = double(p.size());
  state.counters["particles_full_body"] = double(p.size()) * domain.copies();
  state.counters["phi0"] = p.phi_achieved;
  state.counters["steps"] = double(p.iterations);
  state.counters["wall_s"] = p.wall_s;
  state.counters["threads"] = threads;
  state.counters["ns_per_particle_step"] = 1e9 * p.wall_s / (double(p.size()) * double(p.iterations));
}

/// C-12-Rout sector of 22.5 deg at phi0 (arg 0: R_out in mm, arg 1: phi0 x 100).
void ring_sector(benchmark::State& state) {
  const auto domain =
      pack::Domain<2>::ring_sector(12 * mm, state.range(0) * mm, 22.5 * std::numbers::pi / 180);
  run<2>(state, domain, state.range(1) / 100.0);
}
BENCHMARK(ring_sector)
    ->ArgsProduct({{20, 30, 50, 80, 120}, {52, 69, 84}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// Full rings C-12-Rout-phi0.
void ring_full(benchmark::State& state) {
  run<2>(state, pack::Domain<2>::annulus(12 * mm, state.range(0) * mm), state.range(1) / 100.0);
}
BENCHMARK(ring_full)
    ->Args({50, 69})
    ->Args({50, 84})
    ->Args({120, 84})  // ~125 thousand discs
    ->Args({220, 84})  // C-12-220-0.84, ~530 thousand discs (issue 3: under 2 minutes)
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

/// Periodic cube of edge arg mm at phi0 = 0.64 (no walls, so the bulk random close packing of
/// the paper's sizes, ~0.64, is reachable). 38 mm holds ~400 thousand spheres (issue 3: under
/// 5 minutes).
void box_3d(benchmark::State& state) {
  const double edge = double(state.range(0)) * mm;
  run<3>(state, pack::Domain<3>::box(Vec<3>::Zero(), Vec<3>::Constant(edge), {true, true, true}), 0.64);
}
BENCHMARK(box_3d)->Arg(10)->Arg(20)->Arg(38)->Unit(benchmark::kSecond)->Iterations(1);

/// S-12-Rout shells in the 1/48 fundamental domain at phi0 = 0.60.
void shell_48(benchmark::State& state) {
  run<3>(state, pack::Domain<3>::shell_fundamental_48(12 * mm, state.range(0) * mm), 0.60);
}
BENCHMARK(shell_48)->Arg(18)->Arg(24)->Arg(30)->Unit(benchmark::kMillisecond)->Iterations(1);

/// The relaxation on 1 and 2 threads (arg 1): S-12-48-0.61 in the 1/48 domain (about 65 thousand
/// spheres) and the full ring C-12-120-0.84 (about 125 thousand discs). Same seed: on each thread
/// count its own packing, in about the same relaxation steps.
void shell_48_threads(benchmark::State& state) {
  run<3>(state, pack::Domain<3>::shell_fundamental_48(12 * mm, double(state.range(0)) * mm), 0.61,
         int(state.range(1)));
}
BENCHMARK(shell_48_threads)->ArgsProduct({{48}, {1, 2}})->Unit(benchmark::kSecond)->Iterations(1);
void ring_full_threads(benchmark::State& state) {
  run<2>(state, pack::Domain<2>::annulus(12 * mm, double(state.range(0)) * mm), 0.84, int(state.range(1)));
}
BENCHMARK(ring_full_threads)->ArgsProduct({{120}, {1, 2}})->Unit(benchmark::kSecond)->Iterations(1);

/// Local volume fraction of a packed C-12-50-0.84 sector (2D Boost.Polygon Voronoi).
void voronoi_2d(benchmark::State& state) {
  const auto domain = pack::Domain<2>::ring_sector(12 * mm, 50 * mm, 22.5 * std::numbers::pi / 180);
  pack::PackingOptions options;
  options.phi_target = 0.84;
  const auto p = pack::pack_radius_expansion<2>(domain, pack::SizeDistribution::paper(), options);
  for (auto _ : state) benchmark::DoNotOptimize(diag::local_volume_fraction<2>(domain, p.position, p.radius));
  state.counters["particles"] = double(p.size());
}
BENCHMARK(voronoi_2d)->Unit(benchmark::kMillisecond);

/// Local volume fraction of a packed S-12-18-0.60 fundamental domain (3D voxel Voronoi).
void voronoi_3d(benchmark::State& state) {
  const auto domain = pack::Domain<3>::shell_fundamental_48(12 * mm, 18 * mm);
  pack::PackingOptions options;
  options.phi_target = 0.60;
  const auto p = pack::pack_radius_expansion<3>(domain, pack::SizeDistribution::paper(), options);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        diag::local_volume_fraction<3>(domain, p.position, p.radius, int(state.range(0))));
  state.counters["particles"] = double(p.size());
}
BENCHMARK(voronoi_3d)->Arg(8)->Arg(12)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
