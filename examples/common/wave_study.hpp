#pragma once
// Shared driver of the wave-system studies (paper section 5, Figs. 7-16): runs each system for
// several realizations (packing seeds) with a diag::RunObserver, writes every run's field and
// analysis into OUT/<label>/seed<k>/, a table of the tracked quantities (table.csv: one row per
// run; table_stats.csv: mean and sample standard deviation per system), and renders the study's
// plot with scripts/plot_<study>.py.
//
//   <study> [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU]
//     --small   one seed, C-12-50 systems only, t~ <= 3.2: runs in seconds (CI)
//     --paper   add the C-48-150 systems (7x more grains, 2.7x longer tau: about a minute each)
#include <blastgran/core/timer.hpp>
#include <blastgran/diag/run_observer.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace blastgran::examples {

namespace fs = std::filesystem;

struct StudyOptions {
  std::string name;                        // e.g. fig07_rt_diagram (plot script scripts/plot_<name>.py)
  std::vector<std::string> systems;        // default systems
  std::vector<std::string> paper_systems;  // added by --paper
  std::vector<std::string> small_systems;  // used by --small
  int seeds = 2;
  double t_end_tau = 5.0;
  double small_t_end_tau = 3.2;
  double r_max = 1.0;  // band extent in r~ (> 1 follows the expanding ring in the profiles)
};

inline int run_study(StudyOptions o, int argc, char** argv) {
  fs::path out = o.name + "_out";
  bool small = false, paper = false;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--small")
      small = true;
    else if (a == "--paper")
      paper = true;
    else if (a == "--seeds" && k + 1 < argc)
      o.seeds = std::atoi(argv[++k]);
    else if (a == "--t-end" && k + 1 < argc)
      o.t_end_tau = std::atof(argv[++k]);
    else if (!a.empty() && a[0] != '-')
      out = a;
    else {
      fmt::print(stderr, "usage: {} [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU]\n", o.name);
      return 2;
    }
  }
  if (std::getenv("BLASTGRAN_SMALL")) small = true;
  require(o.seeds >= 1 && o.seeds <= 50, "{}: --seeds {} must lie in [1, 50]", o.name, o.seeds);
  std::vector<std::string> systems = small ? o.small_systems : o.systems;
  if (paper && !small) systems.insert(systems.end(), o.paper_systems.begin(), o.paper_systems.end());
  const int seeds = small ? 1 : o.seeds;
  const double t_end = small ? std::min(o.t_end_tau, o.small_t_end_tau) : o.t_end_tau;
  io::ensure_folder(out);
  const char* keys[] = {"V_BW",       "V_BW_fit", "V_TEW_t",  "V_RW", "V_RW_fit",          "t_DW_in",
                        "t_REW_h_in", "t_BW_out", "t_SSW_in", "r_cr", "r_cr_extrapolated", "r_RW_died"};
  std::vector<std::vector<double>> table(std::size(keys));
  std::vector<double> system_index, seed_column, wall_column, phi_column;
  std::map<std::string, std::vector<std::vector<double>>> per_system;
  std::string index_text = "system_index,label\n";
  WallTimer total;
  for (std::size_t s = 0; s < systems.size(); ++s) {
    index_text += fmt::format("{},{}\n", s, systems[s]);
    for (int seed = 1; seed <= seeds; ++seed) {
      WallTimer wall;
      scene::SceneOptions so;
      so.label = systems[s];
      so.seed = std::uint64_t(seed);
      so.t_end_tau = t_end;
      const auto label = scene::parse_label(so.label);
      require(label.dimension == 2, "{}: the studies run the 2D systems (got {})", o.name, so.label);
      scene::BuriedBlast<2> blast(so);
      diag::ObserverOptions oo;
      oo.r_max = o.r_max;
      diag::RunObserver<2> observer(blast, oo);
      while (blast.time() < blast.end_time()) {
        observer.sample(blast);
        blast.step();
      }
      observer.sample_now(blast);
      const fs::path folder = out / so.label / fmt::format("seed{}", seed);
      auto summary = io::Json::object();
      summary["label"] = so.label;
      summary["seed"] = double(seed);
      summary["sector_deg"] = so.sector_deg;  // the scene's default reduced domain
      summary["t_end_over_tau"] = t_end;
      summary["particles"] = double(blast.dem().particles().size());
      summary["phi0_achieved"] = blast.packing().phi_achieved;
      summary["tau_s"] = blast.tau();
      summary["velocity_scale_m_s"] = blast.numbers().velocity_scale_m_s;
      const auto analysis = observer.finish(folder, summary);
      summary["wall_s"] = wall.seconds();
      io::write_json_file(folder / "summary.json", summary);
      const auto fields = diag::summary_fields(analysis.waves);
      std::vector<double> row;
      for (std::size_t k = 0; k < std::size(keys); ++k) {
        double v = std::nan("");
        for (const auto& [name, value] : fields)
          if (name == keys[k] && value) v = *value;
        table[k].push_back(v);
        row.push_back(v);
      }
      per_system[so.label].push_back(row);
      system_index.push_back(double(s));
      seed_column.push_back(double(seed));
      wall_column.push_back(wall.seconds());
      phi_column.push_back(blast.packing().phi_achieved);
      fmt::print(
          "  {} seed {}: {} grains, V~_BW {:.4g}, V~_TEW_t {:.4g}, V~_RW {:.4g}, r~_cr {:.4g} ({:.1f} s)\n",
          so.label, seed, blast.dem().particles().size(), row[0], row[2], row[3], row[9], wall.seconds());
      std::fflush(stdout);
    }
  }
  io::CsvTable runs;
  runs.add_column("system_index", system_index);
  runs.add_column("seed", seed_column);
  runs.add_column("phi0_achieved", phi_column);
  for (std::size_t k = 0; k < std::size(keys); ++k) runs.add_column(keys[k], table[k]);
  runs.add_column("wall_s", wall_column);
  io::write_csv(out / "table.csv", runs);
  io::write_file_atomic(out / "systems.csv", index_text);
  // Mean and sample standard deviation over the realizations that found the quantity.
  std::string stats = "label,quantity,mean,std,found,runs\n";
  for (const auto& label : systems) {
    const auto& rows = per_system[label];
    for (std::size_t k = 0; k < std::size(keys); ++k) {
      double sum = 0.0, sum2 = 0.0;
      int n = 0;
      for (const auto& r : rows)
        if (std::isfinite(r[k])) sum += r[k], sum2 += r[k] * r[k], ++n;
      const double mean = n ? sum / n : std::nan("");
      const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : std::nan("");
      stats += fmt::format("{},{},{},{},{},{}\n", label, keys[k], mean, sd, n, rows.size());
    }
  }
  io::write_file_atomic(out / "table_stats.csv", stats);
  fmt::print("{}: {} runs in {:.1f} s -> {}\n", o.name, system_index.size(), total.seconds(), out.string());
  const fs::path script = fs::weakly_canonical(fs::path(__FILE__)).parent_path().parent_path().parent_path() /
                          "scripts" / ("plot_" + o.name + ".py");
  const std::string command = fmt::format("/usr/bin/python3 '{}' '{}'", script.string(), out.string());
  if (fs::exists(script) && std::system(command.c_str()) == 0)
    fmt::print("  plot: {}\n", (out / (o.name + ".png")).string());
  else
    fmt::print("  (no plot: {} failed or matplotlib missing)\n", script.string());
  return 0;
}

}  // namespace blastgran::examples
