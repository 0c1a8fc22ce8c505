// Paper Figs. 19-20: the blast compaction model (section 6) against runs. For each run folder (of
// `blastgran run` or a sweep's runs/<label>-s<seed>/) the model is driven by the run's own gas
// pressure on the inner surface, P_in(t), from the detonation wave's arrival, with the packing's
// phi0 and the measured phi_comp behind the BW (diag/compaction_check.hpp), and set beside the
// run's inner and outer surfaces and BW trajectory (Fig. 19), and the model's dynamic pressure at
// the BW (Eq. 28) beside the run's <P_d> averaged over the blast front (Eq. 29, Fig. 20).
//   fig19_compaction OUT RUN_DIR [RUN_DIR ...]
// Writes OUT/compaction.csv (one row per run: phi0, phi_comp, V~_BW measured and by the model,
// their relative difference; up to mid-ring the BW's transit from t0 to r~ = 0.5 and the inner
// surface's displacement then, each in the run and the model, and their relative differences;
// Fig. 20's P_d,BW at mid-ring, its power-law exponent and how well a power law and an exponential
// fit it; the report's claims compaction-model and pd-bw read it),
// OUT/<label>-s<seed>/{model.csv, surfaces.csv, bw.csv, front_pd.csv}
// and renders scripts/plot_fig19_compaction.py (argument vector, no shell) into OUT.
#include <blastgran/diag/compaction_check.hpp>
#include <blastgran/diag/run_analysis.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/scene/run_observer.hpp>

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "../common/plot_script.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

std::string cell(double x) {
  return fmt::format("{:.9g}", x);
}

/// One run: its tables in OUT/<name>/ and its row of compaction.csv.
std::string study_run(const fs::path& run, const fs::path& out) {
  if (!fs::exists(run / "summary.json")) {  // a failed or unfinished run of a sweep
    fmt::print("  {}: skipped: no summary.json (the run did not complete)\n", run.string());
    return std::string();
  }
  const auto summary = io::read_json_scalars_file(run / "summary.json", "run summary");
  const std::string label = summary.string("label").value_or("?");
  const auto seed = summary.number("seed").value_or(0.0);
  const auto phi0 = summary.number("phi0_achieved");
  const auto density = summary.number("grain_density_kg_m3");
  const auto dimension = summary.number("dimension");
  require(phi0 && density && dimension,
          "fig19_compaction: '{}' lacks phi0_achieved, grain_density_kg_m3 or dimension",
          (run / "summary.json").string());
  const auto field = diag::read_field_csv((run / "field.csv").string());
  const auto analysis = diag::analyze_field(field, scene::ObserverOptions().tracking);  // as the run tracked
  const std::string name = fmt::format("{}-s{}", label, seed);
  const auto check = diag::compaction_check(field, analysis.waves, *phi0, *density, int(*dimension));
  if (!check.skipped.empty()) {
    fmt::print("  {}: skipped: {}\n", name, check.skipped);
    return fmt::format("{},{},{},,,,,,,,,,,,,,,,,,,,,\n", label, seed, cell(*phi0));
  }
  const fs::path dir = out / name;
  io::ensure_folder(dir);
  const auto& xy = field.coordinates;
  std::string model = "t_scaled,r_in_scaled,r_BW_scaled,V_in_m_s,V_BW_m_s,P_d_BW_Pa,shock_stress_jump_Pa\n";
  const std::size_t stride = std::max<std::size_t>(1, check.model.size() / 2000);
  for (std::size_t k = 0; k < check.model.size(); k += stride) {
    const auto& m = check.model[k];
    model += fmt::format("{},{},{},{},{},{},{}\n", cell(check.t0_scaled + m.t_s / xy.tau_s),
                         cell(xy.r_scaled(m.R_in_m)), cell(xy.r_scaled(m.R_BW_m)), cell(m.V_in_m_s),
                         cell(m.V_BW_m_s), cell(m.P_d_BW_Pa), cell(m.shock_stress_jump_Pa));
  }
  io::write_file_atomic(dir / "model.csv", model);
  std::string surfaces = "t_scaled,r_in_scaled,r_out_scaled,P_gas_in_Pa\n";
  for (std::size_t it = 0; it < field.samples(); ++it)
    surfaces += fmt::format("{},{},{},{}\n", cell(field.t[it]), cell(field.r_inner[it]),
                            cell(field.r_outer[it]), cell(field.gas_pressure_Pa[it]));
  io::write_file_atomic(dir / "surfaces.csv", surfaces);
  std::string bw = "t_scaled,r_scaled\n";
  for (std::size_t k = 0; k < analysis.waves.BW.size(); ++k)
    bw += fmt::format("{},{}\n", cell(analysis.waves.BW.t[k]), cell(analysis.waves.BW.r[k]));
  io::write_file_atomic(dir / "bw.csv", bw);
  std::string front = "t_scaled,r_centre_scaled,width_scaled,P_d_Pa,bands\n";
  for (const auto& p : diag::front_dynamic_pressure_history(field, analysis.fronts, &analysis.waves.BW))
    front += fmt::format("{},{},{},{},{}\n", cell(p.t_scaled), cell(p.r_centre_scaled), cell(p.width_scaled),
                         cell(p.P_d_Pa), p.bands);
  io::write_file_atomic(dir / "front_pd.csv", front);
  const double difference = check.V_BW_model / check.V_BW_measured - 1.0;
  const auto finite = [](double x) { return std::isfinite(x) ? cell(x) : std::string(); };
  // Up to mid-ring: the BW's transit time from t0, and the inner surface's displacement.
  const double transit_run = check.t_BW_mid_measured - check.t0_scaled;
  const double transit_model = check.t_BW_mid_model - check.t0_scaled;
  const double r_in_run = check.r_in_mid_measured, r_in_model = check.r_in_mid_model;
  const auto relative = [](double model, double run) {
    return run > 0.0 && std::isfinite(model) ? model / run - 1.0 : std::nan("");
  };
  const auto decay = diag::dynamic_pressure_decay(check, xy);
  fmt::print("  {}: phi0 {:.4f}, phi_comp {:.4f}, V~_BW {:.4f} (run) vs {:.4f} (model, {:+.1f} %)\n", name,
             *phi0, check.phi_comp, check.V_BW_measured, check.V_BW_model, 100.0 * difference);
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", label, seed,
                     cell(*phi0), cell(check.phi_comp), cell(check.t0_scaled), cell(check.V_BW_measured),
                     cell(check.V_BW_model), cell(difference),
                     check.t_BW_out_measured ? cell(*check.t_BW_out_measured) : std::string(),
                     cell(check.t_BW_out_model), check.model_reached_outer ? 1 : 0, finite(transit_run),
                     finite(transit_model), finite(relative(transit_model, transit_run)), finite(r_in_run),
                     finite(r_in_model), finite(relative(r_in_model, r_in_run)), finite(decay.P_d_mid_Pa),
                     finite(decay.exponent), finite(decay.power_r2), finite(decay.exponential_r2),
                     finite(decay.P_d_momentum_mid_Pa), finite(check.mid_transit_resolution),
                     finite(check.mid_r_in_resolution));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    require(argc >= 3, "usage: fig19_compaction OUT RUN_DIR [RUN_DIR ...]");
    const fs::path out(argv[1]);
    io::ensure_folder(out);
    io::FolderLock lock(out);
    std::string table =
        "label,seed,phi0,phi_comp,t_start,V_BW_run,V_BW_model,model_over_run_minus_1,t_BW_out_run,"
        "t_BW_out_model,model_reached_outer,mid_transit_run,mid_transit_model,mid_transit_model_over_run_"
        "minus_1,"
        "mid_r_in_run,mid_r_in_model,mid_r_in_model_over_run_minus_1,P_d_BW_mid_Pa,P_d_BW_exponent,"
        "P_d_BW_power_r2,P_d_BW_exponential_r2,P_d_momentum_mid_Pa,mid_transit_resolution,mid_r_in_"
        "resolution\n";
    for (int i = 2; i < argc; ++i) table += study_run(fs::path(argv[i]), out);
    io::write_file_atomic(out / "compaction.csv", table);
    // The plot script next to the sources (as the other examples find theirs).
    examples::render_plot("plot_fig19_compaction.py", out, "fig19_compaction");
    fmt::print("fig19_compaction: {}\n", (out / "compaction.csv").string());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig19_compaction: {}\n", e.what());
    return 2;
  }
}
