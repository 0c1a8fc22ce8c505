#pragma once
// Wave tracking on the space-time pressure field <P>(r~, t~) (paper section 5.1, Fig. 8,
// Table 2; Appendix II, Eqs. 34-37).
//
// Criteria, applied to each band's pressure history after a centred moving average over
// `smoothing_samples` samples (grain-scale noise):
//  * BW arrival t~_BW(r~): the last upward crossing of `arrival_fraction` (default 1/2) of the
//    band's peak before the peak (a half-maximum crossing; earlier noise blips do not count).
//    The peak is the highest sample of the first excursion above `first_peak_fraction` (0.8) of
//    the band's highest value, so that a later reloading (grains pressed against the gas as the
//    inner surface sweeps the band) does not move the arrival; a band whose peak lies within
//    `peak_end_guard` (0.1 t~) of the record's end is still rising and carries no BW arrival (a
//    loose ring's slow BW would otherwise "reach" the outer surface at the end of a short record).
//  * RW arrival t~_RW(r~): the first crossing after the peak below `release_fraction` (default
//    0.1) of the peak that stays below for `release_persistence` samples, while the band still
//    holds grains (a band emptied by the inner surface sweeping past is not a release).
//    Near the inner surface the gas keeps the skeleton loaded (the grains there carry about the
//    gas pressure after the RW has passed) and the fall may never reach that level. A band with
//    a TEW_t plateau and no such crossing takes the line through its release between
//    (1 + plateau_release_fraction)/2 and plateau_release_fraction (default 3/4 and 1/2) of the
//    plateau <P_TEW_t> (persistent crossings after the kink), extended to the release level: the
//    time the fall would have reached it, consistent with the neighbouring bands' arrivals.
//  * TEW_t arrival (the kink at the end of the post-peak decline, Fig. 16): the plateau level
//    <P_TEW_t> is the median of the history over `plateau_window` t~ (default 1) after the kink;
//    the straight line fitted to the decline between its 75 % and 25 % crossings (between peak
//    and plateau) is extended to the plateau level (exact for a linear decline onto a flat
//    plateau, and insensitive to noise at the corner); the two are iterated from a first plateau
//    level, the median over 40-90 % of the band's record after the peak, but of at most two
//    plateau windows. Every window is a fixed span of t~ clipped only at the band's own end (its
//    RW, or its emptying by the inner surface), so a record that runs longer does not change the
//    result (the plateau declines slowly: a median over "the rest of the record" would).
//    A kink counts only if the plateau is flat: |plateau slope| <= kink_slope_ratio x |decline
//    slope|; otherwise the band has a single peak (regime III, Fig. 16c). If the peak stands
//    above the plateau by less than `distinct_peak_fraction` of the peak, the TEW_t has caught
//    the BW there (Dt~_I = 0).
//  * Bands whose peak is below min_peak_Pa or min_peak_fraction of the largest band peak carry
//    no wave (noise only) and are skipped.
// From the per-band arrivals:
//  * t~_DW,in: the line fitted to the BW arrivals within `surface_fit_fraction` (in r~) of the innermost one,
//    r~ = 0 (the inner surface is at rest until the DW arrives); t~_BW,out likewise at r~ = 1.
//    (fits to the band arrivals before outlier rejection, which is for the whole-trajectory line).
//    Each only if the tracked BW comes within `surface_reach_bands` band widths of that surface
//    (a record that ends before the BW reaches the outer surface has no t~_BW,out and no V~_BW).
//    V~_BW = 1/(t~_BW,out - t~_DW,in) (Eq. 36, R~_out,0 = 1); V~_BW_fit is the slope of the
//    least-squares line through all BW arrivals.
//  * Trajectories are fitted by least squares of the arrival time on the band position, with
//    outlier rejection (fit_line_robust); the fits are reported as lines r~(t~).
//  * TEW_t: the chain of bands with a distinct kink, from the innermost one outward (ended by
//    more than two bands in a row without a kink); V~_TEW_t is the slope of its line;
//    t~_REWh,in and r~_in,REWh where the inner part of that line meets the inner surface
//    trajectory r~_in(t~).
//  * r~_cr: where the TEW_t line meets the measured BW trajectory; +inf if not inside the ring.
//    Bands flagged "caught up" inside r~_cr are single peaks cut short by the RW (regime III).
//  * RW: followed band by band inward from the outer surface while its arrival times keep
//    increasing (2 samples of slack, and at most `rw_max_step` t~ later than the last accepted
//    band); a band out of order or without a release is skipped, more than two in a row end the
//    RW. It reaches the inner surface if the innermost tracked band lies within
//    `surface_reach_bands` band widths, or `rw_surface_reach` (0.04) in r~, of r~_in at that time
//    (the layer pressed by the gas on the inner surface is released only partly: in C-48-150-0.84
//    the release of the bands within ~0.035 of r~_in is hidden under the returning SSW, 3 band
//    widths there, while 2 band widths of C-12-50 are 0.058); then t~_SSW,in and
//    r~_SSW,in are where the inner part of the RW line meets r~_in(t~), and
//    V~_RW = (1 - r~_SSW,in)/(t~_SSW,in - t~_BW,out) (Eq. 37). Otherwise the RW died at
//    r~_RW,died and V~_RW, t~_SSW,in are absent (JSON null).
#include <blastgran/core/error.hpp>
#include <blastgran/diag/fits.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/io/json.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace blastgran::diag {

struct WaveTrackingOptions {
  int smoothing_samples = 3;
  double arrival_fraction = 0.5;
  double release_fraction = 0.1;
  int release_persistence = 3;
  double plateau_release_fraction = 0.5;
  double distinct_peak_fraction = 0.15;  // a peak less than this above its plateau: TEW_t caught up
  int tew_max_misses = 2;                // the TEW_t chain ends after more bands in a row without a kink
  double decline_upper = 0.75;
  double decline_lower = 0.25;
  double kink_slope_ratio = 0.25;
  double plateau_window = 1.0;       // t~: span after the kink over which the plateau is measured
  double min_peak_Pa = 0.0;          // bands whose peak is below this are ignored...
  double min_peak_fraction = 0.02;   // ...or below this fraction of the largest band peak (noise only)
  double first_peak_fraction = 0.8;  // the BW peak: first excursion above this x the band maximum
  double peak_end_guard = 0.1;       // t~: no BW in a band whose peak is this close to the record end
  double surface_fit_fraction = 0.25;
  double surface_reach_bands = 2.0;
  double rw_surface_reach = 0.04;  // r~: the RW reaches the inner surface if followed this close...
  double rw_max_step = 0.3;        // t~: largest delay of a band's release after its outer neighbour's

  void validate() const {
    require(smoothing_samples >= 1 && smoothing_samples % 2 == 1,
            "wave tracking: smoothing window {} must be odd and >= 1", smoothing_samples);
    require(arrival_fraction > 0.0 && arrival_fraction < 1.0,
            "wave tracking: arrival fraction {} must lie in (0, 1)", arrival_fraction);
    require(release_fraction > 0.0 && release_fraction < arrival_fraction,
            "wave tracking: release fraction {} must lie in (0, arrival fraction {})", release_fraction,
            arrival_fraction);
    require(decline_lower > 0.0 && decline_upper > decline_lower && decline_upper < 1.0,
            "wave tracking: decline levels {} and {} need 0 < lower < upper < 1", decline_lower,
            decline_upper);
    require(surface_fit_fraction > 0.0 && surface_fit_fraction <= 1.0,
            "wave tracking: surface fit fraction {} must lie in (0, 1]", surface_fit_fraction);
    require(min_peak_fraction >= 0.0 && min_peak_fraction < 1.0,
            "wave tracking: minimum peak fraction {} must lie in [0, 1)", min_peak_fraction);
    require(first_peak_fraction > arrival_fraction && first_peak_fraction <= 1.0,
            "wave tracking: first peak fraction {} must lie in (arrival fraction {}, 1]", first_peak_fraction,
            arrival_fraction);
    require(peak_end_guard >= 0.0 && peak_end_guard <= 1.0,
            "wave tracking: peak end guard {} t~ must lie in [0, 1]", peak_end_guard);
    require(rw_surface_reach >= 0.0 && rw_surface_reach < 0.5,
            "wave tracking: RW surface reach {} must lie in [0, 0.5)", rw_surface_reach);
    require(rw_max_step > 0.0, "wave tracking: RW max step {} t~ must be > 0", rw_max_step);
    require(distinct_peak_fraction > 0.0 && distinct_peak_fraction < 1.0,
            "wave tracking: distinct peak fraction {} must lie in (0, 1)", distinct_peak_fraction);
    require(tew_max_misses >= 0 && tew_max_misses <= 100000,
            "wave tracking: TEW_t chain misses {} must lie in [0, 100000]", tew_max_misses);
    require(release_persistence >= 1, "wave tracking: release persistence {} must be >= 1",
            release_persistence);
    require(plateau_window > 0.0 && plateau_window <= 10.0,
            "wave tracking: plateau window {} t~ must lie in (0, 10]", plateau_window);
    require(plateau_release_fraction > 0.0 && plateau_release_fraction < 1.0,
            "wave tracking: plateau release fraction {} must lie in (0, 1)", plateau_release_fraction);
  }
};

/// What one band's pressure history shows (scaled times).
struct BandWaveTimes {
  double r = 0.0;
  bool valid = false;  // a BW peak was found
  double t_BW = std::numeric_limits<double>::quiet_NaN();
  double t_peak = std::numeric_limits<double>::quiet_NaN();
  double P_peak_Pa = std::numeric_limits<double>::quiet_NaN();
  bool caught_up = false;              // no distinct peak: TEW_t has caught the BW
  std::optional<double> t_TEW_t;       // end of the post-peak decline (= t_BW when caught up)
  std::optional<double> P_plateau_Pa;  // <P_TEW_t>
  std::optional<double> t_RW;
};

struct Trajectory {
  std::vector<double> t;  // t~
  std::vector<double> r;  // r~
  LineFit fit;            // r~ = fit.at(t~) (from t~ regressed on r~; rms_residual in t~)
  std::size_t size() const { return t.size(); }
};

struct WaveTracking {
  std::vector<BandWaveTimes> bands;
  Trajectory BW, TEW_t, RW;
  std::optional<double> t_DW_in, t_BW_out, t_REW_h_in, r_in_REW_h, t_SSW_in, r_SSW_in;
  std::optional<double> V_BW, V_BW_fit, V_TEW_t, V_RW, V_RW_fit;  // scaled; V_RW inward speed
  double r_cr = std::numeric_limits<double>::infinity();
  double r_cr_extrapolated = std::numeric_limits<double>::infinity();  // of the two fitted lines
  bool rw_reaches_inner_surface = false;
  std::optional<double> r_RW_died;  // innermost r~ the RW was followed to, when it dies
  // The record ended before the wave could be settled (a sweep counts these apart from waves
  // that died; see track_waves): the BW had not (visibly) reached the outer surface, or the RW
  // had neither come back to the inner surface nor shown, before the end, that it stops.
  bool BW_record_ended = false;
  bool RW_record_ended = false;
};

namespace detail {

inline std::vector<double> moving_average(std::span<const double> x, int window) {
  const int n = static_cast<int>(x.size()), half = window / 2;
  std::vector<double> out(x.size());
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    int count = 0;
    for (int k = std::max(0, i - half); k <= std::min(n - 1, i + half); ++k) {
      sum += x[k];
      ++count;
    }
    out[i] = sum / count;
  }
  return out;
}

/// Time at which the straight line between samples i and i + 1 reaches `level`.
inline double crossing(std::span<const double> t, std::span<const double> h, std::size_t i, double level) {
  const double a = h[i], b = h[i + 1];
  if (a == b) return t[i];
  return t[i] + (level - a) / (b - a) * (t[i + 1] - t[i]);
}

inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// First downward crossing of `level` at or after index `from`, before `end`; returns the index
/// of the sample after the crossing.
inline std::optional<std::size_t> first_below(std::span<const double> h, std::size_t from, std::size_t end,
                                              double level) {
  for (std::size_t k = std::max<std::size_t>(from, 1); k < end; ++k)
    if (h[k] < level && h[k - 1] >= level) return k;
  return std::nullopt;
}

inline BandWaveTimes analyse_band(double r, std::span<const double> t, std::span<const double> raw,
                                  const WaveTrackingOptions& o) {
  BandWaveTimes out;
  out.r = r;
  const std::size_t n = t.size();
  if (n < 3) return out;
  std::vector<double> filled(raw.begin(), raw.end());
  for (double& v : filled)
    if (!std::isfinite(v)) v = 0.0;  // an empty band carries no stress
  const auto h = moving_average(filled, o.smoothing_samples);
  const double highest = *std::max_element(h.begin(), h.end());
  if (!(highest > 0.0) || !(highest > o.min_peak_Pa)) return out;
  // The BW peak: the highest sample of the first excursion above first_peak_fraction of the
  // band's highest value (a later reloading, e.g. grains pressed against the gas as the inner
  // surface sweeps the band, does not move the BW arrival).
  std::size_t ip = 0;
  while (h[ip] < o.first_peak_fraction * highest) ++ip;
  for (std::size_t k = ip + 1; k < n && h[k] >= o.first_peak_fraction * highest; ++k)
    if (h[k] > h[ip]) ip = k;
  const double peak = h[ip];
  // A peak within peak_end_guard of the record's end may still be rising: the BW has not
  // passed the band yet (its half-maximum would be that of a partial rise).
  if (t[n - 1] - t[ip] < o.peak_end_guard) return out;

  // BW: last upward crossing of the arrival level before the peak.
  const double arrival = o.arrival_fraction * peak;
  std::size_t i = ip;
  while (i > 0 && h[i - 1] >= arrival) --i;
  if (i == 0) return out;  // already loaded when the record starts
  out.valid = true;
  out.t_BW = crossing(t, h, i - 1, arrival);
  out.t_peak = t[ip];
  out.P_peak_Pa = peak;

  // The band's record ends when it empties (the inner surface has swept past it).
  std::size_t end = n;
  for (std::size_t k = ip + 1; k < n; ++k)
    if (!std::isfinite(raw[k])) {
      end = k;
      break;
    }

  // RW: persistent fall below the release level.
  const double release = o.release_fraction * peak;
  std::size_t window_end = end;
  for (std::size_t k = ip + 1; k < end; ++k) {
    if (!(h[k] < release && h[k - 1] >= release)) continue;
    if (k + o.release_persistence > end) break;  // too close to the end of the band's record
    bool stays = true;
    for (std::size_t q = k; q < k + o.release_persistence; ++q) stays = stays && h[q] < release;
    if (!stays) continue;
    out.t_RW = crossing(t, h, k - 1, release);
    window_end = k;
    break;
  }

  // TEW_t: kink at the end of the post-peak decline. Every window below is a fixed span of t~
  // after the peak or the kink, clipped at the band's own end (RW, emptied band or record end),
  // so that a record longer than those windows does not change the result.
  // The last sample the plateau may use: the record's last, or, where the band empties or the RW
  // releases it, the last one the moving average does not mix with the empty band or the
  // release front (half a window plus two samples for the front's own width).
  const int half = o.smoothing_samples / 2;
  const double dt_sample = t[1] - t[0];
  const double t_stop = window_end == n ? t[n - 1]
                        : out.t_RW      ? t[window_end - 1] - (half + 2) * dt_sample
                                        : t[window_end - 1] - half * dt_sample;
  if (!(t_stop > t[ip])) return out;
  auto samples_in = [&](double from_t, double to_t, std::vector<double>& ts, std::vector<double>& hs) {
    ts.clear();
    hs.clear();
    for (std::size_t k = ip; k < window_end; ++k)
      if (t[k] >= from_t && t[k] <= std::min(to_t, t_stop)) {
        ts.push_back(t[k]);
        hs.push_back(h[k]);
      }
  };
  std::vector<double> ts, hs;
  auto window_median = [&](double from_t, double to_t) -> std::optional<double> {
    samples_in(from_t, to_t, ts, hs);
    if (hs.size() < 3) return std::nullopt;
    return median(hs);
  };
  // First guess of the plateau: the median over 40-90 % of the span after the peak, the span
  // being the band's own record (to its RW or emptying) but at most two plateau windows.
  const double span = std::min(t_stop - t[ip], 2.0 * o.plateau_window);
  std::optional<double> plateau = window_median(t[ip] + 0.4 * span, t[ip] + 0.9 * span);
  std::optional<double> kink;
  double decline_slope = 0.0;
  for (int pass = 0; pass < 3 && plateau; ++pass) {
    const double amplitude = peak - *plateau;
    if (amplitude < o.distinct_peak_fraction * peak) {
      out.caught_up = true;
      out.t_TEW_t = out.t_BW;
      out.P_plateau_Pa = window_median(out.t_BW, out.t_BW + o.plateau_window);
      return out;
    }
    const auto ka = first_below(h, ip, window_end, *plateau + o.decline_upper * amplitude);
    if (!ka) return out;
    const auto kb = first_below(h, *ka, window_end, *plateau + o.decline_lower * amplitude);
    if (!kb) return out;
    const double ta = crossing(t, h, *ka - 1, *plateau + o.decline_upper * amplitude);
    const double tb = crossing(t, h, *kb - 1, *plateau + o.decline_lower * amplitude);
    // The decline's line: least squares through its samples between the two crossings (noise
    // averages out), or through the two crossings when the decline spans too few samples.
    std::vector<double> dt_decline, dh_decline;
    for (std::size_t k = *ka; k < *kb; ++k) {
      dt_decline.push_back(t[k]);
      dh_decline.push_back(h[k]);
    }
    const LineFit decline = fit_line(dt_decline, dh_decline);
    if (dt_decline.size() >= 4 && decline.valid() && decline.slope < 0.0) {
      kink = decline.solve(*plateau);
      decline_slope = -decline.slope;
    } else {
      kink = tb + (tb - ta) * o.decline_lower / (o.decline_upper - o.decline_lower);
      decline_slope = (o.decline_upper - o.decline_lower) * amplitude / std::max(tb - ta, 1e-300);
    }
    const auto refined = window_median(*kink, *kink + o.plateau_window);
    if (!refined) break;
    plateau = refined;
  }
  if (!kink || !plateau) return out;
  // Flat plateau test: the kink is real only if the pressure after it changes much more slowly.
  samples_in(*kink, *kink + o.plateau_window, ts, hs);
  const LineFit after = fit_line(ts, hs);
  if (!after.valid() || std::abs(after.slope) > o.kink_slope_ratio * decline_slope)
    return out;  // single peak
  out.t_TEW_t = kink;
  out.P_plateau_Pa = plateau;
  if (!out.t_RW && *plateau > release) {
    // Gas-supported release (see the header): the fall's line extended to the release level.
    auto persistent_crossing = [&](double level, std::size_t from) -> std::optional<std::size_t> {
      for (std::size_t k = std::max<std::size_t>(from, 1); k < end; ++k) {
        if (t[k] <= *kink || !(h[k] < level && h[k - 1] >= level)) continue;
        if (k + o.release_persistence > end) return std::nullopt;
        bool stays = true;
        for (std::size_t q = k; q < k + o.release_persistence; ++q) stays = stays && h[q] < level;
        if (stays) return k;
      }
      return std::nullopt;
    };
    const double lower = o.plateau_release_fraction * *plateau;
    const double upper = 0.5 * (1.0 + o.plateau_release_fraction) * *plateau;
    const auto ku = persistent_crossing(upper, ip + 1);
    const auto kl = ku ? persistent_crossing(lower, *ku) : std::nullopt;
    if (kl && lower > release) {
      const double tu = crossing(t, h, *ku - 1, upper), tl = crossing(t, h, *kl - 1, lower);
      if (tl > tu) out.t_RW = tl + (lower - release) * (tl - tu) / (upper - lower);
    }
  }
  return out;
}

/// Scaled inner-surface position at t~ (linear in the samples; 0 where unknown).
inline double inner_surface_at(const SpaceTimeField& f, double t) {
  auto at = [&](std::size_t k) { return std::isfinite(f.r_inner[k]) ? f.r_inner[k] : 0.0; };
  if (f.t.empty()) return 0.0;
  if (t <= f.t.front()) return at(0);
  for (std::size_t k = 1; k < f.t.size(); ++k)
    if (t <= f.t[k]) return at(k - 1) + (t - f.t[k - 1]) / (f.t[k] - f.t[k - 1]) * (at(k) - at(k - 1));
  return at(f.t.size() - 1);
}

/// First t~ >= t_from at which line(t~) - r~_in(t~) changes sign; scanned at the field samples.
inline std::optional<double> meets_inner_surface(const SpaceTimeField& f, const LineFit& line,
                                                 double t_from) {
  if (!line.valid() || f.t.empty()) return std::nullopt;
  std::vector<double> times{t_from};
  for (double tk : f.t)
    if (tk > t_from) times.push_back(tk);
  auto gap = [&](double t) { return line.at(t) - inner_surface_at(f, t); };
  for (std::size_t k = 1; k < times.size(); ++k) {
    const double a = gap(times[k - 1]), b = gap(times[k]);
    if (a == 0.0) return times[k - 1];
    if ((a < 0.0) != (b < 0.0)) return times[k - 1] + a / (a - b) * (times[k] - times[k - 1]);
  }
  return std::nullopt;
}

/// The line r~ = fit.at(t~) from a regression of the arrival times on the band positions: the
/// positions are exact and the times carry the noise, so t~ is the dependent variable (this
/// also keeps a late outlier from levering the slope).
inline LineFit line_from_arrivals(const LineFit& t_of_r) {
  LineFit out = t_of_r;
  if (!t_of_r.valid() || t_of_r.slope == 0.0) {
    out.slope = out.intercept = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  out.slope = 1.0 / t_of_r.slope;
  out.intercept = -t_of_r.intercept / t_of_r.slope;
  out.rms_residual = t_of_r.rms_residual;  // in t~
  return out;
}

/// Fits the trajectory robustly and drops the rejected arrivals from it.
inline void fit_trajectory(Trajectory& traj) {
  const auto robust = fit_line_robust(traj.r, traj.t);
  Trajectory kept;
  for (std::size_t i = 0; i < traj.size(); ++i)
    if (robust.kept[i]) {
      kept.t.push_back(traj.t[i]);
      kept.r.push_back(traj.r[i]);
    }
  kept.fit = line_from_arrivals(robust.fit);
  traj = std::move(kept);
}

inline LineFit fit_part(const Trajectory& traj, std::size_t first, std::size_t count) {
  return line_from_arrivals(fit_line(std::span<const double>(traj.r).subspan(first, count),
                                     std::span<const double>(traj.t).subspan(first, count)));
}

/// How many arrivals of a trajectory (ordered from its first point) lie within `reach` (in r~)
/// of its first point: at least 2. A span of r~, not a share of the arrivals found, so that a
/// record that follows the wave farther does not change the fit at the surface it started from.
inline std::size_t surface_points(const Trajectory& traj, double reach, bool from_back = false) {
  const std::size_t n = traj.size();
  std::size_t m = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = from_back ? n - 1 - k : k;
    const std::size_t first = from_back ? n - 1 : 0;
    if (std::abs(traj.r[i] - traj.r[first]) <= reach + 1e-12) ++m;
  }
  return std::min(n, std::max<std::size_t>(2, m));
}

}  // namespace detail

inline WaveTracking track_waves(const SpaceTimeField& field, const WaveTrackingOptions& options = {}) {
  options.validate();
  require(field.bands() >= 2 && field.samples() >= 3,
          "wave tracking: need >= 2 bands and >= 3 samples, have {} and {}", field.bands(), field.samples());
  WaveTracking out;
  double largest = 0.0;
  for (double p : field.pressure_Pa)
    if (std::isfinite(p)) largest = std::max(largest, p);
  WaveTrackingOptions band_options = options;
  band_options.min_peak_Pa = std::max(options.min_peak_Pa, options.min_peak_fraction * largest);
  for (std::size_t ir = 0; ir < field.bands(); ++ir)
    out.bands.push_back(
        detail::analyse_band(field.r[ir], field.t, field.history(field.pressure_Pa, ir), band_options));
  const double band_width = std::abs(field.r[1] - field.r[0]);
  const double dt = field.t[1] - field.t[0];

  // BW.
  for (const auto& b : out.bands)
    if (b.valid) {
      out.BW.t.push_back(b.t_BW);
      out.BW.r.push_back(b.r);
    }
  // The surface arrivals come from the band arrivals themselves (before the outlier rejection of
  // the whole-trajectory fit): a decelerating BW, and the early half-maximum crossings of the
  // bands at the free surface (the reflected release lowers their peaks), bend the trajectory,
  // and the global line's rejection would cut its ends off.
  const Trajectory raw_BW = out.BW;
  detail::fit_trajectory(out.BW);
  const std::size_t nbw = raw_BW.size();
  if (out.BW.fit.valid() && out.BW.fit.slope > 0.0) out.V_BW_fit = out.BW.fit.slope;
  if (nbw >= 2) {
    const std::size_t mi = detail::surface_points(raw_BW, options.surface_fit_fraction);
    const std::size_t mo = detail::surface_points(raw_BW, options.surface_fit_fraction, true);
    const LineFit inner = detail::fit_part(raw_BW, 0, mi), outer = detail::fit_part(raw_BW, nbw - mo, mo);
    const double reach = options.surface_reach_bands * band_width;
    if (inner.valid() && inner.slope > 0.0 && raw_BW.r.front() <= reach) out.t_DW_in = inner.solve(0.0);
    if (outer.valid() && outer.slope > 0.0 && raw_BW.r.back() >= 1.0 - reach) out.t_BW_out = outer.solve(1.0);
    if (out.t_DW_in && out.t_BW_out && *out.t_BW_out > *out.t_DW_in)
      out.V_BW = 1.0 / (*out.t_BW_out - *out.t_DW_in);
  }

  // TEW_t.
  // The TEW_t starts at the inner surface: a chain of distinct kinks from the innermost one,
  // ended by more than tew_max_misses (2) consecutive bands without one.
  int misses = 0;
  for (const auto& b : out.bands) {
    if (!b.valid) continue;
    if (b.t_TEW_t && !b.caught_up) {
      out.TEW_t.t.push_back(*b.t_TEW_t);
      out.TEW_t.r.push_back(b.r);
      misses = 0;
    } else if (!out.TEW_t.t.empty() && ++misses > options.tew_max_misses) {
      break;
    }
  }
  detail::fit_trajectory(out.TEW_t);
  const bool tew_ok = out.TEW_t.fit.valid() && out.TEW_t.fit.slope > 0.0;
  if (tew_ok) {
    out.V_TEW_t = out.TEW_t.fit.slope;
    const std::size_t m = detail::surface_points(out.TEW_t, options.surface_fit_fraction);
    const LineFit inner = detail::fit_part(out.TEW_t, 0, m);
    if (inner.valid() && inner.slope > 0.0) {
      const double t0 = out.t_DW_in.value_or(field.t.front());
      out.t_REW_h_in = detail::meets_inner_surface(field, inner, t0);
      if (out.t_REW_h_in) out.r_in_REW_h = detail::inner_surface_at(field, *out.t_REW_h_in);
    }
    // Catch-up: the TEW_t line against the measured BW arrivals.
    std::optional<double> previous_gap, previous_r;
    for (const auto& b : out.bands) {
      if (!b.valid) continue;
      const double gap = out.TEW_t.fit.solve(b.r) - b.t_BW;  // > 0 while the TEW_t trails the BW
      if (previous_gap && *previous_gap > 0.0 && gap <= 0.0) {
        out.r_cr = *previous_r + *previous_gap / (*previous_gap - gap) * (b.r - *previous_r);
        break;
      }
      previous_gap = gap;
      previous_r = b.r;
    }
    if (out.BW.fit.valid() && out.TEW_t.fit.slope > out.BW.fit.slope) {
      const double t_meet =
          (out.BW.fit.intercept - out.TEW_t.fit.intercept) / (out.TEW_t.fit.slope - out.BW.fit.slope);
      out.r_cr_extrapolated = out.BW.fit.at(t_meet);
    }
  }
  if (out.r_cr > 1.0) out.r_cr = std::numeric_limits<double>::infinity();
  // A flat-topped pulse inside r~_cr is not a caught-up history but a single peak cut short by
  // the RW (regime III near the outer surface): locally the two look alike.
  for (auto& b : out.bands)
    if (b.caught_up && !(b.r > out.r_cr)) {
      b.caught_up = false;
      b.t_TEW_t.reset();
      b.P_plateau_Pa.reset();
    }

  // RW: follow inward from the outermost band. A band whose release is missing, earlier than the
  // last accepted one by more than 2 samples, or later by more than rw_max_step, is skipped; more
  // than two such bands in a row end the RW (near the inner surface the release is partial and
  // the arrivals of neighbouring bands scatter by a few samples).
  double previous_t = -std::numeric_limits<double>::infinity();
  std::optional<std::size_t> innermost;
  int rw_misses = 0;
  for (std::size_t k = out.bands.size(); k-- > 0;) {
    const auto& b = out.bands[k];
    if (!b.valid && out.RW.t.empty()) continue;
    const bool in_order = b.valid && b.t_RW && *b.t_RW >= previous_t - 2.0 * dt &&
                          (out.RW.t.empty() || *b.t_RW <= previous_t + options.rw_max_step);
    if (!in_order) {
      if (++rw_misses > 2) break;
      continue;
    }
    rw_misses = 0;
    out.RW.t.push_back(*b.t_RW);
    out.RW.r.push_back(b.r);
    previous_t = *b.t_RW;
    innermost = k;
  }
  // In time order: the outermost band (earliest arrival) first.
  detail::fit_trajectory(out.RW);
  if (out.RW.fit.valid() && out.RW.fit.slope < 0.0) out.V_RW_fit = -out.RW.fit.slope;
  if (innermost) {
    const auto& b = out.bands[*innermost];
    const double distance = b.r - detail::inner_surface_at(field, *b.t_RW);
    const std::size_t m = detail::surface_points(out.RW, options.surface_fit_fraction, true);
    if (distance <= std::max(options.surface_reach_bands * band_width, options.rw_surface_reach) &&
        out.RW.size() >= 2) {
      const LineFit inner = detail::fit_part(out.RW, out.RW.size() - m, m);
      if (inner.valid() && inner.slope < 0.0)
        out.t_SSW_in = detail::meets_inner_surface(field, inner, out.RW.t.back() - 2.0 * dt);
    }
    if (out.t_SSW_in) {
      out.rw_reaches_inner_surface = true;
      out.r_SSW_in = detail::inner_surface_at(field, *out.t_SSW_in);
      if (out.t_BW_out && *out.t_SSW_in > *out.t_BW_out)
        out.V_RW = (1.0 - *out.r_SSW_in) / (*out.t_SSW_in - *out.t_BW_out);  // Eq. 37
    } else {
      out.r_RW_died = b.r;
    }
  }

  // Record ended or died? Judged by the tracker's own rules against the record's end t~_end:
  //  * BW: without t~_BW,out, the outermost BW arrivals' line (or, with one arrival, the whole
  //    line) is extrapolated to r~ = 1. A band's arrival counts only once its peak, a rise time
  //    (t~_peak - t~_BW of the outermost band with a BW) later, lies peak_end_guard before the
  //    end; if the extrapolated arrival is later than t~_end minus both, the record could not have
  //    shown it. No BW arrival at all: the BW never entered the record.
  //  * RW: without t~_SSW,in, a live RW releases the next band within rw_max_step of the last
  //    accepted one, and a release is seen release_persistence samples later; if t~_end comes
  //    before the last accepted release (t~_BW,out when none) plus both, or the BW record ended,
  //    the RW's death is not settled.
  const double t_end = field.t.back();
  if (!out.t_BW_out) {
    const BandWaveTimes* outermost = nullptr;
    for (const auto& b : out.bands)
      if (b.valid) outermost = &b;
    if (!outermost) {
      out.BW_record_ended = true;
    } else {
      const std::size_t mo =
          nbw >= 2 ? detail::surface_points(raw_BW, options.surface_fit_fraction, true) : 0;
      const LineFit local = mo >= 2 ? detail::fit_part(raw_BW, nbw - mo, mo) : out.BW.fit;
      const double rise = std::max(0.0, outermost->t_peak - outermost->t_BW);
      if (local.valid() && local.slope > 0.0)
        out.BW_record_ended = local.solve(1.0) > t_end - options.peak_end_guard - rise;
    }
  }
  if (!out.rw_reaches_inner_surface) {
    const std::optional<double> last_release = innermost ? out.bands[*innermost].t_RW : out.t_BW_out;
    out.RW_record_ended =
        out.BW_record_ended ||
        (last_release && *last_release + options.rw_max_step + options.release_persistence * dt > t_end);
  }
  return out;
}

/// The tracked quantities under the summary.json keys of issue 6; absent values are nullopt.
inline std::vector<std::pair<std::string, std::optional<double>>> summary_fields(const WaveTracking& w) {
  auto finite = [](double x) { return std::isfinite(x) ? std::optional<double>(x) : std::nullopt; };
  return {{"V_BW", w.V_BW},
          {"V_BW_fit", w.V_BW_fit},
          {"V_TEW_t", w.V_TEW_t},
          {"V_RW", w.V_RW},
          {"V_RW_fit", w.V_RW_fit},
          {"t_DW_in", w.t_DW_in},
          {"t_REW_h_in", w.t_REW_h_in},
          {"r_in_REW_h", w.r_in_REW_h},
          {"t_BW_out", w.t_BW_out},
          {"t_SSW_in", w.t_SSW_in},
          {"r_SSW_in", w.r_SSW_in},
          {"r_cr", finite(w.r_cr)},
          {"r_cr_extrapolated", finite(w.r_cr_extrapolated)},
          {"r_RW_died", w.r_RW_died}};
}

/// A JSON object of summary_fields (null where absent or infinite) plus the booleans
/// "TEW_t_catches_BW" and "RW_reaches_inner_surface".
inline io::Json summary_object(const WaveTracking& w) {
  auto out = io::Json::object();
  for (const auto& [key, value] : summary_fields(w)) out[key] = value ? io::Json(*value) : io::Json();
  out["TEW_t_catches_BW"] = std::isfinite(w.r_cr);
  out["RW_reaches_inner_surface"] = w.rw_reaches_inner_surface;
  out["BW_record_ended"] = w.BW_record_ended;
  out["RW_record_ended"] = w.RW_record_ended;
  return out;
}

/// summary_object() as text (io::Json's layout: one member a line).
inline std::string summary_json(const WaveTracking& w) {
  return summary_object(w).dump();
}

}  // namespace blastgran::diag
