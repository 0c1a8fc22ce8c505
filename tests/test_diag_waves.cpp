// Space-time field, wave tracking and profile diagnostics on planted synthetic wave systems
// with known arrival lines, speeds, peak-decay laws and front widths.
#include <blastgran/core/rng.hpp>
#include <blastgran/diag/fits.hpp>
#include <blastgran/diag/profiles.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/wave_tracking.hpp>
#include <blastgran/model/scaling.hpp>
#include <blastgran/model/wave_timing.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace diag = blastgran::diag;
namespace model = blastgran::model;

namespace {

/// A planted wave system in scaled coordinates: a BW from (t_DW, 0) at V_BW, a TEW_t from
/// (t_REWh, r_REWh) at V_TEW, an RW from (t_BW,out, 1) inward at V_RW, an inner surface moving
/// at V_in after t_DW. Pressure histories: a 0.04-wide rise to the peak A(r) at the BW (held for
/// 0.05), a linear decline to the plateau 0.4 A(r) ending at the TEW_t, release by the RW over
/// 0.02. Where the TEW_t trails the BW by less than 0.12 the history is a plain step to the
/// plateau (caught up). Bands inside the inner surface are empty (NaN).
struct PlantedWaves {
  model::ConstantVelocityWaves w;
  double V_in = 0.05;
  double r_die = -1.0;         // the RW releases only bands with r >= r_die
  double noise = 0.0;          // Gaussian noise, as a fraction of A(r)
  double plateau_slope = 0.0;  // d(shape)/dt~ of a distinct history after its TEW_t (a slow decline)
  double dt = 0.01;
  double t_end = 6.0;
  int bands = 50;
  std::uint64_t seed = 1;

  double decay_exponent = -1.5;
  double amplitude(double r) const { return 1e8 * std::pow(1.0 + r / 0.3, decay_exponent); }  // Pa
  static double dynamic_amplitude(double r) { return 4e6 * std::pow(1.0 + r / 0.3, -0.8); }   // Pa
  double r_inner(double t) const { return t > w.t_DW_in ? V_in * (t - w.t_DW_in) : 0.0; }
  bool distinct(double r) const { return w.t_TEW_t(r) - w.t_BW(r) > 0.12; }

  double pressure_shape(double r, double t) const {  // in units of A(r)
    const double tb = w.t_BW(r), tt = w.t_TEW_t(r), tr = w.t_RW(r), plateau = 0.4;
    const double top = distinct(r) ? 1.0 : plateau;
    if (t < tb - 0.02) return 0.0;
    if (t < tb + 0.02) return top * (t - (tb - 0.02)) / 0.04;
    double v = plateau;
    if (distinct(r)) {
      const double hold_end = tb + 0.07;
      v = t < hold_end ? 1.0
          : t < tt     ? 1.0 + (plateau - 1.0) * (t - hold_end) / (tt - hold_end)
                       : plateau - plateau_slope * (t - tt);
    }
    if (r >= r_die) {
      if (t >= tr + 0.01) return 0.0;
      if (t > tr - 0.01) v *= (tr + 0.01 - t) / 0.02;
    }
    return v;
  }

  diag::SpaceTimeField field() const {
    const auto xy = model::ScaledCoordinates::from_geometry(0.048, 0.150);
    std::vector<double> r;
    for (int k = 0; k < bands; ++k) r.push_back((k + 0.5) / bands);
    diag::SpaceTimeField f(xy, r);
    blastgran::Rng rng(seed);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int it = 0; it * dt <= t_end; ++it) {
      const double t = it * dt;
      std::vector<double> P(bands), Pd(bands), u(bands, 0.0), phi(bands, 0.6);
      for (int k = 0; k < bands; ++k) {
        if (r[k] < r_inner(t)) {
          P[k] = Pd[k] = u[k] = phi[k] = nan;
          continue;
        }
        const double shape = pressure_shape(r[k], t);
        P[k] = amplitude(r[k]) * (shape + noise * rng.normal());
        Pd[k] = dynamic_amplitude(r[k]) * (shape + noise * rng.normal());
      }
      f.append_scaled(t, P, Pd, u, phi, r_inner(t), 1.0, 2e9);
    }
    return f;
  }
};

PlantedWaves catching_up() {
  PlantedWaves p;
  p.w.t_DW_in = 0.5;
  p.w.V_BW = 0.5;  // t_BW,out = 2.5
  p.w.t_REWh_in = 0.9;
  p.w.r_in_REWh = 0.02;  // = V_in (t_REWh - t_DW)
  p.w.V_TEW_t = 0.8;     // catches the BW at r~ = 0.5
  p.w.V_RW = 0.6;
  return p;
}

/// Where the planted RW line meets the planted inner surface.
double planted_t_SSW(const PlantedWaves& p) {
  // 1 - V_RW (t - t_BW,out) = V_in (t - t_DW)
  return (1.0 + p.w.V_RW * p.w.t_BW_out() + p.V_in * p.w.t_DW_in) / (p.w.V_RW + p.V_in);
}

}  // namespace

TEST_CASE("wave tracking recovers a planted wave system to sampling accuracy without noise",
          "[diag][waves]") {
  const auto planted = catching_up();
  REQUIRE(planted.w.r_cr() == Approx(0.5).epsilon(1e-12));
  const auto tracked = diag::track_waves(planted.field());
  // Without noise the errors are sampling (dt = 0.01), the 0.02-wide RW release, whose 10 %
  // crossing lags the RW line by <= 0.008, and the outermost bands, where the reflected RW
  // clips the BW peak (as in the real ring): tolerances of half a sample or less.
  REQUIRE(tracked.t_DW_in);
  CHECK(*tracked.t_DW_in == Approx(0.5).margin(1e-9));  // inner bands: linear interpolation is exact
  CHECK(*tracked.t_BW_out == Approx(2.5).margin(0.002));
  CHECK(*tracked.V_BW == Approx(0.5).epsilon(0.001));
  CHECK(*tracked.V_BW_fit == Approx(0.5).epsilon(0.001));
  REQUIRE(tracked.V_TEW_t);
  CHECK(*tracked.V_TEW_t == Approx(0.8).epsilon(0.005));
  REQUIRE(tracked.t_REW_h_in);
  CHECK(*tracked.t_REW_h_in == Approx(0.9).margin(0.01));
  CHECK(*tracked.r_in_REW_h == Approx(0.02).margin(0.001));
  CHECK(tracked.r_cr == Approx(0.5).margin(0.01));
  REQUIRE(tracked.rw_reaches_inner_surface);
  CHECK_FALSE(tracked.r_RW_died);
  CHECK_FALSE(tracked.BW_record_ended);
  CHECK_FALSE(tracked.RW_record_ended);
  CHECK(*tracked.t_SSW_in == Approx(planted_t_SSW(planted)).margin(0.01));
  CHECK(*tracked.V_RW == Approx(0.6).epsilon(0.01));
  CHECK(*tracked.V_RW_fit == Approx(0.6).epsilon(0.005));

  // Per-band durations agree with the corrected Eqs. 15-16 of the constant-velocity model.
  int checked = 0;
  for (const auto& band : tracked.bands) {
    if (!band.valid || band.r < 0.05 || band.r > 0.95 || std::abs(band.r - 0.5) < 0.1) continue;
    const auto expected = planted.w.durations(band.r);
    const auto measured = diag::history_characteristics(band).durations;
    INFO("r~ = " << band.r);
    // Bands the inner surface sweeps past before the RW arrives (r~ < r~_SSW,in) have no RW.
    const bool released = band.r > planted.r_inner(planted.w.t_RW(band.r) + 0.05);
    if (std::abs(band.r - planted.r_inner(planted.w.t_RW(band.r))) > 0.02)
      CHECK(released == static_cast<bool>(band.t_RW));
    if (planted.distinct(band.r)) {
      REQUIRE(measured.dt_I);
      CHECK(*measured.dt_I == Approx(*expected.dt_I).margin(0.01));
      if (released) CHECK(*measured.dt_II == Approx(*expected.dt_II).margin(0.015));
      CHECK(*band.P_plateau_Pa == Approx(0.4 * planted.amplitude(band.r)).epsilon(1e-9));
      ++checked;
    } else if (band.r > 0.5) {
      CHECK(*measured.dt_I == 0.0);
      CHECK(*measured.dt_II == Approx(*expected.dt_II).margin(0.015));
      ++checked;
    }
  }
  CHECK(checked > 30);
}

TEST_CASE("the plateau and the tracked waves do not depend on the record length", "[diag][waves]") {
  // A slowly declining plateau (-0.1 A(r) per t~ after the TEW_t, the "second gradual decreasing
  // phase" of Fig. 16a), recorded to t~ = 3 (the RW has released only the bands r~ > 0.7) and to
  // t~ = 6. A band whose kink lies more than one plateau window before the end of the short
  // record has all it needs in both records, so its TEW_t kink and <P_TEW_t> must agree to
  // rounding, and so must the quantities built from them. (A median over "the rest of the
  // record" gave a plateau that fell with the record length.)
  const diag::WaveTrackingOptions defaults;
  const double short_end = 3.0, W = defaults.plateau_window;
  for (double noise : {0.0, 0.03}) {
    INFO("noise " << noise);
    auto planted = catching_up();
    planted.plateau_slope = 0.1;
    planted.noise = noise;
    auto longer = planted;
    planted.t_end = short_end;
    longer.t_end = 6.0;
    const auto a = diag::track_waves(planted.field()), b = diag::track_waves(longer.field());
    REQUIRE(a.bands.size() == b.bands.size());
    int compared = 0;
    for (std::size_t k = 0; k < a.bands.size(); ++k) {
      const auto &x = a.bands[k], &y = b.bands[k];
      if (!y.valid || !y.t_TEW_t || y.caught_up || *y.t_TEW_t + W > short_end - 0.03) continue;
      INFO("r~ = " << y.r);
      REQUIRE(x.t_TEW_t);
      CHECK(*x.t_TEW_t == Approx(*y.t_TEW_t).margin(1e-12));
      CHECK(*x.P_plateau_Pa == Approx(*y.P_plateau_Pa).epsilon(1e-12));
      // (The innermost bands empty before their window ends: a shorter window, by the physics.)
      if (noise == 0.0 && planted.r_inner(*y.t_TEW_t + W) < y.r - 0.01) {
        // The median of the linear plateau over the window after the kink is its value half a
        // window in: 0.4 A - 0.1 A W/2 (to half a sample, 0.005 x 0.1 A, and the kink's own offset:
        // the decline line meets that level 0.05 A / (0.6 A / 0.23) = 0.02 t~ late, 2e-3 A).
        const double expected = (0.4 - 0.1 * W / 2) * planted.amplitude(y.r);
        CHECK(*y.P_plateau_Pa == Approx(expected).epsilon(0.01));
      }
      ++compared;
    }
    CHECK(compared >= 10);  // the distinct bands r~ < 0.5 (kinks at t~ <= 1.5)
    REQUIRE(a.V_TEW_t);
    REQUIRE(b.V_TEW_t);
    CHECK(*a.V_TEW_t == Approx(*b.V_TEW_t).epsilon(1e-12));
    CHECK(*a.t_DW_in == Approx(*b.t_DW_in).epsilon(1e-12));
    CHECK(*a.t_BW_out == Approx(*b.t_BW_out).epsilon(1e-12));
    REQUIRE(a.t_REW_h_in);
    CHECK(*a.t_REW_h_in == Approx(*b.t_REW_h_in).epsilon(1e-12));
    // r~_cr compares the TEW_t line with the caught-up bands' BW arrivals, whose half-maximum
    // level follows the band's highest (noise) sample: with noise, a longer record may move one
    // arrival by a fraction of a sample (0.005 t~ x V~_BW 0.5 = 0.0025 in r~).
    CHECK(a.r_cr == Approx(b.r_cr).margin(noise > 0.0 ? 0.003 : 1e-12));
    CHECK(b.r_cr == Approx(0.5).margin(noise > 0.0 ? 0.04 : 0.015));  // and they are right
  }
}

TEST_CASE("wave tracking is robust to grain-scale noise", "[diag][waves]") {
  // 3 % Gaussian noise on every sample of every band (about the scatter of a 2 d_p band average
  // in the paper's R-t diagrams). Tolerances from a 100-seed Monte Carlo of this very set-up
  // (mean +- sd of the error; max over the 100 seeds): V_BW -0.01 +- 0.06 % (max 0.2 %);
  // V_TEW_t +1.2 +- 2.1 % (max 7.2 %: the kinks sit on a shallow decline, ~0.01 t~ scatter each,
  // 16 kinks over 0.3 in r~); r~_cr -0.005 +- 0.010 (max 0.026); t~_REWh,in +0.006 +- 0.013
  // (max 0.046). We allow about 3.5 sd plus the bias.
  for (std::uint64_t seed : {11u, 12u, 13u}) {
    INFO("seed " << seed);
    auto planted = catching_up();
    planted.noise = 0.03;
    planted.seed = seed;
    const auto tracked = diag::track_waves(planted.field());
    REQUIRE(tracked.V_BW);
    CHECK(*tracked.V_BW == Approx(0.5).epsilon(0.003));
    CHECK(*tracked.V_BW_fit == Approx(0.5).epsilon(0.003));
    CHECK(*tracked.t_DW_in == Approx(0.5).margin(0.01));
    CHECK(*tracked.t_BW_out == Approx(2.5).margin(0.01));
    REQUIRE(tracked.V_TEW_t);
    CHECK(*tracked.V_TEW_t == Approx(0.8).epsilon(0.085));
    CHECK(*tracked.t_REW_h_in == Approx(0.9).margin(0.05));
    CHECK(tracked.r_cr == Approx(0.5).margin(0.04));
    REQUIRE(tracked.rw_reaches_inner_surface);
    CHECK(*tracked.V_RW == Approx(0.6).epsilon(0.03));
    CHECK(*tracked.t_SSW_in == Approx(planted_t_SSW(planted)).margin(0.03));
  }
}

TEST_CASE("a rarefaction wave that dies inside the ring is reported as such", "[diag][waves]") {
  auto planted = catching_up();
  planted.r_die = 0.4;
  planted.noise = 0.03;
  const auto tracked = diag::track_waves(planted.field());
  CHECK_FALSE(tracked.rw_reaches_inner_surface);
  CHECK_FALSE(tracked.V_RW);
  CHECK_FALSE(tracked.t_SSW_in);
  REQUIRE(tracked.r_RW_died);
  CHECK(*tracked.r_RW_died == Approx(0.41).margin(0.021));  // innermost released band centre
  REQUIRE(tracked.V_RW_fit);
  CHECK(*tracked.V_RW_fit == Approx(0.6).epsilon(0.03));  // the part it did travel
  // It died well before the record's end: settled, not "record ended" (a sweep counts it apart).
  CHECK_FALSE(tracked.BW_record_ended);
  CHECK_FALSE(tracked.RW_record_ended);
  const std::string json = diag::summary_json(tracked);
  CHECK(json.find("\"V_RW\": null") != std::string::npos);
  CHECK(json.find("\"t_SSW_in\": null") != std::string::npos);
  CHECK(json.find("\"RW_reaches_inner_surface\": false") != std::string::npos);
  CHECK(json.find("\"V_BW\": 0.") != std::string::npos);
}

TEST_CASE("a record that ends before the BW reaches the outer surface", "[diag][waves]") {
  // BW at r~ = 0.5 when the record ends; the bands beyond hold only noise (3 % of A(r)).
  auto planted = catching_up();
  planted.noise = 0.03;
  planted.t_end = 1.5;
  const auto tracked = diag::track_waves(planted.field());
  CHECK_FALSE(tracked.t_BW_out);
  CHECK_FALSE(tracked.V_BW);
  CHECK(*tracked.t_DW_in == Approx(0.5).margin(0.01));
  CHECK(*tracked.V_BW_fit == Approx(0.5).epsilon(0.003));  // the noise-only bands were rejected
  CHECK(tracked.BW.r.back() < 0.52);
  CHECK_FALSE(tracked.rw_reaches_inner_surface);
  CHECK(tracked.BW_record_ended);  // the BW line reaches r~ = 1 at t~ = 2.5, after the end
  CHECK(tracked.RW_record_ended);
  CHECK(diag::summary_json(tracked).find("\"BW_record_ended\": true") != std::string::npos);
}

TEST_CASE("a record that ends while the RW is on its way in", "[diag][waves]") {
  // t~_BW,out = 2.5, the RW (V~ 0.6) at r~ = 0.7 when the record ends at t~ = 3: the BW is
  // settled, the RW's return is not (a sweep counts V_RW and t_SSW_in as record-ended).
  auto planted = catching_up();
  planted.noise = 0.03;
  planted.t_end = 3.0;
  const auto tracked = diag::track_waves(planted.field());
  REQUIRE(tracked.t_BW_out);
  CHECK_FALSE(tracked.BW_record_ended);
  CHECK_FALSE(tracked.t_SSW_in);
  CHECK(tracked.RW_record_ended);
}

TEST_CASE("a TEW_t slower than needed never catches the BW: r_cr is infinite", "[diag][waves]") {
  auto planted = catching_up();
  planted.w.V_TEW_t = 0.55;  // planted lines meet at r~ = 4.5
  planted.w.t_REWh_in = 1.4;
  planted.w.r_in_REWh = planted.r_inner(1.4);
  planted.w.V_RW = 1.0;  // meets the TEW_t at r~_RW = 0.77
  planted.noise = 0.03;
  REQUIRE(planted.w.catch_up_extrapolated() == Approx(4.5).epsilon(1e-12));
  const auto tracked = diag::track_waves(planted.field());
  CHECK(std::isinf(tracked.r_cr));
  CHECK(tracked.r_cr_extrapolated > 1.0);
  CHECK(*tracked.V_TEW_t == Approx(0.55).epsilon(0.085));
  CHECK(diag::summary_json(tracked).find("\"r_cr\": null") != std::string::npos);
  // Beyond r~_RW the RW cuts the decline: single-peak histories (Dt_III, Eq. 17).
  const double r_rw = planted.w.r_RW();
  REQUIRE(r_rw < 0.9);
  int single = 0;
  for (const auto& band : tracked.bands) {
    if (band.r < r_rw + 0.1 || band.r > 0.95) continue;
    const auto c = diag::history_characteristics(band);
    INFO("r~ = " << band.r);
    REQUIRE(c.durations.dt_III);
    CHECK(*c.durations.dt_III == Approx(*planted.w.durations(band.r).dt_III).margin(0.02));
    ++single;
  }
  CHECK(single >= 3);
}

TEST_CASE("space-time field CSV round trip is exact, NaN included", "[diag][field]") {
  auto planted = catching_up();
  planted.noise = 0.03;
  planted.t_end = 1.0;
  const auto field = planted.field();
  const std::string path = "test_diag_waves_field.csv";
  diag::write_field_csv(field, path);
  const auto back = diag::read_field_csv(path);
  std::remove(path.c_str());
  REQUIRE(back.bands() == field.bands());
  REQUIRE(back.samples() == field.samples());
  CHECK(back.coordinates.tau_s == field.coordinates.tau_s);
  CHECK(back.coordinates.R_in0_m == field.coordinates.R_in0_m);
  CHECK(back.t == field.t);
  CHECK(back.r == field.r);
  CHECK(back.r_inner == field.r_inner);
  int nans = 0;
  for (std::size_t k = 0; k < field.pressure_Pa.size(); ++k) {
    if (std::isnan(field.pressure_Pa[k])) {
      ++nans;
      CHECK(std::isnan(back.pressure_Pa[k]));
    } else {
      CHECK(back.pressure_Pa[k] == field.pressure_Pa[k]);
      CHECK(back.dynamic_pressure_Pa[k] == field.dynamic_pressure_Pa[k]);
    }
  }
  CHECK(nans > 0);
  CHECK_THROWS_AS(diag::read_field_csv("does-not-exist.csv"), blastgran::InputError);
}

TEST_CASE("fixed-interval sampling and SI appends into scaled coordinates", "[diag][field]") {
  diag::SamplingClock clock(1e-7);
  int due = 0;
  for (int step = 0; step < 1000; ++step) due += clock.due(step * 3e-9);  // 3 ns steps over 3 us
  CHECK(due == 30);
  const auto xy = model::ScaledCoordinates::from_geometry(0.012, 0.050);
  const diag::RadialBands bands(0.012, 0.0019, 20);
  diag::SpaceTimeField field(xy, bands);
  CHECK(field.r.front() == Approx(0.025).epsilon(1e-12));
  diag::BandAverages a;
  for (std::size_t k = 0; k < 20; ++k) {
    a.radius_m.push_back(bands.centre(k));
    a.pressure_Pa.push_back(1e6);
    a.dynamic_pressure_Pa.push_back(1e5);
    a.radial_velocity_m_s.push_back(10.0);
    a.volume_fraction.push_back(0.8);
  }
  field.append(xy.tau_s * 1.7, a, 0.0138, 0.050);
  CHECK(field.t.back() == Approx(1.7).epsilon(1e-14));
  CHECK(field.r_inner.back() == Approx(0.0018 / 0.038).epsilon(1e-12));
  CHECK_THROWS_AS(field.append(xy.tau_s * 1.0, a, 0.0138, 0.050),
                  blastgran::InputError);  // not after the last
}

TEST_CASE("peak decay recovers a planted power law; dynamic peaks too", "[diag][profiles]") {
  auto planted = catching_up();
  planted.w.V_TEW_t = 0.55;  // distinct peak A(r) in every band
  planted.w.V_RW = 0.3;
  const auto decay = diag::peak_decay(planted.field());
  std::vector<double> x, P, Pd;
  for (std::size_t k = 0; k < decay.r.size(); ++k) {
    INFO("r~ = " << decay.r[k]);
    // The planted peak is held flat for 5 samples: the smoothed maximum is exact.
    CHECK(decay.P_peak_Pa[k] == Approx(planted.amplitude(decay.r[k])).epsilon(1e-12));
    x.push_back(1.0 + decay.r[k] / 0.3);
    P.push_back(decay.P_peak_Pa[k]);
    Pd.push_back(decay.P_d_peak_Pa[k]);
  }
  CHECK(diag::fit_power_law(x, P).exponent == Approx(-1.5).epsilon(1e-10));
  CHECK(diag::fit_power_law(x, Pd).exponent == Approx(-0.8).epsilon(1e-10));
  CHECK(diag::fit_power_law(x, P).prefactor == Approx(1e8).epsilon(1e-10));

  // With 3 % noise, the 3-sample average leaves a noise of 1.7 %; the maximum over the 5-sample
  // flat top sits ~2 sigma high, the same factor in every band: the exponent stays within 2 %.
  planted.noise = 0.03;
  const auto noisy = diag::peak_decay(planted.field());
  CHECK(diag::fit_power_law(x, noisy.P_peak_Pa).exponent == Approx(-1.5).epsilon(0.02));
  CHECK(diag::fit_power_law(x, noisy.P_d_peak_Pa).exponent == Approx(-0.8).epsilon(0.04));
}

TEST_CASE("front width of known profiles", "[diag][profiles]") {
  std::vector<double> r, ramp, smooth;
  const double w = 0.08, front = 0.6, delta = 0.02;
  for (int k = 0; k <= 400; ++k) {
    const double x = k / 400.0;
    r.push_back(x);
    // Peak 3e8 at r = 0.3, then a plateau and a linear leading edge of width w ending at `front`.
    const double edge = std::clamp((front - x) / w, 0.0, 1.0);
    ramp.push_back(x <= 0.3 ? 1e8 + 2e8 * x / 0.3 : 2e8 * edge);
    smooth.push_back(1e8 * 0.5 * (1.0 - std::tanh((x - front) / delta)));
  }
  // Linear ramp: 10 %-90 % of the maximum (3e8) on the leading edge. The edge runs from 2e8 to 0
  // over w, so levels 0.9 x 3e8 lie above it: use levels relative to the edge's own top.
  const auto lin = diag::front_width(r, ramp, 0.1 * 2.0 / 3.0, 0.9 * 2.0 / 3.0);
  REQUIRE(lin.valid());
  CHECK(lin.width() == Approx(0.8 * w).epsilon(1e-9));  // linear interpolation is exact on a ramp
  CHECK(lin.centre() == Approx(front - 0.5 * w).epsilon(1e-9));
  // tanh front: 10-90 width 2 atanh(0.8) delta; grid spacing 0.0025 = delta/8 -> 0.5 % error.
  const auto th = diag::front_width(r, smooth);
  CHECK(th.width() == Approx(2.0 * std::atanh(0.8) * delta).epsilon(0.005));
  CHECK(th.centre() == Approx(front).margin(1e-3));
}

TEST_CASE("front width history of a planted BW with a known leading edge", "[diag][profiles]") {
  // The planted BW rises linearly over 0.04 t~ in time; at V_BW = 0.5 that is a linear edge
  // 0.02 wide in r~, so its 10 %-90 % width is 0.016. Constant amplitude; 0.002-wide bands put
  // at most one band (0.002) of interpolation error at each end of the edge: 5 %.
  auto planted = catching_up();
  planted.decay_exponent = 0.0;
  planted.bands = 500;
  planted.t_end = 1.2;
  const auto history = diag::front_width_history(planted.field());
  int checked = 0;
  for (const auto& s : history) {
    if (s.r_centre < 0.05 || s.r_centre > 0.3) continue;  // the inner edge and the catch-up region
    INFO("t~ = " << s.t);
    CHECK(s.width == Approx(0.016).epsilon(0.05));
    CHECK(s.r_centre == Approx(planted.w.V_BW * (s.t - planted.w.t_DW_in)).margin(0.004));
    ++checked;
  }
  CHECK(checked > 30);
}

TEST_CASE("a later reloading does not move the BW arrival; a still-rising band has none", "[diag][waves]") {
  // One band sampled every 0.01 t~: a 0.04-wide rise centred on t~ = 1 to 1 GPa, a decline to
  // a 0.4 GPa plateau, then (t~ 2.9-3.0) a spike to 1.2 GPa as the band empties (NaN after 3.0).
  // The half-maximum of the first rise is crossed at t~ = 1 exactly (linear rise, the 3-sample
  // average of a linear ramp is the ramp); the spike's own half-maximum lies near t~ = 2.9.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> t, p;
  for (int k = 0; k <= 400; ++k) {
    const double tk = 0.01 * k;
    t.push_back(tk);
    double v = tk < 0.98   ? 0.0
               : tk < 1.02 ? (tk - 0.98) / 0.04
               : tk < 1.1  ? 1.0
                           : std::max(0.4, 1.0 - (tk - 1.1));
    if (tk > 2.895 && tk < 3.005) v = 1.2;
    if (tk > 3.005) v = nan;
    p.push_back(1e9 * v);
  }
  const diag::WaveTrackingOptions o;
  const auto band = diag::detail::analyse_band(0.1, t, p, o);
  REQUIRE(band.valid);
  CHECK(band.t_BW == Approx(1.0).margin(1e-9));
  CHECK(band.P_peak_Pa == Approx(1e9).epsilon(1e-12));
  REQUIRE(band.t_TEW_t);
  CHECK(*band.t_TEW_t == Approx(1.7).margin(0.02));  // the decline 1 - (t - 1.1) meets 0.4 at 1.7
  // The same band recorded only to t~ = 1.02 (the rise incomplete, peak at the last sample): no
  // BW arrival, rather than the half-maximum of a partial rise.
  const std::vector<double> t_short(t.begin(), t.begin() + 103), p_short(p.begin(), p.begin() + 103);
  CHECK_FALSE(diag::detail::analyse_band(0.1, t_short, p_short, o).valid);
  // Recorded to t~ = 1.2, the peak plateau (hold to 1.1) lies 0.1 before the end: tracked.
  const std::vector<double> t_mid(t.begin(), t.begin() + 121), p_mid(p.begin(), p.begin() + 121);
  const auto mid = diag::detail::analyse_band(0.1, t_mid, p_mid, o);
  REQUIRE(mid.valid);
  CHECK(mid.t_BW == Approx(1.0).margin(1e-9));
}

TEST_CASE("the RW is followed past a band or two without a release, not past three", "[diag][waves]") {
  // The planted system without noise; bands whose pressure stays on the 0.4 A(r) plateau after
  // the planted RW (no release there). One or two such bands in a row are skipped: the RW still
  // reaches the inner surface at the planted speed. Three in a row end it at the band outside them.
  auto planted = catching_up();
  auto unreleased = [&](std::vector<int> ks) {
    auto f = planted.field();
    for (int k : ks)
      for (std::size_t it = 0; it < f.samples(); ++it)
        if (f.t[it] > planted.w.t_RW(f.r[k]) - 0.01)
          f.pressure_Pa[it * f.bands() + k] = 0.4 * planted.amplitude(f.r[k]);
    return diag::track_waves(f);
  };
  for (const auto& ks : {std::vector<int>{30}, std::vector<int>{20, 30, 31}}) {
    const auto tracked = unreleased(ks);
    INFO("first unreleased band " << ks.front());
    REQUIRE(tracked.rw_reaches_inner_surface);
    CHECK(*tracked.V_RW == Approx(0.6).epsilon(0.03));  // as in the noise test (Eq. 37)
  }
  const auto died = unreleased({20, 21, 22});
  CHECK_FALSE(died.rw_reaches_inner_surface);
  REQUIRE(died.r_RW_died);
  CHECK(*died.r_RW_died == Approx(23.5 / 50).margin(1e-12));  // the band centre outside the three
}
