#pragma once
// The TEW_t's catch-up read off the radial profiles <P>(r~) at fixed t~ (the paper's Fig. 10),
// beside the band histories' reading in track_waves.
//
// Before the catch-up, a profile read from the BW front inward shows a jump to a crest, the
// decline behind it, and the plateau <P_TEW_t> from the TEW_t back to the inner surface. Once the
// TEW_t has caught the BW, the crest is worn down to the plateau: the jump leads straight onto it.
// track_waves asks the same question of each band's history (does its peak stand above the
// plateau that follows?). The two readings can differ: a band's history also falls because the
// whole wave weakens as it spreads and compacts the ring, so a band can show a distinct peak in
// time while the profile through it has none in space.
//
// At each sample whose BW front lies inside the ring:
//  * the front band is the outermost band whose BW has arrived (t~_BW <= t~, from the band
//    histories' half-maximum crossings). Where the band beyond it has no valid arrival (its
//    history ends before its peak, holds none above the noise, or was loaded from the start),
//    the front cannot be placed: not judged;
//  * the profile is averaged over `smoothing_bands` neighbouring loaded bands (grain-scale noise);
//  * the crest is the profile's highest value within `crest_bands` bands inward of the front band;
//  * the plateau is the median of the profile over `plateau_from`-`plateau_to` (40-90 %) of the
//    way from the crest back to the inner surface (the innermost tenth is pressed by the gas).
//    The profile is judged only if the plateau is flat there: the line fitted to it, carried
//    across the whole way from the inner surface to the crest, changes by at most
//    `plateau_flatness` of the crest. Early on, before the TEW_t has left the inner surface, the
//    decline behind the crest fills the whole stretch and there is no plateau to compare with;
//  * the profile is caught up when the crest stands less than `distinct_peak_fraction` of itself
//    above the plateau (track_waves' cut, so both readings use one criterion). A plateau that
//    stands that much above the crest (the profile rises inward: a stronger wave behind the
//    front, or a front band ahead of the jump) is not the jump-crest-plateau form this test reads:
//    such an inverted profile is not judged, neither caught up nor distinct, and the shares below
//    count judged profiles only.
// r~_cr,profile is the front band's r~ at the first of `persistence` caught-up profiles of
// consecutive field samples after which the profiles stay caught up: at least `min_caught_after`
// of the judged samples from there on. Once the TEW_t has caught the BW nothing builds the crest
// up again, so a short caught-up stretch followed by distinct crests is noise, not the catch-up.
// +inf when the TEW_t never catches the BW before the front comes within `surface_reach_bands`
// bands of the outer surface (where the surface's reflection shapes the profile; r~ = 1 is the
// ring's initial outer surface, the last band tracked).
// A reading decides only if it finds the catch-up, or if at least `persistence` of its judged
// profiles have the front at r~ >= `min_reach` and fewer than `min_caught_after` of those are
// caught up: a run whose judged profiles all lie near the inner surface (a short record, or a
// dense thick ring whose profiles decline all the way back) says nothing about the outer part,
// and neither do caught-up outer profiles that never follow each other. `min_reach` must lie
// below the outer guard (1 less `surface_reach_bands` bands), or "never caught" cannot decide.
#include <blastgran/core/error.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/wave_tracking.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace blastgran::diag {

struct ProfileCatchUpOptions {
  int smoothing_bands = 3;               // centred moving average across loaded bands, odd
  int crest_bands = 3;                   // the crest lies within this many bands inward of the front band
  double distinct_peak_fraction = 0.15;  // a crest less than this above the plateau: caught up
  int persistence = 3;                   // caught up in this many consecutive samples
  double min_caught_after = 0.5;         // ...and in this share of the judged samples from there on
  int min_bands_behind = 6;              // fewer loaded bands behind the crest: not judged
  double plateau_flatness = 0.1;     // the plateau line's change from the inner surface to the crest, / crest
  double plateau_from = 0.4;         // the plateau stretch, as shares of the way back from the crest
  double plateau_to = 0.9;           // ...to the inner surface
  double surface_reach_bands = 2.0;  // fronts this close to the outer surface: not judged
  double min_reach = 0.75;           // r~ the judged fronts must reach for "never caught" to decide

  void validate() const {
    require(smoothing_bands >= 1 && smoothing_bands % 2 == 1 && smoothing_bands <= 101,
            "profile catch-up: smoothing window {} bands must be odd and in [1, 101]", smoothing_bands);
    require(crest_bands >= 0 && crest_bands <= 100, "profile catch-up: crest bands {} must lie in [0, 100]",
            crest_bands);
    require(distinct_peak_fraction > 0.0 && distinct_peak_fraction < 1.0,
            "profile catch-up: distinct peak fraction {} must lie in (0, 1)", distinct_peak_fraction);
    require(persistence >= 1 && persistence <= 100000,
            "profile catch-up: persistence {} must lie in [1, 100000]", persistence);
    require(min_caught_after > 0.0 && min_caught_after <= 1.0,
            "profile catch-up: minimum caught-up share {} must lie in (0, 1]", min_caught_after);
    require(min_bands_behind >= 2 && min_bands_behind <= 100000,
            "profile catch-up: minimum bands behind the crest {} must lie in [2, 100000]", min_bands_behind);
    require(plateau_flatness > 0.0 && plateau_flatness <= 1.0,
            "profile catch-up: plateau flatness {} must lie in (0, 1]", plateau_flatness);
    require(plateau_from >= 0.0 && plateau_from < plateau_to && plateau_to <= 1.0,
            "profile catch-up: plateau stretch {}-{} of the way back must satisfy 0 <= from < to <= 1",
            plateau_from, plateau_to);
    require(min_reach >= 0.0 && min_reach <= 1.0, "profile catch-up: minimum reach r~ {} must lie in [0, 1]",
            min_reach);
    require(surface_reach_bands >= 0.0 && surface_reach_bands <= 100.0,
            "profile catch-up: surface reach {} bands must lie in [0, 100]", surface_reach_bands);
  }
};

/// One judged profile.
struct ProfileCatchUpSample {
  std::size_t sample = 0;  // index of the field sample
  double t = 0.0;          // t~
  double r_front = 0.0;    // r~ of the front band
  double r_crest = 0.0;    // r~ of the crest
  double P_crest_Pa = 0.0;
  double P_plateau_Pa = 0.0;
  double excess = 0.0;  // (crest - plateau) / crest
  bool caught_up = false;
};

struct ProfileCatchUp {
  std::vector<ProfileCatchUpSample> samples;
  double r_cr = std::numeric_limits<double>::infinity();  // r~_cr,profile
  std::optional<double> t_cr;                             // t~ of that sample
  std::optional<double> caught_fraction_after;            // share of judged samples from t~_cr on caught up
  std::optional<double> reach;                            // largest judged front r~ (reported)
  int inverted = 0;                                       // profiles rising inward, not judged
  bool decided = false;  // found the catch-up, or enough judged outer profiles without it
};

namespace detail {

/// Centred moving average over the loaded bands [first, last] of one profile.
inline std::vector<double> smooth_bands(std::span<const double> p, std::size_t first, std::size_t last,
                                        int window) {
  const int half = window / 2;
  std::vector<double> out(last - first + 1);
  for (std::size_t i = first; i <= last; ++i) {
    const std::size_t lo = i >= first + std::size_t(half) ? i - half : first;
    const std::size_t hi = std::min(last, i + std::size_t(half));
    double sum = 0.0;
    for (std::size_t k = lo; k <= hi; ++k) sum += p[k];
    out[i - first] = sum / double(hi - lo + 1);
  }
  return out;
}

}  // namespace detail

/// Judges every profile of `field` whose BW front (from `bands`, track_waves' per-band arrivals
/// on the same field) lies inside the ring; see the file comment.
inline ProfileCatchUp profile_catch_up(const SpaceTimeField& field, std::span<const BandWaveTimes> bands,
                                       const ProfileCatchUpOptions& o = {}) {
  o.validate();
  require(bands.size() == field.bands(), "profile catch-up: {} band arrivals for {} bands", bands.size(),
          field.bands());
  ProfileCatchUp out;
  if (field.bands() < 2) return out;
  const double band_width = std::abs(field.r[1] - field.r[0]);
  const double r_last = 1.0 - o.surface_reach_bands * band_width;
  for (std::size_t it = 0; it < field.samples(); ++it) {
    const double t = field.t[it];
    std::optional<std::size_t> front;
    for (std::size_t i = 0; i < bands.size(); ++i)
      if (bands[i].valid && bands[i].t_BW <= t) front = i;
    if (!front || field.r[*front] > r_last + 1e-12) continue;
    // The loaded bands from the inner surface out to the front: a run of finite values ending there.
    const auto p = field.profile(field.pressure_Pa, it);
    std::size_t first = *front;
    while (first > 0 && std::isfinite(p[first - 1]) && field.r[first - 1] > field.r_inner[it]) --first;
    if (!std::isfinite(p[*front])) continue;
    const auto h = detail::smooth_bands(p, first, *front, o.smoothing_bands);
    const std::size_t crest_from =
        *front >= first + std::size_t(o.crest_bands) ? *front - o.crest_bands : first;
    std::size_t crest = *front;
    for (std::size_t i = crest_from; i <= *front; ++i)
      if (h[i - first] > h[crest - first]) crest = i;
    if (crest < first + std::size_t(o.min_bands_behind)) continue;
    const double span = field.r[crest] - field.r[first];
    std::vector<double> plateau, plateau_r;
    for (std::size_t i = first; i < crest; ++i) {
      const double back = field.r[crest] - field.r[i];
      if (back >= o.plateau_from * span - 1e-12 && back <= o.plateau_to * span + 1e-12) {
        plateau.push_back(h[i - first]);
        plateau_r.push_back(field.r[i]);
      }
    }
    const double P_crest = h[crest - first];
    if (plateau.size() < 2 || !(P_crest > 0.0)) continue;
    if (*front + 1 < bands.size() && !bands[*front + 1].valid) continue;  // the front's place unknown
    const LineFit level = fit_line(plateau_r, plateau);
    if (!level.valid() || std::abs(level.slope) * span > o.plateau_flatness * P_crest) continue;
    ProfileCatchUpSample s;
    s.sample = it;
    s.t = t;
    s.r_front = field.r[*front];
    s.r_crest = field.r[crest];
    s.P_crest_Pa = P_crest;
    s.P_plateau_Pa = detail::median(std::move(plateau));
    s.excess = (P_crest - s.P_plateau_Pa) / P_crest;
    if (s.excess <= -o.distinct_peak_fraction) {
      ++out.inverted;
      continue;
    }
    s.caught_up = s.excess < o.distinct_peak_fraction;
    out.reach = std::max(out.reach.value_or(s.r_front), s.r_front);
    out.samples.push_back(s);
  }
  // Caught-up samples from each sample on (suffix counts), then the first qualifying run.
  const std::size_t n = out.samples.size();
  std::vector<std::size_t> caught_from(n + 1, 0);
  for (std::size_t k = n; k-- > 0;) caught_from[k] = caught_from[k + 1] + (out.samples[k].caught_up ? 1 : 0);
  int run = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const bool follows = k > 0 && out.samples[k].sample == out.samples[k - 1].sample + 1;
    run = !out.samples[k].caught_up ? 0 : follows ? run + 1 : 1;
    if (run != o.persistence) continue;  // each run of caught-up samples is tried once, at its start
    const std::size_t start = k + 1 - std::size_t(o.persistence);
    const double share = double(caught_from[start]) / double(n - start);
    if (share < o.min_caught_after) continue;
    out.r_cr = out.samples[start].r_front;
    out.t_cr = out.samples[start].t;
    out.caught_fraction_after = share;
    break;
  }
  // "Never caught" decides only on the outer part of the ring: at least `persistence` judged
  // profiles with the front at r~ >= min_reach, fewer than `min_caught_after` of them caught up
  // (caught-up profiles out there that merely fail to follow each other decide nothing).
  std::size_t outer = 0, outer_caught = 0;
  for (const auto& s : out.samples) {
    if (s.r_front < o.min_reach - 1e-12) continue;
    ++outer;
    outer_caught += s.caught_up ? 1 : 0;
  }
  out.decided = std::isfinite(out.r_cr) || (outer >= std::size_t(o.persistence) &&
                                            double(outer_caught) < o.min_caught_after * double(outer));
  return out;
}

}  // namespace blastgran::diag
