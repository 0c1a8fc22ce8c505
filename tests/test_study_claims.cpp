// The claims report's numbers (study/claims.hpp) on synthetic sweeps whose drops, standard errors
// and verdicts are computed by hand in the comments; table2.csv is made by the sweep's own writer
// (study/sweep_table.hpp) and read back by study/sweep_table_read.hpp, so the round trip is tested
// too. Tolerances: the writer prints 9 significant digits, so a mean read back is within 1e-8
// relative of the exact value, and everything computed from it within a few 1e-8.
#include <blastgran/core/error.hpp>
#include <blastgran/study/claims.hpp>
#include <blastgran/study/paper_comparison.hpp>
#include <blastgran/study/sweep_folder.hpp>
#include <blastgran/study/sweep_table.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "input_error.hpp"
#include "scratch_folder.hpp"

using namespace blastgran;
using study::RunRecord;
using study::Verdict;

namespace {

constexpr double digits_tolerance = 1e-7;  // 9 printed digits, then a few operations

RunRecord run(const std::string& label, std::uint64_t seed,
              std::map<std::string, std::optional<double>> values) {
  RunRecord r;
  r.label = label;
  r.seed = seed;
  r.status = "complete";
  r.values = std::move(values);
  r.BW_record_ended = false;
  r.RW_record_ended = false;
  return r;
}

/// table2.csv text of `runs` by the sweep's writer, systems in the order given.
std::string table_text(const std::vector<RunRecord>& runs, const std::vector<std::string>& labels) {
  std::vector<study::SystemRow> rows;
  for (const auto& l : labels) rows.push_back(study::aggregate(l, runs));
  return study::table_csv(rows);
}

// A small sweep:
//  C-12-50-0.84:  V_BW 0.50, 0.52, 0.48 -> mean 0.5, sd 0.02, se 0.02/sqrt(3); V_RW found twice
//  C-12-50-0.52:  V_BW 0.30, 0.28, 0.32 -> mean 0.3, sd 0.02; the RW dies (V_RW absent in all 3)
//  C-12-220-0.84: V_BW 0.55, 0.57, 0.53 -> mean 0.55 (faster than the thin ring: opposite)
//  C-48-150-0.84: V_BW missing (the record ended in both runs)
//  S-12-24-0.6, S-12-84-0.6: one run each (the 3D claim at another phi0, no error bar)
std::vector<RunRecord> example_runs() {
  std::vector<RunRecord> runs;
  const double thin[] = {0.50, 0.52, 0.48}, loose[] = {0.30, 0.28, 0.32}, thick[] = {0.55, 0.57, 0.53};
  for (int k = 0; k < 3; ++k) {
    runs.push_back(run("C-12-50-0.84", k + 1,
                       {{"V_BW", thin[k]},
                        {"V_TEW_t", thin[k] + 0.2},
                        {"V_RW", k < 2 ? std::optional(0.4) : std::nullopt},
                        {"V_mean_over_V_G_phi", 1.0 + 0.01 * k}}));
    runs.push_back(run("C-12-50-0.52", k + 1, {{"V_BW", loose[k]}, {"V_mean_over_V_G_phi", 0.7}}));
    runs.push_back(run("C-12-220-0.84", k + 1, {{"V_BW", thick[k]}}));
  }
  for (int k = 0; k < 2; ++k) {
    auto r = run("C-48-150-0.84", k + 1, {});
    r.BW_record_ended = true;
    runs.push_back(r);
  }
  runs.push_back(run("S-12-24-0.6", 1, {{"V_BW", 0.4}}));
  runs.push_back(run("S-12-84-0.6", 1, {{"V_BW", 0.3}}));
  return runs;
}

const std::vector<std::string> example_labels = {"C-12-50-0.84",  "C-12-50-0.52", "C-12-220-0.84",
                                                 "C-48-150-0.84", "S-12-24-0.6",  "S-12-84-0.6"};

study::Table2 example_table() {
  return study::parse_table2(table_text(example_runs(), example_labels), "t.csv");
}

/// Checks that `expr` throws an InputError whose one-line message holds `part`.
#define CHECK_INPUT_ERROR(expr, part)                                                \
  do {                                                                               \
    const std::string message = blastgran::testing::error_of([&] { (void)(expr); }); \
    INFO(message);                                                                   \
    CHECK(message.find(part) != std::string::npos);                                  \
    CHECK(message.find('\n') == std::string::npos);                                  \
  } while (false)

const study::Claim& claim(const std::vector<study::Claim>& claims, const std::string& id) {
  for (const auto& c : claims)
    if (c.id == id) return c;
  FAIL("no claim " << id);
  return claims.front();
}

}  // namespace

TEST_CASE("table2.csv reads back what the sweep wrote", "[study][claims]") {
  const auto table = example_table();
  REQUIRE(table.rows.size() == 6);
  const auto* row = table.find("C-12-50-0.84");
  REQUIRE(row);
  CHECK(row->n_runs() == 3);
  const auto e = study::estimate(*row, "V_BW");
  REQUIRE(e.mean);
  CHECK(*e.mean == Approx(0.5).epsilon(digits_tolerance));
  CHECK(*e.sd == Approx(0.02).epsilon(digits_tolerance));
  CHECK(e.n == 3);
  CHECK(*e.se() == Approx(0.02 / std::sqrt(3.0)).epsilon(digits_tolerance));
  // A missing quantity: no mean, no sd, n = 0; a lone run: a mean without sd or se.
  const auto none = study::estimate(*table.find("C-48-150-0.84"), "V_BW");
  CHECK(!none.mean);
  CHECK(none.n == 0);
  const auto lone = study::estimate(*table.find("S-12-24-0.60"), "V_BW");  // another spelling of the label
  CHECK(lone.mean);
  CHECK(!lone.se());
  // The Gurney ratio has no _found column: n is n_runs.
  const auto g = study::estimate(*row, "V_mean_over_V_G_phi");
  CHECK(g.n == 3);
  CHECK(*g.mean == Approx(1.01).epsilon(digits_tolerance));
}

TEST_CASE("relative drops carry both rows' standard errors", "[study][claims]") {
  const auto claims = study::paper_claims(example_table());
  // phi0 0.84 -> 0.52 at R_in 12 mm: d = 1 - 0.3/0.5 = 0.4;
  // se_d = 0.6 sqrt((0.011547/0.3)^2 + (0.011547/0.5)^2) = 0.026932; |0.4 - 0.426| = 0.026 <= 2 se_d.
  const auto& phi = claim(claims, "vbw-phi0-12");
  REQUIRE(phi.value);
  CHECK(*phi.value == Approx(0.4).epsilon(digits_tolerance));
  CHECK(*phi.se == Approx(0.02693201316896554).epsilon(digits_tolerance));
  CHECK(phi.verdict == Verdict::agrees);
  // M/C 21 -> 436: d = 1 - 0.55/0.5 = -0.1 (the thick ring is faster): opposite to the paper's +22.2 %;
  // se_d = 1.1 sqrt((0.011547/0.55)^2 + (0.011547/0.5)^2) = 0.034332.
  const auto& mc = claim(claims, "vbw-mc-2d");
  CHECK(*mc.value == Approx(-0.1).epsilon(digits_tolerance));
  CHECK(*mc.se == Approx(0.03433171517222329).epsilon(digits_tolerance));
  CHECK(mc.verdict == Verdict::opposite);
  // C-48-150-0.84 has no V_BW: inconclusive, and the 0.52 system is not in the sweep: not measured.
  CHECK(claim(claims, "vbw-phi0-48").verdict == Verdict::not_measured);
  // 3D at phi0 = 0.6 instead of 0.68: d = 1 - 0.3/0.4 = 0.25, no error bar -> same trend, differs; said so.
  const auto& s = claim(claims, "vbw-mc-3d");
  CHECK(*s.value == Approx(0.25).epsilon(digits_tolerance));
  CHECK(s.verdict == Verdict::same_trend_differs);
  CHECK(s.note.find("phi0 = 0.6") != std::string::npos);
  CHECK(s.note.find("no error bar") != std::string::npos);
}

TEST_CASE("the verdict rules on hand-made estimates", "[study][claims]") {
  using study::Estimate;
  // A drop without error bars on one side: se from the other alone, flagged incomplete.
  const auto d = study::relative_drop(Estimate{0.3, std::nullopt, 1}, Estimate{0.5, 0.02, 4});
  REQUIRE(d);
  CHECK(d->value == Approx(0.4));
  CHECK(d->se == Approx(0.6 * (0.01 / 0.5)));  // se_b = 0.02/sqrt(4) = 0.01
  CHECK(!d->complete_error);
  CHECK(study::drop_verdict(*d, 0.41) == Verdict::agrees);               // |0.4 - 0.41| = 0.01 <= 2 * 0.012
  CHECK(study::drop_verdict(*d, 0.42) == Verdict::agrees);               // 0.02 <= 0.024 (beyond 1 se)
  CHECK(study::drop_verdict(*d, 0.425) == Verdict::same_trend_differs);  // 0.025 > 0.024
  CHECK(study::drop_verdict(*d, 0.5) == Verdict::same_trend_differs);
  CHECK(study::drop_verdict(*d, -0.2) == Verdict::opposite);
  CHECK(!study::relative_drop(Estimate{std::nullopt, std::nullopt, 0}, Estimate{0.5, 0.02, 4}));
  // Orderings: B - A = 0.1 with se = sqrt(0.03^2 + 0.04^2) = 0.05: exactly 2 se is not beyond it.
  const auto diff = study::difference(Estimate{0.4, 0.06, 4}, Estimate{0.5, 0.08, 4});
  REQUIRE(diff);
  CHECK(diff->se == Approx(0.05));
  CHECK(study::ordering_verdict({0.1, 0.05}) == Verdict::inconclusive);
  CHECK(study::ordering_verdict({0.11, 0.05}) == Verdict::agrees);
  CHECK(study::ordering_verdict({-0.11, 0.05}) == Verdict::opposite);
  // Trends: missing values are skipped, equal neighbours count against.
  const auto t = study::trend({0.5, std::nullopt, 0.4, 0.4, 0.3}, false);
  CHECK(t.steps == 3);
  CHECK(t.with == 2);
  CHECK(study::trend_verdict(t) == Verdict::same_trend_differs);
  CHECK(study::trend_verdict(study::trend({0.1, 0.2}, false)) == Verdict::opposite);
  CHECK(study::trend_verdict(study::trend({0.1}, false)) == Verdict::not_measured);
}

TEST_CASE("wave events, the Gurney ratio and absent systems", "[study][claims]") {
  const auto claims = study::paper_claims(example_table());
  // The RW dies in every run of C-12-50-0.52: agrees; C-12-50-0.4 and 0.6 are not in the sweep.
  CHECK(claim(claims, "rw-dies-0.52").verdict == Verdict::agrees);
  CHECK(claim(claims, "rw-dies-0.4").verdict == Verdict::not_measured);
  // C-12-50-0.84 is "not caught" (r_cr absent in all 3 runs): agrees.
  CHECK(claim(claims, "rcr-12-0.84").verdict == Verdict::agrees);
  // C-48-150-0.84's records ended before the BW settled: neither caught nor not caught.
  CHECK(claim(claims, "rcr-48-0.84").verdict == Verdict::inconclusive);
  CHECK(claim(claims, "rcr-48-0.84").ours.find("2 record ended") != std::string::npos);
  // Other systems' RW: found in 2 of 3 runs of C-12-50-0.84 and none of the rest: inconclusive.
  CHECK(claim(claims, "rw-reaches-others").verdict == Verdict::inconclusive);
  // Gurney (2D): C-12-50-0.84 at 1.01 is within 10 %, C-12-50-0.52 at 0.7 is not: differs.
  const auto& g = claim(claims, "gurney-2d");
  CHECK(g.verdict == Verdict::differs);
  CHECK(g.ours.find("1 within") != std::string::npos);
  CHECK(claim(claims, "gurney-3d").verdict == Verdict::not_measured);  // the S runs have no ratio
  // TEW_t faster by 0.2 exactly in each run of C-12-50-0.84 (sd 0.02): one system of one.
  CHECK(claim(claims, "tew-faster").verdict == Verdict::agrees);
  // The slowest BW: C-12-50-0.4 is not in the sweep.
  CHECK(claim(claims, "vbw-slowest").verdict == Verdict::not_measured);
  // Statements table2.csv cannot settle.
  CHECK(claim(claims, "ppeak-decay").verdict == Verdict::needs_study);
}

TEST_CASE("the markdown shows table2.csv's numbers", "[study][claims]") {
  const auto table = example_table();
  study::SweepDescription sweep{
      "dir", "C-12-50-0.84", "3", "0", "22.5", "1/48", "0.1.0", "0.1.0", "Made on the test machine.", ""};
  const auto md = study::comparison_markdown(
      sweep, table, {{"C-12-50-0.84", {{"complete", 3}, {"failed", 1}}}}, study::report_figures());
  CHECK(md.find("| vbw-phi0-12 |") != std::string::npos);
  CHECK(md.find("40.0 +- 2.7 %") != std::string::npos);  // d = 0.4, se 0.0269
  CHECK(md.find("| C-12-50-0.84 | 22.8 | 0.500 +- 0.020 (n = 3) |") != std::string::npos);
  CHECK(md.find("3 / 1 / 0") != std::string::npos);
  CHECK(md.find("not rendered") != std::string::npos);
  // The note (report --note) is its own paragraph right after the sweep's.
  CHECK(md.find("tau (0: automatic per system)") < md.find("\n\nMade on the test machine.\n\n## Claims"));
  CHECK(md.find("\n\nMade on the test machine.\n\n## Claims") != std::string::npos);
}

TEST_CASE("a table2.csv that is not the writer's is refused naming file, line and value", "[study][claims]") {
  const std::string good = table_text(example_runs(), example_labels);
  // A column renamed.
  std::string renamed = good;
  renamed.replace(renamed.find("V_BW_sd"), 7, "V_BW_SD");
  CHECK_INPUT_ERROR(study::parse_table2(renamed, "t.csv"), "column 5 is 'V_BW_SD'");
  // A number that does not parse, on line 2.
  std::string bad = good;
  const auto line2 = bad.find('\n') + 1;
  const auto first_comma = bad.find(',', line2);
  const auto n_runs_end = bad.find(',', first_comma + 1);
  const auto n_inc_end = bad.find(',', n_runs_end + 1);
  const auto mean_end = bad.find(',', n_inc_end + 1);
  bad.replace(n_inc_end + 1, mean_end - n_inc_end - 1, "0.5x");
  CHECK_INPUT_ERROR(study::parse_table2(bad, "t.csv"),
                    "line 2, column 4 (V_BW_mean): '0.5x' is not a number");
  // A truncated row.
  CHECK_INPUT_ERROR(study::parse_table2(good.substr(0, good.size() - 20), "t.csv"),
                    "fields where the header has");
  // Counts that do not add up.
  std::string counts = good;
  counts.replace(first_comma + 1, 1, "7");
  CHECK_INPUT_ERROR(study::parse_table2(counts, "t.csv"), "not n_runs = 7");
  // A label twice, and a label that is not one.
  const auto header_end = good.find('\n') + 1;
  const std::string row2 = good.substr(header_end, good.find('\n', header_end) + 1 - header_end);
  CHECK_INPUT_ERROR(study::parse_table2(good + row2, "t.csv"), "appears twice");
  CHECK_INPUT_ERROR(study::parse_table2(good.substr(0, header_end) + "X" + row2, "t.csv"),
                    "column 1 (label)");
  CHECK_INPUT_ERROR(study::parse_table2("", "t.csv"), "is empty");
  // runs.csv statuses.
  CHECK_INPUT_ERROR(study::parse_run_statuses("label,status\nC-12-50-0.84,done\n", "r.csv"),
                    "'done' is not complete");
  CHECK(study::parse_run_statuses("label,status\nC-12-50-0.84,failed\n", "r.csv")
            .at("C-12-50-0.84")
            .at("failed") == 1);
}

TEST_CASE("equal threshold medians (neither reached: inf and inf) are inconclusive, not opposite",
          "[study][claims]") {
  // V_TEW_t below V_BW: the TEW_t never catches the BW, R_out,th^II = inf in both geometries.
  std::vector<RunRecord> runs;
  const std::vector<std::string> labels = {"C-12-50-0.84", "S-12-24-0.6"};
  for (const auto& label : labels)
    runs.push_back(
        run(label, 1,
            {{"V_BW", 0.5}, {"V_TEW_t", 0.4}, {"t_DW_in", 0.5}, {"t_REW_h_in", 0.7}, {"r_in_REW_h", 0.01}}));
  const auto table = study::parse_table2(table_text(runs, labels), "t.csv");
  const auto claims = study::paper_claims(table);
  const auto& c = claim(claims, "thII-sphere");
  INFO(c.ours);
  CHECK(c.ours.find("inf (S-12) vs inf") != std::string::npos);
  CHECK(c.verdict == Verdict::inconclusive);
}

TEST_CASE("the catch-up read off the profiles: counted over the runs that carry it", "[study][claims]") {
  // C-48-150-0.52: 3 runs carry the profile reading, caught in 2 (r~_cr,profile 0.3 and 0.5:
  // mean 0.4, sd 0.1414); a fourth run's summary predates it and is not counted.
  // C-12-50-0.84: 2 runs carry it, caught in neither. C-48-150-0.84: none carries it.
  std::vector<RunRecord> runs;
  const std::optional<double> caught[] = {0.3, std::nullopt, 0.5};
  for (int k = 0; k < 3; ++k) {
    auto r = run("C-48-150-0.52", k + 1, {{"V_BW", 0.16}, {"r_cr_profile", caught[k]}});
    r.profile_judged = true;
    runs.push_back(r);
  }
  runs.push_back(run("C-48-150-0.52", 4, {{"V_BW", 0.16}, {"r_cr_profile", 0.9}}));  // not judged
  for (int k = 0; k < 2; ++k) {
    auto r = run("C-12-50-0.84", k + 1, {{"V_BW", 0.5}});
    r.profile_judged = true;
    runs.push_back(r);
  }
  runs.push_back(run("C-48-150-0.84", 1, {{"V_BW", 0.5}}));
  const auto row = study::aggregate("C-48-150-0.52", runs);
  CHECK(row.profile_judged == 3);
  CHECK(row.r_cr_profile.found == 2);
  CHECK(*row.r_cr_profile.mean == Approx(0.4));
  CHECK(*row.r_cr_profile.sd == Approx(std::sqrt(0.02)));
  // runs.csv's last column: r~_cr,profile, inf where judged and never caught, empty where the
  // run's summary predates the reading.
  std::vector<std::string> lines;
  const auto csv = study::runs_csv(runs);
  for (std::size_t at = 0, end; (end = csv.find('\n', at)) != std::string::npos; at = end + 1)
    lines.push_back(csv.substr(at, end - at));
  REQUIRE(lines.size() == 8);
  CHECK(lines[0].ends_with(",RW_record_ended,r_cr_profile"));
  CHECK(lines[1].ends_with(",0.3"));
  CHECK(lines[2].ends_with(",inf"));
  CHECK(lines[4].ends_with(",0,0,"));  // seed 4: not judged
  const auto table =
      study::parse_table2(table_text(runs, {"C-48-150-0.52", "C-12-50-0.84", "C-48-150-0.84"}), "t.csv");
  CHECK(table.find("C-48-150-0.52")->count("r_cr_profile_judged") == 3);
  const auto claims = study::paper_claims(table);
  const auto& loose = claim(claims, "rcr-profile-48-0.52");
  CHECK(loose.verdict == Verdict::inconclusive);  // 2 of 3
  CHECK(loose.ours.find(
            "caught in the profiles in 2 of 3 deciding runs (4 complete) (r~_cr,profile 0.4 +- 0.14)") !=
        std::string::npos);
  CHECK(claim(claims, "rcr-profile-12-0.84").verdict == Verdict::agrees);  // 0 of 2: not caught
  {
    // Fewer than half of the runs judged: no verdict, whatever they show.
    auto more = runs;
    for (int seed = 3; seed <= 5; ++seed) more.push_back(run("C-12-50-0.84", seed, {{"V_BW", 0.5}}));
    const auto text = table_text(more, {"C-12-50-0.84"});
    const auto few = study::paper_claims(study::parse_table2(text, "t.csv"));
    CHECK(claim(few, "rcr-profile-12-0.84").verdict == Verdict::inconclusive);  // 2 judged of 5
    // A table whose counts contradict each other is refused.
    auto broken = text;
    broken.replace(broken.rfind(",0,2"), 4, ",3,2");  // found 3 > judged 2
    CHECK_THROWS_WITH(study::parse_table2(broken, "t.csv"),
                      Catch::Contains("r_cr_profile_found 3 <= _judged 2"));
  }
  CHECK(claim(claims, "rcr-profile-48-0.84").verdict == Verdict::not_measured);
  CHECK(claim(claims, "rcr-profile-48-0.84").ours.find("no run's profile reading decides") !=
        std::string::npos);
  CHECK(claim(claims, "rcr-profile-12-220").verdict == Verdict::not_measured);  // not in the sweep
}

TEST_CASE("tables of a sweep before the profile reading are read in today's layout", "[study][claims]") {
  // Today's tables of runs without the profile reading, their trailing profile columns cut off
  // (the older layout), read back: byte for byte today's tables.
  const auto cut = [](const std::string& text, int fields) {
    std::string out;
    for (std::size_t at = 0, end; (end = text.find('\n', at)) != std::string::npos; at = end + 1) {
      std::string line = text.substr(at, end - at);
      for (int k = 0; k < fields; ++k) line.erase(line.rfind(','));
      out += line + "\n";
    }
    return out;
  };
  const auto table = table_text(example_runs(), example_labels);
  const auto runs = study::runs_csv(example_runs());
  CHECK(cut(table, 4).find("r_cr_profile") == std::string::npos);
  CHECK(study::with_profile_columns(cut(table, 4), true) == table);
  CHECK(study::with_profile_columns(cut(runs, 1), false) == runs);
  CHECK(study::with_profile_columns(table, true) == table);  // today's layout: unchanged
  // Another layout is left to the parser, which names the column.
  const std::string other = cut(table, 5);
  CHECK(study::with_profile_columns(other, true) == other);
  CHECK_THROWS_WITH(study::parse_table2(other, "t.csv"), Catch::Contains("where a sweep's table2.csv has"));
}

TEST_CASE("a run counts in the profile reading only where its reading decides", "[study][claims]") {
  // summary.json of a run: catch_up_decided says whether the reading decides; a summary written
  // before that key (no reach known) is not counted, whatever its profiles showed.
  const testing::ScratchFolder scratch("profile-judged");
  const auto dir = scratch("run");
  std::filesystem::create_directories(dir);
  for (const auto& [decided, judged] :
       {std::pair{std::string(), false}, std::pair{std::string(", \"catch_up_decided\": false"), false},
        std::pair{std::string(", \"catch_up_decided\": true"), true}}) {
    std::ofstream(dir / "summary.json")
        << "{\"label\": \"C-12-50-0.84\", \"seed\": 1, \"r_cr_profile\": null, "
        << "\"catch_up_profiles\": 40" << decided << "}";
    const auto r = study::read_run_record(dir, "C-12-50-0.84", 1, 2, "22.5-mirror", "pending");
    CHECK(r.profile_judged == judged);
  }
}

namespace {

const study::Claim& claim_of(const std::vector<study::Claim>& claims, const std::string& id) {
  for (const auto& c : claims)
    if (c.id == id) return c;
  FAIL("no claim " << id);
  return claims.front();
}

/// A metrics table as the plot scripts write it, from (label, seed, values) rows.
std::string metrics_csv(const std::string& header, const std::vector<std::string>& rows) {
  std::string text = header + "\n";
  for (const auto& r : rows) text += r + "\n";
  return text;
}

/// Three seeds of `label` with `values` (one per column after label and seed), each value wobbling
/// by -step, 0, +step across the seeds: mean as given, sample sd = step.
std::vector<std::string> three_seeds(const std::string& label, const std::vector<double>& values,
                                     double step) {
  std::vector<std::string> out;
  for (int seed = 1; seed <= 3; ++seed) {
    std::string row = fmt::format("{},{}", label, seed);
    for (double v : values) row += fmt::format(",{}", v + step * (seed - 2));
    out.push_back(row);
  }
  return out;
}

std::string header_of(const std::vector<std::string>& columns) {
  std::string out = "label,seed";
  for (const auto& c : columns) out += "," + c;
  return out;
}

}  // namespace

TEST_CASE("the wave studies' per-run tables: read strictly, summarised per system", "[study][claims]") {
  study::StudyMetrics m;
  study::parse_study_metrics(
      metrics_csv("label,seed,P_peak_decay_rate,Pd_peak_decay_rate,Pd_over_P",
                  {"C-12-50-0.84,1,1.0,0.5,0.10", "C-12-50-0.84,2,3.0,,0.12", "C-12-50-0.520,1,2.0,0.4,0.2"}),
      "a.csv", m);
  // An empty cell is a run without the quantity; labels are read in any accepted spelling.
  CHECK(m.runs("C-12-50-0.84", "P_peak_decay_rate") == std::vector<double>{1.0, 3.0});
  CHECK(m.runs("C-12-50-0.84", "Pd_peak_decay_rate") == std::vector<double>{0.5});
  CHECK(m.runs("C-12-50-0.52", "Pd_over_P") == std::vector<double>{0.2});
  CHECK(m.runs("C-48-150-0.84", "Pd_over_P").empty());
  const auto e = study::summarise(m.runs("C-12-50-0.84", "P_peak_decay_rate"));
  CHECK(*e.mean == Approx(2.0));
  CHECK(*e.sd == Approx(std::sqrt(2.0)));  // ((1 - 2)^2 + (3 - 2)^2) / (2 - 1)
  CHECK(e.n == 2);
  CHECK_FALSE(study::summarise({4.0}).sd);  // one run: no spread
  // The message of reading a table into `m` (an InputError's; "" if it reads).
  const auto refusal = [&m](const std::string& header, const std::vector<std::string>& rows,
                            const std::vector<std::string>& columns = {}) {
    return blastgran::testing::error_of(
        [&] { study::parse_study_metrics(metrics_csv(header, rows), "bad.csv", m, columns); });
  };
  CHECK_THAT(refusal("label,seed,x", {"C-12-50-0.84,1,1", "C-12-50-0.84,1,2"}),
             Catch::Contains("run C-12-50-0.84 seed 1 appears twice"));
  CHECK_THAT(refusal("label,x", {"C-12-50-0.84,1"}), Catch::Contains("starts 'label,seed,'"));
  CHECK_THAT(refusal("label,seed,x", {"C-12-50-0.84,1,nan"}), Catch::Contains("'nan' is not a number"));
  CHECK_THAT(refusal("label,seed,x", {"Q-1-2-0.5,1,1"}), Catch::Contains("column 1 (label)"));
  // Seeds are positive integers (01 is seed 1); values finite; a study's own header when asked.
  CHECK_THAT(refusal("label,seed,x", {"C-12-50-0.84,1,1", "C-12-50-0.84,01,2"}),
             Catch::Contains("run C-12-50-0.84 seed 1 appears twice"));
  CHECK_THAT(refusal("label,seed,x", {"C-12-50-0.84,0,1"}),
             Catch::Contains("column 2 (seed): '0' is not a positive integer"));
  CHECK_THAT(refusal("label,seed,x", {"C-12-50-0.84,3,inf"}),
             Catch::Contains("'inf' is not a finite number"));
  CHECK_THAT(
      refusal("label,seed,V_in_peek", {"C-12-50-0.84,3,1"}, {"V_in_peak", "P_in_half_time"}),
      Catch::Contains(
          "header 'label,seed,V_in_peek' where the study writes 'label,seed,V_in_peak,P_in_half_time'"));
  CHECK(m.runs("C-12-50-0.84", "x").empty());  // every refused file left `m` as it was
  study::StudyMetrics twice;
  study::parse_study_metrics(metrics_csv("label,seed,x", {"C-12-50-0.84,1,1"}), "f.csv", twice);
  CHECK_THAT(blastgran::testing::error_of([&] {
               study::parse_study_metrics(metrics_csv("label,seed,x", {"C-12-50-0.84,2,1"}), "g.csv", twice);
             }),
             Catch::Contains("x of C-12-50-0.84 is given by another study metrics file too"));
}

TEST_CASE("the Fig. 12-13 orderings from the studies' per-run tables", "[study][claims]") {
  SECTION("without the studies' tables the statements need a study") {
    const auto claims = study::paper_claims(study::Table2{});
    for (const char* id : {"ppeak-decay", "pdpeak-decay", "pd-order", "vin-phi0", "vin-sphere"})
      CHECK(claim_of(claims, id).verdict == Verdict::needs_study);
  }
  // Three runs a system; rates 3 +- 0.1 (loosest) ... : every ordering clear by > 2 se.
  const auto rows = [](const std::string& label, double rate, double rate_d, double ratio) {
    return three_seeds(label, {rate, rate_d, ratio}, 0.01);
  };
  std::vector<std::string> decay;
  for (const auto& [label, rate, rate_d] :
       std::vector<std::tuple<std::string, double, double>>{{"C-12-50-0.52", 3.0, 0.5},
                                                            {"C-12-50-0.69", 2.0, 0.8},
                                                            {"C-12-50-0.84", 1.0, 1.1},
                                                            {"C-48-150-0.52", 2.5, 0.6},
                                                            {"C-48-150-0.84", 0.5, 1.2}})
    for (const auto& r : rows(label, rate, rate_d, 0.12)) decay.push_back(r);
  study::StudyMetrics m;
  study::parse_study_metrics(metrics_csv("label,seed,P_peak_decay_rate,Pd_peak_decay_rate,Pd_over_P", decay),
                             "decay.csv", m);
  {
    const auto claims = study::paper_claims(study::Table2{}, m);
    // Faster <P_peak> decay with smaller phi0: the series' ends 0.52 > 0.84 (C-12-50 and C-48-150);
    // with smaller R_in,0 at 0.52 and 0.84: 4 orderings, all agree; the means along the series shown.
    const auto& p = claim_of(claims, "ppeak-decay");
    CHECK(p.verdict == Verdict::agrees);
    CHECK_THAT(p.ours, Catch::StartsWith("4 of 4 orderings agree, 0 opposite"));
    CHECK_THAT(p.ours, Catch::Contains("along C-12-50-X (phi0 0.52 ... 0.84): 3.00, 2.00, 1.00 (falling)"));
    // <P_d,peak>: slower with smaller phi0 (0.5 < 1.1; 0.6 < 1.2), and with smaller R_in,0 (0.5 <
    // 0.6 at 0.52, 1.1 < 1.2 at 0.84): all four agree too.
    CHECK(claim_of(claims, "pdpeak-decay").verdict == Verdict::agrees);
    CHECK(claim_of(claims, "pd-order").verdict == Verdict::agrees);       // 0.12 within [0.032, 0.32]
    CHECK(claim_of(claims, "vin-phi0").verdict == Verdict::needs_study);  // no fig13 table
  }
  {
    // Reversed <P_peak> rates: every ordering opposite; a ratio of 0.5 is not an order below.
    std::vector<std::string> reversed;
    for (const auto& [label, rate] :
         std::vector<std::pair<std::string, double>>{{"C-12-50-0.52", 1.0}, {"C-12-50-0.84", 3.0}})
      for (const auto& r : rows(label, rate, 1.0, 0.5)) reversed.push_back(r);
    study::StudyMetrics r;
    study::parse_study_metrics(
        metrics_csv("label,seed,P_peak_decay_rate,Pd_peak_decay_rate,Pd_over_P", reversed), "r.csv", r);
    const auto claims = study::paper_claims(study::Table2{}, r);
    CHECK(claim_of(claims, "ppeak-decay").verdict == Verdict::opposite);
    CHECK(claim_of(claims, "pdpeak-decay").verdict == Verdict::inconclusive);  // equal rates: within 2 se
    CHECK(claim_of(claims, "pd-order").verdict == Verdict::differs);
  }
  {
    // Fig. 13: V~_in larger and Dt~_1/2 shorter for looser rings; the shell at 0.61 stands in for
    // the paper's S-12-60-0.68 and has the largest V~_in but not the fastest decay of one ring.
    std::vector<std::string> inner;
    for (const auto& [label, v, half] :
         std::vector<std::tuple<std::string, double, double>>{{"C-12-50-0.4", 0.20, 0.08},
                                                              {"C-12-50-0.6", 0.15, 0.14},
                                                              {"C-12-50-0.84", 0.10, 0.22},
                                                              {"C-48-150-0.84", 0.11, 0.18},
                                                              {"S-12-60-0.61", 0.21, 0.14}})
      for (const auto& r : three_seeds(label, {v, half}, 0.001)) inner.push_back(r);
    study::StudyMetrics f;
    study::parse_study_metrics(metrics_csv("label,seed,V_in_peak,P_in_half_time", inner), "f.csv", f);
    const auto claims = study::paper_claims(study::Table2{}, f);
    const auto& phi = claim_of(claims, "vin-phi0");
    CHECK(phi.verdict == Verdict::agrees);
    CHECK_THAT(phi.ours, Catch::StartsWith("2 of 2 orderings agree"));  // 0.4 against 0.84, 2 quantities
    CHECK_THAT(phi.ours, Catch::Contains("P_in_half_time along C-12-50-X (phi0 0.4 ... 0.84): 0.0800, 0.140, "
                                         "0.220 (rising)"));
    const auto& sphere = claim_of(claims, "vin-sphere");
    // V~_in: 0.21 > 0.11, 0.21 > 0.10; Dt~_1/2: 0.14 < 0.18, 0.14 < 0.22 (a reversed P_in ordering
    // would give 2 of 4).
    CHECK(sphere.verdict == Verdict::agrees);
    CHECK_THAT(sphere.ours, Catch::StartsWith("4 of 4 orderings agree, 0 opposite"));
    CHECK_THAT(sphere.note, Catch::Contains("the study's shell is S-12-60-0.61"));
    CHECK(claim_of(claims, "ppeak-decay").verdict == Verdict::needs_study);  // no fig12 table
  }
}

TEST_CASE("the Fig. 14 statements: the front widens, more in looser rings", "[study][claims]") {
  CHECK(claim_of(study::paper_claims(study::Table2{}), "front-width").verdict == Verdict::needs_study);
  // Slopes 0.5 +- 0.01 (C-12-50-0.52) and 0.05 +- 0.01 (C-12-50-0.84): both widen (2 se = 0.012);
  // the looser more. A narrowing dense ring (-0.05) makes "widens" inconclusive.
  const auto table = [](double dense) {
    auto rows = three_seeds("C-12-50-0.52", {0.5}, 0.01);
    for (const auto& r : three_seeds("C-12-50-0.84", {dense}, 0.01)) rows.push_back(r);
    study::StudyMetrics m;
    study::parse_study_metrics(metrics_csv("label,seed,front_widening", rows), "w.csv", m);
    return study::paper_claims(study::Table2{}, m);
  };
  const auto widening = table(0.05);
  CHECK(claim_of(widening, "front-widens").verdict == Verdict::agrees);
  CHECK_THAT(claim_of(widening, "front-widens").ours, Catch::StartsWith("2 of 2 systems widen, 0 narrow"));
  CHECK(claim_of(widening, "front-width").verdict == Verdict::agrees);
  const auto narrowing = table(-0.05);
  CHECK(claim_of(narrowing, "front-widens").verdict == Verdict::inconclusive);
  CHECK_THAT(claim_of(narrowing, "front-widens").ours, Catch::StartsWith("1 of 2 systems widen, 1 narrow"));
  CHECK(claim_of(narrowing, "front-width").verdict == Verdict::agrees);  // 0.5 > -0.05
}

TEST_CASE("the Fig. 10-11 statements from the profiles' per-run table", "[study][claims]") {
  for (const char* id : {"peak-phi0", "peak-rin"})
    CHECK(claim_of(study::paper_claims(study::Table2{}), id).verdict == Verdict::needs_study);
  // Columns: P_peak, P_amplitude, u_p_peak, phi_peak at t~ 1.7, then at 2.6. The loose rings have
  // the lower peak and amplitude, the faster grains (the paper's Fig. 10); C-12-50 the lower peak,
  // the slower grains and the lower phi than C-48-150 at each phi0 (Fig. 11). sd 0.01: every gap
  // below is > 2 se = 0.016 (two systems of 3 seeds: se = 0.01 sqrt(2/3)).
  const auto rows_of = [](double p, double amp, double u, double phi) {
    return std::vector<double>{p, amp, u, phi, p, amp, u, phi};
  };
  const auto table = [&](double loose_u) {
    std::vector<std::string> rows;
    for (const auto& [label, values] : std::vector<std::pair<std::string, std::vector<double>>>{
             {"C-48-150-0.52", rows_of(1.0, 0.5, loose_u, 0.80)},
             {"C-48-150-0.84", rows_of(2.0, 1.0, 1.0, 0.90)},
             {"C-12-50-0.52", rows_of(0.8, 0.4, loose_u - 0.2, 0.75)},
             {"C-12-50-0.84", rows_of(1.8, 0.9, 0.8, 0.88)}})
      for (const auto& r : three_seeds(label, values, 0.01)) rows.push_back(r);
    study::StudyMetrics m;
    study::parse_study_metrics(metrics_csv(header_of(study::profile_metric_columns()), rows), "p.csv", m,
                               study::profile_metric_columns());
    return study::paper_claims(study::Table2{}, m);
  };
  const auto faster = table(3.0);
  // phi0: 3 quantities x 2 series; R_in,0: 4 quantities x 2 fractions.
  CHECK(claim_of(faster, "peak-phi0").verdict == Verdict::agrees);
  CHECK_THAT(claim_of(faster, "peak-phi0").ours, Catch::StartsWith("6 of 6 orderings agree"));
  CHECK(claim_of(faster, "peak-rin").verdict == Verdict::agrees);
  CHECK_THAT(claim_of(faster, "peak-rin").ours, Catch::StartsWith("8 of 8 orderings agree"));
  // Loose grains slower than the dense ones' (0.5 against 1.0; 0.3 against 0.8): the u_p orderings
  // turn opposite, the statement is no longer borne out.
  const auto slower = table(0.5);
  CHECK(claim_of(slower, "peak-phi0").verdict == Verdict::inconclusive);
  CHECK_THAT(claim_of(slower, "peak-phi0").ours, Catch::StartsWith("4 of 6 orderings agree, 2 opposite"));
}

TEST_CASE("Fig. 17: a duration follows Eqs. 15-17 where the line passes through the bands' middle half",
          "[study][claims]") {
  for (const char* id : {"durations-I", "durations-II", "durations-III"})
    CHECK(claim_of(study::paper_claims(study::Table2{}), id).verdict == Verdict::needs_study);
  // Per duration: bands, q25, median, q75 of model / run - 1, and the relative resolution.
  //  I: quartiles [-10, +10] % around +2 %: consistent through the spread; shifted by +15 %
  //     ([+5, +25]): off, unless the arrival times resolve no better than the 17 % median;
  //  II: the model 3 % above the run on every band ([+2, +4] %) with a 5 % resolution: consistent
  //     only within the resolution;
  //  III: [-20, -5] % around -10 % with a 5 % resolution: off.
  // A second system (`second`) has II through the spread ([-1, +4] %), I and III as the first's.
  const auto claims = [](double dt_I_shift, double dt_I_resolution, bool second) {
    std::vector<std::string> rows;
    for (const auto& r :
         three_seeds("C-12-50-0.84",
                     {10, -0.1 + dt_I_shift, 0.02 + dt_I_shift, 0.1 + dt_I_shift, dt_I_resolution, 12, 0.02,
                      0.03, 0.04, 0.05, 4, -0.2, -0.1, -0.05, 0.05},
                     0.0))
      rows.push_back(r);
    if (second)
      for (const auto& r : three_seeds(
               "C-48-150-0.84",
               {10, -0.1, 0.02, 0.1, 0.05, 12, -0.01, 0.01, 0.04, 0.05, 4, -0.2, -0.1, -0.05, 0.05}, 0.0))
        rows.push_back(r);
    study::StudyMetrics m;
    study::parse_study_metrics(metrics_csv(header_of(study::duration_metric_columns()), rows), "d.csv", m,
                               study::duration_metric_columns());
    return study::paper_claims(study::Table2{}, m);
  };
  const auto centred = claims(0.0, 0.05, false);
  CHECK(claim_of(centred, "durations-I").verdict == Verdict::agrees);
  CHECK_THAT(
      claim_of(centred, "durations-I").ours,
      Catch::Contains("1 of 1 systems consistent, 1 through the spread and 0 only within the resolution; "
                      "the model below the run in 0 of 1 (model / run - 1: median [quartiles] over the "
                      "bands): C-12-50-0.84 +2 % [-10, +10] (resolution 5 %, n = 3)"));
  // Consistent only within the resolution: the data cannot tell how good the model is.
  CHECK(claim_of(centred, "durations-II").verdict == Verdict::inconclusive);
  CHECK_THAT(claim_of(centred, "durations-II").ours,
             Catch::Contains("+3 % [+2, +4] (resolution 5 %, n = 3) within the resolution"));
  CHECK(claim_of(centred, "durations-III").verdict == Verdict::differs);  // -10 % beyond 5 %
  CHECK_THAT(claim_of(centred, "durations-III").ours,
             Catch::Contains("-10 % [-20, -5] (resolution 5 %, n = 3) off"));
  CHECK_THAT(claim_of(centred, "durations-III").ours, Catch::Contains("the model below the run in 1 of 1"));
  // One system through the spread and one within the resolution: agrees.
  CHECK(claim_of(claims(0.0, 0.05, true), "durations-II").verdict == Verdict::agrees);
  // III off in both systems, I off in one of two (not most): differs.
  CHECK(claim_of(claims(0.0, 0.05, true), "durations-III").verdict == Verdict::differs);
  CHECK(claim_of(claims(0.15, 0.05, true), "durations-I").verdict == Verdict::differs);
  CHECK(claim_of(claims(0.15, 0.05, false), "durations-I").verdict == Verdict::differs);
  CHECK(claim_of(claims(0.15, 0.2, false), "durations-I").verdict ==
        Verdict::inconclusive);  // 17 % within 20 %
  // A table with a median but no quartiles (a hand-made one) is passed over, not read.
  study::StudyMetrics holes;
  study::parse_study_metrics(
      metrics_csv(header_of(study::duration_metric_columns()),
                  {"C-12-50-0.84,1,10,,0.1,,0.05,12,-0.05,0.0,0.05,0.05,4,-0.2,-0.1,-0.05,0.05"}),
      "h.csv", holes, study::duration_metric_columns());
  CHECK(claim_of(study::paper_claims(study::Table2{}, holes), "durations-I").verdict ==
        Verdict::not_measured);
  CHECK(claim_of(study::paper_claims(study::Table2{}, holes), "durations-II").verdict == Verdict::agrees);
}

TEST_CASE("Figs. 19-20: the compaction model within the runs' scatter; P_d,BW's level and decay",
          "[study][claims]") {
  for (const char* id : {"compaction-model", "pd-bw", "pd-bw-power"})
    CHECK(claim_of(study::paper_claims(study::Table2{}), id).verdict == Verdict::needs_study);
  const auto columns = study::compaction_metric_columns();
  // A compaction.csv row: the run's transit and R_in shift 1.0 (three_seeds' step 0.02 on every
  // column: a 2 % realization scatter), the model's relative differences d_transit and d_rin, P_d,BW
  // at mid-ring, its exponent and the two fits' R^2, and the field's resolution of both comparisons.
  double resolution = 0.0;  // of the transit and of the inner surface, relative
  const auto row = [&resolution](double d_transit, double d_rin, double P_mid, double exponent,
                                 double r2_power, double r2_exp) {
    return std::vector<double>{0.5,      0.7,      0.7,    0.2,        0.2,        0.0,       5.0,   5.0,
                               1.0,      1.0,      1.0,    d_transit,  1.0,        1.0,       d_rin, P_mid,
                               exponent, r2_power, r2_exp, P_mid / 10, resolution, resolution};
  };
  // A model 3 % off lies within 2 x 2 %, 6 % off does not.
  const auto claims = [&](double dense_transit, double P_loose, double r2_exp) {
    std::vector<std::string> rows;
    for (const auto& [label, values] : std::vector<std::pair<std::string, std::vector<double>>>{
             {"C-48-150-0.52", row(0.03, 0.0, P_loose, -1.5, 0.99, r2_exp)},
             {"C-48-150-0.84", row(dense_transit, 0.0, 1e6, -1.2, 0.99, r2_exp)},
             {"C-12-50-0.52", row(0.5, 0.5, P_loose * 1.5, -1.5, 0.99, r2_exp)},  // not a Fig. 19 system
             {"C-12-50-0.84", row(-0.03, 0.0, 1.5e6, -1.2, 0.99, r2_exp)}})
      for (const auto& r : three_seeds(label, values, 0.02)) rows.push_back(r);
    study::StudyMetrics m;
    study::parse_study_metrics(metrics_csv(header_of(columns), rows), "c.csv", m, columns);
    return study::paper_claims(study::Table2{}, m);
  };
  const auto good = claims(0.03, 2e6, 0.9);
  const auto& model = claim_of(good, "compaction-model");
  CHECK(model.verdict == Verdict::agrees);
  // 3 Fig. 19 systems x 2 comparisons; C-12-50-0.52 (50 % off) listed but not judged.
  CHECK_THAT(model.ours,
             Catch::StartsWith("6 of 6 comparisons in the Fig. 19 systems within the scatter or resolution"));
  CHECK_THAT(model.ours, Catch::Contains("C-12-50-0.52 [not in Fig. 19] (n = 3): BW transit +50.0"));
  CHECK(claim_of(claims(0.06, 2e6, 0.9), "compaction-model").verdict == Verdict::differs);
  // ... unless the field resolves no better than 7 %: then 6 % off is within what it can tell.
  resolution = 0.07;
  CHECK(claim_of(claims(0.06, 2e6, 0.9), "compaction-model").verdict == Verdict::agrees);
  CHECK_THAT(
      claim_of(claims(0.06, 2e6, 0.9), "compaction-model").ours,
      Catch::Contains("C-48-150-0.84 (n = 3): BW transit +6.0 +- 2.0 % (scatter 2.0 %, resolution 7.0 %)"));
  resolution = 0.0;
  // P_d,BW at mid-ring: loose 2e6 > dense 1e6 (C-48-150), 3e6 > 1.5e6 (C-12-50), and C-12-50 above
  // C-48-150 at 0.52 and 0.84: 4 of 4. Loose at 0.5e6: the phi0 orderings turn opposite.
  CHECK(claim_of(good, "pd-bw").verdict == Verdict::agrees);
  CHECK_THAT(claim_of(good, "pd-bw").ours, Catch::StartsWith("4 of 4 orderings agree"));
  CHECK(claim_of(claims(0.03, 0.5e6, 0.9), "pd-bw").verdict == Verdict::inconclusive);
  // Power law: exponent -1.5 +- 0.02 below 0 and R^2 0.99 > 0.9; an exponential that fits better
  // (R^2 0.999) in every system: differs.
  CHECK(claim_of(good, "pd-bw-power").verdict == Verdict::agrees);
  // Judged in Fig. 20's three systems; C-12-50-0.52 listed.
  CHECK_THAT(claim_of(good, "pd-bw-power").ours, Catch::StartsWith("3 of 3 Fig. 20 systems"));
  CHECK_THAT(claim_of(good, "pd-bw-power").ours, Catch::Contains("C-12-50-0.52 [not in Fig. 20]: exponent"));
  CHECK(claim_of(claims(0.03, 2e6, 0.999), "pd-bw-power").verdict == Verdict::differs);
}
