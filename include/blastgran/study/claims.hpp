#pragma once
// The paper's statements of sections 4-6 beside our sweep (issue 15, "The claims report"): one
// Claim per quantitative or qualitative statement, with the paper's figure or table and value,
// our value computed from table2.csv (study/sweep_table_read.hpp), and a verdict by a stated
// rule. Pure: no I/O, so each rule is tested on hand-made rows.
//
// Our numbers: a system's quantity Q is Q_mean +- Q_sd over the Q_found runs that found it; its
// standard error is se = sd / sqrt(n) (none with n < 2). Verdict rules (verdict_rule() prints them):
//  * a relative drop d = 1 - a/b (a at the end of the series, b at its start), se propagated from
//    both rows, se_d = (a/b) sqrt((se_a/a)^2 + (se_b/b)^2); "agrees" if |d - paper| <= 2 se_d,
//    else "same trend, differs" if d has the paper's sign, else "opposite";
//  * an ordering (A below B): the difference B - A with se = sqrt(se_A^2 + se_B^2) (0 where a
//    standard error is missing); "agrees" if B - A > 2 se, "opposite" if B - A < -2 se, else
//    "inconclusive";
//  * a trend along a series (V~_BW falling with M/C, thresholds rising with phi0): the steps
//    between neighbours in the series; "agrees" if every step goes the paper's way, "same trend,
//    differs" if most do, "opposite" otherwise;
//  * whether a wave does something (the RW reaches the inner surface, the TEW_t catches the BW):
//    "agrees" if every run says what the paper says, "opposite" if every run says the contrary,
//    "inconclusive" if the runs are split or some records ended first;
//  * "about 1" (the Gurney ratio): "agrees" if every system's mean lies within
//    gurney_tolerance of 1, else "differs";
//  * orderings of the wave studies' per-run quantities (Figs. 10-14 and 20, study/study_metrics.hpp;
//    a trend with phi0 by the loosest against the densest system of the series, whose means the
//    report lists): each by the ordering rule; "agrees" if every one agrees, "opposite" if every
//    one is opposite, else "inconclusive";
//  * "an order of magnitude below": agrees if every system's mean ratio lies within a factor
//    sqrt(10) of 0.1, else "differs";
//  * "consistent" (Fig. 17's durations against Eqs. 15-17): a system is if 0 lies between the
//    seeds' mean quartiles of model / run - 1 over the bands, or the median lies within the arrival
//    times' resolution; "agrees" if every system is, "inconclusive" if most, else "differs";
//  * "good agreement" (Fig. 19's compaction model): the model's mean relative difference within
//    twice the run's realization scatter, in each of the paper's Fig. 19 systems;
//  * "a power law" (Fig. 20): the exponent 2 se below 0 and the power law fitting better than an
//    exponential, in each of the paper's Fig. 20 systems;
//  * "not measured": a system the statement needs is not in the sweep; "needs a study": the
//    statement is about a quantity neither table2.csv nor the studies' tables hold.
#include <blastgran/model/label.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/study/study_metrics.hpp>
#include <blastgran/study/sweep_table.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace blastgran::study {

enum class Verdict { agrees, same_trend_differs, differs, opposite, inconclusive, not_measured, needs_study };

inline const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::agrees:
      return "agrees";
    case Verdict::same_trend_differs:
      return "same trend, differs";
    case Verdict::differs:
      return "differs";
    case Verdict::opposite:
      return "opposite";
    case Verdict::inconclusive:
      return "inconclusive";
    case Verdict::not_measured:
      return "not measured";
    case Verdict::needs_study:
      return "needs a study";
  }
  return "?";
}

/// How far from 1 a Gurney ratio V_mean/V_G,phi may lie and count as "about 1" (Fig. 5b, c: the
/// paper gives no number; 10 % is about the scatter of its Fig. 5c points around the line).
inline constexpr double gurney_tolerance = 0.10;

/// A quantity of one system from table2.csv: mean +- sd over n runs.
struct Estimate {
  std::optional<double> mean, sd;
  int n = 0;
  /// Standard error of the mean, sd / sqrt(n); none without an sd (n < 2).
  std::optional<double> se() const {
    if (!mean || !sd || n < 2) return std::nullopt;
    return *sd / std::sqrt(double(n));
  }
};

/// Quantity `q` (V_BW, ..., r_cr; or V_mean_over_V_G_phi) of `row`.
inline Estimate estimate(const Table2Row& row, std::string_view q) {
  Estimate e;
  const std::string base(q);
  e.mean = row.get(base + "_mean");
  e.sd = row.get(base + "_sd");
  e.n = base == "V_mean_over_V_G_phi" ? (e.mean ? row.n_runs() : 0) : row.count(base + "_found");
  return e;
}

/// Mean, sample standard deviation (none with one run) and n of per-run values (the sweep
/// table's own spread()).
inline Estimate summarise(const std::vector<double>& runs) {
  const Spread s = spread(runs);
  return Estimate{s.mean, s.sd, s.found};
}

/// "0.505 +- 0.012 (n = 5)", "0.500 (n = 1)" (trailing zeros kept: the digits shown are
/// significant), or "none (n = 0)".
inline std::string format_estimate(const Estimate& e, int digits = 3) {
  if (!e.mean) return fmt::format("none (n = {})", e.n);
  if (!e.sd) return fmt::format("{:#.{}g} (n = {})", *e.mean, digits, e.n);
  return fmt::format("{:#.{}g} +- {:#.2g} (n = {})", *e.mean, digits, *e.sd, e.n);
}

/// d = 1 - a/b with its standard error from both (se 0 where one is missing: then
/// `complete_error` is false and the verdict cannot be "agrees" unless d equals the paper).
struct Drop {
  double value = 0.0, se = 0.0;
  bool complete_error = false;
};

inline std::optional<Drop> relative_drop(const Estimate& a, const Estimate& b) {
  if (!a.mean || !b.mean || *b.mean == 0.0 || *a.mean == 0.0) return std::nullopt;
  const double ratio = *a.mean / *b.mean;
  Drop d;
  d.value = 1.0 - ratio;
  const auto se_a = a.se(), se_b = b.se();
  d.complete_error = se_a && se_b;
  const double rel_a = se_a ? *se_a / *a.mean : 0.0, rel_b = se_b ? *se_b / *b.mean : 0.0;
  d.se = std::abs(ratio) * std::sqrt(rel_a * rel_a + rel_b * rel_b);
  return d;
}

inline Verdict drop_verdict(const Drop& d, double paper) {
  if (std::abs(d.value - paper) <= 2.0 * d.se) return Verdict::agrees;
  return d.value * paper > 0.0 ? Verdict::same_trend_differs : Verdict::opposite;
}

/// B - A and its standard error.
struct Difference {
  double value = 0.0, se = 0.0;
};

inline std::optional<Difference> difference(const Estimate& a, const Estimate& b) {
  if (!a.mean || !b.mean) return std::nullopt;
  const double se_a = a.se().value_or(0.0), se_b = b.se().value_or(0.0);
  return Difference{*b.mean - *a.mean, std::sqrt(se_a * se_a + se_b * se_b)};
}

/// The paper says B - A > 0.
inline Verdict ordering_verdict(const Difference& d) {
  if (d.value > 2.0 * d.se) return Verdict::agrees;
  if (d.value < -2.0 * d.se) return Verdict::opposite;
  return Verdict::inconclusive;
}

/// The paper says the values rise along the series (`rising`) or fall; steps with a missing or
/// equal value do not count either way. nullopt with fewer than one step.
struct Trend {
  int steps = 0, with = 0;  // steps counted, steps going the paper's way
};

inline Trend trend(const std::vector<std::optional<double>>& series, bool rising) {
  Trend t;
  std::optional<double> last;
  for (const auto& x : series) {
    if (!x) continue;
    if (last) {
      ++t.steps;
      if (rising ? *x > *last : *x < *last) ++t.with;
    }
    last = x;
  }
  return t;
}

inline Verdict trend_verdict(const Trend& t) {
  if (t.steps == 0) return Verdict::not_measured;
  if (t.with == t.steps) return Verdict::agrees;
  return 2 * t.with > t.steps ? Verdict::same_trend_differs : Verdict::opposite;
}

/// One statement of the paper beside ours.
struct Claim {
  std::string id;         // short, stable: "vbw-mc-2d"
  std::string statement;  // the paper's statement in our words
  std::string source;     // the paper's section / figure / table
  std::string paper;      // the paper's value, as text
  std::string ours;       // ours, as text (mean +- sd (n), or counts)
  Verdict verdict = Verdict::not_measured;
  std::string note;                 // how ours was computed, caveats
  std::optional<double> value, se;  // ours as a number where there is one (a drop: a fraction)
};

/// A statement of the paper with nothing of ours yet (verdict "not measured" until a rule sets it).
inline Claim open_claim(std::string id, std::string statement, std::string source, std::string paper,
                        std::string note = {}) {
  Claim c;
  c.id = std::move(id);
  c.statement = std::move(statement);
  c.source = std::move(source);
  c.paper = std::move(paper);
  c.note = std::move(note);
  return c;
}

/// The rows of a series present in the table, in the given order (absent ones skipped).
inline std::vector<const Table2Row*> present(const Table2& table, const std::vector<std::string>& labels) {
  std::vector<const Table2Row*> out;
  for (const auto& l : labels)
    if (const auto* row = table.find(l)) out.push_back(row);
  return out;
}

inline std::string missing_list(const Table2& table, const std::vector<std::string>& labels) {
  std::string out;
  for (const auto& l : labels)
    if (!table.find(l)) out += (out.empty() ? "" : ", ") + l;
  return out;
}

/// Whether a label's number (a radius in mm, a fraction) is `b`, up to its decimal rounding.
inline bool same_value(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

/// The rows of `table` of geometry `dimension`, inner radius `R_in_mm` and outer radius
/// `R_out_mm` (0: any), at `phi0` (negative: any), sorted by (phi0, R_out).
inline std::vector<const Table2Row*> select(const Table2& table, int dimension, double R_in_mm,
                                            double R_out_mm = 0.0, double phi0 = -1.0) {
  std::vector<const Table2Row*> out;
  for (const auto& row : table.rows) {
    const auto& s = row.system;
    if (s.dimension != dimension || !same_value(s.R_in_m * 1e3, R_in_mm)) continue;
    if (R_out_mm > 0.0 && !same_value(s.R_out_m * 1e3, R_out_mm)) continue;
    if (phi0 >= 0.0 && !same_value(s.phi0, phi0)) continue;
    out.push_back(&row);
  }
  std::sort(out.begin(), out.end(), [](const Table2Row* a, const Table2Row* b) {
    return a->system.phi0 != b->system.phi0 ? a->system.phi0 < b->system.phi0
                                            : a->system.R_out_m < b->system.R_out_m;
  });
  return out;
}

inline std::string percent(double fraction) {
  return fmt::format("{:.1f} %", 100.0 * fraction);
}

/// A claim "V~_BW falls by `paper` (a fraction) from system `from` to system `to`".
inline Claim drop_claim(const Table2& table, std::string id, std::string statement, std::string source,
                        double paper, const std::string& from, const std::string& to, std::string note = {}) {
  Claim c =
      open_claim(std::move(id), std::move(statement), std::move(source), percent(paper), std::move(note));
  const auto* a = table.find(to);
  const auto* b = table.find(from);
  if (!a || !b) {
    c.ours = fmt::format("{} not in the sweep", missing_list(table, {from, to}));
    return c;
  }
  const auto ea = estimate(*a, "V_BW"), eb = estimate(*b, "V_BW");
  const auto d = relative_drop(ea, eb);
  if (!d) {
    c.ours =
        fmt::format("V~_BW missing ({}: {}, {}: {})", from, format_estimate(eb), to, format_estimate(ea));
    c.verdict = Verdict::inconclusive;
    return c;
  }
  c.value = d->value;
  c.se = d->se;
  c.ours = fmt::format("{:.1f} +- {:.1f} % (se; {} {} -> {} {})", 100.0 * d->value, 100.0 * d->se, from,
                       format_estimate(eb), to, format_estimate(ea));
  c.verdict = drop_verdict(*d, paper);
  if (!d->complete_error)
    c.note += (c.note.empty() ? "" : "; ") + std::string("no error bar (a system with n < 2)");
  return c;
}

/// Claim: the paper says quantity `q` falls (rising = false) or rises along the series.
inline Claim trend_claim(std::string id, std::string statement, std::string source, std::string paper,
                         const std::vector<const Table2Row*>& rows, std::string_view q, bool rising,
                         std::string note = {}) {
  Claim c =
      open_claim(std::move(id), std::move(statement), std::move(source), std::move(paper), std::move(note));
  if (rows.size() < 2) {
    c.ours = fmt::format("systems of the series in the sweep: {} (2 needed)", rows.size());
    return c;
  }
  std::vector<std::optional<double>> series;
  std::string listing;
  for (const auto* r : rows) {
    const auto e = estimate(*r, q);
    series.push_back(e.mean);
    listing += fmt::format("{}{}: {}", listing.empty() ? "" : "; ", r->label,
                           e.mean ? fmt::format("{:#.3g}", *e.mean) : "none");
  }
  const auto t = trend(series, rising);
  c.verdict = trend_verdict(t);
  c.ours = fmt::format("{} of {} steps {} ({})", t.with, t.steps, rising ? "rise" : "fall", listing);
  return c;
}

/// Whether every run of `label` found `q` (expect_found) or every run settled it absent.
inline Claim presence_claim(const Table2& table, std::string id, std::string statement, std::string source,
                            std::string paper, const std::string& label, std::string_view q,
                            bool expect_found, std::string note = {}) {
  Claim c =
      open_claim(std::move(id), std::move(statement), std::move(source), std::move(paper), std::move(note));
  const auto* row = table.find(label);
  if (!row) {
    c.ours = label + " not in the sweep";
    return c;
  }
  const std::string base(q);
  const int n = row->n_runs(), found = row->count(base + "_found"),
            ended = row->count(base + "_record_ended"), absent = row->count(base + "_absent");
  c.ours = fmt::format("{}: {} found in {} of {} runs ({} absent, {} record ended)", label, q, found, n,
                       absent, ended);
  if (n == 0) return c;
  const int agree = expect_found ? found : absent, contrary = expect_found ? absent : found;
  c.verdict = agree == n ? Verdict::agrees : contrary == n ? Verdict::opposite : Verdict::inconclusive;
  return c;
}

/// The catch-up read off the radial profiles (diag/profile_catch_up.hpp) for one system: caught in
/// r_cr_profile_found of the r_cr_profile_judged runs (those whose reading decides); the verdict as
/// presence_claim's over those, inconclusive when fewer than half of the system's runs decide.
inline Claim profile_catch_up_claim(const Table2& table, std::string id, std::string statement,
                                    std::string source, std::string paper, const std::string& label,
                                    bool expect_caught) {
  Claim c = open_claim(
      std::move(id), std::move(statement), std::move(source), std::move(paper),
      "read off the radial profiles: the crest stands less than the caught-up cut above the plateau "
      "behind it (catch_up.csv; docs/results/tew_t/profile/)");
  const auto* row = table.find(label);
  if (!row) {
    c.ours = label + " not in the sweep";
    return c;
  }
  const int n = row->count("r_cr_profile_judged"), caught = row->count("r_cr_profile_found");
  if (n == 0) {
    c.ours = fmt::format("{}: no run's profile reading decides", label);
    return c;
  }
  c.ours = fmt::format("{}: caught in the profiles in {} of {} deciding runs ({} complete)", label, caught, n,
                       row->n_runs());
  if (caught > 0) {
    const auto mean = row->get("r_cr_profile_mean"), sd = row->get("r_cr_profile_sd");
    c.ours += fmt::format(" (r~_cr,profile {}{})", mean ? fmt::format("{:.3g}", *mean) : std::string("none"),
                          sd ? fmt::format(" +- {:.2g}", *sd) : std::string());
  }
  const int agree = expect_caught ? caught : n - caught, contrary = n - agree;
  c.verdict = 2 * n < row->n_runs() ? Verdict::inconclusive
              : agree == n          ? Verdict::agrees
              : contrary == n       ? Verdict::opposite
                                    : Verdict::inconclusive;
  return c;
}

/// R_out,th / R_in,0 of a row (threshold "I" or "II"): the paper's double-tilde scaling.
inline std::optional<double> scaled_threshold(const Table2Row& row, std::string_view which) {
  const auto t = row.get(which == "I" ? "R_out_th_I_m" : "R_out_th_II_m");
  if (!t) return std::nullopt;
  return *t / row.system.R_in_m;
}

inline std::string format_value(const std::optional<double>& x) {
  if (!x) return "none";
  if (std::isinf(*x)) return *x > 0 ? "inf" : "-inf";
  return fmt::format("{:#.3g}", *x);
}

/// The verdict rules, as the report prints them.
inline std::vector<std::string> verdict_rules() {
  return {
      "relative drop d = 1 - a/b, se_d = (a/b) sqrt((se_a/a)^2 + (se_b/b)^2) with se = sd/sqrt(n): agrees if "
      "|d - paper| <= 2 se_d; same trend, differs if d has the paper's sign; else opposite",
      "ordering (paper: A < B): agrees if B - A > 2 se (se = sqrt(se_A^2 + se_B^2)); opposite if B - A < -2 "
      "se; "
      "else inconclusive",
      "trend along a series: agrees if every step between neighbours goes the paper's way; same trend, "
      "differs "
      "if most do; else opposite",
      "wave events (RW reaches the inner surface, TEW_t catches the BW): agrees if every run does what the "
      "paper says; opposite if every run does the contrary; else inconclusive",
      fmt::format(
          "'about 1' (Gurney ratio): agrees if every system's mean lies within {:.0f} % of 1, else differs",
          100.0 * gurney_tolerance),
      "orderings of the wave studies' per-run quantities (Figs. 10-14 and 20; a trend with phi0 by the "
      "series' "
      "loosest against its densest system): each by the ordering rule (a system of one run has no se: its "
      "ordering is judged on the difference alone); agrees if every one agrees, opposite if every one is "
      "opposite, else inconclusive",
      "'an order of magnitude below': agrees if every system's mean ratio lies within a factor sqrt(10) of "
      "0.1, "
      "else differs",
      "'consistent' (Fig. 17, durations against Eqs. 15-17): a system is if 0 lies between the seeds' mean "
      "quartiles of model / run - 1 over the bands or the median within the arrival times' resolution; "
      "agrees "
      "if every system is, inconclusive if most are, else differs",
      "'good agreement' (Fig. 19, the compaction model): the model's mean relative difference within twice "
      "the "
      "run's realization scatter (sd / mean over the seeds) in each of the paper's Fig. 19 systems, else "
      "differs",
      "'a power law' (Fig. 20): the exponent 2 se below 0 and a better fit than an exponential in each of "
      "the "
      "paper's Fig. 20 systems; agrees if all, differs if none, else inconclusive",
      "not measured: a system the statement needs is not in the sweep; needs a study: neither table2.csv nor "
      "the wave studies' per-run tables hold the quantity"};
}

namespace detail {

inline Claim needs_study(std::string id, std::string statement, std::string source, std::string paper,
                         std::string study) {
  return Claim{std::move(id),
               std::move(statement),
               std::move(source),
               std::move(paper),
               "not in table2.csv",
               Verdict::needs_study,
               std::move(study),
               {},
               {}};
}

inline std::vector<std::string> labels_of(const std::vector<const Table2Row*>& rows) {
  std::vector<std::string> out;
  for (const auto* r : rows) out.push_back(r->label);
  return out;
}

}  // namespace detail

/// The paper's M/C of its series ends (21 -> 436, 7 -> 363) are those of a grain density of
/// 2500 kg/m^3 (shared/reference/systems.csv MC_rho2500); ours use Eq. 1 with 2700 kg/m^3.
inline std::string mass_ratio_note(const std::string& from, const std::string& to) {
  const auto mc = [](const std::string& label) {
    return model::system_numbers(model::parse_label(label)).mass_ratio;
  };
  return fmt::format(
      "our M/C {:.3g} -> {:.3g} (Eq. 1, grain density 2700 kg/m^3; the paper's ends match 2500: "
      "shared/reference/README.md, section 2, item 3)",
      mc(from), mc(to));
}

/// Where the contact-law study (a Hertzian spring on the same packings) bears on a claim.
inline constexpr const char* contact_law_study_note =
    "the same packings with a stiffening (Hertzian) contact: docs/results/tew_t/hertz/";

/// One ordering the paper states between two systems: the quantity of `higher` exceeds `lower`'s.
struct Ordering {
  std::string higher, lower;
};
/// The orderings a statement makes for one per-run study quantity.
struct QuantityOrderings {
  std::string quantity;  // a column of a study metrics table
  std::vector<Ordering> orderings;
};

/// A statement that is a set of orderings of the studies' per-run quantities: each by the ordering
/// rule (difference over 2 se); agrees if all agree, opposite if all are opposite, else inconclusive.
/// An ordering whose systems lack the quantity is left out; none left: not measured.
inline Claim ordering_set_claim(const StudyMetrics& metrics, std::string id, std::string statement,
                                std::string source, std::string paper,
                                const std::vector<QuantityOrderings>& statements, std::string note = {}) {
  Claim c =
      open_claim(std::move(id), std::move(statement), std::move(source), std::move(paper), std::move(note));
  int compared = 0, agree = 0, opposite = 0;
  std::string listing;
  for (const auto& s : statements)
    for (const auto& o : s.orderings) {
      const auto high = summarise(metrics.runs(o.higher, s.quantity));
      const auto low = summarise(metrics.runs(o.lower, s.quantity));
      const auto d = difference(low, high);
      if (!d) continue;
      ++compared;
      const Verdict v = ordering_verdict(*d);
      agree += v == Verdict::agrees;
      opposite += v == Verdict::opposite;
      listing += fmt::format("{}{} {} {:#.3g} vs {} {:#.3g}: {:+.2g} +- {:.2g}", listing.empty() ? "" : "; ",
                             s.quantity, o.higher, *high.mean, o.lower, *low.mean, d->value, d->se);
    }
  if (compared == 0) {
    c.ours = "none of the orderings' systems in the studies' tables";
    return c;
  }
  c.verdict = agree == compared      ? Verdict::agrees
              : opposite == compared ? Verdict::opposite
                                     : Verdict::inconclusive;
  c.ours = fmt::format("{} of {} orderings agree, {} opposite (difference +- se: {})", agree, compared,
                       opposite, listing);
  return c;
}

namespace detail {

/// The systems of `metrics` with `quantity`, of dimension D and inner and outer radius [mm],
/// sorted by phi0.
inline std::vector<model::SystemLabel> series_of(const StudyMetrics& metrics, std::string_view quantity,
                                                 int dimension, double R_in_mm, double R_out_mm) {
  std::vector<model::SystemLabel> out;
  for (const auto& s : metrics.systems_with(quantity))
    if (s.dimension == dimension && same_value(s.R_in_m * 1e3, R_in_mm) &&
        same_value(s.R_out_m * 1e3, R_out_mm))
      out.push_back(s);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.phi0 < b.phi0; });
  return out;
}

/// The ends of a series by phi0: "the loosest ring is higher than the densest" (or lower,
/// `looser_higher` false). Neighbouring fractions (0.69 against 0.76) lie closer than five seeds
/// resolve; the statement is about the trend, which the ends settle and series_means shows.
inline std::vector<Ordering> phi0_orderings(const std::vector<model::SystemLabel>& series,
                                            bool looser_higher) {
  if (series.size() < 2) return {};
  const auto looser = model::format_label(series.front()), denser = model::format_label(series.back());
  return {looser_higher ? Ordering{looser, denser} : Ordering{denser, looser}};
}

/// "Q along C-12-50-X (phi0 0.4 ... 0.84): 0.223, ..., 0.102 (falling)": the series' means.
inline std::string series_means(const StudyMetrics& metrics, std::string_view quantity,
                                const std::vector<model::SystemLabel>& series) {
  if (series.size() < 2) return {};
  std::string values;
  std::vector<std::optional<double>> means;
  for (const auto& s : series) {
    means.push_back(summarise(metrics.runs(model::format_label(s), quantity)).mean);
    values += fmt::format("{}{:#.3g}", values.empty() ? "" : ", ", means.back().value_or(0.0));
  }
  const Trend up = trend(means, true), down = trend(means, false);
  return fmt::format("{} along {}-{}-{}-X (phi0 {:g} ... {:g}): {} ({})", quantity,
                     series.front().dimension == 2 ? "C" : "S", int(std::lround(series.front().R_in_m * 1e3)),
                     int(std::lround(series.front().R_out_m * 1e3)), series.front().phi0, series.back().phi0,
                     values,
                     up.with == up.steps       ? "rising"
                     : down.with == down.steps ? "falling"
                                               : "not monotone");
}

/// C-12-50-X against C-48-150-X at each phi0 both have: "the smaller R_in,0 is higher" (or lower).
inline std::vector<Ordering> rin_orderings(const StudyMetrics& metrics, std::string_view quantity,
                                           bool smaller_higher) {
  std::vector<Ordering> out;
  for (const auto& small : series_of(metrics, quantity, 2, 12.0, 50.0))
    for (const auto& large : series_of(metrics, quantity, 2, 48.0, 150.0))
      if (same_value(small.phi0, large.phi0)) {
        const auto a = model::format_label(small), b = model::format_label(large);
        out.push_back(smaller_higher ? Ordering{a, b} : Ordering{b, a});
      }
  return out;
}

/// The orderings "higher with smaller phi0 and R_in,0" (`smaller_higher`) or lower, of `quantity`
/// in the C-12-50 and C-48-150 series.
inline std::vector<Ordering> phi0_and_rin_orderings(const StudyMetrics& metrics, std::string_view quantity,
                                                    bool smaller_higher) {
  auto out = phi0_orderings(series_of(metrics, quantity, 2, 12.0, 50.0), smaller_higher);
  for (const auto& o : phi0_orderings(series_of(metrics, quantity, 2, 48.0, 150.0), smaller_higher))
    out.push_back(o);
  for (const auto& o : rin_orderings(metrics, quantity, smaller_higher)) out.push_back(o);
  return out;
}

}  // namespace detail

/// How far from 0.1 the ratio <P_d,peak> / <P_peak> may lie and be "an order of magnitude below":
/// a factor sqrt(10) either way (half a decade).
inline constexpr double order_of_magnitude_factor = 3.1622776601683795;

namespace detail {

/// "; Q along C-48-150-X (...): ..." for each series of the C-12-50 and C-48-150 rings that has Q.
inline std::string ring_series_means(const StudyMetrics& m, std::string_view quantity) {
  std::string out;
  for (const auto& [R_in, R_out] : {std::pair{12.0, 50.0}, std::pair{48.0, 150.0}})
    if (const auto means = series_means(m, quantity, series_of(m, quantity, 2, R_in, R_out)); !means.empty())
      out += "; " + means;
  return out;
}

/// The paper's Fig. 19 systems (section 6, its text and caption) and Fig. 20's (its caption).
inline const std::vector<std::string>& compaction_figure_systems() {
  static const std::vector<std::string> systems = {"C-48-150-0.52", "C-48-150-0.69", "C-48-150-0.84",
                                                   "C-12-50-0.84"};
  return systems;
}
inline const std::vector<std::string>& dynamic_pressure_figure_systems() {
  static const std::vector<std::string> systems = {"C-48-150-0.52", "C-48-150-0.84", "C-12-50-0.84"};
  return systems;
}
inline bool listed(const std::vector<std::string>& labels, const std::string& label) {
  return std::find(labels.begin(), labels.end(), label) != labels.end();
}

/// Whether the model's relative difference from the run, mean over the seeds of `difference`,
/// lies within twice the realization scatter of the run's own quantity `run` (its sample sd over
/// the seeds relative to its mean): the model then predicts a run as well as another seed would.
/// nullopt with fewer than two seeds (no scatter to judge by).
struct WithinScatter {
  Estimate difference;
  double scatter = 0.0;  // sd / mean of the run's quantity
  bool within = false;
};
inline std::optional<WithinScatter> within_scatter(const StudyMetrics& m, const std::string& label,
                                                   std::string_view difference, std::string_view run) {
  const auto d = summarise(m.runs(label, difference)), r = summarise(m.runs(label, run));
  if (!d.mean || !r.mean || !r.sd || *r.mean == 0.0) return std::nullopt;
  const double scatter = *r.sd / std::abs(*r.mean);
  return WithinScatter{d, scatter, std::abs(*d.mean) <= 2.0 * scatter};
}

}  // namespace detail

/// Figs. 10-11: the profiles' peak pressure, its amplitude, the compacted grains' speed and
/// fraction at the paper's times (wave_studies/fig10_11_profiles/profile_metrics.csv).
inline std::vector<Claim> profile_claims(const StudyMetrics& m) {
  if (m.systems_with("P_peak_t17_Pa").empty())
    return {detail::needs_study("peak-phi0",
                                "<P_peak> and the peak amplitude fall with smaller phi0; <u_p> of the "
                                "compacted grains rises",
                                "Sec. 5.2, Fig. 10a-b", "ordering", "needs the fig10/11 profiles study"),
            detail::needs_study("peak-rin",
                                "a smaller R_in,0 gives a lower <P_peak>, slower compacted grains and a "
                                "lower compacted fraction",
                                "Sec. 5.2, Fig. 11a-c", "ordering", "needs the fig10/11 profiles study")};
  const std::string note =
      "per run, from the profile at the sample nearest t~ (wave_studies/fig10_11_profiles/"
      "profile_metrics.csv): P_peak the largest <P>, P_amplitude its height above the lowest <P> between the "
      "inner surface and the peak, u_p_peak the largest <u_p>, phi_peak the largest <phi_p>";
  std::vector<QuantityOrderings> phi0;
  for (const auto& [q, looser_higher] :
       {std::pair{"P_peak_t17_Pa", false}, std::pair{"P_amplitude_t17_Pa", false},
        std::pair{"u_p_peak_t17_m_s", true}}) {
    auto orderings = detail::phi0_orderings(detail::series_of(m, q, 2, 48.0, 150.0), looser_higher);
    for (const auto& o : detail::phi0_orderings(detail::series_of(m, q, 2, 12.0, 50.0), looser_higher))
      orderings.push_back(o);
    phi0.push_back({q, orderings});
  }
  auto a =
      ordering_set_claim(m, "peak-phi0",
                         "<P_peak> and the peak amplitude fall with smaller phi0; <u_p> of the compacted "
                         "grains rises",
                         "Sec. 5.2, Fig. 10a-b", "ordering", phi0,
                         note + "; at t~ = 1.7, the loosest against the densest C-48-150-X and C-12-50-X");
  a.ours += detail::ring_series_means(m, "P_peak_t17_Pa") + detail::ring_series_means(m, "u_p_peak_t17_m_s");
  std::vector<QuantityOrderings> rin;
  for (const char* q : {"P_peak_t26_Pa", "P_amplitude_t26_Pa", "u_p_peak_t26_m_s", "phi_peak_t26"})
    rin.push_back({q, detail::rin_orderings(m, q, false)});
  auto b = ordering_set_claim(m, "peak-rin",
                              "a smaller R_in,0 gives a lower <P_peak> and peak amplitude, slower compacted "
                              "grains and a lower compacted fraction",
                              "Sec. 5.2, Fig. 11a-c", "ordering", rin,
                              note + "; at t~ = 2.6, C-12-50-X against C-48-150-X at each phi0");
  return {std::move(a), std::move(b)};
}

/// Fig. 17: the bands' durations against Eqs. 15-17, one statement per duration
/// (wave_studies/fig17_durations/duration_metrics.csv).
inline std::vector<Claim> duration_claims(const StudyMetrics& m) {
  const std::vector<std::tuple<std::string, std::string, std::string>> durations = {
      {"dt_I", "I", "the initial peak, Dt~_I (Eq. 15)"},
      {"dt_II", "II", "the plateau, Dt~_II (Eq. 16)"},
      {"dt_III", "III", "the single peak, Dt~_III (Eq. 17)"}};
  std::vector<Claim> out;
  for (const auto& [d, roman, what] : durations) {
    const std::string id = "durations-" + roman,
                      statement = "the bands' pressure histories follow Eqs. 15-17: " + what;
    if (m.systems_with(d + "_rel_median").empty()) {
      out.push_back(detail::needs_study(id, statement, "Sec. 5.3, Fig. 17", "consistent",
                                        "needs the fig17 duration study (pressure histories per band)"));
      continue;
    }
    Claim c = open_claim(id, statement, "Sec. 5.3, Fig. 17", "consistent",
                         "per run, over its bands: the quartiles of model / run - 1 (the model from the "
                         "run's own tracked waves; "
                         "wave_studies/fig17_durations/duration_metrics.csv), means over the seeds; a system "
                         "is consistent if the "
                         "line passes through the middle half of its points (lower quartile <= 0 <= upper "
                         "quartile) or its median "
                         "deviation lies within the arrival times' resolution (a band crossed at the slowest "
                         "modelled wave plus one "
                         "sample interval, relative to the duration)");
    int judged = 0, consistent = 0;
    std::string listing;
    for (const auto& s : m.systems_with(d + "_rel_median")) {
      const auto label = model::format_label(s);
      const auto q25 = summarise(m.runs(label, d + "_rel_q25")),
                 q50 = summarise(m.runs(label, d + "_rel_median")),
                 q75 = summarise(m.runs(label, d + "_rel_q75")),
                 res = summarise(m.runs(label, d + "_resolution"));
      const bool ok = (*q25.mean <= 0.0 && 0.0 <= *q75.mean) || std::abs(*q50.mean) <= res.mean.value_or(0.0);
      ++judged;
      consistent += ok;
      listing += fmt::format("{}{} {:+.0f} % [{:+.0f}, {:+.0f}] (resolution {:.0f} %, n = {}){}",
                             listing.empty() ? "" : "; ", label, 100.0 * *q50.mean, 100.0 * *q25.mean,
                             100.0 * *q75.mean, 100.0 * res.mean.value_or(0.0), q50.n, ok ? "" : " off");
    }
    c.ours =
        fmt::format("{} of {} systems consistent (model / run - 1: median [quartiles] over the bands): {}",
                    consistent, judged, listing);
    c.verdict = consistent == judged      ? Verdict::agrees
                : 2 * consistent > judged ? Verdict::inconclusive
                                          : Verdict::differs;
    out.push_back(std::move(c));
  }
  return out;
}

/// Figs. 19-20: the blast compaction model driven by the run's P_in(t) against the run
/// (wave_studies/fig19_compaction/compaction.csv).
inline std::vector<Claim> compaction_claims(const StudyMetrics& m) {
  if (m.systems_with("mid_transit_model_over_run_minus_1").empty())
    return {
        detail::needs_study("compaction-model",
                            "the blast compaction model driven by P_in(t) follows the simulated R_in, R_BW "
                            "up to mid-ring",
                            "Sec. 6, Fig. 19", "good agreement", "needs the fig19 study"),
        detail::needs_study("pd-bw", "P_d,BW of Eq. 28 is higher for smaller phi0 and R_in,0",
                            "Sec. 6, Fig. 20", "ordering", "needs the fig19 study"),
        detail::needs_study("pd-bw-power", "P_d,BW of Eq. 28 decays as a power law of r~", "Sec. 6, Fig. 20",
                            "power law", "needs the fig19 study")};
  Claim c = open_claim(
      "compaction-model",
      "the blast compaction model driven by P_in(t) follows the simulated R_in, R_BW up to mid-ring",
      "Sec. 6, Fig. 19", "good agreement",
      "per run (wave_studies/fig19_compaction/compaction.csv): model / run - 1 of the BW's transit from the "
      "DW's "
      "arrival to r~ = 0.5 and of the inner surface's displacement then; agrees where the seeds' mean lies "
      "within "
      "twice the run's own realization scatter (sd / mean over the seeds), in each of the paper's Fig. 19 "
      "systems "
      "(C-48-150-0.52, 0.69, 0.84 and C-12-50-0.84); the other systems are listed");
  int judged = 0, within = 0;
  std::set<std::string> systems;
  for (const auto& s : m.systems_with("mid_transit_model_over_run_minus_1"))
    systems.insert(model::format_label(s));
  for (const auto& label : systems) {
    const bool figure = detail::listed(detail::compaction_figure_systems(), label);
    std::string row;
    for (const auto& [name, difference, run] :
         {std::tuple{"BW transit", "mid_transit_model_over_run_minus_1", "mid_transit_run"},
          std::tuple{"R_in shift", "mid_r_in_model_over_run_minus_1", "mid_r_in_run"}}) {
      const auto w = detail::within_scatter(m, label, difference, run);
      if (!w) continue;
      if (figure) {
        ++judged;
        within += w->within;
      }
      row += fmt::format("{}{} {:+.1f} +- {:.1f} % (scatter {:.1f} %)", row.empty() ? "" : ", ", name,
                         100.0 * *w->difference.mean, 100.0 * w->difference.sd.value_or(0.0),
                         100.0 * w->scatter);
    }
    if (!row.empty())
      c.ours += fmt::format("{}{}{} (n = {}): {}", c.ours.empty() ? "" : "; ", label,
                            figure ? "" : " [not in Fig. 19]", m.runs(label, "mid_transit_run").size(), row);
  }
  c.ours = fmt::format("{} of {} comparisons in the Fig. 19 systems within the scatter: {}", within, judged,
                       c.ours);
  c.verdict = judged == 0 ? Verdict::not_measured : within == judged ? Verdict::agrees : Verdict::differs;

  auto level = ordering_set_claim(
      m, "pd-bw", "P_d,BW of Eq. 28 is higher for smaller phi0 and R_in,0", "Sec. 6, Fig. 20", "ordering",
      {{"P_d_BW_mid_Pa", detail::phi0_and_rin_orderings(m, "P_d_BW_mid_Pa", true)}},
      "the model's P_d,BW when its BW is at r~ = 0.5, per run "
      "(wave_studies/fig19_compaction/compaction.csv); the "
      "loosest against the densest C-12-50-X and C-48-150-X, and C-12-50-X against C-48-150-X at each phi0");
  level.ours += detail::ring_series_means(m, "P_d_BW_mid_Pa");
  // The same orderings of rho_p phi_comp u^2, the form of the runs' P_d (Eq. 33): not the verdict,
  // which judges Eq. 28 as printed, but where the difference comes from.
  if (!m.systems_with("P_d_momentum_mid_Pa").empty()) {
    const auto alternative = ordering_set_claim(
        m, "", "", "", "",
        {{"P_d_momentum_mid_Pa", detail::phi0_and_rin_orderings(m, "P_d_momentum_mid_Pa", true)}});
    level.ours +=
        "; with the grains' speed u in place of V_BW in Eq. 28 (rho_p phi_comp u^2, the form of Eq. 33; "
        "by Eq. 22 P_d,BW (phi_comp - phi0) / phi_comp): " +
        alternative.ours;
  }

  Claim power = open_claim(
      "pd-bw-power", "P_d,BW of Eq. 28 decays as a power law of r~", "Sec. 6, Fig. 20", "power law",
      "the model's P_d,BW over 0.1 <= r~ <= 0.9 per run: ln P_d against ln r~ (power law) and against r~ "
      "(exponential), least squares; a system agrees if its exponent lies 2 se below 0 and the power law "
      "fits better (larger mean R^2); judged in the paper's Fig. 20 systems (C-48-150-0.52, C-48-150-0.84, "
      "C-12-50-0.84), the others listed");
  int systems_power = 0, agree_power = 0;
  for (const auto& s : m.systems_with("P_d_BW_exponent")) {
    const auto label = model::format_label(s);
    const auto b = summarise(m.runs(label, "P_d_BW_exponent"));
    const auto r2p = summarise(m.runs(label, "P_d_BW_power_r2")),
               r2e = summarise(m.runs(label, "P_d_BW_exponential_r2"));
    if (!b.mean || !r2p.mean || !r2e.mean) continue;
    const bool decays = ordering_verdict(*difference(b, Estimate{0.0, std::nullopt, 0})) == Verdict::agrees;
    const bool ok = decays && *r2p.mean >= *r2e.mean;
    const bool figure = detail::listed(detail::dynamic_pressure_figure_systems(), label);
    systems_power += figure;
    agree_power += figure && ok;
    power.ours += fmt::format("{}{}{}: exponent {}, R^2 {:.3f} (power) vs {:.3f} (exponential){}",
                              power.ours.empty() ? "" : "; ", label, figure ? "" : " [not in Fig. 20]",
                              format_estimate(b), *r2p.mean, *r2e.mean, ok ? "" : " (not a power-law decay)");
  }
  power.ours = fmt::format("{} of {} Fig. 20 systems: {}", agree_power, systems_power, power.ours);
  power.verdict = systems_power == 0             ? Verdict::not_measured
                  : agree_power == systems_power ? Verdict::agrees
                  : agree_power == 0             ? Verdict::differs
                                                 : Verdict::inconclusive;
  return {std::move(c), std::move(level), std::move(power)};
}

/// The statements of Figs. 10-20 from the wave studies' per-run tables; where a study's table is
/// absent its statements stay "needs a study".
inline std::vector<Claim> study_claims(const StudyMetrics& m) {
  std::vector<Claim> claims = profile_claims(m);
  const std::string inner_note =
      "per run: the largest V~_in, and Dt~_1/2 from the peak of P_in to half of it "
      "(wave_studies/fig13_inner_surface/inner_surface_metrics.csv)";
  if (m.systems_with("P_peak_decay_rate").empty()) {
    claims.push_back(detail::needs_study("ppeak-decay",
                                         "<P_peak> declines faster with smaller phi0 and R_in,0",
                                         "Sec. 5.2, Fig. 12a", "ordering", "needs the fig12 study"));
    claims.push_back(detail::needs_study("pdpeak-decay",
                                         "<P_d,peak> declines slower with smaller phi0 and R_in,0",
                                         "Sec. 5.2, Fig. 12b", "ordering", "needs the fig12 study"));
    claims.push_back(detail::needs_study("pd-order", "<P_d,peak> is an order of magnitude below <P_peak>",
                                         "Sec. 5.2, Fig. 12b", "x0.1", "needs the fig12 study"));
  } else {
    for (const auto& [id, statement, source, paper, quantity, faster, window] : std::vector<
             std::tuple<const char*, const char*, const char*, const char*, const char*, bool, const char*>>{
             {"ppeak-decay", "<P_peak> declines faster with smaller phi0 and R_in,0", "Sec. 5.2, Fig. 12a",
              "faster decay", "P_peak_decay_rate", true, "0.1"},
             {"ppeak-decay-tempered",
              "<P_peak> declines faster with smaller phi0 and R_in,0 (the tempered decline)",
              "Sec. 5.2, Fig. 12a", "faster decay", "P_peak_tempered_rate", true, "0.3"},
             {"pdpeak-decay", "<P_d,peak> declines slower with smaller phi0 and R_in,0", "Sec. 5.2, Fig. 12b",
              "slower decay", "Pd_peak_decay_rate", false, "0.1"},
             {"pdpeak-decay-tempered",
              "<P_d,peak> declines slower with smaller phi0 and R_in,0 (the tempered decline)",
              "Sec. 5.2, Fig. 12b", "slower decay", "Pd_peak_tempered_rate", false, "0.3"}}) {
      auto c = ordering_set_claim(
          m, id, statement, source, paper, {{quantity, detail::phi0_and_rin_orderings(m, quantity, faster)}},
          fmt::format("rate k of ln P = c - k r~ fitted over the bands {} <= r~ <= 0.8 per "
                      "run (wave_studies/fig12_peak_decay/peak_decay_metrics.csv)",
                      window));
      for (const auto& [R_in, R_out] : {std::pair{12.0, 50.0}, std::pair{48.0, 150.0}})
        if (const auto means =
                detail::series_means(m, quantity, detail::series_of(m, quantity, 2, R_in, R_out));
            !means.empty())
          c.ours += "; " + means;
      claims.push_back(std::move(c));
    }
    Claim c = open_claim(
        "pd-order", "<P_d,peak> is an order of magnitude below <P_peak> in all systems", "Sec. 5.2, Fig. 12b",
        "x0.1",
        "median over the bands 0.1 <= r~ <= 0.8 of P_d,peak / P_peak per run; agrees if every system's "
        "mean lies within a factor sqrt(10) of 0.1");
    int within = 0, systems = 0;
    for (const auto& s : m.systems_with("Pd_over_P")) {
      const auto e = summarise(m.runs(model::format_label(s), "Pd_over_P"));
      ++systems;
      within += *e.mean >= 0.1 / order_of_magnitude_factor && *e.mean <= 0.1 * order_of_magnitude_factor;
      c.ours +=
          fmt::format("{}{}: {}", c.ours.empty() ? "" : "; ", model::format_label(s), format_estimate(e));
    }
    if (systems > 0) c.verdict = within == systems ? Verdict::agrees : Verdict::differs;
    claims.push_back(std::move(c));
  }
  if (m.systems_with("V_in_peak").empty()) {
    claims.push_back(detail::needs_study("vin-phi0",
                                         "looser rings show a larger <V~_in> and a faster falling <P_in>",
                                         "Sec. 5.2, Fig. 13a-b", "ordering", "needs the fig13 study"));
    claims.push_back(detail::needs_study("vin-sphere",
                                         "S-12-60-0.68 has the largest <V~_in> and fastest <P_in> decay of "
                                         "C-48-150-0.84, C-12-50-0.84, S-12-60-0.68",
                                         "Sec. 5.2, Fig. 13c-d", "ordering", "needs the fig13 study"));
  } else {
    const auto rings = detail::series_of(m, "V_in_peak", 2, 12.0, 50.0);
    auto phi =
        ordering_set_claim(m, "vin-phi0", "looser rings show a larger <V~_in> and a faster falling <P_in>",
                           "Sec. 5.2, Fig. 13a-b", "ordering",
                           {{"V_in_peak", detail::phi0_orderings(rings, true)},
                            {"P_in_half_time", detail::phi0_orderings(rings, false)}},
                           inner_note + "; the loosest against the densest C-12-50-X");
    for (const char* quantity : {"V_in_peak", "P_in_half_time"})
      if (const auto means = detail::series_means(m, quantity, rings); !means.empty())
        phi.ours += "; " + means;
    claims.push_back(std::move(phi));
    // The paper's S-12-60-0.68; a study of the shell at another phi0 stands in for it (and says so).
    std::string shell;
    for (const auto& s : detail::series_of(m, "V_in_peak", 3, 12.0, 60.0))
      if (shell.empty() || same_value(s.phi0, 0.68)) shell = model::format_label(s);
    std::vector<Ordering> larger, faster;
    if (!shell.empty())
      for (const char* ring : {"C-48-150-0.84", "C-12-50-0.84"}) {
        larger.push_back({shell, ring});
        faster.push_back({ring, shell});
      }
    claims.push_back(ordering_set_claim(
        m, "vin-sphere",
        "S-12-60-0.68 has the largest <V~_in> and fastest <P_in> decay of C-48-150-0.84, C-12-50-0.84, "
        "S-12-60-0.68",
        "Sec. 5.2, Fig. 13c-d", "ordering", {{"V_in_peak", larger}, {"P_in_half_time", faster}},
        inner_note +
            (shell.empty() || shell == "S-12-60-0.68" ? std::string() : "; the study's shell is " + shell)));
  }
  if (m.systems_with("front_widening").empty()) {
    claims.push_back(detail::needs_study("front-widens", "the blast front widens with distance",
                                         "Sec. 5.2, Fig. 14", "widens", "needs the fig14 front-width study"));
    claims.push_back(
        detail::needs_study("front-width", "the blast front widens more for smaller phi0 and R_in,0",
                            "Sec. 5.2, Fig. 14", "ordering", "needs the fig14 front-width study"));
  } else {
    const std::string width_note =
        "per run: the slope of the front width against its centre, both in r~, over 0.1 <= r~ <= 0.9 "
        "(wave_studies/fig14_front_width/front_width_metrics.csv)";
    // Widens: every system's slope above zero by more than 2 se (the ordering rule against 0).
    Claim c =
        open_claim("front-widens", "the blast front widens with distance", "Sec. 5.2, Fig. 14", "widens",
                   width_note +
                       "; agrees if every system's slope exceeds 0 by 2 se, opposite "
                       "if every one lies 2 se below");
    int systems = 0, above = 0, below = 0;
    for (const auto& s : m.systems_with("front_widening")) {
      const auto e = summarise(m.runs(model::format_label(s), "front_widening"));
      const auto d = difference(Estimate{0.0, std::nullopt, 0}, e);
      const Verdict v = ordering_verdict(*d);
      ++systems;
      above += v == Verdict::agrees;
      below += v == Verdict::opposite;
      c.ours +=
          fmt::format("{}{}: {}", c.ours.empty() ? "" : "; ", model::format_label(s), format_estimate(e));
    }
    c.ours = fmt::format("{} of {} systems widen, {} narrow ({})", above, systems, below, c.ours);
    c.verdict = above == systems   ? Verdict::agrees
                : below == systems ? Verdict::opposite
                                   : Verdict::inconclusive;
    claims.push_back(std::move(c));
    auto more = ordering_set_claim(
        m, "front-width", "the blast front widens more for smaller phi0 and R_in,0", "Sec. 5.2, Fig. 14",
        "ordering", {{"front_widening", detail::phi0_and_rin_orderings(m, "front_widening", true)}},
        width_note);
    for (const auto& [R_in, R_out] : {std::pair{12.0, 50.0}, std::pair{48.0, 150.0}})
      if (const auto means = detail::series_means(m, "front_widening",
                                                  detail::series_of(m, "front_widening", 2, R_in, R_out));
          !means.empty())
        more.ours += "; " + means;
    claims.push_back(std::move(more));
  }
  for (auto& c : duration_claims(m)) claims.push_back(std::move(c));
  for (auto& c : compaction_claims(m)) claims.push_back(std::move(c));
  return claims;
}

/// The claims of the paper's sections 4-6 against `table` (and the studies' per-run tables).
inline std::vector<Claim> paper_claims(const Table2& table, const StudyMetrics& studies = {}) {
  std::vector<Claim> claims;
  const std::vector<double> phi_series = {0.4, 0.52, 0.6, 0.69, 0.76, 0.84};

  // --- Sec. 5.1, Table 2: V~_BW falls with the ring thickness (M/C).
  claims.push_back(drop_claim(
      table, "vbw-mc-2d", "V~_BW falls as M/C goes from 21 to 436 (2D, R_in,0 = 12 mm, phi0 = 0.84)",
      "Sec. 5.1, Table 2", 0.222, "C-12-50-0.84", "C-12-220-0.84",
      mass_ratio_note("C-12-50-0.84", "C-12-220-0.84") + "; " + contact_law_study_note));
  {
    // 3D: the paper's S-12-24-0.68 -> S-12-84-0.68; a sweep that ran the S systems at another phi0
    // is compared at that phi0 (and says so).
    std::string from = "S-12-24-0.68", to = "S-12-84-0.68", note;
    if (!table.find(from) || !table.find(to)) {
      const auto thin = select(table, 3, 12.0, 24.0), thick = select(table, 3, 12.0, 84.0);
      for (const auto* a : thin)
        for (const auto* b : thick)
          if (a->system.phi0 == b->system.phi0 && (note.empty())) {
            from = a->label;
            to = b->label;
            note = fmt::format("the sweep ran the spherical systems at phi0 = {:g}, not the paper's 0.68",
                               a->system.phi0);
          }
    }
    note += (note.empty() ? "" : "; ") + mass_ratio_note(from, to);
    claims.push_back(drop_claim(table, "vbw-mc-3d",
                                "V~_BW falls as M/C goes from 7 to 363 (3D, R_in,0 = 12 mm)",
                                "Sec. 5.1, Table 2", 0.154, from, to, note));
  }
  claims.push_back(trend_claim("vbw-thickness-2d", "V~_BW falls with the ring thickness (C-12-X-0.84)",
                               "Sec. 5.1, Fig. 9a, Table 2", "falls", select(table, 2, 12.0, 0.0, 0.84),
                               "V_BW", false));
  {
    auto shells = select(table, 3, 12.0);
    std::sort(shells.begin(), shells.end(),
              [](const Table2Row* a, const Table2Row* b) { return a->system.R_out_m < b->system.R_out_m; });
    claims.push_back(trend_claim("vbw-thickness-3d", "V~_BW falls with the shell thickness (S-12-X)",
                                 "Sec. 5.1, Fig. 9b, Table 2", "falls", shells, "V_BW", false));
  }

  // --- Sec. 5.1: V~_BW falls with phi0.
  claims.push_back(drop_claim(table, "vbw-phi0-12", "V~_BW falls as phi0 goes from 0.84 to 0.52 (C-12-50-X)",
                              "Sec. 5.1, Table 2", 0.426, "C-12-50-0.84", "C-12-50-0.52"));
  claims.push_back(drop_claim(table, "vbw-phi0-48", "V~_BW falls as phi0 goes from 0.84 to 0.52 (C-48-150-X)",
                              "Sec. 5.1, Table 2", 0.391, "C-48-150-0.84", "C-48-150-0.52"));
  claims.push_back(trend_claim("vbw-phi0-trend-12", "V~_BW rises with phi0 (C-12-50-X)", "Sec. 5.1, Fig. 8b",
                               "rises", select(table, 2, 12.0, 50.0), "V_BW", true));
  claims.push_back(trend_claim("vbw-phi0-trend-48", "V~_BW rises with phi0 (C-48-150-X)", "Sec. 5.1, Fig. 8b",
                               "rises", select(table, 2, 48.0, 150.0), "V_BW", true));

  // --- Sec. 5.1: a smaller R_in,0 gives a slower BW, at each phi0 the two series share.
  {
    int compared = 0;
    for (double phi : phi_series) {
      const auto small = select(table, 2, 12.0, 50.0, phi), large = select(table, 2, 48.0, 150.0, phi);
      if (small.empty() || large.empty()) continue;
      ++compared;
      Claim c = open_claim(
          fmt::format("vbw-rin-{:g}", phi),
          fmt::format("a smaller R_in,0 gives a slower BW: V~_BW(C-12-50-{0:g}) < V~_BW(C-48-150-{0:g})",
                      phi),
          "Sec. 5.1, Figs. 7-8, Table 2", "C-12-50 slower", {});
      const auto a = estimate(*small.front(), "V_BW"), b = estimate(*large.front(), "V_BW");
      if (const auto d = difference(a, b)) {
        c.value = d->value;
        c.se = d->se;
        c.verdict = ordering_verdict(*d);
        c.ours = fmt::format("{} vs {}; difference {:.3g} +- {:.2g} (se)", format_estimate(a),
                             format_estimate(b), d->value, d->se);
      } else {
        c.ours = fmt::format("{} vs {}", format_estimate(a), format_estimate(b));
        c.verdict = Verdict::inconclusive;
      }
      claims.push_back(std::move(c));
    }
    if (compared == 0)
      claims.push_back(Claim{"vbw-rin",
                             "a smaller R_in,0 gives a slower BW (C-12-50-X against C-48-150-X)",
                             "Sec. 5.1, Figs. 7-8, Table 2",
                             "C-12-50 slower",
                             "no phi0 with both C-12-50 and C-48-150 in the sweep",
                             Verdict::not_measured,
                             {},
                             {},
                             {}});
  }

  // --- Sec. 5.1: the slowest BW of all systems is C-12-50-0.4.
  {
    Claim c =
        open_claim("vbw-slowest", "the slowest BW of all systems is C-12-50-0.4 (smallest phi0 and R_in,0)",
                   "Sec. 5.1, Table 2", "C-12-50-0.4", {});
    const Table2Row* slowest = nullptr;
    const Table2Row* second = nullptr;
    for (const auto& row : table.rows) {
      const auto v = row.get("V_BW_mean");
      if (!v) continue;
      if (!slowest || *v < *slowest->get("V_BW_mean")) {
        second = slowest;
        slowest = &row;
      } else if (!second || *v < *second->get("V_BW_mean")) {
        second = &row;
      }
    }
    if (!table.find("C-12-50-0.4")) {
      c.ours = "C-12-50-0.4 not in the sweep";
    } else if (slowest) {
      c.ours = fmt::format("slowest {} ({})", slowest->label, format_estimate(estimate(*slowest, "V_BW")));
      if (second)
        c.ours += fmt::format("; next {} ({})", second->label, format_estimate(estimate(*second, "V_BW")));
      if (slowest->label != "C-12-50-0.4") {
        c.verdict = Verdict::opposite;
      } else if (second) {
        const auto d = difference(estimate(*slowest, "V_BW"), estimate(*second, "V_BW"));
        c.verdict = d ? (ordering_verdict(*d) == Verdict::agrees ? Verdict::agrees : Verdict::inconclusive)
                      : Verdict::inconclusive;
      } else {
        c.verdict = Verdict::inconclusive;
      }
    }
    claims.push_back(std::move(c));
  }

  // --- Sec. 5.1: the TEW_t is faster than the BW (in every system).
  {
    Claim c = open_claim("tew-faster", "the TEW_t moves faster than the BW (every system)",
                         "Sec. 5.1, Table 2", "V~_TEW_t > V~_BW",
                         std::string("how it is timed: docs/results/tew_t/; ") + contact_law_study_note);
    int systems = 0, faster = 0, slower = 0;
    std::string slower_list;
    for (const auto& row : table.rows) {
      const auto d = difference(estimate(row, "V_BW"), estimate(row, "V_TEW_t"));
      if (!d) continue;
      ++systems;
      const auto v = ordering_verdict(*d);
      if (v == Verdict::agrees) ++faster;
      if (v == Verdict::opposite) ++slower, slower_list += (slower_list.empty() ? "" : ", ") + row.label;
    }
    if (systems > 0) {
      c.ours = fmt::format("faster beyond 2 se in {} of {} systems, slower in {}{}", faster, systems, slower,
                           slower_list.empty() ? "" : " (" + slower_list + ")");
      c.verdict = faster == systems      ? Verdict::agrees
                  : 2 * faster > systems ? Verdict::same_trend_differs
                  : slower > faster      ? Verdict::opposite
                                         : Verdict::inconclusive;
    } else {
      c.ours = "no system with both V~_BW and V~_TEW_t";
    }
    claims.push_back(std::move(c));
  }

  // --- Where the TEW_t catches the BW inside the ring (r~_cr < 1) and where it does not.
  claims.push_back(presence_claim(
      table, "rcr-48-0.52", "the TEW_t catches the BW inside the ring (r~_cr < 1)",
      "Sec. 5.2, Fig. 10d (by t~ = 3.98)", "caught", "C-48-150-0.52", "r_cr", true, contact_law_study_note));
  claims.push_back(
      presence_claim(table, "rcr-48-0.69", "the TEW_t catches the BW inside the ring (r~_cr < 1)",
                     "Sec. 5.2, Fig. 10d (by t~ = 3.98)", "caught", "C-48-150-0.69", "r_cr", true));
  claims.push_back(presence_claim(
      table, "rcr-12-220", "the TEW_t catches the BW inside the thickest ring", "Sec. 5.3, Fig. 16a-b",
      "caught", "C-12-220-0.84", "r_cr", true,
      "the Fig. 16 caption lists C-12-220-0.84 for both (a) and (b) (shared/reference/README.md, "
      "section 2, item 7)"));
  claims.push_back(
      presence_claim(table, "rcr-48-0.84", "the TEW_t does not catch the BW before the outer surface",
                     "Sec. 5.2, Fig. 12a; Sec. 5.3", "not caught", "C-48-150-0.84", "r_cr", false));
  claims.push_back(
      presence_claim(table, "rcr-12-0.84", "the TEW_t does not catch the BW before the outer surface",
                     "Sec. 5.2, Fig. 12a; Sec. 5.3", "not caught", "C-12-50-0.84", "r_cr", false));

  // --- The same catch-up read off the radial profiles, as Fig. 10 shows it.
  claims.push_back(
      profile_catch_up_claim(table, "rcr-profile-48-0.52",
                             "the TEW_t catches the BW inside the ring: the profile's crest is worn "
                             "down to the plateau",
                             "Sec. 5.2, Fig. 10d (by t~ = 3.98)", "caught", "C-48-150-0.52", true));
  claims.push_back(
      profile_catch_up_claim(table, "rcr-profile-48-0.69",
                             "the TEW_t catches the BW inside the ring: the profile's crest is worn "
                             "down to the plateau",
                             "Sec. 5.2, Fig. 10d (by t~ = 3.98)", "caught", "C-48-150-0.69", true));
  claims.push_back(profile_catch_up_claim(table, "rcr-profile-12-220",
                                          "the TEW_t catches the BW inside the thickest ring (profiles)",
                                          "Sec. 5.3, Fig. 16a-b", "caught", "C-12-220-0.84", true));
  claims.push_back(profile_catch_up_claim(
      table, "rcr-profile-48-0.84", "the TEW_t does not catch the BW before the outer surface (profiles)",
      "Sec. 5.2, Fig. 12a; Sec. 5.3", "not caught", "C-48-150-0.84", false));
  claims.push_back(profile_catch_up_claim(
      table, "rcr-profile-12-0.84", "the TEW_t does not catch the BW before the outer surface (profiles)",
      "Sec. 5.2, Fig. 12a; Sec. 5.3", "not caught", "C-12-50-0.84", false));

  // --- Sec. 5.1: the RW dies before the inner surface in the loosest small rings only.
  for (const char* label : {"C-12-50-0.4", "C-12-50-0.52", "C-12-50-0.6"})
    claims.push_back(presence_claim(table, fmt::format("rw-dies-{}", label + 8),
                                    "the RW dies before it reaches the inner surface (V~_RW infinite)",
                                    "Sec. 5.1, Table 2", "dies", label, "V_RW", false));
  claims.push_back(presence_claim(table, "rw-reaches-0.69", "the RW reaches the inner surface",
                                  "Sec. 5.1, Table 2", "reaches", "C-12-50-0.69", "V_RW", true));
  {
    Claim c = open_claim("rw-reaches-others", "the RW reaches the inner surface in every other system",
                         "Sec. 5.1, Table 2", "reaches", {});
    int systems = 0, all = 0, none = 0;
    std::string missing;
    for (const auto& row : table.rows) {
      if (row.label == "C-12-50-0.4" || row.label == "C-12-50-0.52" || row.label == "C-12-50-0.6") continue;
      if (row.n_runs() == 0) continue;
      ++systems;
      const int found = row.count("V_RW_found");
      if (found == row.n_runs()) ++all;
      if (found == 0) ++none, missing += (missing.empty() ? "" : ", ") + row.label;
    }
    if (systems > 0) {
      c.ours = fmt::format("in every run of {} of {} systems; in no run of {}{}", all, systems, none,
                           missing.empty() ? "" : " (" + missing + ")");
      c.verdict = all == systems    ? Verdict::agrees
                  : none == systems ? Verdict::opposite
                                    : Verdict::inconclusive;
    } else {
      c.ours = "no other system in the sweep";
    }
    claims.push_back(std::move(c));
  }

  // --- Sec. 5.1: a faster BW makes a faster RW (correlation over the systems).
  {
    Claim c =
        open_claim("rw-follows-bw", "a faster BW transitions into a faster RW (V~_RW correlates with V~_BW)",
                   "Sec. 5.1, Table 2", "positive correlation",
                   "Pearson r of the systems' means; agrees if r >= 0.5, same trend if 0 < r < 0.5");
    std::vector<double> x, y;
    for (const auto& row : table.rows) {
      const auto a = row.get("V_BW_mean"), b = row.get("V_RW_mean");
      if (a && b) x.push_back(*a), y.push_back(*b);
    }
    if (x.size() >= 3) {
      double mx = 0, my = 0;
      for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
      mx /= double(x.size());
      my /= double(y.size());
      double sxy = 0, sxx = 0, syy = 0;
      for (std::size_t k = 0; k < x.size(); ++k)
        sxy += (x[k] - mx) * (y[k] - my), sxx += (x[k] - mx) * (x[k] - mx), syy += (y[k] - my) * (y[k] - my);
      if (sxx > 0 && syy > 0) {
        const double r = sxy / std::sqrt(sxx * syy);
        c.value = r;
        c.ours = fmt::format("r = {:.2f} over {} systems", r, x.size());
        c.verdict = r >= 0.5 ? Verdict::agrees : r > 0 ? Verdict::same_trend_differs : Verdict::opposite;
      } else {
        c.ours = fmt::format("no spread over {} systems", x.size());
        c.verdict = Verdict::inconclusive;
      }
    } else {
      c.ours = fmt::format("systems with both V~_BW and V~_RW: {} (3 needed)", x.size());
    }
    claims.push_back(std::move(c));
  }

  // --- Sec. 4, Fig. 5b-c: V_mean,con / V_G,phi about 1 at xi = 0.2.
  for (int dimension : {2, 3}) {
    Claim c = open_claim(
        fmt::format("gurney-{}d", dimension),
        fmt::format(
            "the converged mean velocity matches the modified Gurney velocity, V_mean/V_G,phi about 1 "
            "({})",
            dimension == 2 ? "2D rings" : "3D shells"),
        "Sec. 4, Fig. 5b-c", "about 1", {});
    int systems = 0, inside = 0;
    double lo = 0, hi = 0;
    std::string outside;
    for (const auto& row : table.rows) {
      if (row.system.dimension != dimension) continue;
      const auto v = row.get("V_mean_over_V_G_phi_mean");
      if (!v) continue;
      lo = systems == 0 ? *v : std::min(lo, *v);
      hi = systems == 0 ? *v : std::max(hi, *v);
      ++systems;
      if (std::abs(*v - 1.0) <= gurney_tolerance)
        ++inside;
      else
        outside += (outside.empty() ? "" : ", ") + row.label;
    }
    if (systems > 0) {
      c.ours = fmt::format("{:.3g} to {:.3g} over {} systems; {} within {:.0f} % of 1", lo, hi, systems,
                           inside, 100.0 * gurney_tolerance);
      c.verdict = inside == systems ? Verdict::agrees : Verdict::differs;
      c.note = "V_mean at the end of each run (summary V_mean_over_V_G_phi), not necessarily converged";
    } else {
      c.ours = fmt::format("no {} system in the sweep", dimension == 2 ? "cylindrical" : "spherical");
    }
    claims.push_back(std::move(c));
  }

  // --- Sec. 5.3, Table 2, Fig. 17: the thresholds R_out,th^I and ^II (scaled by R_in,0).
  for (const char* which : {"I", "II"}) {
    const std::string name = fmt::format("R_out,th^{}/R_in,0", which);
    for (double R_in : {12.0, 48.0}) {
      const auto rows = select(table, 2, R_in, R_in == 12.0 ? 50.0 : 150.0);
      Claim c = trend_claim(
          fmt::format("th{}-phi0-{:g}", which, R_in),
          fmt::format("{} increases with phi0 (C-{:g}-{:g}-X)", name, R_in, R_in == 12.0 ? 50.0 : 150.0),
          "Sec. 5.3, Table 2", "increases", rows, "", true);
      std::vector<std::optional<double>> series;
      std::string listing;
      for (const auto* r : rows) {
        series.push_back(scaled_threshold(*r, which));
        listing +=
            fmt::format("{}{}: {}", listing.empty() ? "" : "; ", r->label, format_value(series.back()));
      }
      if (rows.size() >= 2) {
        const auto t = trend(series, true);
        c.verdict = trend_verdict(t);
        c.ours = fmt::format("{} of {} steps rise ({})", t.with, t.steps, listing);
      }
      c.note = "from the means of each system's runs (Eqs. 6-8); no error bar";
      claims.push_back(std::move(c));
    }
    {
      Claim c = open_claim(fmt::format("th{}-rin", which),
                           fmt::format("{} decreases with R_in,0 (C-12-50-X above C-48-150-X)", name),
                           "Sec. 5.3, Table 2", "decreases",
                           "at each phi0 both series hold; from the means (no error bar)");
      int compared = 0, with = 0;
      std::string listing;
      for (double phi : phi_series) {
        const auto small = select(table, 2, 12.0, 50.0, phi), large = select(table, 2, 48.0, 150.0, phi);
        if (small.empty() || large.empty()) continue;
        const auto a = scaled_threshold(*small.front(), which), b = scaled_threshold(*large.front(), which);
        if (!a || !b) continue;
        ++compared;
        if (*a > *b) ++with;
        listing += fmt::format("{}{:g}: {} vs {}", listing.empty() ? "" : "; ", phi, format_value(a),
                               format_value(b));
      }
      if (compared > 0) {
        c.ours = fmt::format("larger for R_in,0 = 12 mm at {} of {} phi0 ({})", with, compared, listing);
        c.verdict = with == compared      ? Verdict::agrees
                    : 2 * with > compared ? Verdict::same_trend_differs
                                          : Verdict::opposite;
      } else {
        c.ours = "no phi0 with thresholds of both C-12-50 and C-48-150";
      }
      claims.push_back(std::move(c));
    }
    {
      Claim c = open_claim(
          fmt::format("th{}-sphere", which),
          fmt::format("{} is larger for spherical shells than for cylindrical rings (R_in,0 = 12 mm)", name),
          "Sec. 5.3, Table 2", "spherical larger",
          "median over the S-12-X systems against the median over C-12-X-0.84; from the means");
      const auto median = [&](const std::vector<const Table2Row*>& rows) -> std::optional<double> {
        std::vector<double> v;
        for (const auto* r : rows)
          if (const auto t = scaled_threshold(*r, which)) v.push_back(*t);
        if (v.empty()) return std::nullopt;
        std::sort(v.begin(), v.end());
        return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
      };
      const auto s = median(select(table, 3, 12.0)), cyl = median(select(table, 2, 12.0, 0.0, 0.84));
      if (s && cyl) {
        c.ours = fmt::format("{} (S-12) vs {} (C-12-X-0.84)", format_value(s), format_value(cyl));
        // Equal medians (both inf: neither threshold is reached in the sweep) cannot order them.
        c.verdict = *s > *cyl ? Verdict::agrees : (*s < *cyl ? Verdict::opposite : Verdict::inconclusive);
      } else {
        c.ours = s ? "no C-12-X-0.84 threshold" : "no S-12-X threshold in the sweep";
      }
      claims.push_back(std::move(c));
    }
  }
  // Where the paper places four systems against the thresholds (Sec. 5.3, Fig. 16).
  {
    struct Place {
      const char* label;
      const char* paper;  // "below I", "between", "above II"
      const char* source;
    };
    for (const Place& p : {Place{"C-120-240-0.84", "below I", "Sec. 5.3, Fig. 16d"},
                           Place{"C-48-150-0.84", "between", "Sec. 5.3, Fig. 8b"},
                           Place{"C-12-50-0.84", "between", "Sec. 5.3, Fig. 8b"},
                           Place{"C-12-220-0.84", "above II", "Sec. 5.3, Fig. 16a-b"}}) {
      const std::string paper = std::string(p.paper) == "below I"   ? "R_out,0 < R_out,th^I"
                                : std::string(p.paper) == "between" ? "R_out,th^I <= R_out,0 < R_out,th^II"
                                                                    : "R_out,0 >= R_out,th^II";
      const std::string where_text =
          std::string(p.paper) == "below I"   ? "below R_out,th^I (one pressure peak)"
          : std::string(p.paper) == "between" ? "between the thresholds (RW meets TEW_t)"
                                              : "above R_out,th^II (TEW_t catches BW)";
      Claim c = open_claim(fmt::format("place-{}", p.label), fmt::format("{} lies {}", p.label, where_text),
                           p.source, paper, "from the means; no error bar");
      const auto* row = table.find(p.label);
      if (!row) {
        c.ours = std::string(p.label) + " not in the sweep";
      } else {
        const auto I = row->get("R_out_th_I_m"), II = row->get("R_out_th_II_m");
        const double R = row->system.R_out_m;
        c.ours = fmt::format("R_out,0 = {:.3g} mm, R_out,th^I = {} mm, R_out,th^II = {} mm", R * 1e3,
                             I ? format_value(*I * 1e3) : "none", II ? format_value(*II * 1e3) : "none");
        const std::string where = std::string(p.paper);
        if (where == "below I" && I) c.verdict = R < *I ? Verdict::agrees : Verdict::opposite;
        if (where == "between" && I && II)
          c.verdict = (*I <= R && R < *II) ? Verdict::agrees : Verdict::differs;
        if (where == "above II" && II) c.verdict = R >= *II ? Verdict::agrees : Verdict::opposite;
        if (c.verdict == Verdict::not_measured) c.verdict = Verdict::inconclusive;
      }
      claims.push_back(std::move(c));
    }
  }

  // --- Statements about quantities table2.csv does not hold: the studies' per-run tables.
  for (auto& c : study_claims(studies)) claims.push_back(std::move(c));
  return claims;
}

}  // namespace blastgran::study
