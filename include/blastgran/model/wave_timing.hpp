#pragma once
// Constant-velocity wave model of section 5.3 (paper Eqs. 6-17): the blast wave (BW), the tail
// of the transmitted expansion wave (TEW_t) and the rarefaction wave (RW) move at their average
// velocities; their arrival times give the catch-up distance r~_cr, the threshold outer radii
// R^I_out,th and R^II_out,th, and the durations Dt~_I, Dt~_II, Dt~_III of the pressure histories.
//
// Fixes of the printed equations (derived from Eqs. 12-14; each fix keeps the durations
// invariant to a shift of the time origin and continuous at r~_cr, which the printed forms are not):
//  * t~_BW,out = t~_DW,in + 1/V~_BW (Eq. 12 at r~ = 1). The paper substitutes 1/V~_BW alone,
//    which leaves a stray "- t~_DW,in" in Eqs. 16 (second case) and 17 and a missing "+ t~_DW,in"
//    in Eq. 16 (first case).
//  * Eq. 15 is garbled; from Eqs. 12-13: Dt~_I = (r~ - r~_in,REWh)/V~_TEWt - r~/V~_BW + t~_REWh,in -
//  t~_DW,in.
//  * Eqs. 7-8 print R^II where the text defines R^I_out,th (the criterion t~_REWh,in = t~_SSW,in);
//    and their scaled times depend on the threshold system's own tau, so Eq. 8 is implicit. We
//    solve the same criterion in physical units (outer_radius_threshold_I), which is explicit.
#include <blastgran/core/error.hpp>

#include <cmath>
#include <limits>
#include <optional>

namespace blastgran::model {

/// Durations of the pressure history at one radius (Fig. 16-17); absent where the regime has none.
struct PressureHistoryDurations {
  std::optional<double> dt_I;    // initial peak: TEW_t arrival - BW arrival
  std::optional<double> dt_II;   // plateau: RW arrival - TEW_t arrival (or - BW arrival beyond r~_cr)
  std::optional<double> dt_III;  // single peak: RW arrival - BW arrival (beyond r~_RW, or thin rings)
};

/// The scaled wave system: all times t~ = t/tau, positions r~, velocities V~ = V/varsigma.
struct ConstantVelocityWaves {
  double t_DW_in = 0.0;    // BW starts at r~ = 0 (detonation reaches the inner surface)
  double t_REWh_in = 0.0;  // TEW_t starts at the inner surface (REW_h arrives there)
  double r_in_REWh = 0.0;  // r~ of the inner surface at t~_REWh,in
  double V_BW = 1.0;       // > 0, outward
  double V_TEW_t = 1.0;    // > 0, outward
  double V_RW = 1.0;       // > 0, inward speed

  void validate() const {
    require(V_BW > 0.0 && V_TEW_t > 0.0 && V_RW > 0.0,
            "wave model: scaled speeds V_BW = {}, V_TEW_t = {}, V_RW = {} must be positive", V_BW, V_TEW_t,
            V_RW);
    require(t_REWh_in >= t_DW_in, "wave model: t_REWh_in = {} must not precede t_DW_in = {}", t_REWh_in,
            t_DW_in);
  }

  double t_BW(double r) const { return t_DW_in + r / V_BW; }                        // Eq. 12
  double t_TEW_t(double r) const { return t_REWh_in + (r - r_in_REWh) / V_TEW_t; }  // Eq. 13
  double t_BW_out() const { return t_BW(1.0); }                                     // Eq. 12, r~ = 1
  double t_RW(double r) const { return t_BW_out() + (1.0 - r) / V_RW; }             // Eq. 14
  /// RW reaches the inner surface (taken at r~_in,REWh as in Eq. 7).
  double t_SSW_in() const { return t_RW(r_in_REWh); }

  /// Where the TEW_t line meets the BW line (may lie beyond r~ = 1); +inf if V_TEW_t <= V_BW.
  double catch_up_extrapolated() const {
    const double slowness_gap = 1.0 / V_BW - 1.0 / V_TEW_t;
    if (slowness_gap <= 0.0) return std::numeric_limits<double>::infinity();
    return (t_REWh_in - t_DW_in - r_in_REWh / V_TEW_t) / slowness_gap;
  }
  /// r~_cr: catch-up inside the ring, +inf if it never happens before the outer surface.
  double r_cr() const {
    const double r = catch_up_extrapolated();
    return r <= 1.0 ? r : std::numeric_limits<double>::infinity();
  }
  /// r~_RW: where the inward RW meets the outgoing TEW_t (Eq. 6 with constant speeds).
  double r_RW() const {
    return (t_BW_out() + 1.0 / V_RW - t_REWh_in + r_in_REWh / V_TEW_t) / (1.0 / V_TEW_t + 1.0 / V_RW);
  }
  /// Thin ring (R_out,0 < R^I_out,th): the TEW_t starts only after the RW has crossed the ring.
  bool single_peak_everywhere() const { return t_REWh_in >= t_SSW_in(); }

  /// Eqs. 15-17 (corrected, see the header comment) for the regime this ring is in.
  PressureHistoryDurations durations(double r) const {
    validate();
    PressureHistoryDurations out;
    const double rcr = r_cr();
    if (single_peak_everywhere() || (!(rcr < 1.0) && r > r_RW())) {
      out.dt_III = t_RW(r) - t_BW(r);  // Eq. 17: (1 - r~)(1/V~_RW + 1/V~_BW)
      return out;
    }
    if (r <= rcr) {
      out.dt_I = t_TEW_t(r) - t_BW(r);   // Eq. 15
      out.dt_II = t_RW(r) - t_TEW_t(r);  // Eq. 16, first case
    } else {
      out.dt_I = 0.0;                 // TEW_t has caught the BW: no initial peak
      out.dt_II = t_RW(r) - t_BW(r);  // Eq. 16, second case
    }
    return out;
  }
};

/// R^I_out,th [m]: outer radius at which the RW reaches the inner surface exactly when the REW_h
/// does (t_SSW,in = t_REWh,in, the criterion of Eq. 7), in physical units:
///   t_REWh,in - t_DW,in = (R - R_in,0)/V_BW + (R - R_in,REWh)/V_RW.
inline double outer_radius_threshold_I(double R_in0_m, double R_in_REWh_m, double t_DW_in_s,
                                       double t_REWh_in_s, double V_BW_m_s, double V_RW_m_s) {
  require(V_BW_m_s > 0.0 && V_RW_m_s > 0.0, "threshold radius: V_BW = {} and V_RW = {} m/s must be positive",
          V_BW_m_s, V_RW_m_s);
  const double delay = t_REWh_in_s - t_DW_in_s;
  return (delay + R_in0_m / V_BW_m_s + R_in_REWh_m / V_RW_m_s) / (1.0 / V_BW_m_s + 1.0 / V_RW_m_s);
}

/// R^II_out,th [m]: radius at which the TEW_t (from R_in,REWh at t_REWh,in) catches the BW (from
/// R_in,0 at t_DW,in); the BW and TEW_t then reach the outer surface together. +inf if never.
inline double outer_radius_threshold_II(double R_in0_m, double R_in_REWh_m, double t_DW_in_s,
                                        double t_REWh_in_s, double V_BW_m_s, double V_TEW_m_s) {
  require(V_BW_m_s > 0.0 && V_TEW_m_s > 0.0,
          "threshold radius: V_BW = {} and V_TEW_t = {} m/s must be positive", V_BW_m_s, V_TEW_m_s);
  if (V_TEW_m_s <= V_BW_m_s) return std::numeric_limits<double>::infinity();
  const double delay = t_REWh_in_s - t_DW_in_s;
  const double since_dw = (V_TEW_m_s * delay - (R_in_REWh_m - R_in0_m)) / (V_TEW_m_s - V_BW_m_s);
  return R_in0_m + V_BW_m_s * since_dw;
}

}  // namespace blastgran::model
