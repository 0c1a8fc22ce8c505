// blastgran sweep: systems x seeds, each an independent `blastgran run` in DIR/runs/<label>-s<seed>/
// (so `analyze` and `resume` work on it), J at a time as worker processes of this executable
// (argument vectors, no shell), gathered by this process into DIR/runs.csv and DIR/table2.csv
// (study/sweep_table.hpp). Resumable run by run: a complete run is read back, one with a
// checkpoint resumed, the others started; killed and restarted with the same arguments it gives
// the same tables (each run on one thread, whose results are the reference). A --scene file sets
// what every run shares (grains, charge, explosive, numerics: a study's variant); DIR/scene.toml
// keeps its bytes, which every worker reads.
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/model/paper_systems.hpp>
#include <blastgran/scene/run.hpp>
#include <blastgran/study/job_runner.hpp>
#if defined(BLASTGRAN_HAVE_MPI)
#include <blastgran/study/mpi_pool.hpp>
#endif
#include <blastgran/study/sweep_folder.hpp>
#include <blastgran/study/sweep_table.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cli.hpp"
#include "mpi_session.hpp"
#include "scene_file.hpp"
#include "stop_signals.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

constexpr int max_seeds = 1000;
constexpr int max_jobs = 256;

/// The canonical labels of `--systems` ("all": the paper's 23), each once.
std::vector<std::string> parse_systems(const std::string& text) {
  std::vector<std::string> out;
  if (text == "all") {
    for (const auto& p : model::paper_systems)
      out.push_back(model::format_label(model::parse_label(p.label)));
    return out;
  }
  std::set<std::string> seen;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    require(!item.empty(), "sweep: --systems '{}' has an empty entry (give all or LABEL,LABEL,...)",
            io::printable(text));
    require(item != "all", "sweep: --systems 'all' cannot be combined with labels");
    const std::string label = model::format_label(model::parse_label(item));
    require(seen.insert(label).second,
            "sweep: --systems lists {} twice (each system once; --seeds N gives N runs of each)", label);
    out.push_back(label);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// Scene-file keys the sweep sets itself (its own options and the job's system and seed): a
/// --scene file that gives one is refused rather than silently overridden.
bool owned_by_sweep(const std::string& key) {
  static const std::set<std::string> owned = {
      "run.seed",           "run.t_end_tau", "run.threads",          "run.out",
      "run.vtk_every_tau",  "run.plot",      "grains.packing_route", "grains.packing_max_overlap_d",
      "grains.packing_file"};
  return key.rfind("geometry.", 0) == 0 || owned.count(key) > 0;
}

/// The settings every job shares: the defaults of `blastgran run`, with the --scene file's.
scene::RunOptions shared_options(const std::string& scene_path, const std::string& scene_text) {
  scene::RunOptions o;
  if (scene_path.empty()) return o;
  const auto keys = driver::apply_scene_text(scene_text, scene_path, o);
  for (const auto& key : keys.given)
    require(!owned_by_sweep(key),
            "sweep: scene file '{}' sets {}, which the sweep sets for each run (--systems, --seeds, "
            "--t-end, --sector, --domain, --packing-route): remove it from the file",
            scene_path, key);
  return o;
}

/// The scene of one job, as `blastgran run` would build it, checked before anything is written.
scene::RunOptions job_options(const scene::RunOptions& shared, const study::SweepArguments& a,
                              const std::string& label, std::uint64_t seed) {
  scene::RunOptions o = shared;
  auto& s = o.scene;
  s.label = label;
  s.seed = seed;
  s.sector_deg = a.sector_deg;
  s.domain = a.domain;
  s.t_end_tau = a.t_end_tau;
  s.packing_route = a.packing_route;
  s.packing_max_overlap = a.packing_max_overlap;
  s.threads = 1;
  s.resolve_geometry();
  scene::check_domain_options(s, s.geometry(), false, false);
  s = scene::resolve_run_length(s);
  o.vtk_every_tau = 0.0;
  o.plot = false;
  scene::check_run_length(o);
  return o;
}

/// This executable: the workers are copies of it.
fs::path own_executable() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  require(!error, "sweep: cannot find this executable (/proc/self/exe: {})", error.message());
  return exe;
}

int sweep(const std::vector<std::string>& args) {
  namespace po = cli::po;
  std::string systems = "all", out, scene_path;
  int seeds = 1, jobs = 1;
  study::SweepArguments a;
  po::options_description described("sweep");
  described.add_options()("systems", po::value(&systems)->default_value(systems),
                          "all (the paper's 23) or a comma-separated list of labels")(
      "seeds", cli::with_default(&seeds), "runs per system, seeds 1..N, N in [1, 1000]")(
      "jobs", cli::with_default(&jobs), "runs side by side (worker processes, one thread each), [1, 256]")(
      "t-end", cli::with_default(&a.t_end_tau), "run end [tau]; 0: automatic per system")(
      "sector", cli::with_default(&a.sector_deg), "2D systems: mirror wedge [deg], 360 or 180/n")(
      "domain", po::value(&a.domain)->default_value(a.domain), "3D systems: octant, 1/48 or full")(
      "packing-route", po::value(&a.packing_route)->default_value(a.packing_route),
      "overlap-free | overlap (past jamming keep the residual overlaps: the shells at 0.68)")(
      "packing-max-overlap", cli::with_default(&a.packing_max_overlap),
      "route overlap: largest pair overlap accepted [d_mean], (0, 0.2]")(
      "scene", po::value(&scene_path),
      "a TOML scene file applied to every run: grains, charge, explosive, numerics (not [geometry], "
      "seed, t_end, threads, out, frames, plot or the packing route and file, which the sweep sets)")(
      "out", po::value(&out), "sweep folder (runs/, logs/, sweep.json, runs.csv, table2.csv)");
  po::variables_map values;
  if (!cli::parse_options(
          "sweep",
          "[--systems all|LABEL,LABEL...] [--seeds N] [--jobs J] [--t-end TAU] [--sector DEG] "
          "[--domain D] [--packing-route overlap-free|overlap] [--scene FILE.toml] --out DIR",
          described, args, values))
    return 0;
  const auto world = driver::mpi_world();
#if defined(BLASTGRAN_HAVE_MPI)
  // Under mpirun: rank 0 is the sweep (folder, job list, tables); the others start the worker
  // processes it sends them (--jobs per rank) until it is done.
  if (world.rank > 0) {
    driver::install_stop_handlers();
    study::serve_jobs(std::clamp(jobs, 1, max_jobs), [] { return int(driver::stop_signal); });
    return 0;
  }
  std::optional<study::ServingRanks> serving;
  if (world.size > 1) serving.emplace();
#endif
  require(!out.empty(), "sweep: give the sweep folder (--out DIR)");
  require(seeds >= 1 && seeds <= max_seeds, "sweep: --seeds {} must lie in [1, {}]", seeds, max_seeds);
  require(jobs >= 1 && jobs <= max_jobs, "sweep: --jobs {} must lie in [1, {}]", jobs, max_jobs);
  require(a.packing_route == "overlap-free" || a.packing_route == "overlap",
          "sweep: --packing-route '{}' must be overlap-free or overlap", io::printable(a.packing_route));
  require(a.packing_max_overlap > 0.0 && a.packing_max_overlap <= 0.2,
          "sweep: --packing-max-overlap {} d_mean must lie in (0, 0.2]", a.packing_max_overlap);
  a.systems = parse_systems(systems);
  a.seeds = seeds;
  const std::string scene_text =
      scene_path.empty() ? std::string()
                         : io::read_regular_file(scene_path, driver::max_scene_file_bytes, "scene file");
  const scene::RunOptions shared = shared_options(scene_path, scene_text);
  if (!scene_path.empty()) a.scene_fnv1a = fmt::format("{:016x}", io::fnv1a64(scene_text));
  bool any_2d = false, any_3d = false;
  for (const auto& label : a.systems) (model::parse_label(label).dimension == 2 ? any_2d : any_3d) = true;
  require(any_2d || values["sector"].defaulted(),
          "sweep: --sector {} deg applies to cylindrical (C) systems, and --systems lists none",
          a.sector_deg);
  require(any_3d || values["domain"].defaulted(),
          "sweep: --domain '{}' applies to spherical (S) systems, and --systems lists none",
          io::printable(a.domain));
  // Every job's scene is checked before the folder is touched.
  for (const auto& label : a.systems) job_options(shared, a, label, 1);

  const fs::path dir(out);
  io::FolderLock lock(dir);
  io::remove_own_temporaries(dir, study::is_sweep_output);
  const fs::path record = dir / "sweep.json";
  if (fs::exists(record)) a.check_same_as(record);
  io::write_json_file(record, a.json());  // unchanged, or with more seeds
  io::ensure_folder(dir / "runs");
  io::ensure_folder(dir / "logs");
  const fs::path scene_copy = dir / "scene.toml";
  if (!scene_path.empty()) io::write_file_atomic(scene_copy, scene_text);  // the bytes sweep.json names

  // The job list, and the record of each from its folder (read back, or pending).
  std::vector<study::SweepJob> pending;
  std::vector<std::size_t> pending_index;
  std::vector<study::RunRecord> records;
  for (const auto& label : a.systems) {
    const auto g = model::parse_label(label);
    for (int seed = 1; seed <= a.seeds; ++seed) {
      study::SweepJob job{study::job_name(label, std::uint64_t(seed)), label, std::uint64_t(seed),
                          dir / "runs" / study::job_name(label, std::uint64_t(seed)), false};
      const auto state = study::job_state(job.folder);
      records.push_back(study::read_run_record(job.folder, label, job.seed, g.dimension,
                                               study::domain_name(g.dimension, a.sector_deg, a.domain),
                                               "pending"));
      if (state == study::JobState::fresh || state == study::JobState::resume) {
        job.resume = state == study::JobState::resume;
        pending_index.push_back(records.size() - 1);
        pending.push_back(std::move(job));
      }
    }
  }
  const auto write_tables = [&] {
    std::vector<study::SystemRow> rows;
    for (const auto& label : a.systems) rows.push_back(study::aggregate(label, records));
    io::write_file_atomic(dir / "runs.csv", study::runs_csv(records));
    io::write_file_atomic(dir / "table2.csv", study::table_csv(rows));
  };
  write_tables();
  const std::size_t total = records.size();
  fmt::print("blastgran sweep: {} systems x {} seeds = {} runs in {}; {} to run, {} at a time{}\n",
             a.systems.size(), a.seeds, total, (dir / "runs").string(), pending.size(), jobs * world.size,
             world.size > 1 ? fmt::format(" ({} on each of {} MPI ranks)", jobs, world.size) : std::string());
  std::fflush(stdout);

  const std::string exe = own_executable().string();
  const study::ProcessPool::Command command = [&](const study::SweepJob& job) -> std::vector<std::string> {
    if (job.resume) return {exe, "resume", job.folder.string(), "--threads", "1", "--no-plot"};
    const auto o = job_options(shared, a, job.label, job.seed);
    std::vector<std::string> argv = {exe,       "run",    "--system",
                                     job.label, "--seed", fmt::format("{}", job.seed)};
    if (!scene_path.empty()) argv.insert(argv.end(), {"--scene", scene_copy.string()});
    if (o.scene.geometry().dimension == 2)
      argv.insert(argv.end(), {"--sector", fmt::format("{}", a.sector_deg)});
    else
      argv.insert(argv.end(), {"--domain", a.domain});
    if (a.packing_route != "overlap-free")
      argv.insert(argv.end(), {"--packing-route", a.packing_route, "--packing-max-overlap",
                               fmt::format("{}", a.packing_max_overlap)});
    argv.insert(argv.end(), {"--t-end", fmt::format("{}", a.t_end_tau), "--threads", "1", "--out",
                             job.folder.string(), "--no-plot", "--vtk-every", "0"});
    return argv;
  };
  const study::ProcessPool::Log log = [&](const study::SweepJob& job) {
    return dir / "logs" / (job.name + ".log");
  };
  std::unique_ptr<study::JobRunner> runner = std::make_unique<study::ProcessPool>(jobs, command, log);
#if defined(BLASTGRAN_HAVE_MPI)
  if (world.size > 1) runner = std::make_unique<study::MpiPool>(jobs, command, log);
#endif
  driver::install_stop_handlers();
  std::size_t done = total - pending.size();
  int failed = 0;
  runner->run(
      pending,
      [&](const study::JobEnd& end) {
        const auto& job = pending[end.index];
        auto& r = records[pending_index[end.index]];
        const bool stopped = end.exit_code > 128 && end.exit_code < 160;
        r = study::read_run_record(job.folder, r.label, r.seed, r.dimension, r.domain,
                                   stopped ? "interrupted" : "failed");
        if (r.complete()) ++done;
        if (r.status == "failed") ++failed;
        write_tables();  // after every run: the tables show the sweep as far as it has come
        fmt::print("  [{}/{}] {}: {} (exit {}; log {})\n", done, total, job.name, r.status, end.exit_code,
                   (dir / "logs" / (job.name + ".log")).string());
        std::fflush(stdout);
      },
      [] { return int(driver::stop_signal); });
  if (const int signal = driver::stop_signal) {
    fmt::print(stderr, "sweep: interrupted by {}: {} of {} runs complete; continue with the same command\n",
               driver::signal_name(signal), done, total);
    return 128 + signal;
  }
  fmt::print("  tables: {}, {}\n", (dir / "runs.csv").string(), (dir / "table2.csv").string());
  if (failed > 0) {
    fmt::print(stderr, "sweep: {} of {} runs failed (their logs in {}; remove a run's folder to retry it)\n",
               failed, total, (dir / "logs").string());
    return 1;
  }
  return 0;
}

const bool registered = cli::register_command(
    {"sweep", "systems x seeds, resumable, J runs at a time: runs.csv and table2.csv", sweep});

}  // namespace
