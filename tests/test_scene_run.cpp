// The library run protocol (scene/run.hpp) used as a library: a run completes with the one set
// of summary keys and its status; a stop request leaves a checkpoint and the resumed run's
// outputs are bit for bit those of an uninterrupted run; the convergence rule behind
// V_mean_con finds the exact onset on a series with a closed-form growth rate.
#include <blastgran/diag/convergence.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/scene/run.hpp>

#include <catch2/catch.hpp>

#include "scratch_folder.hpp"

#include <cmath>
#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

using namespace blastgran;
namespace fs = std::filesystem;

namespace {

// One scratch folder per test process, removed when it ends; a name's old contents are cleared.
const testing::ScratchFolder scratch_folder("scene-run");
fs::path scratch(const std::string& name) {
  const auto path = scratch_folder(name);
  fs::remove_all(path);
  return path;
}

scene::RunOptions small_run(const fs::path& out) {
  scene::RunOptions o;
  o.scene.label = "C-12-24-0.8";  // ~560 discs in a 45-degree wedge
  o.scene.sector_deg = 45.0;
  o.scene.t_end_tau = 1.0;
  o.scene.threads = 1;
  o.out = out.string();
  o.vtk_every_tau = 0.5;
  o.checkpoint_every_tau = 0.0;
  o.thermo_every = 0;
  o.plot = false;
  return o;
}

scene::RunHooks<2> quiet() {
  scene::RunHooks<2> hooks;
  hooks.print = [](const std::string&) {};
  hooks.warn = [](const std::string&) {};
  return hooks;
}

std::string file(const fs::path& path) {
  return io::read_regular_file(path, 1u << 30, "test output");
}

}  // namespace

TEST_CASE("convergence: onset of growth below 1 %/tau on V = 1 - exp(-t/T)", "[run][convergence]") {
  // Over the preceding tau, g(t) = (V(t) - V(t - 1)) / V(t) = x (e^{1/T} - 1) / (1 - x) with
  // x = e^{-t/T}; g = 0.01 at x* = 0.01 / (e^{1/T} - 1 + 0.01). The first sample past t* is the
  // onset: within one sample interval (0.02) of t*.
  const double T = 3.0, dt = 0.02;
  std::vector<double> t, v;
  for (int k = 0; k <= 1500; ++k) {
    t.push_back(k * dt);
    v.push_back(1.0 - std::exp(-t.back() / T));
  }
  const double x_star = 0.01 / (std::exp(1.0 / T) - 1.0 + 0.01);
  const double t_star = -T * std::log(x_star);
  const auto c = diag::convergence(t, v);
  REQUIRE(c.converged);
  CHECK(c.t_over_tau >= t_star);
  CHECK(c.t_over_tau < t_star + dt + 1e-12);
  CHECK(c.value == Approx(1.0 - std::exp(-c.t_over_tau / T)).epsilon(1e-15));
  // A record cut before t* has not converged; its growth at the end is the closed form.
  const std::size_t cut = std::size_t(std::floor(0.8 * t_star / dt));
  const auto early = diag::convergence(std::span(t).first(cut + 1), std::span(v).first(cut + 1));
  CHECK_FALSE(early.converged);
  CHECK(std::isnan(early.value));
  const double x = std::exp(-t[cut] / T);
  CHECK(early.growth_at_end == Approx(x * (std::exp(1.0 / T) - 1.0) / (1.0 - x)).epsilon(1e-9));
}

TEST_CASE("run protocol: a library run completes with status, summary and honest names", "[run]") {
  const auto out = scratch("complete");
  scene::Run<2> run(small_run(out), quiet());
  const auto outcome = run.execute();
  REQUIRE(outcome.complete());
  CHECK(outcome.exit_code == 0);
  CHECK(file(out / "status.json").find("\"status\": \"complete\"") != std::string::npos);
  for (const char* f :
       {"summary.json", "timeseries.csv", "field.csv", "run.log", "grains.pvd", "grains_0002.vtp"})
    CHECK(fs::exists(out / f));
  const std::string summary = file(out / "summary.json");
  // At 1 tau the ring still accelerates: V_mean at the end is reported, no converged value.
  CHECK(summary.find("\"converged\": false") != std::string::npos);
  CHECK(summary.find("\"V_mean_con_m_s\": null") != std::string::npos);
  CHECK(summary.find("\"V_mean_m_s\": ") != std::string::npos);
  // One sample every tau/50 plus the final state: 1 tau gives 51 or 52 rows.
  const auto& samples = run.samples();
  CHECK(samples.size() >= 51);
  CHECK(samples.size() <= 52);
  CHECK(samples.back().t_over_tau == Approx(1.0).margin(0.01));
  REQUIRE(run.analysis());
  // A second run into the folder while this one holds it is refused (the lock lives with the run).
  CHECK_THROWS_WITH(scene::Run<2>(small_run(out), quiet()),
                    Catch::Contains("in use by another blastgran run"));
}

TEST_CASE("run protocol: a stop request leaves a checkpoint and the resume is bit-identical",
          "[run][resume]") {
  const auto reference = scratch("reference"), split = scratch("split");
  {
    scene::Run<2> run(small_run(reference), quiet());
    REQUIRE(run.execute().complete());
  }
  int polls = 0;
  auto hooks = quiet();
  hooks.stop_requested = [&polls] { return ++polls > 200 ? SIGTERM : 0; };  // a signal after 200 steps
  auto options = small_run(split);
  {
    scene::Run<2> run(options, hooks);
    const auto outcome = run.execute();
    REQUIRE(outcome.status == scene::RunOutcome::Status::interrupted);
    CHECK(outcome.exit_code == 128 + SIGTERM);
    CHECK(outcome.message.find("blastgran resume " + split.string()) != std::string::npos);
  }
  CHECK(fs::exists(split / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(split / "summary.json"));
  CHECK(file(split / "status.json").find("\"status\": \"interrupted\"") != std::string::npos);
  {
    scene::Run<2> resumed(scene::open_resume(split), -1, std::nullopt, quiet());
    REQUIRE(resumed.execute().complete());
  }
  for (const char* f :
       {"timeseries.csv", "field.csv", "surfaces.csv", "bands.csv", "waves.json", "grains_0002.vtp"})
    CHECK(file(split / f) == file(reference / f));
  // The resumed run's cost counts both legs: the first leg's 200 steps and set-up are in
  // wall_total_s, not in the last leg's wall_s; a run of one leg has the two equal.
  const auto one = io::read_json_scalars_file(reference / "summary.json", "summary");
  const auto two = io::read_json_scalars_file(split / "summary.json", "summary");
  REQUIRE(one.number("wall_total_s"));
  CHECK(*one.number("wall_total_s") == *one.number("wall_s"));
  REQUIRE(two.number("wall_total_s"));
  CHECK(*two.number("wall_total_s") > *two.number("wall_s"));
}
