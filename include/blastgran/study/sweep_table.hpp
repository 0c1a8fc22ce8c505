#pragma once
// The tables of a sweep (`blastgran sweep`, issue 15): one row per run (runs.csv) and one per
// system (table2.csv, the paper's Table 2 with the spread over seeds). Pure functions of the
// runs' records, so that the aggregation is tested on hand-computed numbers and any job layer
// (worker processes now, MPI ranks later) feeds the same writer.
//
// Accounting of a tracked quantity Q over the n_runs completed runs of a system:
//   Q_found + Q_record_ended + Q_absent = n_runs
//  * found: the run's summary.json holds a number for Q;
//  * record_ended: it holds none and the record ended before Q could be settled: for the BW's
//    quantities (V_BW, t_DW_in, t_BW_out) summary key BW_record_ended, for the others (which need
//    the RW's return or its death) RW_record_ended (diag/wave_tracking.hpp: the tracker's own
//    end-of-record rules; RW_record_ended includes BW_record_ended);
//  * absent: none, and settled: the wave died (V_RW, t_SSW_in of a loose ring), the TEW_t did not
//    catch the BW inside the ring (r_cr), or the tracker found no such wave (V_TEW_t of a thin ring).
// Runs that did not complete (failed, interrupted, not yet run) count in n_incomplete only.
// The catch-up read off the radial profiles (diag/profile_catch_up.hpp) is a second reading of
// r_cr, kept apart: r_cr_profile_found of r_cr_profile_judged runs (those whose reading decides:
// summary key catch_up_decided; runs by a binary before it are not judged), with the mean and sd
// of r~_cr,profile.
#include <blastgran/core/error.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/model/wave_timing.hpp>

#include <fmt/core.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace blastgran::study {

/// The tracked quantities of Table 2 (scaled: V~ = V / varsigma, t~ = t / tau, r~).
inline constexpr std::array<std::string_view, 8> table_quantities = {
    "V_BW", "V_TEW_t", "V_RW", "t_DW_in", "t_REW_h_in", "t_BW_out", "t_SSW_in", "r_cr"};

/// One run of a sweep as runs.csv shows it; optional values are empty cells.
struct RunRecord {
  std::string label;
  std::uint64_t seed = 1;
  int dimension = 2;
  std::string domain;  // "22.5-mirror" (2D wedge), "full", or the 3D domain ("1/48")
  std::string status;  // complete | failed | interrupted | pending
  std::optional<double> t_end_over_tau, wall_s, particle_steps_per_s, steps, particles;
  std::map<std::string, std::optional<double>> values;  // table_quantities, r_in_REW_h, V_mean_over_V_G_phi
  std::optional<bool> converged, BW_record_ended, RW_record_ended;
  // The profile reading of the catch-up decides (values["r_cr_profile"], null where the profiles
  // never show it; summary key catch_up_decided); runs before that key are not counted.
  bool profile_judged = false;

  bool complete() const { return status == "complete"; }
  std::optional<double> value(std::string_view key) const {
    const auto it = values.find(std::string(key));
    return it == values.end() ? std::nullopt : it->second;
  }
};

/// Whether `quantity` of a completed run without a value is "record ended" (file comment).
inline bool record_ended(const RunRecord& run, std::string_view quantity) {
  if (run.value(quantity)) return false;
  const bool bw_only = quantity == "V_BW" || quantity == "t_DW_in" || quantity == "t_BW_out";
  return bw_only ? run.BW_record_ended.value_or(false)
                 : run.RW_record_ended.value_or(false) || run.BW_record_ended.value_or(false);
}

/// Mean and sample standard deviation (n - 1) of the values found.
struct Spread {
  std::optional<double> mean, sd;  // sd needs two values
  int found = 0;
};

inline Spread spread(const std::vector<double>& x) {
  Spread out;
  out.found = int(x.size());
  if (x.empty()) return out;
  double sum = 0.0;
  for (double v : x) sum += v;
  const double mean = sum / double(x.size());
  out.mean = mean;
  if (x.size() >= 2) {
    double squares = 0.0;
    for (double v : x) squares += (v - mean) * (v - mean);
    out.sd = std::sqrt(squares / double(x.size() - 1));
  }
  return out;
}

struct QuantityStats {
  Spread spread;
  int record_ended = 0;
  int absent = 0;  // n_runs - found - record_ended
};

/// One system's row of table2.csv.
struct SystemRow {
  std::string label;
  int n_runs = 0;        // completed runs aggregated
  int n_incomplete = 0;  // failed, interrupted or not yet run
  std::map<std::string, QuantityStats> quantities;
  Spread r_in_REW_h, V_mean_over_V_G_phi;
  Spread r_cr_profile;     // the catch-up read off the profiles, over the runs that found it
  int profile_judged = 0;  // runs whose profile reading decides (catch_up_decided)
  // Eqs. 6-8 (model/wave_timing.hpp, solved in physical units) and Eqs. 15-17 at r~ = 0.5, from
  // the means of this system's runs; empty where a mean is missing, +inf where never reached.
  std::optional<double> R_out_th_I_m, R_out_th_II_m;
  std::optional<double> Dt_I, Dt_II, Dt_III;
};

/// Where the durations of Eqs. 15-17 are evaluated: the middle of the ring.
inline constexpr double duration_radius = 0.5;

/// Aggregates the runs of one system (`runs` may hold other systems' runs: they are skipped).
inline SystemRow aggregate(const std::string& label, const std::vector<RunRecord>& runs) {
  SystemRow row;
  row.label = label;
  std::map<std::string, std::vector<double>> found;
  std::vector<double> r_in, v_mean, r_cr_profile;
  for (const auto& run : runs) {
    if (run.label != label) continue;
    if (!run.complete()) {
      ++row.n_incomplete;
      continue;
    }
    ++row.n_runs;
    for (auto q : table_quantities) {
      const std::string key(q);
      if (const auto v = run.value(q))
        found[key].push_back(*v);
      else if (record_ended(run, q))
        ++row.quantities[key].record_ended;
    }
    if (const auto v = run.value("r_in_REW_h")) r_in.push_back(*v);
    if (const auto v = run.value("V_mean_over_V_G_phi")) v_mean.push_back(*v);
    if (run.profile_judged) {
      ++row.profile_judged;
      if (const auto v = run.value("r_cr_profile")) r_cr_profile.push_back(*v);
    }
  }
  for (auto q : table_quantities) {
    auto& stats = row.quantities[std::string(q)];
    stats.spread = spread(found[std::string(q)]);
    stats.absent = row.n_runs - stats.spread.found - stats.record_ended;
  }
  row.r_in_REW_h = spread(r_in);
  row.V_mean_over_V_G_phi = spread(v_mean);
  row.r_cr_profile = spread(r_cr_profile);

  const auto mean = [&](std::string_view q) { return row.quantities[std::string(q)].spread.mean; };
  const auto t_DW = mean("t_DW_in"), t_REWh = mean("t_REW_h_in"), V_BW = mean("V_BW"),
             V_TEW = mean("V_TEW_t"), V_RW = mean("V_RW");
  const auto r_REWh = row.r_in_REW_h.mean;
  if (!(t_DW && t_REWh && r_REWh && V_BW && *V_BW > 0.0)) return row;
  // Scaled -> SI: t = t~ tau, R = R_in,0 + r~ (R_out,0 - R_in,0), V = V~ (R_out,0 - R_in,0) / tau.
  const auto system = model::parse_label(label);
  const double tau_s = model::system_numbers(system).tau_s, thickness_m = system.thickness_m();
  const double varsigma_m_s = thickness_m / tau_s;
  const double R_REWh_m = system.R_in_m + *r_REWh * thickness_m;
  if (V_RW && *V_RW > 0.0)
    row.R_out_th_I_m = model::outer_radius_threshold_I(
        system.R_in_m, R_REWh_m, *t_DW * tau_s, *t_REWh * tau_s, *V_BW * varsigma_m_s, *V_RW * varsigma_m_s);
  if (V_TEW && *V_TEW > 0.0)
    row.R_out_th_II_m = model::outer_radius_threshold_II(
        system.R_in_m, R_REWh_m, *t_DW * tau_s, *t_REWh * tau_s, *V_BW * varsigma_m_s, *V_TEW * varsigma_m_s);
  if (V_TEW && *V_TEW > 0.0 && V_RW && *V_RW > 0.0 && *t_REWh >= *t_DW) {
    model::ConstantVelocityWaves waves;
    waves.t_DW_in = *t_DW;
    waves.t_REWh_in = *t_REWh;
    waves.r_in_REWh = *r_REWh;
    waves.V_BW = *V_BW;
    waves.V_TEW_t = *V_TEW;
    waves.V_RW = *V_RW;
    const auto d = waves.durations(duration_radius);
    row.Dt_I = d.dt_I;
    row.Dt_II = d.dt_II;
    row.Dt_III = d.dt_III;
  }
  return row;
}

/// A number as a CSV cell: 9 significant digits (round-trips a float, 1e-9 relative for a
/// double), "inf" for +-infinity, empty when absent.
inline std::string cell(const std::optional<double>& x) {
  if (!x) return {};
  if (std::isinf(*x)) return *x > 0 ? "inf" : "-inf";
  if (std::isnan(*x)) return {};
  return fmt::format("{:.9g}", *x);
}

inline std::string cell(const std::optional<bool>& x) {
  return x ? (*x ? "1" : "0") : std::string();
}

/// The columns of runs.csv, in order.
inline std::vector<std::string> runs_columns() {
  std::vector<std::string> names = {"label",          "seed",     "dimension", "domain",
                                    "t_end_over_tau", "status",   "wall_s",    "particle_steps_per_s",
                                    "steps",          "particles"};
  for (auto q : table_quantities) names.emplace_back(q);
  for (const char* extra : {"r_in_REW_h", "V_mean_over_V_G_phi", "converged", "BW_record_ended",
                            "RW_record_ended", "r_cr_profile"})
    names.emplace_back(extra);
  return names;
}

inline std::string join(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (k) line += ',';
    line += cells[k];
  }
  return line + "\n";
}

/// runs.csv: one row per run, in the order given.
inline std::string runs_csv(const std::vector<RunRecord>& runs) {
  std::string out = join(runs_columns());
  for (const auto& r : runs) {
    std::vector<std::string> cells = {
        r.label,          fmt::format("{}", r.seed),    fmt::format("{}", r.dimension),
        r.domain,         cell(r.t_end_over_tau),       r.status,
        cell(r.wall_s),   cell(r.particle_steps_per_s), cell(r.steps),
        cell(r.particles)};
    for (auto q : table_quantities) cells.push_back(cell(r.value(q)));
    cells.push_back(cell(r.value("r_in_REW_h")));
    cells.push_back(cell(r.value("V_mean_over_V_G_phi")));
    cells.push_back(cell(r.converged));
    cells.push_back(cell(r.BW_record_ended));
    cells.push_back(cell(r.RW_record_ended));
    // r_cr_profile: inf where the profiles never show the catch-up, empty where not judged.
    cells.push_back(!r.profile_judged
                        ? std::string()
                        : cell(std::optional<double>(
                              r.value("r_cr_profile").value_or(std::numeric_limits<double>::infinity()))));
    out += join(cells);
  }
  return out;
}

/// The columns of table2.csv, in order (no wall-clock column: the table of a sweep that was
/// killed and restarted is byte-identical to an uninterrupted one).
inline std::vector<std::string> table_columns() {
  std::vector<std::string> names = {"label", "n_runs", "n_incomplete"};
  for (auto q : table_quantities)
    for (const char* suffix : {"_mean", "_sd", "_found", "_record_ended", "_absent"})
      names.push_back(std::string(q) + suffix);
  for (const char* extra : {"r_in_REW_h_mean", "R_out_th_I_m", "R_out_th_II_m", "Dt_I", "Dt_II", "Dt_III",
                            "V_mean_over_V_G_phi_mean", "V_mean_over_V_G_phi_sd", "r_cr_profile_mean",
                            "r_cr_profile_sd", "r_cr_profile_found", "r_cr_profile_judged"})
    names.emplace_back(extra);
  return names;
}

/// table2.csv: one row per system, in the order given.
inline std::string table_csv(const std::vector<SystemRow>& rows) {
  std::string out = join(table_columns());
  for (const auto& row : rows) {
    std::vector<std::string> cells = {row.label, fmt::format("{}", row.n_runs),
                                      fmt::format("{}", row.n_incomplete)};
    for (auto q : table_quantities) {
      const auto& s = row.quantities.at(std::string(q));
      cells.push_back(cell(s.spread.mean));
      cells.push_back(cell(s.spread.sd));
      cells.push_back(fmt::format("{}", s.spread.found));
      cells.push_back(fmt::format("{}", s.record_ended));
      cells.push_back(fmt::format("{}", s.absent));
    }
    for (const auto& x : {row.r_in_REW_h.mean, row.R_out_th_I_m, row.R_out_th_II_m, row.Dt_I, row.Dt_II,
                          row.Dt_III, row.V_mean_over_V_G_phi.mean, row.V_mean_over_V_G_phi.sd,
                          row.r_cr_profile.mean, row.r_cr_profile.sd})
      cells.push_back(cell(x));
    cells.push_back(fmt::format("{}", row.r_cr_profile.found));
    cells.push_back(fmt::format("{}", row.profile_judged));
    out += join(cells);
  }
  return out;
}

}  // namespace blastgran::study
