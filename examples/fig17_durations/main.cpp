// Paper Fig. 17 (a-c): the durations of the pressure histories, Dt~_I (initial peak), Dt~_II
// (plateau) and Dt~_III (single peak), against r~: measured on each band of each run (the arrival
// times of the BW, TEW_t and RW in the band's <P>(t~), diag/profiles.hpp) and predicted by the
// constant-velocity wave model, Eqs. 15-17 (model/wave_timing.hpp, with the printed equations'
// fixes), from the run's own tracked V~_BW, V~_TEW_t, V~_RW, t~_DW,in, t~_REW_h,in and r~_in,REW_h.
//   fig17_durations OUT RUN_DIR [RUN_DIR ...]
// Writes OUT/durations.csv (one row per run and band; the model columns empty where the run lacks
// a wave the model needs, which is then named in OUT/runs.csv, with the RW speed used),
// OUT/duration_metrics.csv (one row per run: for each of Dt~_I..III the number of bands with both a
// measured and a modelled duration, the quartiles of model / run - 1 over them, and the median
// over them of the duration's resolution relative to the duration: half a band's crossing by each
// of its two waves, plus one sample interval; the report's claims durations-* read it) and renders
// scripts/plot_fig17_durations.py (argument vector, no shell) into OUT/fig17_durations.png.
#include <blastgran/diag/run_analysis.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/model/wave_timing.hpp>
#include <blastgran/scene/run_observer.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "../common/plot_script.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

std::string cell(const std::optional<double>& x) {
  return x && std::isfinite(*x) ? fmt::format("{:.9g}", *x) : std::string();
}

/// The waves the model needs, or the name of the first one the run lacks. V~_RW is the RW's mean
/// speed from the outer to the inner surface; where the RW dies on the way (V~_RW absent) the
/// slope of its trajectory as far as it was followed, V~_RW_fit, stands in (`rw` says which).
std::optional<model::ConstantVelocityWaves> wave_model(const diag::WaveTracking& w, std::string& missing,
                                                       std::string& rw) {
  const std::optional<double> V_RW = w.V_RW ? w.V_RW : w.V_RW_fit;
  rw = w.V_RW ? "V_RW" : (w.V_RW_fit ? "V_RW_fit" : "");
  const std::pair<const char*, const std::optional<double>*> needed[] = {
      {"V_BW", &w.V_BW},       {"V_TEW_t", &w.V_TEW_t},       {"V_RW or V_RW_fit", &V_RW},
      {"t_DW_in", &w.t_DW_in}, {"t_REW_h_in", &w.t_REW_h_in}, {"r_in_REW_h", &w.r_in_REW_h}};
  for (const auto& [name, value] : needed)
    if (!*value) {
      missing = name;
      return std::nullopt;
    }
  model::ConstantVelocityWaves m{*w.t_DW_in, *w.t_REW_h_in, *w.r_in_REW_h, *w.V_BW, *w.V_TEW_t, *V_RW};
  if (m.t_REWh_in < m.t_DW_in) {
    missing = "t_REW_h_in after t_DW_in";
    return std::nullopt;
  }
  return m;
}

/// The q-quantile (0 <= q <= 1) of `x` by linear interpolation between order statistics.
double quantile(std::vector<double> x, double q) {
  std::sort(x.begin(), x.end());
  const double at = q * double(x.size() - 1);
  const auto k = std::size_t(at);
  return k + 1 < x.size() ? x[k] + (at - double(k)) * (x[k + 1] - x[k]) : x[k];
}

/// Per duration, over the bands that have it measured and modelled: model / run - 1, and the
/// arrival times' resolution relative to the measured duration.
struct BandDeviations {
  std::vector<double> relative, resolution;
};

/// One run's row of duration_metrics.csv: per duration the band count, the quartiles of model / run
/// - 1 and the median relative resolution (empty with fewer than 3 bands: no spread to speak of).
std::string metrics_row(const std::string& label, double seed, const std::array<BandDeviations, 3>& d) {
  std::string row = fmt::format("{},{}", label, seed);
  for (const auto& x : d)
    row += x.relative.size() < 3 ? fmt::format(",{},,,,", x.relative.size())
                                 : fmt::format(",{},{:.6g},{:.6g},{:.6g},{:.6g}", x.relative.size(),
                                               quantile(x.relative, 0.25), quantile(x.relative, 0.5),
                                               quantile(x.relative, 0.75), quantile(x.resolution, 0.5));
  return row + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    require(argc >= 3, "usage: fig17_durations OUT RUN_DIR [RUN_DIR ...]");
    const fs::path out(argv[1]);
    io::ensure_folder(out);
    io::FolderLock lock(out);
    std::string table =
        "label,seed,r_scaled,dt_I_run,dt_II_run,dt_III_run,dt_I_model,dt_II_model,dt_III_model\n";
    std::string runs = "label,seed,model,rw_speed,missing\n";
    std::string metrics = "label,seed";
    for (const char* q : {"dt_I", "dt_II", "dt_III"})
      metrics += fmt::format(",{0}_bands,{0}_rel_q25,{0}_rel_median,{0}_rel_q75,{0}_resolution", q);
    metrics += "\n";
    for (int i = 2; i < argc; ++i) {
      const fs::path run(argv[i]);
      if (!fs::exists(run / "summary.json")) {  // a failed or unfinished run of a sweep
        fmt::print("  {}: skipped: no summary.json (the run did not complete)\n", run.string());
        continue;
      }
      const auto summary = io::read_json_scalars_file(run / "summary.json", "run summary");
      const std::string label = summary.string("label").value_or("?");
      const double seed = summary.number("seed").value_or(0.0);
      const auto field = diag::read_field_csv((run / "field.csv").string());
      const auto analysis =
          diag::analyze_field(field, scene::ObserverOptions().tracking);  // as the run tracked
      std::string missing, rw;
      const auto waves = wave_model(analysis.waves, missing, rw);
      runs += fmt::format("{},{},{},{},{}\n", label, seed, waves ? 1 : 0, rw, missing);
      std::array<BandDeviations, 3> deviations;  // per band, for Dt~_I..III
      // An arrival in a band is known to within half the time its wave takes to cross the band and
      // half a sample interval (t~); a duration is the difference of two arrivals: Dt~_I of the BW
      // and TEW_t, Dt~_II of the TEW_t and RW, Dt~_III of the BW and RW.
      const auto& bands = analysis.waves.bands;
      std::array<double, 3> resolution{};
      if (waves && bands.size() > 1 && field.samples() > 1) {
        const double band = bands[1].r - bands[0].r, sample = field.t[1] - field.t[0];
        const auto of = [&](double V_a, double V_b) { return 0.5 * band * (1.0 / V_a + 1.0 / V_b) + sample; };
        resolution = {of(waves->V_BW, waves->V_TEW_t), of(waves->V_TEW_t, waves->V_RW),
                      of(waves->V_BW, waves->V_RW)};
      }
      for (std::size_t k = 0; k < analysis.waves.bands.size(); ++k) {
        const auto& measured = analysis.histories[k].durations;
        const double r = analysis.waves.bands[k].r;
        const model::PressureHistoryDurations predicted =
            waves ? waves->durations(r) : model::PressureHistoryDurations{};
        table += fmt::format("{},{},{},{},{},{},{},{},{}\n", label, seed, fmt::format("{:.9g}", r),
                             cell(measured.dt_I), cell(measured.dt_II), cell(measured.dt_III),
                             cell(predicted.dt_I), cell(predicted.dt_II), cell(predicted.dt_III));
        const std::optional<double>* pairs[3][2] = {{&measured.dt_I, &predicted.dt_I},
                                                    {&measured.dt_II, &predicted.dt_II},
                                                    {&measured.dt_III, &predicted.dt_III}};
        for (int q = 0; q < 3; ++q)
          if (const auto& run_dt = *pairs[q][0], &model_dt = *pairs[q][1];
              run_dt && model_dt && std::isfinite(*run_dt) && std::isfinite(*model_dt) && *run_dt > 0.0) {
            deviations[q].relative.push_back(*model_dt / *run_dt - 1.0);
            deviations[q].resolution.push_back(resolution[std::size_t(q)] / *run_dt);
          }
      }
      if (waves) metrics += metrics_row(label, seed, deviations);
      fmt::print("  {}-s{}: {} bands{}\n", label, seed, analysis.waves.bands.size(),
                 waves ? std::string() : fmt::format(" (no model: the run has no {})", missing));
    }
    io::write_file_atomic(out / "durations.csv", table);
    io::write_file_atomic(out / "runs.csv", runs);
    io::write_file_atomic(out / "duration_metrics.csv", metrics);
    examples::render_plot("plot_fig17_durations.py", out, "fig17_durations");
    fmt::print("fig17_durations: {}\n", (out / "durations.csv").string());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig17_durations: {}\n", e.what());
    return 2;
  }
}
