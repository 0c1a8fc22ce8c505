#pragma once
// How long to run a system (issue 15: "choose t_end per system from the models, not one number
// for all"). A fixed t_end = 5 tau fails thin rings: tau scales with the thickness (Eq. 5) but
// the detonation reaches the grains at R_in / D, so C-12-15-0.8 (tau = 0.26 us, R_in/D = 1.73 us =
// 6.7 tau) ended before its grains moved. The run length here follows the wave system of section
// 5.3 (model/wave_timing.hpp) with speeds that bound the measured ones from below:
//  1. breakout: the detonation reaches the inner surface at t_DW,in = R_in / D, plus the burn
//     ramp of the programmed burn (about 1.5 charge zones / D: the breakout delay of a coarse
//     mesh, README "Charge mesh");
//  2. the BW reaches the outer surface at t~_BW,out = t~_DW,in + 1/V~_BW (Eq. 12 at r~ = 1);
//  3. (the sweep's criterion) the RW comes back to the inner surface at t~_SSW,in = t~_BW,out +
//     1/V~_RW (Eq. 14 at r~ = 0).
// V~_BW is the lower bound of bw_speed_lower_bound(): the speeds measured in this code's 45-degree
// wedges (C-12-50-0.84: t~_BW,out = 2.5, so V~_BW = 0.51; C-12-50-0.52: t~_BW,out = 7.5, V~_BW =
// 0.14; the paper's Table 2 ordering: V~_BW falls with phi0), interpolated in ln V~ against phi0
// and multiplied by a safety factor 0.75 that covers the paper's 22 % slowing over M/C 21-436 (2D)
// and 15 % (3D) with room to spare. V~_RW: C-12-50-0.84 returns at t~_SSW,in = 4.9, so V~_RW =
// 1/(4.9 - 2.5) = 0.42, times the same factor. Loose rings (phi0 <= 0.6) have an RW that dies
// before the inner surface (paper Table 2: infinite V~_RW); their run still ends a full RW transit
// after the BW's arrival, which is when it would have come back.
#include <blastgran/core/error.hpp>
#include <blastgran/model/charge.hpp>
#include <blastgran/model/scaling.hpp>
#include <blastgran/model/wave_timing.hpp>

#include <algorithm>
#include <cmath>

namespace blastgran::model {

/// The numbers of the run-length rule (defaults: the measurements in the file comment).
struct RunLengthModel {
  double dense_phi0 = 0.84, dense_V_BW = 0.51;  // C-12-50-0.84: t~_BW,out = 2.5, t~_DW,in = 0.53
  double loose_phi0 = 0.52, loose_V_BW = 0.14;  // C-12-50-0.52: t~_BW,out = 7.5
  double V_RW = 0.42;                           // C-12-50-0.84: t~_SSW,in - t~_BW,out = 2.4
  double safety = 0.75;                         // speeds used = safety x measured (slower: later end)
  double burn_ramp_zones = 1.5;                 // breakout delay of the programmed burn [charge zones / D]
  double margin_tau = 0.5;       // after the last event: the wave tracker drops peaks at the record's end
  bool rw_return = true;         // also wait for the RW at the inner surface (the sweep)
  double max_t_end_tau = 100.0;  // SceneOptions' limit
};

/// The events of one system's run and the t_end chosen from them [tau].
struct RunLength {
  double breakout_tau = 0.0;  // t~_DW,in plus the burn ramp
  double bw_out_tau = 0.0;    // t~_BW,out with the lower-bound V~_BW
  double rw_in_tau = 0.0;     // t~_SSW,in with the lower-bound V~_RW
  double V_BW = 0.0;          // the lower-bound speeds used [varsigma]
  double V_RW = 0.0;
  double t_end_tau = 0.0;
};

/// Lower bound of the scaled BW speed V~_BW for an initial fraction phi0: the measured speeds,
/// interpolated (and extrapolated) in ln V~ against phi0, times the model's safety factor.
inline double bw_speed_lower_bound(double phi0, const RunLengthModel& m = {}) {
  require(phi0 > 0.0 && phi0 < 1.0, "run length: phi0 = {} must lie in (0, 1)", phi0);
  const double slope = std::log(m.dense_V_BW / m.loose_V_BW) / (m.dense_phi0 - m.loose_phi0);
  return m.safety * m.loose_V_BW * std::exp(slope * (phi0 - m.loose_phi0));
}

/// The run length of a ring/shell R_in..R_out [m] at phi0, with a charge of `charge_zone_m`
/// radial zones [m] (the burn ramp). Throws InputError if it exceeds the model's max_t_end_tau.
inline RunLength run_length(double R_in_m, double R_out_m, double phi0, double charge_zone_m,
                            const RunLengthModel& m = {}, const ChargeParameters& charge = tnt()) {
  require(R_in_m > 0.0 && R_out_m > R_in_m && charge_zone_m > 0.0,
          "run length: need 0 < R_in ({} m) < R_out ({} m) and a charge zone {} m > 0", R_in_m, R_out_m,
          charge_zone_m);
  const double tau_s = time_scale(R_out_m - R_in_m, charge);
  const double D = charge.detonation_speed_m_s;
  RunLength out;
  out.V_BW = bw_speed_lower_bound(phi0, m);
  out.V_RW = m.safety * m.V_RW;
  ConstantVelocityWaves waves;
  waves.t_DW_in = R_in_m / D / tau_s;
  waves.t_REWh_in = waves.t_DW_in;
  waves.V_BW = out.V_BW;
  waves.V_TEW_t = out.V_BW;
  waves.V_RW = out.V_RW;
  out.breakout_tau = waves.t_DW_in + m.burn_ramp_zones * charge_zone_m / D / tau_s;
  out.bw_out_tau = std::max(out.breakout_tau, waves.t_BW_out());
  out.rw_in_tau = out.bw_out_tau + (waves.t_SSW_in() - waves.t_BW_out());
  const double last = m.rw_return ? out.rw_in_tau : out.bw_out_tau;
  out.t_end_tau = std::ceil(10.0 * (last + m.margin_tau)) / 10.0;  // a round number of tenths
  require(
      out.t_end_tau <= m.max_t_end_tau,
      "run length: the BW{} of a ring {} - {} mm at phi0 = {} needs t_end = {:.4g} tau, more than {} tau; "
      "give t_end explicitly (the detonation reaches the grains only at {:.4g} tau)",
      m.rw_return ? " and RW" : "", R_in_m * 1e3, R_out_m * 1e3, phi0, out.t_end_tau, m.max_t_end_tau,
      waves.t_DW_in);
  return out;
}

}  // namespace blastgran::model
