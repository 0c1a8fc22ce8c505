#pragma once
// Post-processing of one run's space-time field (live at the end of a run, or from a saved
// field.csv by `blastgran analyze`): wave tracking (section 5.1, Appendix II), peak decay
// (Fig. 12), front width (Fig. 14) and the pressure-history characteristics (Figs. 16-17), with
// the results as summary.json keys and CSV tables.
//
// Files written by write_analysis(folder, ...):
//   waves.json    the summary keys (V_BW, V_TEW_t, V_RW, t_DW_in, t_REW_h_in, t_BW_out,
//                 t_SSW_in, r_cr, ...; null where a wave is not found) and the BW, TEW_t and RW
//                 arrivals with their fitted lines r~ = intercept + slope t~
//   bands.csv     per band: arrivals, peak and plateau pressure, durations Dt~_I, Dt~_II, Dt~_III
//   peaks.csv     <P_peak>(r~) and <P_d,peak>(r~)
//   fronts.csv    blast front centre and width against t~
//   catch_up.csv  per judged profile: the BW front, crest and plateau, and whether the TEW_t has
//                 caught the BW there (profile_catch_up.hpp; summary keys r_cr_profile, t_cr_profile)
// Velocities are scaled as in the paper (V~ = V / varsigma, varsigma = (R_out,0 - R_in,0)/tau),
// which is r~ per t~.
#include <blastgran/core/error.hpp>
#include <blastgran/diag/profile_catch_up.hpp>
#include <blastgran/diag/profiles.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/wave_tracking.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <vector>

namespace blastgran::diag {

/// The bands of `field` whose centre lies at r~ <= r_max (the ring's initial extent for
/// r_max = 1: wave tracking reads arrivals inside the ring, not in the debris beyond it).
inline SpaceTimeField restrict_bands(const SpaceTimeField& field, double r_max) {
  std::vector<std::size_t> keep;
  for (std::size_t ir = 0; ir < field.bands(); ++ir)
    if (field.r[ir] <= r_max + 1e-12) keep.push_back(ir);
  if (keep.size() == field.bands()) return field;
  std::vector<double> r;
  for (auto k : keep) r.push_back(field.r[k]);
  SpaceTimeField out(field.coordinates, r);
  const std::size_t m = keep.size();
  std::vector<double> P(m), Pd(m), u(m), phi(m);
  for (std::size_t it = 0; it < field.samples(); ++it) {
    for (std::size_t q = 0; q < m; ++q) {
      const std::size_t k = field.index(it, keep[q]);
      P[q] = field.pressure_Pa[k];
      Pd[q] = field.dynamic_pressure_Pa[k];
      u[q] = field.velocity_m_s[k];
      phi[q] = field.volume_fraction[k];
    }
    out.append_scaled(field.t[it], P, Pd, u, phi, field.r_inner[it], field.r_outer[it],
                      field.gas_pressure_Pa[it]);
  }
  return out;
}

struct RunAnalysis {
  WaveTracking waves;
  PeakDecay peaks;
  std::vector<FrontWidthSample> fronts;
  std::vector<PressureHistoryCharacteristics> histories;  // one per tracked band (waves.bands)
  ProfileCatchUp catch_up;                                // the TEW_t's catch-up read off the profiles
};

/// Tracks the waves on the bands r~ <= r_max_tracking and evaluates the other diagnostics. The
/// profile reading takes its caught-up cut from `options` (one criterion for both readings).
inline RunAnalysis analyze_field(const SpaceTimeField& field, const WaveTrackingOptions& options = {},
                                 double r_max_tracking = 1.0, ProfileCatchUpOptions catch_up = {}) {
  const SpaceTimeField inside = restrict_bands(field, r_max_tracking);
  RunAnalysis out;
  out.waves = track_waves(inside, options);
  out.peaks = peak_decay(inside, options.smoothing_samples);
  out.fronts = front_width_history(inside);
  for (const auto& b : out.waves.bands) out.histories.push_back(history_characteristics(b));
  catch_up.distinct_peak_fraction = options.distinct_peak_fraction;
  out.catch_up = profile_catch_up(inside, out.waves.bands, catch_up);
  return out;
}

/// Adds the tracked quantities to a summary object under the keys (null where absent).
inline void add_summary_keys(io::Json& summary, const WaveTracking& w) {
  for (const auto& [key, value] : summary_fields(w)) summary[key] = value ? io::Json(*value) : io::Json();
  summary["TEW_t_catches_BW"] = std::isfinite(w.r_cr);
  summary["RW_reaches_inner_surface"] = w.rw_reaches_inner_surface;
  summary["BW_record_ended"] = w.BW_record_ended;
  summary["RW_record_ended"] = w.RW_record_ended;
}

namespace detail {

inline io::Json trajectory_json(const Trajectory& t) {
  auto j = io::Json::object();
  j["t_scaled"] = t.t;
  j["r_scaled"] = t.r;
  j["slope"] = t.fit.valid() ? io::Json(t.fit.slope) : io::Json();
  j["intercept"] = t.fit.valid() ? io::Json(t.fit.intercept) : io::Json();
  return j;
}

/// One CSV column: `field` of every row.
template <class Row, class Field>
std::vector<double> column_of(const std::vector<Row>& rows, Field field) {
  std::vector<double> out;
  out.reserve(rows.size());
  for (const auto& row : rows) out.push_back(field(row));
  return out;
}

inline double or_nan(const std::optional<double>& x) {
  return x ? *x : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace detail

/// The profile reading's keys: r~_cr,profile and its t~ (null where the TEW_t never catches the BW),
/// how many profiles were judged (and how many inverted ones were not), how far out the judged
/// fronts reached, and whether the reading decides (catch_up_decided: the sweep counts only those).
inline void add_catch_up_keys(io::Json& summary, const ProfileCatchUp& c) {
  summary["r_cr_profile"] = std::isfinite(c.r_cr) ? io::Json(c.r_cr) : io::Json();
  summary["t_cr_profile"] = c.t_cr ? io::Json(*c.t_cr) : io::Json();
  summary["catch_up_profiles"] = c.samples.size();
  summary["catch_up_inverted"] = c.inverted;
  summary["catch_up_reach"] = c.reach ? io::Json(*c.reach) : io::Json();
  summary["catch_up_decided"] = c.decided;
}

/// Every summary key of a run's analysis: the tracked waves' and the profile reading's (what
/// write_analysis adds, and what `analyze --update-summary` replaces).
inline void add_analysis_keys(io::Json& summary, const RunAnalysis& a) {
  add_summary_keys(summary, a.waves);
  add_catch_up_keys(summary, a.catch_up);
}

/// Writes waves.json, bands.csv, peaks.csv, fronts.csv and catch_up.csv into `folder` and adds
/// the summary keys to `summary`.
inline void write_analysis(const std::filesystem::path& folder, const RunAnalysis& a, io::Json& summary) {
  io::ensure_folder(folder);
  add_analysis_keys(summary, a);
  auto waves = io::Json::object();
  add_analysis_keys(waves, a);
  waves["caught_fraction_after_profile"] =
      a.catch_up.caught_fraction_after ? io::Json(*a.catch_up.caught_fraction_after) : io::Json();
  waves["BW"] = detail::trajectory_json(a.waves.BW);
  waves["TEW_t"] = detail::trajectory_json(a.waves.TEW_t);
  waves["RW"] = detail::trajectory_json(a.waves.RW);
  io::write_json_file(folder / "waves.json", waves);

  io::CsvTable bands;
  std::vector<double> r, t_BW, t_peak, P_peak, t_TEW, t_RW, P_plateau, caught, dI, dII, dIII;
  for (std::size_t k = 0; k < a.waves.bands.size(); ++k) {
    const auto& b = a.waves.bands[k];
    const auto& h = a.histories[k];
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.push_back(b.r);
    t_BW.push_back(b.valid ? b.t_BW : nan);
    t_peak.push_back(b.valid ? b.t_peak : nan);
    P_peak.push_back(b.valid ? b.P_peak_Pa : nan);
    t_TEW.push_back(detail::or_nan(b.t_TEW_t));
    t_RW.push_back(detail::or_nan(b.t_RW));
    P_plateau.push_back(detail::or_nan(b.P_plateau_Pa));
    caught.push_back(b.caught_up ? 1.0 : 0.0);
    dI.push_back(detail::or_nan(h.durations.dt_I));
    dII.push_back(detail::or_nan(h.durations.dt_II));
    dIII.push_back(detail::or_nan(h.durations.dt_III));
  }
  bands.add_column("r_scaled", r);
  bands.add_column("t_BW", t_BW);
  bands.add_column("t_peak", t_peak);
  bands.add_column("P_peak_Pa", P_peak);
  bands.add_column("t_TEW_t", t_TEW);
  bands.add_column("t_RW", t_RW);
  bands.add_column("P_TEW_t_Pa", P_plateau);
  bands.add_column("caught_up", caught);
  bands.add_column("dt_I", dI);
  bands.add_column("dt_II", dII);
  bands.add_column("dt_III", dIII);
  io::write_csv(folder / "bands.csv", bands);

  io::CsvTable peaks;
  peaks.add_column("r_scaled", a.peaks.r);
  peaks.add_column("P_peak_Pa", a.peaks.P_peak_Pa);
  peaks.add_column("Pd_peak_Pa", a.peaks.P_d_peak_Pa);
  io::write_csv(folder / "peaks.csv", peaks);

  io::CsvTable fronts;
  const auto front = [&](auto field) { return detail::column_of(a.fronts, field); };
  fronts.add_column("t_scaled", front([](const FrontWidthSample& f) { return f.t; }));
  fronts.add_column("r_centre_scaled", front([](const FrontWidthSample& f) { return f.r_centre; }));
  fronts.add_column("width_scaled", front([](const FrontWidthSample& f) { return f.width; }));
  io::write_csv(folder / "fronts.csv", fronts);

  io::CsvTable catch_up;
  using Sample = ProfileCatchUpSample;
  const auto judged = [&](auto field) { return detail::column_of(a.catch_up.samples, field); };
  catch_up.add_column("sample", judged([](const Sample& x) { return double(x.sample); }));
  catch_up.add_column("t_scaled", judged([](const Sample& x) { return x.t; }));
  catch_up.add_column("r_front_scaled", judged([](const Sample& x) { return x.r_front; }));
  catch_up.add_column("r_crest_scaled", judged([](const Sample& x) { return x.r_crest; }));
  catch_up.add_column("P_crest_Pa", judged([](const Sample& x) { return x.P_crest_Pa; }));
  catch_up.add_column("P_plateau_Pa", judged([](const Sample& x) { return x.P_plateau_Pa; }));
  catch_up.add_column("excess", judged([](const Sample& x) { return x.excess; }));
  catch_up.add_column("caught_up", judged([](const Sample& x) { return x.caught_up ? 1.0 : 0.0; }));
  io::write_csv(folder / "catch_up.csv", catch_up);
}

}  // namespace blastgran::diag
