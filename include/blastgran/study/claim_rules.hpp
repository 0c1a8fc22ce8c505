#pragma once
// The verdicts of the claims report (study/claims.hpp for table2.csv's statements,
// study/study_claims.hpp for the wave studies'): our number as an Estimate, the rules that set a
// Claim's verdict, and the rules' text the report prints (verdict_rules()). Pure: no I/O.
//
// Our numbers: a system's quantity Q is Q_mean +- Q_sd over the Q_found runs that found it; its
// standard error is se = sd / sqrt(n) (none with n < 2). Verdict rules (verdict_rules() prints them):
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
#include <blastgran/study/sweep_table.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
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

/// Whether a label's number (a radius in mm, a fraction) is `b`, up to its decimal rounding.
inline bool same_value(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b));
}

/// The verdict rules, as the report prints them.
inline std::vector<std::string> verdict_rules() {
  return {
      "relative drop d = 1 - a/b, se_d = (a/b) sqrt((se_a/a)^2 + (se_b/b)^2) with se = sd/sqrt(n): agrees if "
      "|d - paper| <= 2 se_d; same trend, differs if d has the paper's sign; else opposite",
      "ordering (paper: A < B): agrees if B - A > 2 se (se = sqrt(se_A^2 + se_B^2)); opposite if B - A < -2 "
      "se; else inconclusive",
      "trend along a series: agrees if every step between neighbours goes the paper's way; same trend, "
      "differs if most do; else opposite",
      "wave events (RW reaches the inner surface, TEW_t catches the BW): agrees if every run does what the "
      "paper says; opposite if every run does the contrary; else inconclusive",
      fmt::format(
          "'about 1' (Gurney ratio): agrees if every system's mean lies within {:.0f} % of 1, else differs",
          100.0 * gurney_tolerance),
      "orderings of the wave studies' per-run quantities (Figs. 10-14 and 20; a trend with phi0 by the "
      "series' loosest against its densest system): each by the ordering rule (a system of one run has no "
      "se: its ordering is judged on the difference alone); agrees if every one agrees, opposite if every "
      "one is opposite, else inconclusive",
      "'an order of magnitude below': agrees if every system's mean ratio lies within a factor sqrt(10) of "
      "0.1, else differs",
      "'consistent' (Fig. 17, durations against Eqs. 15-17): a system is if 0 lies between the seeds' mean "
      "quartiles of model / run - 1 over the bands or the median within the arrival times' resolution; "
      "agrees if every system is, inconclusive if most are, else differs",
      "'good agreement' (Fig. 19, the compaction model): the model's mean relative difference within twice "
      "the run's realization scatter (sd / mean over the seeds) in each of the paper's Fig. 19 systems, else "
      "differs",
      "'a power law' (Fig. 20): the exponent 2 se below 0 and a better fit than an exponential in each of "
      "the paper's Fig. 20 systems; agrees if all, differs if none, else inconclusive",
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

}  // namespace detail

}  // namespace blastgran::study
