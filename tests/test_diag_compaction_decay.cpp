// Figs. 19-20's per-run numbers (diag/compaction_check.hpp) on model trajectories made by hand:
//  * dynamic_pressure_decay fits ln P_d,BW against ln r~ and against r~ over 0.1 <= r~ <= 0.9: an
//    exact power law gives its exponent and R^2 = 1 for the power law (and below 1 for the
//    exponential), an exact exponential the reverse; P_d,BW at mid-ring is the first sample at or
//    beyond r~ = 0.5, and rho_p phi_comp u^2, from the sample's own u and V_BW, is P_d,BW (phi_comp -
//    phi0) / phi_comp (Eq. 22) on samples that obey it;
//  * crossing_time interpolates a trajectory linearly between its points.
// Tolerances: the fits are exact up to rounding in sums over a few hundred points (1e-12).
#include <blastgran/diag/compaction_check.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

using namespace blastgran;

namespace {

constexpr double R_in0_m = 0.012, R_out0_m = 0.050;

/// A model whose BW runs from r~ = 0.01 to 0.99 in 400 steps with P_d,BW = p(r~).
diag::CompactionCheck model_with(const std::function<double(double)>& p) {
  diag::CompactionCheck check;
  check.phi0 = 0.6;
  check.phi_comp = 0.8;
  for (int k = 0; k <= 400; ++k) {
    const double r = 0.01 + 0.98 * k / 400.0;
    model::BlastCompactionSample s;
    s.R_BW_m = R_in0_m + r * (R_out0_m - R_in0_m);
    s.P_d_BW_Pa = p(r);
    s.V_BW_m_s = 400.0;  // u / V_BW = (phi_comp - phi0) / phi_comp = 0.25 (Eq. 22)
    s.u_BW_m_s = 100.0;
    check.model.push_back(s);
  }
  return check;
}

}  // namespace

TEST_CASE("Fig. 20: a power-law and an exponential P_d,BW are told apart", "[diag][compaction]") {
  const model::ScaledCoordinates xy(R_in0_m, R_out0_m, 1e-5);
  const auto power =
      diag::dynamic_pressure_decay(model_with([](double r) { return 2e8 * std::pow(r, -1.5); }), xy);
  CHECK(power.exponent == Approx(-1.5).epsilon(1e-12));
  CHECK(power.power_r2 == Approx(1.0).epsilon(1e-12));
  CHECK(power.exponential_r2 < 0.99);
  // Bands 0.1 ... 0.9 of the 401 samples (spacing 0.00245): 327 of them.
  CHECK(power.samples == 327);
  // The first sample at or past 0.5: r~ = 0.01 + 0.98 * 200 / 400 = 0.5 exactly.
  CHECK(power.P_d_mid_Pa == Approx(2e8 * std::pow(0.5, -1.5)).epsilon(1e-12));
  CHECK(power.P_d_momentum_mid_Pa == Approx(power.P_d_mid_Pa * 0.2 / 0.8).epsilon(1e-12));

  const auto exponential =
      diag::dynamic_pressure_decay(model_with([](double r) { return 1e9 * std::exp(-3.0 * r); }), xy);
  CHECK(exponential.exponential_r2 == Approx(1.0).epsilon(1e-12));
  CHECK(exponential.power_r2 < exponential.exponential_r2);
  CHECK(exponential.exponent < 0.0);

  // Too few samples in the window: no fit, no numbers made up.
  diag::CompactionCheck short_model;
  short_model.phi0 = 0.6;
  short_model.phi_comp = 0.8;
  const auto none = diag::dynamic_pressure_decay(short_model, xy);
  CHECK(none.samples == 0);
  CHECK(std::isnan(none.exponent));
  CHECK(std::isnan(none.P_d_mid_Pa));
}

TEST_CASE("the BW's mid-ring crossing: linear between the trajectory's points", "[diag][compaction]") {
  diag::Trajectory path;
  path.t = {1.0, 2.0, 4.0};
  path.r = {0.2, 0.4, 0.8};
  CHECK(*diag::crossing_time(path, 0.5) == Approx(2.5).epsilon(1e-15));  // a quarter of the way to 0.8
  CHECK(*diag::crossing_time(path, 0.1) == 1.0);                         // before the first point: its time
  CHECK_FALSE(diag::crossing_time(path, 0.9));                           // never reached
}
