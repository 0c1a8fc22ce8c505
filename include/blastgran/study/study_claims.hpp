#pragma once
// The paper's statements about Figs. 10-20 from the wave studies' per-run tables
// (study/study_metrics.hpp): orderings of per-run quantities between systems (Figs. 10-14, 20), the
// durations against Eqs. 15-17 (Fig. 17), the blast compaction model against the runs (Fig. 19) and
// the decay of its P_d,BW (Fig. 20). Where a study's table is absent its statements "need a study".
// The rules are study/claim_rules.hpp's.
#include <blastgran/model/label.hpp>
#include <blastgran/study/claim_rules.hpp>
#include <blastgran/study/study_metrics.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace blastgran::study {

/// One ordering the paper states between two systems: the quantity of `higher` exceeds `lower`'s.
struct Ordering {
  std::string higher, lower;
};
/// The orderings a statement makes for one per-run study quantity.
struct QuantityOrderings {
  std::string quantity;  // a column of a study metrics table
  std::vector<Ordering> orderings;
};

/// The orderings of a statement judged one by one (the ordering rule: difference over 2 se).
struct OrderingTally {
  int compared = 0, agree = 0, opposite = 0;
  std::string listing;  // "Q A 0.5 vs B 0.3: +0.2 +- 0.01; ..."
  /// "k of n orderings agree, m opposite (difference +- se: ...)", or why none was compared.
  std::string summary() const {
    if (compared == 0) return "none of the orderings' systems in the studies' tables";
    return fmt::format("{} of {} orderings agree, {} opposite (difference +- se: {})", agree, compared,
                       opposite, listing);
  }
  /// Agrees if all agree, opposite if all are opposite, else inconclusive; none: not measured.
  Verdict verdict() const {
    return compared == 0          ? Verdict::not_measured
           : agree == compared    ? Verdict::agrees
           : opposite == compared ? Verdict::opposite
                                  : Verdict::inconclusive;
  }
};

/// An ordering whose systems lack the quantity is left out.
inline OrderingTally tally_orderings(const StudyMetrics& metrics,
                                     const std::vector<QuantityOrderings>& statements) {
  OrderingTally t;
  for (const auto& s : statements)
    for (const auto& o : s.orderings) {
      const auto high = summarise(metrics.runs(o.higher, s.quantity));
      const auto low = summarise(metrics.runs(o.lower, s.quantity));
      const auto d = difference(low, high);
      if (!d) continue;
      ++t.compared;
      const Verdict v = ordering_verdict(*d);
      t.agree += v == Verdict::agrees;
      t.opposite += v == Verdict::opposite;
      t.listing +=
          fmt::format("{}{} {} {:#.3g} vs {} {:#.3g}: {:+.2g} +- {:.2g}", t.listing.empty() ? "" : "; ",
                      s.quantity, o.higher, *high.mean, o.lower, *low.mean, d->value, d->se);
    }
  return t;
}

/// A statement that is a set of orderings of the studies' per-run quantities, by tally_orderings.
inline Claim ordering_set_claim(const StudyMetrics& metrics, std::string id, std::string statement,
                                std::string source, std::string paper,
                                const std::vector<QuantityOrderings>& statements, std::string note = {}) {
  Claim c =
      open_claim(std::move(id), std::move(statement), std::move(source), std::move(paper), std::move(note));
  const auto t = tally_orderings(metrics, statements);
  c.ours = t.summary();
  c.verdict = t.verdict();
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

/// The phi0 orderings (phi0_orderings) of the 2D rings' series, given as (R_in, R_out) [mm], in
/// that order: C-12-50-X, then C-48-150-X unless told otherwise.
inline std::vector<Ordering> ring_phi0_orderings(const StudyMetrics& metrics, std::string_view quantity,
                                                 bool looser_higher,
                                                 std::initializer_list<std::pair<double, double>> rings = {
                                                     {12.0, 50.0}, {48.0, 150.0}}) {
  std::vector<Ordering> out;
  for (const auto& [R_in, R_out] : rings)
    for (const auto& o : phi0_orderings(series_of(metrics, quantity, 2, R_in, R_out), looser_higher))
      out.push_back(o);
  return out;
}

/// The orderings "higher with smaller phi0 and R_in,0" (`smaller_higher`) or lower, of `quantity`
/// in the C-12-50 and C-48-150 series.
inline std::vector<Ordering> phi0_and_rin_orderings(const StudyMetrics& metrics, std::string_view quantity,
                                                    bool smaller_higher) {
  auto out = ring_phi0_orderings(metrics, quantity, smaller_higher);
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
/// lies within what the runs can tell apart: twice the realization scatter of the run's own
/// quantity `run` (its sample sd over the seeds relative to its mean; the model then predicts a
/// run as well as another seed would), or the measurement's relative resolution `resolution`
/// (mean over the seeds), whichever is larger. nullopt with fewer than two seeds.
struct WithinScatter {
  Estimate difference;
  double scatter = 0.0;     // sd / mean of the run's quantity
  double resolution = 0.0;  // relative
  bool within = false;
};
inline std::optional<WithinScatter> within_scatter(const StudyMetrics& m, const std::string& label,
                                                   std::string_view difference, std::string_view run,
                                                   std::string_view resolution) {
  const auto d = summarise(m.runs(label, difference)), r = summarise(m.runs(label, run));
  if (!d.mean || !r.mean || !r.sd || *r.mean == 0.0) return std::nullopt;
  const double scatter = *r.sd / std::abs(*r.mean);
  const double limit = summarise(m.runs(label, resolution)).mean.value_or(0.0);
  return WithinScatter{d, scatter, limit, std::abs(*d.mean) <= std::max(2.0 * scatter, limit)};
}

/// A statement's identity, given once for its measured and its "needs a study" row.
struct Statement {
  std::string id, text, source, paper;
  Claim open(std::string note) const { return open_claim(id, text, source, paper, std::move(note)); }
  Claim needs(std::string study) const { return needs_study(id, text, source, paper, std::move(study)); }
};

}  // namespace detail

/// Figs. 10-11: the profiles' peak pressure, its amplitude, the compacted grains' speed and
/// fraction at the paper's times (wave_studies/fig10_11_profiles/profile_metrics.csv).
inline std::vector<Claim> profile_claims(const StudyMetrics& m) {
  const detail::Statement phi0_statement{
      "peak-phi0",
      "<P_peak> and the peak amplitude fall with smaller phi0; <u_p> of the compacted grains rises",
      "Sec. 5.2, Fig. 10a-b", "ordering"};
  const detail::Statement rin_statement{"peak-rin",
                                        "a smaller R_in,0 gives a lower <P_peak> and peak amplitude, slower "
                                        "compacted grains and a lower compacted fraction",
                                        "Sec. 5.2, Fig. 11a-c", "ordering"};
  if (m.systems_with("P_peak_t17_Pa").empty() && m.systems_with("P_peak_t26_Pa").empty())
    return {phi0_statement.needs("needs the fig10/11 profiles study"),
            rin_statement.needs("needs the fig10/11 profiles study")};
  const std::string note =
      "per run, from the profile at the sample nearest t~, over the bands beyond r~_in + 0.05 "
      "(wave_studies/fig10_11_profiles/profile_metrics.csv): P_peak the largest <P>, P_amplitude its height "
      "above the lowest <P> behind it, u_p_peak the largest <u_p>, phi_peak the largest <phi_p>; none once "
      "the BW has left the ring (t~ > t~_BW,out)";
  std::vector<QuantityOrderings> phi0;
  for (const auto& [q, looser_higher] :
       {std::pair{"P_peak_t17_Pa", false}, std::pair{"P_amplitude_t17_Pa", false},
        std::pair{"u_p_peak_t17_m_s", true}}) {
    // Fig. 10's series first.
    phi0.push_back({q, detail::ring_phi0_orderings(m, q, looser_higher, {{48.0, 150.0}, {12.0, 50.0}})});
  }
  Claim a =
      phi0_statement.open(note + "; at t~ = 1.7, the loosest against the densest C-48-150-X and C-12-50-X");
  const auto by_phi0 = tally_orderings(m, phi0);
  a.ours = by_phi0.summary() + detail::ring_series_means(m, "P_peak_t17_Pa") +
           detail::ring_series_means(m, "u_p_peak_t17_m_s");
  a.verdict = by_phi0.verdict();
  std::vector<QuantityOrderings> rin;
  for (const char* q : {"P_peak_t26_Pa", "P_amplitude_t26_Pa", "u_p_peak_t26_m_s", "phi_peak_t26"})
    rin.push_back({q, detail::rin_orderings(m, q, false)});
  Claim b = rin_statement.open(note + "; at t~ = 2.6, C-12-50-X against C-48-150-X at each phi0");
  const auto by_rin = tally_orderings(m, rin);
  b.ours = by_rin.summary();
  b.verdict = by_rin.verdict();
  return {std::move(a), std::move(b)};
}

/// Fig. 17: the bands' durations against Eqs. 15-17, one statement per duration
/// (wave_studies/fig17_durations/duration_metrics.csv). A system is consistent through the spread
/// (the line passes through the middle half of its points) or, failing that, through the
/// resolution (its median deviation lies within what the arrival times resolve): "agrees" if every
/// system is and most through the spread; "inconclusive" if every system is but most only through
/// the resolution (the data cannot tell the model's accuracy), or if most are; else "differs".
inline std::vector<Claim> duration_claims(const StudyMetrics& m) {
  const std::vector<std::tuple<std::string, std::string, std::string>> durations = {
      {"dt_I", "I", "the initial peak, Dt~_I (Eq. 15)"},
      {"dt_II", "II", "the plateau, Dt~_II (Eq. 16)"},
      {"dt_III", "III", "the single peak, Dt~_III (Eq. 17)"}};
  std::vector<Claim> out;
  for (const auto& [d, roman, what] : durations) {
    const detail::Statement statement{"durations-" + roman,
                                      "the bands' pressure histories follow Eqs. 15-17: " + what,
                                      "Sec. 5.3, Fig. 17", "consistent"};
    if (m.systems_with(d + "_rel_median").empty()) {
      out.push_back(statement.needs("needs the fig17 duration study (pressure histories per band)"));
      continue;
    }
    Claim c = statement.open(
        "per run, over its bands: the quartiles of model / run - 1 (the model from the run's own tracked "
        "waves; wave_studies/fig17_durations/duration_metrics.csv), means over the seeds; a system is "
        "consistent if the line passes through the middle half of its points (lower quartile <= 0 <= upper "
        "quartile) or else if its median lies within the arrival times' resolution (half a band's crossing "
        "by each of the duration's two waves plus one sample interval, relative to the duration); agrees if "
        "every system is, most through the spread");
    int judged = 0, by_spread = 0, by_resolution = 0, below = 0;
    std::string listing;
    for (const auto& s : m.systems_with(d + "_rel_median")) {
      const auto label = model::format_label(s);
      const auto q25 = summarise(m.runs(label, d + "_rel_q25")),
                 q50 = summarise(m.runs(label, d + "_rel_median")),
                 q75 = summarise(m.runs(label, d + "_rel_q75")),
                 res = summarise(m.runs(label, d + "_resolution"));
      if (!q25.mean || !q50.mean || !q75.mean || !res.mean) continue;  // a hand-made table with holes
      const bool spread = *q25.mean <= 0.0 && 0.0 <= *q75.mean;
      const bool resolved = !spread && std::abs(*q50.mean) <= *res.mean;
      ++judged;
      by_spread += spread;
      by_resolution += resolved;
      below += *q50.mean < 0.0;
      listing += fmt::format("{}{} {:+.0f} % [{:+.0f}, {:+.0f}] (resolution {:.0f} %, n = {}){}",
                             listing.empty() ? "" : "; ", label, 100.0 * *q50.mean, 100.0 * *q25.mean,
                             100.0 * *q75.mean, 100.0 * *res.mean, q50.n,
                             spread ? "" : (resolved ? " within the resolution" : " off"));
    }
    const int consistent = by_spread + by_resolution;
    c.ours = fmt::format(
        "{} of {} systems consistent, {} through the spread and {} only within the resolution; the model "
        "below the run in {} of {} (model / run - 1: median [quartiles] over the bands): {}",
        consistent, judged, by_spread, by_resolution, below, judged, listing);
    c.verdict = judged == 0                                          ? Verdict::not_measured
                : consistent == judged && by_spread >= by_resolution ? Verdict::agrees
                : 2 * consistent > judged                            ? Verdict::inconclusive
                                                                     : Verdict::differs;
    out.push_back(std::move(c));
  }
  return out;
}

/// Figs. 19-20: the blast compaction model driven by the run's P_in(t) against the run
/// (wave_studies/fig19_compaction/compaction.csv).
inline std::vector<Claim> compaction_claims(const StudyMetrics& m) {
  const detail::Statement model_statement{
      "compaction-model",
      "the blast compaction model driven by P_in(t) follows the simulated R_in, R_BW up to mid-ring",
      "Sec. 6, Fig. 19", "good agreement"};
  const detail::Statement level_statement{"pd-bw", "P_d,BW of Eq. 28 is higher for smaller phi0 and R_in,0",
                                          "Sec. 6, Fig. 20", "ordering"};
  const detail::Statement power_statement{"pd-bw-power", "P_d,BW of Eq. 28 decays as a power law of r~",
                                          "Sec. 6, Fig. 20", "power law"};
  if (m.systems_with("mid_transit_model_over_run_minus_1").empty())
    return {model_statement.needs("needs the fig19 study"), level_statement.needs("needs the fig19 study"),
            power_statement.needs("needs the fig19 study")};
  Claim c = model_statement.open(
      "per run (wave_studies/fig19_compaction/compaction.csv): model / run - 1 of the BW's transit from the "
      "DW's arrival to r~ = 0.5 and of the inner surface's displacement then; agrees where the seeds' mean "
      "lies within twice the run's own realization scatter (sd / mean over the seeds) or the measurement's "
      "resolution (a band's crossing at the run's V~_BW plus one sample interval for the transit, a band's "
      "width for the displacement, relative), whichever is larger, in each of the paper's Fig. 19 systems "
      "(C-48-150-0.52, 0.69, 0.84 and C-12-50-0.84); the other systems are listed");
  int judged = 0, within = 0;
  for (const auto& s : m.systems_with("mid_transit_model_over_run_minus_1")) {
    const auto label = model::format_label(s);
    const bool figure = detail::listed(detail::compaction_figure_systems(), label);
    std::string row;
    for (const auto& [name, difference, run, resolution] :
         {std::tuple{"BW transit", "mid_transit_model_over_run_minus_1", "mid_transit_run",
                     "mid_transit_resolution"},
          std::tuple{"R_in shift", "mid_r_in_model_over_run_minus_1", "mid_r_in_run",
                     "mid_r_in_resolution"}}) {
      const auto w = detail::within_scatter(m, label, difference, run, resolution);
      if (!w) continue;
      if (figure) {
        ++judged;
        within += w->within;
      }
      row += fmt::format("{}{} {:+.1f} +- {:.1f} % (scatter {:.1f} %, resolution {:.1f} %)",
                         row.empty() ? "" : ", ", name, 100.0 * *w->difference.mean,
                         100.0 * w->difference.sd.value_or(0.0), 100.0 * w->scatter, 100.0 * w->resolution);
    }
    if (!row.empty())
      c.ours += fmt::format("{}{}{} (n = {}): {}", c.ours.empty() ? "" : "; ", label,
                            figure ? "" : " [not in Fig. 19]", m.runs(label, "mid_transit_run").size(), row);
  }
  c.ours = fmt::format("{} of {} comparisons in the Fig. 19 systems within the scatter or resolution: {}",
                       within, judged, c.ours);
  c.verdict = judged == 0 ? Verdict::not_measured : within == judged ? Verdict::agrees : Verdict::differs;

  Claim level = level_statement.open(
      "the model's P_d,BW when its BW is at r~ = 0.5, per run "
      "(wave_studies/fig19_compaction/compaction.csv); the loosest against the densest C-12-50-X and "
      "C-48-150-X, and C-12-50-X against C-48-150-X at each phi0");
  const auto eq28 =
      tally_orderings(m, {{"P_d_BW_mid_Pa", detail::phi0_and_rin_orderings(m, "P_d_BW_mid_Pa", true)}});
  level.ours = eq28.summary() + detail::ring_series_means(m, "P_d_BW_mid_Pa");
  level.verdict = eq28.verdict();
  // The same orderings of rho_p phi_comp u^2, the form of the runs' P_d (Eq. 33): not the verdict,
  // which judges Eq. 28 as printed, but where the difference comes from.
  if (!m.systems_with("P_d_momentum_mid_Pa").empty())
    level.ours +=
        "; with the grains' speed u in place of V_BW in Eq. 28 (rho_p phi_comp u^2, the form of Eq. 33): " +
        tally_orderings(
            m, {{"P_d_momentum_mid_Pa", detail::phi0_and_rin_orderings(m, "P_d_momentum_mid_Pa", true)}})
            .summary();

  Claim power = power_statement.open(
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
      c.ours += detail::ring_series_means(m, quantity);
      claims.push_back(std::move(c));
    }
    Claim c = open_claim(
        "pd-order", "<P_d,peak> is an order of magnitude below <P_peak> in all systems", "Sec. 5.2, Fig. 12b",
        "x0.1",
        "median over the bands 0.1 <= r~ <= 0.8 of P_d,peak / P_peak per run; agrees if every system's mean "
        "lies within a factor sqrt(10) of 0.1");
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
                       "; agrees if every system's slope exceeds 0 by 2 se, opposite if every one lies 2 se "
                       "below");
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
    more.ours += detail::ring_series_means(m, "front_widening");
    claims.push_back(std::move(more));
  }
  for (auto& c : duration_claims(m)) claims.push_back(std::move(c));
  for (auto& c : compaction_claims(m)) claims.push_back(std::move(c));
  return claims;
}

}  // namespace blastgran::study
