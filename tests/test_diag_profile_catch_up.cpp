// The profile reading of the TEW_t's catch-up (diag/profile_catch_up.hpp) on planted fields whose
// catch-up radius is known in closed form, and on a field where it and the band histories'
// reading must disagree.
#include <blastgran/diag/profile_catch_up.hpp>
#include <blastgran/diag/run_analysis.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/wave_tracking.hpp>
#include <blastgran/model/scaling.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace diag = blastgran::diag;
namespace model = blastgran::model;

namespace {

constexpr int band_count = 100;  // r~ band width 0.01
constexpr double dt = 0.01;      // t~ between samples
constexpr double V_BW = 0.5;     // r~ per t~: the front is at r~ = V_BW t~

/// A field <P>(r~, t~) = shape(r~, t~) on bands of width 0.01 over the ring, inner surface at rest.
diag::SpaceTimeField planted(const std::function<double(double, double)>& shape, double t_end) {
  std::vector<double> r;
  for (int i = 0; i < band_count; ++i) r.push_back((i + 0.5) / band_count);
  diag::SpaceTimeField f(model::ScaledCoordinates{0.012, 0.062, 1e-5}, r);
  std::vector<double> P(r.size()), zero(r.size(), 0.0), phi(r.size(), 0.8);
  for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
    const double t = k * dt;
    for (std::size_t i = 0; i < r.size(); ++i) P[i] = shape(r[i], t);
    f.append_scaled(t, P, zero, zero, phi, 0.0, 1.0);
  }
  return f;
}

/// Behind the front r_f = V_BW t: the plateau P_p, and a triangular crest of height A(t) and
/// length L(t) that the TEW_t (faster than the BW by dV) wears down: L = L0 - dV t, A = A0 L/L0.
/// The crest stands less than the cut c of itself above the plateau once A < c/(1 - c) P_p.
struct WornCrest {
  double P_p = 1e6, A0 = 2e6, L0 = 0.15, dV = 0.1;  // Pa, Pa, r~, r~ per t~
  double length(double t) const { return std::max(0.0, L0 - dV * t); }
  double operator()(double r, double t) const {
    const double front = V_BW * t;
    if (r > front) return 0.0;
    const double L = length(t);
    const double crest = L > 0.0 ? A0 * L / L0 * std::max(0.0, 1.0 - (front - r) / L) : 0.0;
    return P_p + crest;
  }
  /// r~ of the front when the crest's excess falls to the cut c.
  double r_cr(double c) const {
    const double A = c / (1.0 - c) * P_p;
    const double t = (L0 - A / A0 * L0) / dV;
    return V_BW * t;
  }
};

}  // namespace

TEST_CASE("profile catch-up: a crest worn down by a faster TEW_t is caught where its excess reaches the cut",
          "[diag][catch_up]") {
  const WornCrest crest;
  const auto field = planted(crest, 2.1);  // the front leaves the ring at t~ = 2
  const auto waves = diag::track_waves(field);
  diag::ProfileCatchUpOptions o;
  o.smoothing_bands = 1;  // the planted profile has no noise: read it band by band
  const auto c = diag::profile_catch_up(field, waves.bands, o);
  REQUIRE(std::isfinite(c.r_cr));
  // Closed form: r~_cr = 0.684 at the cut 0.15. The front band lags the front by up to one band
  // (0.01), during which the crest is up to 0.01 shorter: that can put the caught-up test up to
  // (0.01 + A/A0 L0) / dV t~ earlier, r~ 0.634 (WornCrest with L0 - 0.01); the persistence of 3
  // samples can put it up to 0.015 later.
  const double exact = crest.r_cr(0.15);
  CHECK(exact == Approx(0.6838).margin(1e-4));
  CHECK(c.r_cr >= 0.634 - 1e-9);
  CHECK(c.r_cr <= exact + 0.015 + 1e-9);
  REQUIRE(c.caught_fraction_after);
  CHECK(*c.caught_fraction_after == Approx(1.0));  // the crest never grows back
  // The excess is at most the triangle's A/(P_p + A) (the front band lags the front); where the
  // plateau's stretch (40-90 % of the way back, bands from r~ 0.005) lies clear of the triangle,
  // the plateau is P_p itself. Early profiles, whose decline reaches into that stretch, are not
  // judged: none is caught before the closed form allows.
  REQUIRE(c.samples.size() > 100);
  for (const auto& s : c.samples) {
    const double A = crest.A0 * crest.length(s.t) / crest.L0;
    CHECK(s.excess <= A / (crest.P_p + A) + 1e-12);
    if (0.4 * (s.r_crest - 0.005) > crest.length(s.t) + 0.02)
      CHECK(s.P_plateau_Pa == Approx(crest.P_p).epsilon(1e-12));
    if (s.caught_up) CHECK(s.r_front >= 0.634 - 1e-9);
  }
  // With the default 3-band smoothing the crest is lower, so the catch-up comes earlier, by less
  // than the smoothing's reach of one band on each side (0.02 of crest length: 0.1 t~, 0.05 r~).
  const auto smoothed = diag::profile_catch_up(field, waves.bands);
  REQUIRE(std::isfinite(smoothed.r_cr));
  CHECK(smoothed.r_cr <= c.r_cr + 1e-9);
  CHECK(smoothed.r_cr >= c.r_cr - 0.05 - 1e-9);
}

TEST_CASE("profile catch-up: a crest that keeps its height is never caught", "[diag][catch_up]") {
  WornCrest crest;
  crest.dV = 0.0;  // the TEW_t runs at the BW's speed
  const auto field = planted(crest, 2.1);
  const auto waves = diag::track_waves(field);
  const auto c = diag::profile_catch_up(field, waves.bands);
  CHECK(std::isinf(c.r_cr));
  CHECK_FALSE(c.t_cr);
  CHECK_FALSE(c.caught_fraction_after);
  // Every judged profile: the fronts short of the outer surface's 2 bands, with a flat plateau
  // (the decline may reach a tenth of the crest into its stretch); the excess is the triangle's
  // 2/3, less the front band's lag (0.01 of 0.15), the 3-band smoothing and that tenth.
  REQUIRE(c.samples.size() > 100);
  for (const auto& s : c.samples) {
    CHECK(s.r_front <= 0.98 + 1e-9);
    CHECK(s.excess > 0.5);
    CHECK(s.excess < 2.0 / 3.0 + 1e-12);
  }
  // Judged out to the outer surface's guard: "never caught" decides.
  REQUIRE(c.reach);
  CHECK(*c.reach == Approx(0.975).margin(0.006));
  CHECK(c.decided);
  CHECK(c.inverted == 0);
  // A record that ends with the front at r~ 0.6: the same crest, never caught, decides nothing
  // about the outer part of the ring, unless the reach asked for is that short.
  const auto early = planted(crest, 1.2);
  const auto early_bands = diag::track_waves(early).bands;
  const auto short_record = diag::profile_catch_up(early, early_bands);
  CHECK(std::isinf(short_record.r_cr));
  REQUIRE(short_record.reach);
  CHECK(*short_record.reach <= 0.6 + 1e-9);
  // Judged to near the record's end; the last bands' histories end before their peaks, so the
  // fronts behind them are not judged.
  CHECK(*short_record.reach >= 0.5);
  CHECK_FALSE(short_record.decided);
  diag::ProfileCatchUpOptions near;
  near.min_reach = 0.5;
  CHECK(diag::profile_catch_up(early, early_bands, near).decided);
  // The caught-up cut is the band histories' one: at 0.9 even this crest counts as caught.
  diag::WaveTrackingOptions loose;
  loose.distinct_peak_fraction = 0.9;
  CHECK(std::isfinite(diag::analyze_field(field, loose).catch_up.r_cr));
  CHECK(std::isinf(diag::analyze_field(field).catch_up.r_cr));
}

TEST_CASE("profile catch-up: a short flat stretch followed by distinct crests is not the catch-up",
          "[diag][catch_up]") {
  // The kept crest of the previous case, flattened for t~ in [0.8, 0.9) (11 samples, the front at
  // r~ 0.40-0.45), distinct again for the 1.1 t~ after: the share caught up from the blip on is
  // about 11 of 120 judged samples, below one half.
  const WornCrest kept{1e6, 2e6, 0.15, 0.0};
  const auto field = planted(
      [&](double r, double t) {
        const double p = kept(r, t);
        return t >= 0.8 - 1e-9 && t < 0.9 - 1e-9 && p > 0.0 ? kept.P_p : p;
      },
      2.1);
  const auto waves = diag::track_waves(field);
  const auto c = diag::profile_catch_up(field, waves.bands);
  CHECK(std::isinf(c.r_cr));
  REQUIRE(std::count_if(c.samples.begin(), c.samples.end(), [](const auto& s) { return s.caught_up; }) >= 3);
  diag::ProfileCatchUpOptions any;
  any.min_caught_after = 0.01;  // any run of 3 counts: the blip
  const auto blip = diag::profile_catch_up(field, waves.bands, any);
  REQUIRE(std::isfinite(blip.r_cr));
  // The front at the blip's start is r~ 0.40; the bands just behind it lose their arrival peak to
  // the blip (their history peaks after it), so the front band can lag by a band more: 0.38-0.40.
  CHECK(blip.r_cr == Approx(0.39).margin(0.011));
  CHECK(*blip.caught_fraction_after < 0.2);
}

TEST_CASE("profile catch-up: a wave that weakens as it spreads is caught in space, not in time",
          "[diag][catch_up]") {
  // A flat step behind the front whose level falls with time (the wave spreads and compacts the
  // ring): every profile is a jump onto a plateau, caught up from the first judged sample, while
  // each band's history rises to the level at its arrival and then falls, a distinct peak.
  const auto field =
      planted([](double r, double t) { return r > V_BW * t ? 0.0 : 1e7 * std::exp(-t / 0.8); }, 2.1);
  const auto waves = diag::track_waves(field);
  const auto c = diag::profile_catch_up(field, waves.bands);
  REQUIRE(std::isfinite(c.r_cr));
  // The first judged front: 6 bands behind the crest, which sits in the front band.
  CHECK(c.r_cr <= 0.085 + 1e-9);
  CHECK(*c.caught_fraction_after == Approx(1.0));
  int distinct_in_time = 0, caught_in_time = 0;
  for (const auto& b : waves.bands) {
    if (!b.valid || b.r > 0.8) continue;  // bands whose histories hold a full plateau window
    distinct_in_time += !b.caught_up;
    caught_in_time += b.caught_up;
  }
  CHECK(caught_in_time == 0);
  CHECK(distinct_in_time > 50);
  CHECK(diag::analyze_field(field).catch_up.r_cr == Approx(c.r_cr));  // a run's analysis carries it
}

TEST_CASE("profile catch-up: a profile that rises inward has no crest to wear down: not judged",
          "[diag][catch_up]") {
  // Behind the front a low shelf 5 bands deep, and twice its level further in (a stronger wave
  // behind the front, not yet arrived): the crest at the front stands below the plateau. Counted
  // as caught up, every such profile would put the catch-up at the first judged front. (Profiles
  // whose plateau stretch straddles the shelf's edge are not flat: not judged either. From t~
  // 1.94 on the outermost bands' histories end before their peak, so their arrivals are not
  // resolved: the front band would stay at r~ 0.945 while the shelf moves on; such profiles,
  // whose front cannot be placed, are not judged.)
  const auto field = planted(
      [](double r, double t) {
        const double front = V_BW * t;
        return r > front ? 0.0 : r > front - 0.05 ? 1e6 : 2e6;
      },
      2.1);
  diag::ProfileCatchUpOptions o;
  o.smoothing_bands = 1;
  const auto c = diag::profile_catch_up(field, diag::track_waves(field).bands, o);
  CHECK(std::isinf(c.r_cr));
  CHECK(c.samples.empty());
  CHECK(c.inverted > 150);  // every front from r~ 0.13 (a plateau stretch clear of the shelf) to 0.945
  CHECK_FALSE(c.reach);
  CHECK_FALSE(c.decided);
  // A profile that rises inward by less than the cut (plateau 1.1 x the shelf: excess -0.1) is the
  // jump onto a plateau within the cut: judged, and caught up.
  const auto mild = planted(
      [](double r, double t) {
        const double front = V_BW * t;
        return r > front ? 0.0 : r > front - 0.05 ? 1e6 : 1.1e6;
      },
      2.1);
  const auto m = diag::profile_catch_up(mild, diag::track_waves(mild).bands, o);
  CHECK(m.inverted == 0);
  REQUIRE(m.samples.size() > 100);
  for (const auto& s : m.samples) CHECK(s.caught_up);
  CHECK(std::isfinite(m.r_cr));
}

TEST_CASE("profile catch-up: the caught-up run is one of consecutive field samples", "[diag][catch_up]") {
  // The worn crest of the first case, with every odd sample from t~ 1 on made unjudgeable (the
  // inner part of the plateau a ramp from half its level, below the band peaks, so the arrivals
  // stay): the caught-up profiles, from r~ 0.68 on, are every other sample, so no 3 follow each
  // other and the TEW_t is never found to catch the BW; with a persistence of 1 it is, where the
  // closed form says.
  const WornCrest crest;
  const auto field = planted(
      [&](double r, double t) {
        const long k = std::lround(t / dt);
        const double p = crest(r, t), inner = V_BW * t - 0.2;
        return t >= 1.0 - 1e-9 && k % 2 == 1 && p > 0.0 && r < inner ? crest.P_p * (0.5 + 0.5 * r / inner)
                                                                     : p;
      },
      2.1);
  const auto bands = diag::track_waves(field).bands;
  diag::ProfileCatchUpOptions o;
  o.smoothing_bands = 1;
  const auto c = diag::profile_catch_up(field, bands, o);
  CHECK(c.inverted == 0);
  REQUIRE(std::count_if(c.samples.begin(), c.samples.end(), [](const auto& s) { return s.caught_up; }) >= 20);
  for (std::size_t k = 1; k < c.samples.size(); ++k) {
    CHECK(c.samples[k].sample > c.samples[k - 1].sample);
    if (c.samples[k].t >= 1.0) CHECK(c.samples[k].sample % 2 == 1);  // sample k holds t~ = (k + 1) dt
  }
  CHECK(std::isinf(c.r_cr));
  // Never 3 caught-up samples in a row, but the outer profiles are caught up: that decides nothing.
  CHECK_FALSE(c.decided);
  o.persistence = 1;
  const auto single = diag::profile_catch_up(field, bands, o);
  REQUIRE(std::isfinite(single.r_cr));
  CHECK(single.r_cr >= 0.634 - 1e-9);
  CHECK(single.r_cr <= crest.r_cr(0.15) + 0.015 + 1e-9);
}

TEST_CASE("profile catch-up: options out of range are refused", "[diag][catch_up]") {
  const auto field = planted(WornCrest{}, 0.5);
  const auto waves = diag::track_waves(field);
  diag::ProfileCatchUpOptions o;
  o.smoothing_bands = 2;
  CHECK_THROWS_WITH(diag::profile_catch_up(field, waves.bands, o), Catch::Contains("must be odd"));
  o = {};
  o.distinct_peak_fraction = 1.0;
  CHECK_THROWS_WITH(diag::profile_catch_up(field, waves.bands, o), Catch::Contains("(0, 1)"));
  o = {};
  o.persistence = 0;
  CHECK_THROWS_WITH(diag::profile_catch_up(field, waves.bands, o), Catch::Contains("persistence 0"));
  o = {};
  o.min_caught_after = 0.0;
  CHECK_THROWS_WITH(diag::profile_catch_up(field, waves.bands, o), Catch::Contains("share 0 must lie"));
  o = {};
  o.plateau_from = 0.9;
  o.plateau_to = 0.4;
  CHECK_THROWS_WITH(diag::profile_catch_up(field, waves.bands, o), Catch::Contains("0 <= from < to <= 1"));
  o = {};
  o.min_reach = 1.5;
  CHECK_THROWS_WITH(diag::profile_catch_up(field, waves.bands, o), Catch::Contains("reach r~ 1.5"));
  CHECK_THROWS_WITH(diag::profile_catch_up(field, std::vector<diag::BandWaveTimes>(3)),
                    Catch::Contains("3 band arrivals for 100 bands"));
}
