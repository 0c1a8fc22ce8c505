#pragma once
// Shared driver of the wave-system studies (paper section 5, Figs. 7-16): runs each system for
// several realizations (packing seeds) with a scene::RunObserver, writes every run's field and
// analysis into OUT/<label>/seed<k>/, a table of the tracked quantities (table.csv: one row per
// run; table_stats.csv: mean and sample standard deviation per system), and renders the study's
// plot with scripts/plot_<study>.py.
//
//   <study> [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU] [--sector DEG]
//     --small   one seed, C-12-50 systems only, t~ <= 3.2: runs in seconds (CI)
//     --paper   add the C-48-150 systems (7x more grains, 2.7x longer tau: about a minute each)
//     --sector  2D wedge angle (180/n deg: 45, 60 or 90; the scene's default is 90)
//     --systems comma-separated labels to run instead of the study's own lists
//     --from-runs DIR  draw the figure from a sweep's finished runs (DIR/runs/<label>-s<seed>/,
//               repeatable) instead of running: every panel of the paper's figure whose system
//               the sweeps hold, every seed they hold (a sweep's runs record bands to r~ = 1 and
//               no grain snapshots)
// 3D labels (S-...) run in the scene's octant domain. A study may also ask for snapshots of the
// grains (x, y, radius, quasistatic pressure P_p) and of the force chains (contacts above
// chain_force_factor x the mean contact force) at given t~ (fig15), into
// OUT/<label>/seed<k>/snapshot_<t~>.csv and chains_<t~>.csv.
#include <blastgran/core/timer.hpp>
#include <blastgran/diag/force_chains.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/scene/buried_blast.hpp>
#include <blastgran/scene/run.hpp>
#include <blastgran/study/sweep_folder.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "plot_script.hpp"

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
  double r_max = 1.0;                  // band extent in r~ (> 1 follows the expanding ring in the profiles)
  double sector_deg = 90.0;            // 2D wedge angle [deg]
  std::vector<double> snapshot_t_tau;  // t~ of grain/force-chain snapshots (2D only)
  double chain_force_factor = 2.0;     // force-chain threshold in mean contact forces
  std::vector<double> small_snapshot_t_tau;  // used by --small (empty: snapshot_t_tau)
  std::vector<std::string> sweep_systems;    // panels drawn by --from-runs (empty: systems + paper_systems)
};

/// One run's row of the study table.
struct StudyRun {
  std::vector<double> values;  // in the order of study_keys()
  double wall_s = 0.0, phi_achieved = 0.0, particles = 0.0;
  int packing_seed = 0;
  double sector_deg = 90.0, t_end_tau = 0.0;  // as the run had them (systems.csv)
  std::string domain;
};

inline const std::vector<std::string>& study_keys() {
  static const std::vector<std::string> keys = {
      "V_BW",     "V_BW_fit", "V_TEW_t",    "V_RW", "V_RW_fit",          "t_DW_in",  "t_REW_h_in",
      "t_BW_out", "t_SSW_in", "r_in_REW_h", "r_cr", "r_cr_extrapolated", "r_RW_died"};
  return keys;
}

/// Writes the grains (x, y, radius, P_p) and the force chains of a 2D run's current state.
template <int D>
void write_snapshot(const scene::BuriedBlast<D>& blast, const fs::path& folder, double t_tau, double factor) {
  if constexpr (D == 2) {
    const auto& g = blast.dem().particles();
    const auto pressure = scene::grain_pressures(blast, true);
    const auto contacts = diag::engine_contacts(blast.dem());
    const std::span<const diag::Contact<D>> view(contacts);
    const double threshold = factor * diag::mean_contact_force<D>(view);
    const auto links = diag::force_chains<D>(view, g.position, threshold);
    std::string grains = "x_m,y_m,radius_m,P_Pa\n", chains = "x0_m,y0_m,x1_m,y1_m,force_N_per_m\n";
    for (std::size_t i = 0; i < g.size(); ++i)
      grains += fmt::format("{:.7g},{:.7g},{:.6g},{:.6g}\n", g.position[i][0], g.position[i][1], g.radius[i],
                            pressure[i]);
    for (const auto& l : links)
      chains += fmt::format("{:.7g},{:.7g},{:.7g},{:.7g},{:.6g}\n", l.from[0], l.from[1], l.to[0], l.to[1],
                            l.force_N);
    const std::string tag = fmt::format("{:.2f}", t_tau);
    io::write_file_atomic(folder / ("snapshot_" + tag + ".csv"), grains);
    io::write_file_atomic(folder / ("chains_" + tag + ".csv"), chains);
    fmt::print("    snapshot t~ = {}: {} grains, {} chains above {:.3g} N/m\n", tag, g.size(), links.size(),
               threshold);
  }
}

/// Runs one realization of `label` and writes its outputs into `folder`.
template <int D>
StudyRun run_one(const StudyOptions& o, const std::string& label, int seed, double t_end,
                 const std::vector<double>& snapshots, const fs::path& folder) {
  WallTimer wall;
  scene::RunOptions ro;
  auto& so = ro.scene;
  so.label = label;
  so.seed = std::uint64_t(seed);
  so.t_end_tau = t_end;
  if constexpr (D == 2) so.sector_deg = o.sector_deg;
  ro.out = folder.string();
  ro.vtk_every_tau = 0.0;  // the studies read the fields, not ParaView frames
  ro.checkpoint_every_tau = 0.0;
  ro.thermo_every = 0;
  ro.plot = false;
  scene::RunHooks<D> hooks;
  hooks.print = [](const std::string&) {};  // the study prints its own table
  std::size_t next_snapshot = 0;
  hooks.observe = [&](const scene::BuriedBlast<D>& blast) {
    while (next_snapshot < snapshots.size() && blast.time() >= snapshots[next_snapshot] * blast.tau()) {
      write_snapshot<D>(blast, folder, snapshots[next_snapshot], o.chain_force_factor);
      ++next_snapshot;
    }
  };
  scene::ObserverOptions oo;
  oo.r_max = o.r_max;
  scene::Run<D> coupled(ro, hooks, oo);
  const auto outcome = coupled.execute();
  require(outcome.complete(), "{} seed {}: {}", label, seed, outcome.message);
  const auto& blast = coupled.scene();
  const auto& analysis = *coupled.analysis();
  const auto fields = diag::summary_fields(analysis.waves);
  StudyRun run;
  for (const auto& key : study_keys()) {
    double v = std::nan("");
    for (const auto& [name, value] : fields)
      if (name == key && value) v = *value;
    run.values.push_back(v);
  }
  run.wall_s = wall.seconds();
  run.phi_achieved = blast.packing().phi_achieved;
  run.particles = double(blast.dem().particles().size());
  return run;
}

/// The files of a run folder the plot scripts read (field.csv and waves.json are required).
inline const std::vector<std::string>& study_run_files() {
  static const std::vector<std::string> files = {"field.csv", "waves.json", "summary.json", "bands.csv",
                                                 "peaks.csv", "fronts.csv", "surfaces.csv", "timeseries.csv"};
  return files;
}

/// One finished run folder of a sweep (`blastgran run` output) as a study row; its plotted files
/// are copied into `folder`. nullopt (with the reason) for a run that has not finished, by the
/// sweep's own test (study::job_state: summary.json is written last).
inline std::optional<StudyRun> collect_run(const fs::path& run_folder, const fs::path& folder,
                                           std::string& why_not) {
  if (study::job_state(run_folder) != study::JobState::complete) {
    const fs::path status = run_folder / "status.json";
    why_not = fmt::format(
        "{}: not complete (status {})", run_folder.string(),
        fs::exists(status)
            ? io::read_json_scalars_file(status, "run status").string("status").value_or("unknown")
            : std::string("unknown"));
    return std::nullopt;
  }
  const auto summary = io::read_json_scalars_file(run_folder / "summary.json", "run summary");
  StudyRun run;
  for (const auto& key : study_keys()) run.values.push_back(summary.number(key).value_or(std::nan("")));
  run.wall_s = summary.number("wall_s").value_or(std::nan(""));
  run.phi_achieved = summary.number("phi0_achieved").value_or(std::nan(""));
  run.particles = summary.number("particles").value_or(std::nan(""));
  run.packing_seed = int(summary.number("seed").value_or(0.0));
  run.sector_deg = summary.number("sector_deg").value_or(90.0);
  run.t_end_tau = summary.number("t_end_over_tau").value_or(std::nan(""));
  run.domain = summary.string("domain").value_or("");
  io::ensure_folder(folder);
  for (const auto& name : study_run_files()) {
    const fs::path from = run_folder / name;
    require(fs::is_regular_file(from) || (name != "field.csv" && name != "waves.json"),
            "{}: a finished run without {}", run_folder.string(), name);
    if (fs::is_regular_file(from)) fs::copy_file(from, folder / name, fs::copy_options::overwrite_existing);
  }
  return run;
}

/// The seeds of `label` a sweep folder holds (DIR/runs/<label>-s<seed>), in increasing order.
inline std::vector<int> sweep_seeds(const fs::path& sweep, const std::string& label) {
  std::vector<int> seeds;
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(sweep / "runs", error)) {
    const std::string name = entry.path().filename().string();
    const std::string prefix = label + "-s";  // study::job_name(label, seed) without its seed
    if (!entry.is_directory() || name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.size() > 4 || digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    seeds.push_back(std::stoi(digits));
  }
  std::sort(seeds.begin(), seeds.end());
  return seeds;
}

inline int run_study(StudyOptions o, int argc, char** argv) {
  fs::path out = o.name + "_out";
  bool small = false, paper = false;
  std::vector<std::string> only;  // --systems A,B,...: run these instead of the study's lists
  std::vector<fs::path> sweeps;   // --from-runs DIR: collect these sweeps' runs instead of running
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
    else if (a == "--sector" && k + 1 < argc)
      o.sector_deg = std::atof(argv[++k]);
    else if (a == "--from-runs" && k + 1 < argc)
      sweeps.emplace_back(argv[++k]);
    else if (a == "--systems" && k + 1 < argc) {
      only.clear();
      for (std::string list = argv[++k]; !list.empty();) {
        const auto comma = list.find(',');
        only.push_back(list.substr(0, comma));
        list = comma == std::string::npos ? "" : list.substr(comma + 1);
      }
    } else if (!a.empty() && a[0] != '-')
      out = a;
    else {
      fmt::print(
          stderr,
          "usage: {} [OUTDIR] [--small] [--paper] [--seeds N] [--t-end TAU] [--sector DEG] [--systems A,B] "
          "[--from-runs SWEEP_DIR ...]\n",
          o.name);
      return 2;
    }
  }
  if (std::getenv("BLASTGRAN_SMALL")) small = true;
  require(o.seeds >= 1 && o.seeds <= 50, "{}: --seeds {} must lie in [1, 50]", o.name, o.seeds);
  std::vector<std::string> systems = small ? o.small_systems : o.systems;
  if (paper && !small) systems.insert(systems.end(), o.paper_systems.begin(), o.paper_systems.end());
  if (!sweeps.empty()) {
    require(
        o.snapshot_t_tau.empty(),
        "{}: --from-runs: the study needs grain snapshots at given t~, which a sweep's runs do not write; "
        "run the study itself",
        o.name);
    for (const auto& sweep : sweeps)
      require(fs::is_directory(sweep / "runs"), "{}: --from-runs '{}' is not a sweep folder (no runs/ in it)",
              o.name, sweep.string());
    systems = o.sweep_systems;
    if (systems.empty()) {
      systems = o.systems;
      systems.insert(systems.end(), o.paper_systems.begin(), o.paper_systems.end());
    }
    if (o.r_max > 1.0)
      fmt::print("{}: a sweep's runs record bands to r~ = 1 (the study's own runs to r~ = {})\n", o.name,
                 o.r_max);
  }
  if (!only.empty()) systems = only;
  const int seeds = small ? 1 : o.seeds;
  const double t_end = small ? std::min(o.t_end_tau, o.small_t_end_tau) : o.t_end_tau;
  io::ensure_folder(out);
  const auto& keys = study_keys();
  std::vector<std::vector<double>> table(keys.size());
  std::vector<double> system_index, seed_column, wall_column, phi_column, particle_column,
      packing_seed_column;
  std::map<std::string, std::vector<std::vector<double>>> per_system;
  std::string index_text = "system_index,label,dimension,sector_deg,domain,t_end_over_tau\n";
  const auto& snapshots =
      small && !o.small_snapshot_t_tau.empty() ? o.small_snapshot_t_tau : o.snapshot_t_tau;
  WallTimer total;
  const auto add_row = [&](std::size_t s, int seed, const StudyRun& run) {
    packing_seed_column.push_back(double(run.packing_seed));
    for (std::size_t k = 0; k < keys.size(); ++k) table[k].push_back(run.values[k]);
    per_system[systems[s]].push_back(run.values);
    system_index.push_back(double(s));
    seed_column.push_back(double(seed));
    wall_column.push_back(run.wall_s);
    phi_column.push_back(run.phi_achieved);
    particle_column.push_back(run.particles);
    const auto& row = run.values;
    fmt::print(
        "  {} seed {}: {} grains, V~_BW {:.4g}, V~_TEW_t {:.4g}, V~_RW {:.4g}, r~_cr {:.4g} ({:.1f} s)\n",
        systems[s], seed, run.particles, row[0], row[2], row[3], row[10], run.wall_s);
    std::fflush(stdout);
  };
  if (!sweeps.empty()) {
    // Each system's seeds from the first sweep that holds the system; a system no sweep holds is
    // left out of the figure (and said so), so that one folder need not hold every panel.
    const std::vector<std::string> wanted = std::move(systems);
    systems.clear();  // the systems found, in the study's order (add_row names systems[s])
    for (const auto& name : wanted) {
      const std::string label = model::format_label(model::parse_label(name));
      bool any = false;
      std::vector<std::string> collected;  // OUT/<label>/seed<k> written here
      for (const auto& sweep : sweeps) {
        const auto held = sweep_seeds(sweep, label);
        if (held.empty()) continue;
        const std::size_t s = systems.size();
        for (const int seed : held) {
          std::string why_not;
          const auto run = collect_run(sweep / "runs" / study::job_name(label, std::uint64_t(seed)),
                                       out / label / fmt::format("seed{}", seed), why_not);
          if (!run) {
            fmt::print("  {} seed {}: skipped, {}\n", label, seed, why_not);
            continue;
          }
          if (!any) {
            systems.push_back(label);
            const int dimension = model::parse_label(label).dimension;
            index_text +=
                fmt::format("{},{},{},{},{},{}\n", s, label, dimension,
                            dimension == 2 ? run->sector_deg : std::nan(""), run->domain, run->t_end_tau);
            any = true;
          }
          add_row(s, seed, *run);
          collected.push_back(fmt::format("seed{}", seed));
        }
        if (any) break;
      }
      if (!any) fmt::print("  {}: no finished run in the sweeps given; its panel is left out\n", label);
      // The plot scripts read every OUT/<label>/seed*: one left from an earlier study would join in.
      std::error_code error;
      for (const auto& entry : fs::directory_iterator(out / label, error)) {
        if (!any) break;  // not in systems.csv: no plot reads it
        const std::string name = entry.path().filename().string();
        require(
            name.rfind("seed", 0) != 0 ||
                std::find(collected.begin(), collected.end(), name) != collected.end(),
            "{}: '{}' is not a run of the sweeps given (left from an earlier study?): give another OUTDIR",
            o.name, entry.path().string());
      }
    }
    require(!systems.empty(),
            "{}: --from-runs: none of the study's systems has a finished run in the sweeps given", o.name);
  } else
    for (std::size_t s = 0; s < systems.size(); ++s) {
      const auto label = model::parse_label(systems[s]);
      index_text += fmt::format("{},{},{},{},{},{}\n", s, systems[s], label.dimension,
                                label.dimension == 2 ? o.sector_deg : 90.0,
                                label.dimension == 2 ? "sector" : "octant", t_end);
      for (int seed = 1; seed <= seeds; ++seed) {
        const fs::path folder = out / systems[s] / fmt::format("seed{}", seed);
        // A dense packing the radius-expansion packer cannot reach for this seed (it jams a few
        // thousandths short in the narrower wedges) is retried with another seed, recorded in the
        // table's packing_seed column.
        StudyRun run;
        int packing_seed = seed;
        for (int attempt = 0;; ++attempt) {
          try {
            run = label.dimension == 2 ? run_one<2>(o, systems[s], packing_seed, t_end, snapshots, folder)
                                       : run_one<3>(o, systems[s], packing_seed, t_end, {}, folder);
            break;
          } catch (const std::exception& e) {
            const bool packing = std::string(e.what()).find("packing") != std::string::npos;
            if (!packing || attempt >= 3) throw;
            fmt::print("  {} seed {}: {}; retrying with seed {}\n", systems[s], packing_seed, e.what(),
                       packing_seed + 100);
            packing_seed += 100;
          }
        }
        run.packing_seed = packing_seed;
        add_row(s, seed, run);
      }
    }
  io::CsvTable runs;
  runs.add_column("system_index", system_index);
  runs.add_column("seed", seed_column);
  runs.add_column("packing_seed", packing_seed_column);
  runs.add_column("phi0_achieved", phi_column);
  runs.add_column("particles", particle_column);
  for (std::size_t k = 0; k < keys.size(); ++k) runs.add_column(keys[k], table[k]);
  runs.add_column("wall_s", wall_column);
  io::write_csv(out / "table.csv", runs);
  io::write_file_atomic(out / "systems.csv", index_text);
  // Mean and sample standard deviation over the realizations that found the quantity (an
  // infinite r~_cr, a RW that died: not found), also as a markdown table.
  std::string stats = "label,quantity,mean,std,found,runs\n";
  std::string md = "| system | runs |";
  for (const auto& k : keys) md += " " + k + " |";
  md += "\n|---|---|";
  for (std::size_t k = 0; k < keys.size(); ++k) md += "---|";
  md += "\n";
  for (const auto& label : systems) {
    const auto& rows = per_system[label];
    md += fmt::format("| {} | {} |", label, rows.size());
    for (std::size_t k = 0; k < keys.size(); ++k) {
      double sum = 0.0, sum2 = 0.0;
      int n = 0;
      for (const auto& r : rows)
        if (std::isfinite(r[k])) sum += r[k], sum2 += r[k] * r[k], ++n;
      const double mean = n ? sum / n : std::nan("");
      const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1))) : std::nan("");
      stats += fmt::format("{},{},{},{},{},{}\n", label, keys[k], mean, sd, n, rows.size());
      if (n == 0)
        md += " - |";
      else if (n == 1)
        md +=
            fmt::format(" {:.3f}{} |", mean, rows.size() > 1 ? fmt::format(" ({}/{})", n, rows.size()) : "");
      else
        md += fmt::format(" {:.3f} ± {:.3f}{} |", mean, sd,
                          std::size_t(n) < rows.size() ? fmt::format(" ({}/{})", n, rows.size()) : "");
    }
    md += "\n";
  }
  io::write_file_atomic(out / "table_stats.md", md);
  io::write_file_atomic(out / "table_stats.csv", stats);
  fmt::print("{}: {} runs in {:.1f} s -> {}\n", o.name, system_index.size(), total.seconds(), out.string());
  if (render_plot("plot_" + o.name + ".py", out, o.name))
    fmt::print("  plot: {}\n", (out / (o.name + ".png")).string());
  return 0;
}

}  // namespace blastgran::examples
