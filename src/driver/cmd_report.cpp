// blastgran report DIR: the claims report of a sweep folder (issue 15), in place or (--out-dir D)
// into a folder of its own, which several folders (DIR DIR... --out-dir D) need: their tables
// merged into D, each system from one sweep. Reads DIR/sweep.json,
// DIR/table2.csv and DIR/runs.csv (study/sweep_table_read.hpp), renders the figures into
// DIR/figures/ by scripts/plot_sweep.py (argument vector, no shell) and writes
// DIR/paper_comparison.md (study/paper_comparison.hpp) atomically. The folder is the user's: it is
// locked as a sweep locks it, and only paper_comparison.md and figures/ are written. Without
// python or matplotlib the markdown is still written, with a one-line warning, exit 0.
#include <blastgran/core/process.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/io/read_file.hpp>
#include <blastgran/study/paper_comparison.hpp>
#include <blastgran/study/sweep_folder.hpp>
#include <blastgran/study/sweep_table_read.hpp>
#include <blastgran/version.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "cli.hpp"
#include "plot.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

/// Largest --note file [bytes]: a paragraph or two of provenance.
constexpr std::uint64_t max_note_bytes = 64 * 1024;

/// A sweep folder's record and tables, read and checked (nothing written).
struct SweepInput {
  study::SweepDescription description;
  std::string table_text, runs_text;  // table2.csv and runs.csv as read
};

SweepInput read_sweep(const fs::path& dir) {
  require(fs::is_directory(dir), "report: '{}' is not a folder (give a sweep folder)", dir.string());
  for (const char* name : {"sweep.json", "table2.csv", "runs.csv"})
    require(fs::exists(dir / name),
            "report: '{}' is not a sweep folder: no {} (made by blastgran sweep --out DIR)", dir.string(),
            name);
  const auto record = io::read_json_scalars_file(dir / "sweep.json", "sweep file");
  require(record.number("sweep_format") == 1.0,
          "report: '{}' is not a sweep file of this blastgran (sweep_format)", (dir / "sweep.json").string());
  const auto text = [](const std::optional<double>& x) {
    return x ? fmt::format("{}", *x) : std::string("?");
  };
  SweepInput in;
  in.description = {dir.string(),
                    record.string("systems").value_or("?"),
                    text(record.number("seeds")),
                    text(record.number("t_end_tau")),
                    text(record.number("sector_deg")),
                    record.string("domain").value_or("?"),
                    record.string("blastgran_version").value_or("?"),
                    version_string,
                    {},
                    record.string("scene_fnv1a").value_or("")};
  // A sweep's tables from before the profile reading are read in today's layout (with_profile_columns).
  in.table_text = study::with_profile_columns(
      io::read_regular_file(dir / "table2.csv", study::max_sweep_table_bytes, "sweep table"), true);
  in.runs_text = study::with_profile_columns(
      io::read_regular_file(dir / "runs.csv", study::max_sweep_table_bytes, "sweep table"), false);
  study::parse_table2(in.table_text, (dir / "table2.csv").string());  // checked here, parsed again merged
  study::parse_run_statuses(in.runs_text, (dir / "runs.csv").string());
  return in;
}

/// The CSV texts of several folders as one: the first header, every folder's rows in order; a
/// header that differs is refused (tables of another blastgran).
std::string merged_csv(const std::vector<SweepInput>& inputs, std::string SweepInput::*text,
                       const char* name) {
  std::string out, header;
  for (const auto& in : inputs) {
    const std::string& t = in.*text;
    const std::size_t end = t.find('\n');
    const std::string head = t.substr(0, end);
    if (header.empty()) {
      header = head;
      out = head + "\n";
    }
    require(head == header,
            "report: {} of '{}' has other columns than that of '{}': sweeps of another blastgran", name,
            in.description.folder, inputs.front().description.folder);
    if (end != std::string::npos) out += t.substr(end + 1);
    if (!out.ends_with('\n')) out += '\n';
  }
  return out;
}

int report(const std::vector<std::string>& args) {
  namespace po = cli::po;
  std::vector<std::string> folders;
  std::string out, out_dir, note_file, studies_dir;
  bool plot = true;
  po::options_description described("report");
  described.add_options()("dir", po::value(&folders)->multitoken(),
                          "sweep folder(s) (sweep.json, table2.csv, runs.csv, runs/)")(
      "out", po::value(&out), "the markdown file (default: DIR/paper_comparison.md)")(
      "out-dir", po::value(&out_dir),
      "the folder of the (merged) table2.csv, runs.csv, paper_comparison.md and figures/ (needed with "
      "several sweep folders; default: the one sweep folder)")("no-plot", po::bool_switch(),
                                                               "write the markdown only, no figures")(
      "note", po::value(&note_file),
      "a Markdown paragraph put under the title (the sweep's commit, machine, wall time), at most 64 kB")(
      "studies", po::value(&studies_dir),
      "the wave studies' folder of the same runs (render_figures.py's D/wave_studies): the statements about "
      "Figs. 10-20 from its per-run tables");
  po::positional_options_description positional;
  positional.add("dir", -1);
  po::variables_map values;
  if (!cli::parse_options("report",
                          "DIR [DIR ...] [--out FILE] [--out-dir D] [--no-plot] [--note FILE] [--studies D]",
                          described, args, values, &positional))
    return 0;
  plot = !values["no-plot"].as<bool>();
  require(!folders.empty(), "report: give the sweep folder (DIR, made by blastgran sweep --out DIR)");
  const bool merging = folders.size() > 1;
  require(!merging || !out_dir.empty(),
          "report: {} sweep folders are merged into one table: give the folder for it (--out-dir D)",
          folders.size());
  const bool separate = !out_dir.empty();  // the report goes into a folder of its own

  // Everything is read and checked before a folder is locked or written.
  std::vector<SweepInput> inputs;
  for (const auto& folder : folders) inputs.push_back(read_sweep(fs::path(folder)));
  const fs::path dir = separate ? fs::path(out_dir) : fs::path(folders.front());
  if (separate)
    for (const auto& folder : folders)
      require(!fs::exists(dir) || !fs::equivalent(dir, fs::path(folder)),
              "report: --out-dir '{}' is one of the sweep folders: give a folder of its own", out_dir);
  const std::string table_text =
      merging ? merged_csv(inputs, &SweepInput::table_text, "table2.csv") : inputs.front().table_text;
  const std::string runs_text =
      merging ? merged_csv(inputs, &SweepInput::runs_text, "runs.csv") : inputs.front().runs_text;
  const auto table = study::parse_table2(
      table_text, merging ? "the merged table2.csv" : (fs::path(folders.front()) / "table2.csv").string());
  {
    std::set<std::string> seen;
    for (const auto& row : table.rows)
      require(seen.insert(row.label).second,
              "report: {} is in more than one of the sweep folders: a system is reported from one sweep",
              row.label);
  }
  const auto statuses = study::parse_run_statuses(
      runs_text, merging ? "the merged runs.csv" : (fs::path(folders.front()) / "runs.csv").string());
  const fs::path markdown = out.empty() ? dir / "paper_comparison.md" : fs::path(out);
  require(!fs::is_directory(markdown), "report: --out '{}' is a folder (give the markdown file)",
          markdown.string());
  study::StudyMetrics studies;
  if (!studies_dir.empty()) {
    require(fs::is_directory(studies_dir), "report: --studies '{}' is not a folder", studies_dir);
    studies = study::read_study_metrics(studies_dir);
    require(!studies.empty(), "report: --studies '{}' holds none of {}", studies_dir,
            study::study_metrics_list());
  }
  std::string note;
  if (!note_file.empty()) {
    // Text for a reader of the report: bounded, and no control characters but line breaks and tabs.
    note = io::read_regular_file(note_file, max_note_bytes, "report note");
    for (const char c : note)
      require(c == '\n' || c == '\t' || static_cast<unsigned char>(c) >= 0x20,
              "report: --note '{}' holds a control character (byte {}): give a text file", note_file, int(c));
  }

  if (separate) io::ensure_folder(dir);
  io::FolderLock lock(dir);
  const auto ours = [separate](std::string_view name) {
    return name == "paper_comparison.md" || (separate && (name == "table2.csv" || name == "runs.csv"));
  };
  if (out.empty() || separate) io::remove_own_temporaries(dir, ours);
  if (separate) {
    io::write_file_atomic(dir / "table2.csv", table_text);
    io::write_file_atomic(dir / "runs.csv", runs_text);
  }
  auto figures = study::report_figures();
  if (plot) {
    io::ensure_folder(dir / "figures");
    const fs::path script = driver::plot_script("plot_sweep.py");
    std::vector<std::string> argv = {BLASTGRAN_PYTHON, script.string(), dir.string()};
    if (separate) argv.insert(argv.end(), folders.begin(), folders.end());  // where the runs are
    const auto result = run_program(argv);
    if (!result.ok())
      fmt::print(stderr,
                 "blastgran: warning: no figures: {} {} {} (exit {}; python with matplotlib needed); the "
                 "markdown is complete\n",
                 BLASTGRAN_PYTHON, script.string(), result.started ? "failed" : "could not be started",
                 result.exit_code);
  }
  const fs::path base = markdown.has_parent_path() ? markdown.parent_path() : fs::path(".");
  for (auto& f : figures) {
    const fs::path file = dir / f.file;
    std::error_code error;
    f.present = fs::is_regular_file(file, error) && fs::file_size(file, error) > 0;
    const fs::path relative = fs::proximate(file, base, error);
    if (!error) f.file = relative.generic_string();
  }
  std::vector<study::SweepDescription> sweeps;
  for (const auto& in : inputs) sweeps.push_back(in.description);
  io::write_file_atomic(markdown,
                        study::comparison_markdown(sweeps, note, table, statuses, figures, studies));
  int present = 0;
  for (const auto& f : figures) present += f.present ? 1 : 0;
  fmt::print("blastgran report: {} systems of {}; {} of {} figures; {}\n", table.rows.size(),
             merging ? fmt::format("{} sweep folders", folders.size())
                     : (fs::path(folders.front()) / "table2.csv").string(),
             present, figures.size(), markdown.string());
  return 0;
}

const bool registered = cli::register_command(
    {"report", "the claims report and figures of a sweep folder: paper_comparison.md, figures/", report});

}  // namespace
