// ParaView frames of a coupled run: write time and bytes per grain per frame of each format, and
// of the frames blastgran wrote before the binary formats ("legacy": ASCII Float64 radius,
// velocity, speed and id, Int64 vertices), from one scene stepped to t/tau = 1 so the arrays hold
// moving grains and loaded contacts. The scene comes from the environment:
//   BLASTGRAN_BENCH_SYSTEM (C-12-50-0.84), BLASTGRAN_BENCH_SECTOR (90), BLASTGRAN_BENCH_TAU (1).
// Counters: B_per_grain (all files of one frame / grains), s_per_grain (write time / grains).
#include <blastgran/scene/snapshot.hpp>

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

std::string env(const char* name, const char* fallback) {
  const char* value = std::getenv(name);
  return value ? value : fallback;
}

const scene::BuriedBlast<2>& blast() {
  static const auto scene = [] {
    scene::SceneOptions o;
    o.label = env("BLASTGRAN_BENCH_SYSTEM", "C-12-50-0.84");
    o.sector_deg = std::stod(env("BLASTGRAN_BENCH_SECTOR", "90"));
    o.threads = 1;
    o.t_end_tau = 100.0;
    auto b = std::make_unique<scene::BuriedBlast<2>>(o);
    const double until = std::stod(env("BLASTGRAN_BENCH_TAU", "1")) * b->tau();
    while (b->time() < until) b->step();
    return b;
  }();
  return *scene;
}

fs::path folder() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("blastgran_bench_snapshot_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::uintmax_t folder_bytes() {
  std::uintmax_t total = 0;
  for (const auto& entry : fs::directory_iterator(folder())) total += entry.file_size();
  return total;
}

/// What write_snapshot wrote before (cmd_run.cpp up to 6502a98), for the "before" figures.
void write_legacy(const scene::BuriedBlast<2>& b, const fs::path& dir) {
  const auto& g = b.dem().particles();
  std::vector<double> speed(g.size()), id(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    speed[i] = g.velocity[i].norm();
    id[i] = double(g.id[i]);
  }
  const std::vector<io::VtkField> fields{io::VtkField::vector<2>("velocity", g.velocity),
                                         io::VtkField::scalar("speed", speed),
                                         io::VtkField::scalar("id", id)};
  io::write_grains_vtp<2>(dir / "grains_0000.vtp", g.position, g.radius, fields);
  const auto& fem = b.charge();
  std::vector<std::int64_t> connectivity;
  std::vector<double> pressure;
  for (int e = 0; e < fem.element_count(); ++e) {
    for (int n : fem.mesh().elements[std::size_t(e)]) connectivity.push_back(n);
    pressure.push_back(fem.element_pressure(e));
  }
  const std::vector<io::VtkField> cells{io::VtkField::scalar("pressure_Pa", pressure)};
  const auto x = fem.positions();
  io::write_mesh_vtu<2>(dir / "charge_0000.vtu", x, connectivity, io::VtkCell::quad, {}, cells);
}

void frame(benchmark::State& state, int format) {
  const auto& b = blast();
  fs::remove_all(folder());
  fs::create_directories(folder());
  for (auto _ : state) {
    if (format < 0)
      write_legacy(b, folder());
    else
      scene::write_snapshot(b, folder(), 0, scene::SnapshotFormat(format));
  }
  const double n = double(b.dem().particles().size());
  state.counters["grains"] = n;
  state.counters["B_per_grain"] = double(folder_bytes()) / n;
  state.counters["s_per_grain"] =
      benchmark::Counter(n, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void legacy(benchmark::State& state) {
  frame(state, -1);
}
void ascii(benchmark::State& state) {
  frame(state, int(scene::SnapshotFormat::ascii));
}
void binary(benchmark::State& state) {
  frame(state, int(scene::SnapshotFormat::binary));
}
void compressed(benchmark::State& state) {
  frame(state, int(scene::SnapshotFormat::compressed));
}

BENCHMARK(legacy)->Unit(benchmark::kMillisecond);
BENCHMARK(ascii)->Unit(benchmark::kMillisecond);
BENCHMARK(binary)->Unit(benchmark::kMillisecond);
BENCHMARK(compressed)->Unit(benchmark::kMillisecond);
#ifdef BLASTGRAN_HAVE_HDF5
void xdmf(benchmark::State& state) {
  frame(state, int(scene::SnapshotFormat::xdmf));
}
BENCHMARK(xdmf)->Unit(benchmark::kMillisecond);
#endif

}  // namespace
