// Wave-timing model (Eqs. 6-17, corrected) and blast compaction model (Eqs. 18-28, 38-46).
#include <blastgran/model/blast_compaction.hpp>
#include <blastgran/model/scaling.hpp>
#include <blastgran/model/wave_timing.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace model = blastgran::model;

namespace {

/// Typical scaled numbers of a dense ring (orders of magnitude as in Fig. 8).
model::ConstantVelocityWaves dense_ring() {
  model::ConstantVelocityWaves w;
  w.t_DW_in = 0.53;
  w.t_REWh_in = 0.95;
  w.r_in_REWh = 0.03;
  w.V_BW = 0.12 / 0.3;  // BW crosses in 2.5 t~
  w.V_TEW_t = 0.6;
  w.V_RW = 0.5;
  return w;
}

}  // namespace

TEST_CASE("wave arrivals follow Eqs. 12-14 and meet where they should", "[model][waves]") {
  const auto w = dense_ring();
  CHECK(w.t_BW(0.0) == w.t_DW_in);
  CHECK(w.t_BW_out() == Approx(w.t_DW_in + 1.0 / w.V_BW).epsilon(1e-15));
  CHECK(w.t_RW(1.0) == Approx(w.t_BW_out()).epsilon(1e-15));
  CHECK(w.t_TEW_t(w.r_in_REWh) == w.t_REWh_in);
  // The catch-up point lies on both trajectories (independent check of the closed form).
  const double r = w.catch_up_extrapolated();
  CHECK(w.t_BW(r) == Approx(w.t_TEW_t(r)).epsilon(1e-13));
  CHECK(w.r_cr() == Approx(r).epsilon(1e-15));  // this ring: catch-up inside (r < 1)
  REQUIRE(r < 1.0);
  // r~_RW: the RW meets the TEW_t line (Eq. 6).
  CHECK(w.t_RW(w.r_RW()) == Approx(w.t_TEW_t(w.r_RW())).epsilon(1e-13));

  auto slow_tail = w;
  slow_tail.V_TEW_t = 0.9 * slow_tail.V_BW;
  CHECK(std::isinf(slow_tail.r_cr()));
  CHECK(std::isinf(slow_tail.catch_up_extrapolated()));
  auto late_catch = w;
  late_catch.V_TEW_t = 0.43;  // meets the BW line beyond the outer surface
  CHECK(late_catch.catch_up_extrapolated() > 1.0);
  CHECK(std::isinf(late_catch.r_cr()));
}

TEST_CASE("corrected durations (Eqs. 15-17) are shift-invariant and continuous", "[model][waves]") {
  const auto w = dense_ring();
  const double rcr = w.r_cr();
  // Closed forms written out as the corrected Eqs. 15-17 (not via the arrival helpers).
  const double r = 0.5 * rcr;
  const auto inner = w.durations(r);
  REQUIRE(inner.dt_I);
  REQUIRE(inner.dt_II);
  CHECK_FALSE(inner.dt_III);
  CHECK(*inner.dt_I ==
        Approx((r - w.r_in_REWh) / w.V_TEW_t - r / w.V_BW + w.t_REWh_in - w.t_DW_in).epsilon(1e-13));
  CHECK(*inner.dt_II ==
        Approx((1 - r) / w.V_RW - (r - w.r_in_REWh) / w.V_TEW_t + 1 / w.V_BW - w.t_REWh_in + w.t_DW_in)
            .epsilon(1e-13));
  const double outer_r = 0.5 * (1.0 + rcr);
  const auto outer = w.durations(outer_r);
  CHECK(*outer.dt_I == 0.0);
  CHECK(*outer.dt_II == Approx((1 - outer_r) / w.V_RW + (1 - outer_r) / w.V_BW).epsilon(1e-13));

  // Continuity at r~_cr: Dt_I -> 0 and Dt_II continuous (the printed Eq. 16 jumps by t_DW,in).
  const double eps = 1e-9;
  const auto below = w.durations(rcr - eps);
  const auto above = w.durations(rcr + eps);
  CHECK(*below.dt_I == Approx(0.0).margin(1e-8));
  CHECK(*below.dt_II == Approx(*above.dt_II).margin(1e-8));

  // Shifting the time origin must not change any duration.
  auto shifted = w;
  shifted.t_DW_in += 0.7;
  shifted.t_REWh_in += 0.7;
  for (double x : {0.1, 0.5, 0.9}) {
    const auto a = w.durations(x);
    const auto b = shifted.durations(x);
    CHECK(a.dt_I.value_or(-1) == Approx(b.dt_I.value_or(-1)).epsilon(1e-12));
    CHECK(a.dt_II.value_or(-1) == Approx(b.dt_II.value_or(-1)).epsilon(1e-12));
  }

  // Beyond r~_RW of a ring without catch-up: single peak, Dt_III -> 0 at the outer surface.
  auto thick_tail = w;
  thick_tail.V_TEW_t = 0.42;
  REQUIRE(std::isinf(thick_tail.r_cr()));
  const double rrw = thick_tail.r_RW();
  REQUIRE(rrw < 1.0);
  CHECK(thick_tail.durations(0.5 * (rrw + 1.0)).dt_III);
  CHECK(*thick_tail.durations(1.0).dt_III == Approx(0.0).margin(1e-14));
  CHECK(thick_tail.durations(0.5 * rrw).dt_I);

  // A ring so thin that the RW is back before the REW_h: single peak everywhere.
  auto thin = w;
  thin.t_REWh_in = thin.t_SSW_in() + 0.1;
  CHECK(thin.single_peak_everywhere());
  CHECK(thin.durations(0.2).dt_III);
}

TEST_CASE("threshold radii: R^I solves the scaled Eq. 7 with its own tau, R^II matches r~_cr",
          "[model][waves]") {
  const double R_in0 = 0.012, R_in_REWh = 0.0135;             // m
  const double t_DW = 1.73e-6, t_REWh = 6.2e-6;               // s
  const double V_BW = 1800.0, V_TEW = 2600.0, V_RW = 1500.0;  // m/s
  const double R1 = model::outer_radius_threshold_I(R_in0, R_in_REWh, t_DW, t_REWh, V_BW, V_RW);
  // Eq. 7 in scaled variables of the threshold system (tau from its own thickness, Eq. 5).
  const auto xy = model::ScaledCoordinates::from_geometry(R_in0, R1);
  const double lhs = xy.t_scaled(t_REWh) - xy.t_scaled(t_DW);
  const double rhs = 1.0 / xy.V_scaled(V_BW) + (R1 - R_in_REWh) / ((R1 - R_in0) * xy.V_scaled(V_RW));
  CHECK(lhs == Approx(rhs).epsilon(1e-12));
  // Eq. 8 as printed, evaluated with that same tau, gives back R^I.
  const double d = lhs, vb = xy.V_scaled(V_BW), vr = xy.V_scaled(V_RW);
  CHECK((d * vb * vr * R_in0 - vr * R_in0 - vb * R_in_REWh) / (d * vb * vr - vr - vb) ==
        Approx(R1).epsilon(1e-12));

  // R^II is where the scaled model of a ring of that outer radius has r~_cr = 1.
  const double R2 = model::outer_radius_threshold_II(R_in0, R_in_REWh, t_DW, t_REWh, V_BW, V_TEW);
  const auto xy2 = model::ScaledCoordinates::from_geometry(R_in0, R2);
  model::ConstantVelocityWaves w;
  w.t_DW_in = xy2.t_scaled(t_DW);
  w.t_REWh_in = xy2.t_scaled(t_REWh);
  w.r_in_REWh = xy2.r_scaled(R_in_REWh);
  w.V_BW = xy2.V_scaled(V_BW);
  w.V_TEW_t = xy2.V_scaled(V_TEW);
  w.V_RW = xy2.V_scaled(V_RW);
  CHECK(w.catch_up_extrapolated() == Approx(1.0).epsilon(1e-12));
  CHECK(std::isinf(model::outer_radius_threshold_II(R_in0, R_in_REWh, t_DW, t_REWh, V_BW, 0.9 * V_BW)));
}

TEST_CASE("blast compaction: initial state is the planar shock Hugoniot", "[model][compaction]") {
  const double P = 2.0e9, phi0 = 0.6, phic = 0.8, rho = 2700.0;
  const double u0 = model::initial_inner_velocity(P, phi0, phic, rho);
  const double V0 = model::initial_blast_wave_velocity(P, phi0, phic, rho);
  CHECK(u0 == Approx(V0 * (1.0 - phi0 / phic)).epsilon(1e-14));  // mass jump
  CHECK(P == Approx(rho * phi0 * V0 * u0).epsilon(1e-14));       // momentum jump
  // The printed Eq. 40 is this V_BW,0 (not V_in,0).
  CHECK(V0 == Approx(std::sqrt(P / rho * phic / (phi0 * (phic - phi0)))).epsilon(1e-14));
  CHECK_THROWS_AS(model::initial_inner_velocity(P, 0.8, 0.7, rho), blastgran::InputError);
}

TEST_CASE("blast compaction (2D): the ODE is Eq. 26; momentum and mass are conserved",
          "[model][compaction]") {
  for (int dimension : {2, 3}) {
    INFO("dimension " << dimension);
    model::BlastCompactionInput in;
    in.dimension = dimension;
    in.R_in0_m = 0.012;
    in.R_out0_m = 0.050;
    in.phi0 = 0.69;
    in.phi_comp = 0.82;
    in.grain_density_kg_m3 = 2700.0;
    // A decaying overpressure against the inner-surface expansion, like Fig. 13(b).
    in.inner_overpressure_Pa = [R0 = in.R_in0_m, dimension](double, double R) {
      return 3.0e9 * std::pow(R0 / R, 2.0 * dimension);
    };
    in.time_step_s = 2e-9;
    const auto history = model::solve_blast_compaction(in);
    REQUIRE(history.size() > 100);
    const auto& last = history.back();
    CHECK(last.R_BW_m >= in.R_out0_m);
    CHECK(last.R_in_m > in.R_in0_m);
    CHECK(last.V_BW_m_s < history.front().V_BW_m_s);  // the BW slows down (Fig. 9)

    // Momentum theorem: d/dt rho_c int u R^j dR = driving force, integrated independently.
    CHECK(last.momentum == Approx(last.impulse).epsilon(1e-5));
    // Mass: grains swept from R_in,0..R_BW at phi0 now fill R_in..R_BW at phi_comp.
    const int n = dimension;
    const double swept = in.phi0 * (std::pow(last.R_BW_m, n) - std::pow(in.R_in0_m, n));
    const double band = in.phi_comp * (std::pow(last.R_BW_m, n) - std::pow(last.R_in_m, n));
    CHECK(band == Approx(swept).epsilon(1e-6));
    // Eq. 28 = Eq. 27 with Eq. 20 substituted.
    CHECK(last.P_d_BW_Pa == Approx(in.grain_density_kg_m3 * in.phi_comp * last.V_BW_m_s * last.V_in_m_s *
                                   std::pow(last.R_in_m / last.R_BW_m, dimension - 1))
                                .epsilon(1e-12));
  }
}

TEST_CASE("blast compaction: the j = 1 rate equals the printed Eq. 26 at arbitrary states",
          "[model][compaction]") {
  model::BlastCompactionInput in;
  in.dimension = 2;
  in.phi0 = 0.52;
  in.phi_comp = 0.7;
  in.grain_density_kg_m3 = 2700.0;
  const double P = 1.3e9;
  in.inner_overpressure_Pa = [P](double, double) { return P; };
  for (auto [Rin, Rbw, V] :
       {std::tuple{0.012, 0.02, 300.0}, std::tuple{0.03, 0.031, 80.0}, std::tuple{0.05, 0.14, 10.0}}) {
    const auto rates = model::detail::compaction_rates(in, 0.0, {Rin, Rbw, V, 0.0});
    const double jump = in.phi_comp / (in.phi_comp - in.phi0);
    const double eq26 = (P / (in.phi_comp * in.grain_density_kg_m3) * 0.5 * (Rbw / Rin + 1.0) -
                         V * V * (Rbw / Rin + jump * Rin / Rbw - 2.0)) /
                        (Rbw - Rin);
    CHECK(rates.dV_in == Approx(eq26).epsilon(1e-10));
    CHECK(rates.dR_BW == Approx(V * Rin * jump / Rbw).epsilon(1e-14));  // Eq. 22 / Eq. 46
  }
}
