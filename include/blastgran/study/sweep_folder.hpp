#pragma once
// A sweep's folder: DIR/sweep.json (the arguments that define its jobs), DIR/runs/<label>-s<seed>/
// (one `blastgran run` folder per job), DIR/logs/<label>-s<seed>.log (a worker's output),
// DIR/runs.csv and DIR/table2.csv (study/sweep_table.hpp), and DIR/scene.toml (the copy of a
// --scene file that every run reads). What state a job's folder is in, and
// its record for the tables, are read here; nothing in the folder is deleted but the
// temporaries of our own atomic writes.
#include <blastgran/core/error.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/study/sweep_table.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::study {

/// The files a sweep writes into DIR (their atomic writes' temporaries are ours to remove).
inline bool is_sweep_output(std::string_view name) {
  return name == "sweep.json" || name == "runs.csv" || name == "table2.csv" || name == "scene.toml";
}

/// What defines a sweep's jobs and their results (not --jobs: how many run at a time does not
/// change a result, each run being on one thread).
struct SweepArguments {
  std::vector<std::string> systems;  // canonical labels (model::format_label)
  int seeds = 1;
  double t_end_tau = 0.0;  // 0: automatic per system
  double sector_deg = 22.5;
  std::string domain = "1/48";
  std::string packing_route = "overlap-free";  // scene::SceneOptions::packing_route
  double packing_max_overlap = 0.05;           // [d_mean], route overlap only
  std::string scene_fnv1a;                     // FNV-1a (hex) of the --scene file's bytes; "" = none

  std::string systems_joined() const {
    std::string out;
    for (const auto& s : systems) out += (out.empty() ? "" : ",") + s;
    return out;
  }

  io::Json json() const {
    auto j = io::Json::object();
    j["sweep_format"] = 1;
    j["blastgran_version"] = version_string;
    j["systems"] = systems_joined();
    j["seeds"] = seeds;
    j["t_end_tau"] = t_end_tau;
    j["sector_deg"] = sector_deg;
    j["domain"] = domain;
    j["packing_route"] = packing_route;
    j["packing_max_overlap_d"] = packing_max_overlap;
    j["scene_fnv1a"] = scene_fnv1a;
    return j;
  }

  /// Refuses (InputError, one line naming the first difference) a sweep.json of other arguments;
  /// a larger --seeds is accepted (the caller then rewrites sweep.json).
  void check_same_as(const std::filesystem::path& file) const {
    const auto old = io::read_json_scalars_file(file, "sweep file");
    const std::string folder = file.parent_path().string();
    require(old.number("sweep_format") == 1.0,
            "sweep: '{}' is not a sweep file of this blastgran (sweep_format)", file.string());
    const auto differ = [&](const char* option, const std::string& was, const std::string& now) {
      fail(
          "sweep: '{}' holds a sweep with {} {}, not {}: restart it with the same arguments, or choose "
          "another --out",
          folder, option, was, now);
    };
    const auto text = [](const std::optional<double>& x) {
      return x ? fmt::format("{}", *x) : std::string("(none)");
    };
    const std::string old_systems = old.string("systems").value_or("(none)");
    if (old_systems != systems_joined()) differ("--systems", old_systems, systems_joined());
    // More seeds extend the sweep (seeds old+1..N join it); fewer would orphan runs.
    if (!(old.number("seeds") <= double(seeds)))
      fail(
          "sweep: '{}' holds a sweep with --seeds {}, more than {}: give at least {} (more seeds extend a "
          "sweep), or choose another --out",
          folder, text(old.number("seeds")), seeds, text(old.number("seeds")));
    if (old.number("t_end_tau") != t_end_tau)
      differ("--t-end", text(old.number("t_end_tau")), fmt::format("{}", t_end_tau));
    if (old.number("sector_deg") != sector_deg)
      differ("--sector", text(old.number("sector_deg")), fmt::format("{}", sector_deg));
    const std::string old_domain = old.string("domain").value_or("(none)");
    if (old_domain != domain) differ("--domain", old_domain, domain);
    // Absent from the sweep.json of earlier versions: their sweeps were overlap-free.
    const std::string old_route = old.string("packing_route").value_or("overlap-free");
    if (old_route != packing_route) differ("--packing-route", old_route, packing_route);
    const double old_bound = old.number("packing_max_overlap_d").value_or(0.05);
    if (packing_route == "overlap" && old_bound != packing_max_overlap)
      differ("--packing-max-overlap", fmt::format("{}", old_bound), fmt::format("{}", packing_max_overlap));
    // Absent from earlier versions' sweep.json: no scene file.
    const std::string old_scene = old.string("scene_fnv1a").value_or("");
    const auto scene_text = [](const std::string& hash) {
      return hash.empty() ? std::string("no scene file") : "a scene file of FNV-1a " + hash;
    };
    if (old_scene != scene_fnv1a) differ("--scene", scene_text(old_scene), scene_text(scene_fnv1a));
  }
};

/// The domain column of runs.csv: "22.5-mirror" for a 2D mirror wedge, "full" for the full ring,
/// the 3D domain name otherwise.
inline std::string domain_name(int dimension, double sector_deg, const std::string& domain) {
  if (dimension == 3) return domain;
  return sector_deg == 360.0 ? std::string("full") : fmt::format("{}-mirror", sector_deg);
}

/// A job's folder (and log) name under DIR/runs/ (DIR/logs/): "<label>-s<seed>".
inline std::string job_name(const std::string& label, std::uint64_t seed) {
  return fmt::format("{}-s{}", label, seed);
}

/// Where a job's folder stands.
enum class JobState { fresh, resume, complete, failed };

/// complete: summary.json (written last, only by a finished run); failed: status.json says
/// "failed" (a run fails again the same way on one thread: not re-run; remove the folder to
/// retry); resume: a checkpoint.bin; fresh: anything else (nothing, or a run stopped before
/// its first checkpoint).
inline JobState job_state(const std::filesystem::path& folder) {
  namespace fs = std::filesystem;
  if (fs::exists(folder / "summary.json")) return JobState::complete;
  if (fs::exists(folder / "status.json") &&
      io::read_json_scalars_file(folder / "status.json", "status file").string("status") == "failed")
    return JobState::failed;
  if (fs::exists(folder / "checkpoint.bin")) return JobState::resume;
  return JobState::fresh;
}

/// The record of job `job` (label, seed) from its folder; `status` "pending" or "interrupted" is
/// kept unless the folder shows the run complete or failed. A summary of another system or seed
/// is refused (a folder copied in would pose as this job).
inline RunRecord read_run_record(const std::filesystem::path& folder, const std::string& label,
                                 std::uint64_t seed, int dimension, const std::string& domain,
                                 const std::string& status) {
  RunRecord r;
  r.label = label;
  r.seed = seed;
  r.dimension = dimension;
  r.domain = domain;
  r.status = status;
  const JobState state = job_state(folder);
  if (state == JobState::failed) r.status = "failed";
  if (state != JobState::complete) return r;
  const auto summary_path = folder / "summary.json";
  const auto s = io::read_json_scalars_file(summary_path, "run summary");
  const std::string got = s.string("label").value_or("(none)");
  const auto got_seed = s.number("seed");
  require(got == label && got_seed && *got_seed == double(seed),
          "sweep: '{}' is a run of {} seed {}, not of {} seed {}: move that folder away (the sweep never "
          "deletes a folder)",
          summary_path.string(), io::printable(got), got_seed ? fmt::format("{}", *got_seed) : "(none)",
          label, seed);
  r.status = "complete";
  r.t_end_over_tau = s.number("t_end_over_tau");
  // The whole run's wall time: every leg of a resumed run (summaries before run format 6 have
  // only the last leg's wall_s).
  r.wall_s = s.number("wall_total_s");
  if (!r.wall_s) r.wall_s = s.number("wall_s");
  r.particle_steps_per_s = s.number("particle_steps_per_s");
  r.steps = s.number("steps");
  r.particles = s.number("particles");
  for (auto q : table_quantities) r.values[std::string(q)] = s.number(std::string(q));
  r.values["r_in_REW_h"] = s.number("r_in_REW_h");
  r.values["V_mean_over_V_G_phi"] = s.number("V_mean_over_V_G_phi");
  r.values["r_cr_profile"] = s.number("r_cr_profile");
  // Judged: the reading decides (it found the catch-up, or its judged fronts reached far enough
  // out for "never caught" to mean something; catch_up_decided). Summaries written before that
  // key existed lack the reach, so their readings are not counted.
  r.profile_judged = s.boolean("catch_up_decided").value_or(false);
  r.converged = s.boolean("converged");
  r.BW_record_ended = s.boolean("BW_record_ended");
  r.RW_record_ended = s.boolean("RW_record_ended");
  return r;
}

}  // namespace blastgran::study
