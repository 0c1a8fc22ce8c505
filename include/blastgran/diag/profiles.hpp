#pragma once
// Post-processing of profiles and histories: decay of the pressure peaks <P_peak>(r~) and
// <P_d,peak>(r~) (Fig. 12), the blast front width (Fig. 14, Eq. 29's R+ and R-), and the
// characteristic pressures and durations of the pressure histories (Figs. 16-17).
#include <blastgran/core/error.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/wave_tracking.hpp>
#include <blastgran/model/wave_timing.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace blastgran::diag {

struct PeakDecay {
  std::vector<double> r;            // r~ of the bands
  std::vector<double> P_peak_Pa;    // max over time of <P> (after the moving average)
  std::vector<double> P_d_peak_Pa;  // max over time of <P_d>
};

/// Band-wise maxima over the record; histories are smoothed by a centred moving average of
/// `smoothing_samples` (odd) so that grain-scale noise does not bias the maxima upward.
inline PeakDecay peak_decay(const SpaceTimeField& field, int smoothing_samples = 3) {
  require(smoothing_samples >= 1 && smoothing_samples % 2 == 1,
          "peak decay: smoothing window {} must be odd and >= 1", smoothing_samples);
  PeakDecay out;
  for (std::size_t ir = 0; ir < field.bands(); ++ir) {
    auto peak_of = [&](const std::vector<double>& quantity) {
      auto h = field.history(quantity, ir);
      for (double& v : h)
        if (!std::isfinite(v)) v = 0.0;
      const auto s = detail::moving_average(h, smoothing_samples);
      return s.empty() ? 0.0 : *std::max_element(s.begin(), s.end());
    };
    out.r.push_back(field.r[ir]);
    out.P_peak_Pa.push_back(peak_of(field.pressure_Pa));
    out.P_d_peak_Pa.push_back(peak_of(field.dynamic_pressure_Pa));
  }
  return out;
}

/// The leading (outer) edge of a radial pressure profile: from the outermost point where <P>
/// is still at `upper` x its maximum (R-) to where it has fallen to `lower` x its maximum (R+).
struct FrontWidth {
  double r_upper = std::numeric_limits<double>::quiet_NaN();  // inner end of the edge
  double r_lower = std::numeric_limits<double>::quiet_NaN();  // outer end (the foot)
  double width() const { return r_lower - r_upper; }
  double centre() const { return 0.5 * (r_lower + r_upper); }
  bool valid() const { return std::isfinite(r_upper) && std::isfinite(r_lower); }
};

/// Front width of the profile P(r) (r ascending; any length unit). NaN entries count as 0.
/// For a linear ramp of width w the default 90 %-10 % width is 0.8 w; for
/// P0 (1 - tanh((r - r_f)/delta))/2 it is 2 atanh(0.8) delta.
inline FrontWidth front_width(std::span<const double> r, std::span<const double> P, double lower = 0.1,
                              double upper = 0.9) {
  require(r.size() == P.size(), "front width: {} radii for {} pressures", r.size(), P.size());
  require(lower > 0.0 && upper > lower && upper < 1.0,
          "front width: levels {} and {} need 0 < lower < upper < 1", lower, upper);
  FrontWidth out;
  const std::size_t n = r.size();
  if (n < 2) return out;
  std::vector<double> p(P.begin(), P.end());
  for (double& v : p)
    if (!std::isfinite(v)) v = 0.0;
  const std::size_t im = static_cast<std::size_t>(std::max_element(p.begin(), p.end()) - p.begin());
  const double top = p[im];
  if (!(top > 0.0)) return out;
  auto outward_crossing = [&](double level) -> double {
    // The outermost downward crossing of `level` beyond the maximum: the foot of the front.
    for (std::size_t k = n - 1; k > im; --k)
      if (p[k - 1] >= level && p[k] < level)
        return r[k - 1] + (p[k - 1] - level) / (p[k - 1] - p[k]) * (r[k] - r[k - 1]);
    return std::numeric_limits<double>::quiet_NaN();
  };
  out.r_upper = outward_crossing(upper * top);
  out.r_lower = outward_crossing(lower * top);
  return out;
}

/// The blast front width against distance (Fig. 14): the front of <P>(r~) at every sample
/// whose profile has one, as (t~, front centre r~, width in r~).
struct FrontWidthSample {
  double t = 0.0;
  double r_centre = 0.0;
  double width = 0.0;
};

inline std::vector<FrontWidthSample> front_width_history(const SpaceTimeField& field, double lower = 0.1,
                                                         double upper = 0.9) {
  std::vector<FrontWidthSample> out;
  for (std::size_t it = 0; it < field.samples(); ++it) {
    const auto front = front_width(field.r, field.profile(field.pressure_Pa, it), lower, upper);
    if (front.valid()) out.push_back({field.t[it], front.centre(), front.width()});
  }
  return out;
}

/// Characteristic pressures and durations of one band's history (Fig. 16): <P_peak>,
/// <P_TEW_t> and Dt~_I, Dt~_II, Dt~_III, from the tracked arrivals. Regimes:
///  * distinct kink before the RW: Dt_I = t_TEW - t_BW, Dt_II = t_RW - t_TEW;
///  * caught up (r~ > r~_cr): Dt_I = 0, Dt_II = t_RW - t_BW;
///  * single peak (no kink, r~ > r~_RW or a thin ring): Dt_III = t_RW - t_BW.
struct PressureHistoryCharacteristics {
  double P_peak_Pa = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> P_TEW_t_Pa;
  model::PressureHistoryDurations durations;
};

inline PressureHistoryCharacteristics history_characteristics(const BandWaveTimes& b) {
  PressureHistoryCharacteristics out;
  if (!b.valid) return out;
  out.P_peak_Pa = b.P_peak_Pa;
  out.P_TEW_t_Pa = b.P_plateau_Pa;
  if (b.caught_up) {
    out.durations.dt_I = 0.0;
    if (b.t_RW) out.durations.dt_II = *b.t_RW - b.t_BW;
  } else if (b.t_TEW_t) {
    out.durations.dt_I = *b.t_TEW_t - b.t_BW;
    if (b.t_RW) out.durations.dt_II = *b.t_RW - *b.t_TEW_t;
  } else if (b.t_RW) {
    out.durations.dt_III = *b.t_RW - b.t_BW;
  }
  return out;
}

}  // namespace blastgran::diag
