#pragma once
// The paper's statements of sections 4-6 beside our sweep (issue 15, "The claims report"): one
// Claim per quantitative or qualitative statement, with the paper's figure or table and value,
// our value computed from table2.csv (study/sweep_table_read.hpp), and a verdict by a stated
// rule. Pure: no I/O, so each rule is tested on hand-made rows.
//
// The verdict rules are study/claim_rules.hpp's; the statements about the wave studies' per-run
// tables are study/study_claims.hpp's.
#include <blastgran/model/label.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/study/claim_rules.hpp>
#include <blastgran/study/study_claims.hpp>
#include <blastgran/study/study_metrics.hpp>
#include <blastgran/study/sweep_table.hpp>
#include <blastgran/study/sweep_table_read.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace blastgran::study {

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
      "read off the radial profiles: the crest stands less than the caught-up cut above the plateau behind "
      "it (catch_up.csv; docs/results/tew_t/profile/)");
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

namespace detail {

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
      "the Fig. 16 caption lists C-12-220-0.84 for both (a) and (b) (shared/reference/README.md, section 2, "
      "item 7)"));
  claims.push_back(
      presence_claim(table, "rcr-48-0.84", "the TEW_t does not catch the BW before the outer surface",
                     "Sec. 5.2, Fig. 12a; Sec. 5.3", "not caught", "C-48-150-0.84", "r_cr", false));
  claims.push_back(
      presence_claim(table, "rcr-12-0.84", "the TEW_t does not catch the BW before the outer surface",
                     "Sec. 5.2, Fig. 12a; Sec. 5.3", "not caught", "C-12-50-0.84", "r_cr", false));

  // --- The same catch-up read off the radial profiles, as Fig. 10 shows it.
  claims.push_back(
      profile_catch_up_claim(table, "rcr-profile-48-0.52",
                             "the TEW_t catches the BW inside the ring: the profile's crest is worn down to "
                             "the plateau",
                             "Sec. 5.2, Fig. 10d (by t~ = 3.98)", "caught", "C-48-150-0.52", true));
  claims.push_back(
      profile_catch_up_claim(table, "rcr-profile-48-0.69",
                             "the TEW_t catches the BW inside the ring: the profile's crest is worn down to "
                             "the plateau",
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
            "the converged mean velocity matches the modified Gurney velocity, V_mean/V_G,phi about 1 ({})",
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
