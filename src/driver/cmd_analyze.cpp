// blastgran analyze DIR: recomputes the tracked wave quantities (paper section 5.1, Table 2,
// Appendix II) from a run folder's saved space-time field (DIR/field.csv, written by the run
// observer), prints them and writes DIR/analysis.json with waves.json, bands.csv, peaks.csv and
// fronts.csv (diag/run_analysis.hpp). With --update-summary it also rewrites the wave keys of
// DIR/summary.json (the run protocol's reading, by today's tracker; every other member kept as it
// was), so that a sweep folder's tables can be rebuilt after a tracker fix without rerunning.
#include <blastgran/diag/run_analysis.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/scene/run_observer.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

/// Largest moving-average window [samples] a field of `samples` samples supports: a quarter of
/// them (odd, >= 1); a wider window flattens every front into the series' ends.
int max_smoothing_samples(std::size_t samples) {
  const int quarter = static_cast<int>(std::min<std::size_t>(samples / 4, 1'000'001));
  return std::max(1, quarter % 2 == 1 ? quarter : quarter - 1);
}

/// The options against what the field can support (the value ranges: WaveTrackingOptions::validate).
void check_against_field(const diag::SpaceTimeField& field, const diag::WaveTrackingOptions& o,
                         double r_max) {
  const int widest = max_smoothing_samples(field.samples());
  require(o.smoothing_samples <= widest,
          "analyze: --smoothing {} samples must be at most {} (a quarter of the {} samples in field.csv)",
          o.smoothing_samples, widest, field.samples());
  std::size_t tracked = 0;
  for (double r : field.r) tracked += r <= r_max + 1e-12 ? 1 : 0;
  const std::size_t needed = std::min<std::size_t>(2, field.bands());
  require(
      tracked >= needed,
      "analyze: --r-max {} keeps {} of the {} bands of field.csv (at least {} needed to track a wave; the "
      "second band lies at r~ = {:.4g})",
      r_max, tracked, field.bands(), needed, needed > 0 ? field.r[needed - 1] : 0.0);
}

int analyze(const std::vector<std::string>& args) {
  namespace po = cli::po;
  std::string folder;
  std::string out;
  double r_max = 1.0;
  diag::WaveTrackingOptions o = scene::ObserverOptions::run_tracking_defaults();  // as `blastgran run`
  diag::ProfileCatchUpOptions p;
  po::options_description described("analyze");
  described.add_options()("dir", po::value(&folder), "run folder holding field.csv")(
      "out", po::value(&out), "where to write the analysis (default: the run folder)")(
      "r-max", cli::with_default(&r_max),
      "track waves on the bands with r~ <= this (0, 10]; at least 2 bands")(
      "smoothing", cli::with_default(&o.smoothing_samples),
      "moving-average window [samples, odd, at most a quarter of the field's samples]")(
      "arrival-fraction", cli::with_default(&o.arrival_fraction),
      "BW arrival: crossing of this fraction of a band's peak")(
      "release-fraction", cli::with_default(&o.release_fraction),
      "RW arrival: fall below this fraction of the peak")(
      "min-peak-fraction", cli::with_default(&o.min_peak_fraction),
      "ignore bands whose peak is below this fraction of the largest")(
      "distinct-peak-fraction", cli::with_default(&o.distinct_peak_fraction),
      "TEW_t caught up: a band's peak stands less than this fraction above its plateau, (0, 1)")(
      "tew-max-misses", cli::with_default(&o.tew_max_misses),
      "the TEW_t chain ends after more than this many bands in a row without a kink, [0, 100000]")(
      "profile-flatness", cli::with_default(&p.plateau_flatness),
      "profile reading: judge a profile only if its plateau line changes by at most this share of "
      "the crest, (0, 1]")("profile-plateau-from", cli::with_default(&p.plateau_from),
                           "profile reading: the plateau stretch starts this share of the way back "
                           "from the crest to the inner surface, [0, 1)")(
      "profile-plateau-to", cli::with_default(&p.plateau_to),
      "profile reading: ...and ends this share of the way back, (from, 1]")(
      "profile-min-reach", cli::with_default(&p.min_reach),
      "profile reading: \"never caught\" decides only if judged fronts reach this r~, [0, 1]")(
      "update-summary", po::bool_switch(),
      "also rewrite the wave keys of DIR/summary.json (default tracking options only)");
  po::positional_options_description positional;
  positional.add("dir", 1);
  po::variables_map values;
  if (!cli::parse_options("analyze", "DIR [--out DIR] [--r-max R] [tracking options] [--update-summary]",
                          described, args, values, &positional))
    return 0;
  require(!folder.empty(), "analyze: give the run folder (DIR holding field.csv)");
  const fs::path field_path = fs::path(folder) / "field.csv";
  require(fs::exists(field_path), "analyze: {} not found (run with the observer to write it)",
          field_path.string());
  require(r_max > 0.0 && r_max <= 10.0, "analyze: --r-max {} must lie in (0, 10]", r_max);
  o.validate();
  p.validate();
  const bool update_summary = values["update-summary"].as<bool>();
  if (update_summary) {
    // The summary holds the run protocol's reading: the run's own tracking options, into the run
    // folder. Every option given (on the command line or in --config) other than these is refused,
    // so that an option added later cannot slip into a summary.
    for (const auto& [flag, value] : values)
      require(flag == "dir" || flag == "update-summary" || flag == "config" || value.defaulted(),
              "analyze: --update-summary keeps the run's own reading: drop --{}", flag);
  }
  const fs::path summary_path = fs::path(folder) / "summary.json";
  // Read (and so checked) before anything is written.
  const io::Json run_summary =
      update_summary ? io::read_json_document_file(summary_path, "run summary") : io::Json::object();
  const fs::path target = out.empty() ? fs::path(folder) : fs::path(out);
  io::ensure_folder(target);  // fail on an unwritable folder before the analysis
  const auto field = diag::read_field_csv(field_path.string());
  check_against_field(field, o, r_max);
  const auto analysis = diag::analyze_field(field, o, r_max, p);
  auto summary = io::Json::object();
  summary["source"] = field_path.string();
  summary["samples"] = double(field.samples());
  summary["bands"] = double(field.bands());
  summary["tau_s"] = field.coordinates.tau_s;
  summary["R_in0_m"] = field.coordinates.R_in0_m;
  summary["R_out0_m"] = field.coordinates.R_out0_m;
  diag::write_analysis(target, analysis, summary);
  io::write_json_file(target / "analysis.json", summary);
  if (update_summary) {
    io::Json updated = run_summary;
    diag::add_analysis_keys(updated, analysis);  // the members write_analysis sets, in place
    updated["analysis_updated_by"] = fmt::format("blastgran {}", version_string);
    io::write_json_file(summary_path, updated);
  }
  fmt::print("blastgran analyze: {} ({} samples x {} bands, t~ up to {:.3g})\n", field_path.string(),
             field.samples(), field.bands(), field.t.empty() ? 0.0 : field.t.back());
  for (const auto& [key, value] : diag::summary_fields(analysis.waves))
    fmt::print("  {:<18} {}\n", key, value ? fmt::format("{:.4g}", *value) : std::string("null"));
  fmt::print("  {:<18} {}\n  {:<18} {}\n", "TEW_t_catches_BW", std::isfinite(analysis.waves.r_cr),
             "RW_reaches_inner_surface", analysis.waves.rw_reaches_inner_surface);
  const auto& c = analysis.catch_up;
  fmt::print("  {:<18} {:.4g} ({} profiles judged, {} inverted, fronts out to r~ {}; {})\n", "r_cr_profile",
             c.r_cr, c.samples.size(), c.inverted,
             c.reach ? fmt::format("{:.3g}", *c.reach) : std::string("none"),
             c.decided ? "decides" : "does not decide");
  if (update_summary) fmt::print("  updated: {}\n", summary_path.string());
  fmt::print("  results: {}\n", (target / "analysis.json").string());
  return 0;
}

const bool registered =
    cli::register_command({"analyze", "recompute the tracked waves from a run folder's field.csv", analyze});

}  // namespace
