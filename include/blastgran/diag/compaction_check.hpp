#pragma once
// The blast compaction model (model/blast_compaction.hpp, paper section 6) against a run: the
// paper's check of Figs. 19-20, and an independent check of the loose rings' BW speed (issue 15).
//
//  * compaction_check: the model driven by the run's own gas pressure on the inner surface, P_in(t)
//    (the paper imposes the simulated P_in, Fig. 13b), started when the detonation wave reaches
//    the inner surface (the gas pressure there reaches 1 % of its peak), with phi0 the packing's
//    fraction and phi_comp the measured mean <phi_p> behind the BW when the BW is at mid-ring. The
//    model has no contact stiffness: its BW is a compaction front set by mass and momentum balance
//    (Eqs. 22-23), V_BW = u phi_comp / (phi_comp - phi0), so a stiffer contact law moves the BW
//    only through the compaction it allows behind the front.
//  * front_dynamic_pressure_history: Eq. 29, the run's dynamic pressure <P_d> averaged over the blast front
//    [R_BW^-, R_BW^+] (the bands whose pressure lies between 10 % and 90 % of the sample's peak,
//    diag/profiles.hpp), against the model's P_d,BW of Eq. 28 (Fig. 20).
#include <blastgran/diag/fits.hpp>
#include <blastgran/diag/profiles.hpp>
#include <blastgran/diag/space_time_field.hpp>
#include <blastgran/diag/wave_tracking.hpp>
#include <blastgran/model/blast_compaction.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace blastgran::diag {

struct CompactionCheck {
  std::string skipped;                      // why the model was not run ("" = it was)
  double phi0 = 0.0;                        // the packing's solid fraction
  double phi_comp = 0.0;                    // measured mean <phi_p> behind the BW at mid-ring
  double t0_scaled = 0.0;                   // the DW's arrival at the inner surface: the model's t = 0
  double V_BW_measured = 0.0;               // V~_BW of the tracker (Eq. 36)
  std::optional<double> t_BW_out_measured;  // t~_BW,out of the tracker
  double V_BW_model = 0.0;                  // 1 / (the model BW's transit time in tau)
  double t_BW_out_model = 0.0;              // t0 + the model BW's transit time, in tau
  bool model_reached_outer = false;         // the model's BW reached R_out,0 within max_time
  // Up to mid-ring (Fig. 19's "good agreement"): when the BW reaches r~ = 0.5 in the run (its
  // trajectory) and in the model, and the inner surface's r~ at the run's time in the run and the
  // model; what the field resolves of each, relative to the run's transit t~_BW,mid - t0 and to its
  // inner-surface displacement: a band's crossing at the run's V~_BW plus one sample interval (the
  // model's drive is held one sample: P_in of sample k0 + floor(t / interval) from t0 = t[k0 - 1]),
  // and a band's width.
  double t_BW_mid_measured = 0.0, t_BW_mid_model = 0.0;            // t~
  double r_in_mid_measured = 0.0, r_in_mid_model = 0.0;            // r~ (0 = the initial inner surface)
  double mid_transit_resolution = 0.0, mid_r_in_resolution = 0.0;  // relative
  std::vector<model::BlastCompactionSample> model;                 // t_s from t0
};

/// Fig. 20: how the model's P_d,BW (Eq. 28) falls with the BW's r~, over 0.1 <= r~ <= 0.9.
struct DynamicPressureDecay {
  double P_d_mid_Pa = std::nan("");      // P_d,BW when the BW is at r~ = 0.5
  double exponent = std::nan("");        // b of ln P_d = a + b ln r~ (least squares)
  double power_r2 = std::nan("");        // R^2 of that fit ...
  double exponential_r2 = std::nan("");  // ... and of ln P_d = a + c r~ (the alternative decay)
  // rho_p phi_comp u^2 at mid-ring: Eq. 28 with the grains' speed u behind the BW in place of V_BW,
  // the form of the runs' P_d (Eq. 33, a momentum flux); by Eq. 22 it is P_d,BW (phi_comp - phi0) /
  // phi_comp.
  double P_d_momentum_mid_Pa = std::nan("");
  int samples = 0;
};

/// Mean <phi_p> of the bands between the inner surface (+ margin) and the BW (- margin) at sample
/// `it`, given the BW at r~ = r_BW; nullopt with fewer than 3 such bands.
inline std::optional<double> compacted_fraction(const SpaceTimeField& f, std::size_t it, double r_BW,
                                                double margin = 0.05) {
  double sum = 0.0;
  int count = 0;
  for (std::size_t ir = 0; ir < f.bands(); ++ir)
    if (f.r[ir] > f.r_inner[it] + margin && f.r[ir] < r_BW - margin) {
      sum += f.volume_fraction[f.index(it, ir)];
      ++count;
    }
  if (count < 3) return std::nullopt;
  return sum / count;
}

/// When the trajectory first reaches r~ = r (linear between its points); nullopt if it never does.
inline std::optional<double> crossing_time(const Trajectory& path, double r) {
  for (std::size_t k = 0; k < path.size(); ++k)
    if (path.r[k] >= r) {
      if (k == 0) return path.t[0];
      const double s = (r - path.r[k - 1]) / (path.r[k] - path.r[k - 1]);
      return path.t[k - 1] + s * (path.t[k] - path.t[k - 1]);
    }
  return std::nullopt;
}

/// The model on the run's drive. `skipped` says why it was not run: no tracked BW (no V~_BW or BW
/// fit), no gas pressure record, or no compaction behind the BW (phi_comp <= phi0).
inline CompactionCheck compaction_check(const SpaceTimeField& f, const WaveTracking& w, double phi0,
                                        double grain_density_kg_m3, int dimension,
                                        double max_time_tau = 20.0) {
  CompactionCheck out;
  out.phi0 = phi0;
  if (!w.V_BW || !w.BW.fit.valid() || f.samples() < 2) {
    out.skipped = "no tracked BW";
    return out;
  }
  // The model's t = 0: the detonation wave's arrival at the inner surface, the first sample whose
  // gas pressure there reaches 1 % of the record's largest (the charge's artificial viscosity sends
  // a precursor of Pa to kPa ahead of the DW; the tracker's t~_DW,in is the BW fit extrapolated to
  // r~ = 0, which a loose ring's slow start moves far from the arrival).
  double peak = 0.0;
  for (double p : f.gas_pressure_Pa)
    if (std::isfinite(p)) peak = std::max(peak, p);
  const auto first = std::find_if(f.gas_pressure_Pa.begin(), f.gas_pressure_Pa.end(),
                                  [peak](double p) { return std::isfinite(p) && p >= 0.01 * peak; });
  if (!(peak > 0.0)) {
    out.skipped = "no gas pressure on the inner surface in the record";
    return out;
  }
  const std::size_t k0 = std::size_t(first - f.gas_pressure_Pa.begin());
  out.t0_scaled = f.t[k0 > 0 ? k0 - 1 : 0];
  out.V_BW_measured = *w.V_BW;
  out.t_BW_out_measured = w.t_BW_out;
  const double t_mid = w.BW.fit.solve(0.5);
  const std::size_t it = f.nearest_sample(t_mid);
  const auto phi_comp = compacted_fraction(f, it, 0.5);
  if (!phi_comp || *phi_comp <= phi0 || *phi_comp >= 1.0) {
    out.skipped = phi_comp
                      ? fmt::format("no compaction behind the BW at mid-ring (phi_comp {:.4f}, phi0 {:.4f})",
                                    *phi_comp, phi0)
                      : fmt::format("fewer than 3 bands behind the BW at mid-ring (t~ {:.3g})", t_mid);
    return out;
  }
  out.phi_comp = *phi_comp;

  const auto& xy = f.coordinates;
  model::BlastCompactionInput in;
  in.dimension = dimension;
  in.R_in0_m = xy.R_in0_m;
  in.R_out0_m = xy.R_out0_m;
  in.phi0 = phi0;
  in.phi_comp = out.phi_comp;
  in.grain_density_kg_m3 = grain_density_kg_m3;
  in.time_step_s = xy.tau_s / 2000.0;
  in.max_time_s = max_time_tau * xy.tau_s;
  // P_in of the field sample k0 + floor(t / sampling interval), the last one past the record.
  const double dt_sample = f.t[1] - f.t[0];
  in.inner_overpressure_Pa = [&f, &xy, dt_sample, k0](double t_s, double) {
    const std::size_t k = std::min(f.samples() - 1, k0 + std::size_t(t_s / xy.tau_s / dt_sample));
    const double p = f.gas_pressure_Pa[k];
    return std::isfinite(p) ? std::max(p, 0.0) : 0.0;
  };
  out.model = model::solve_blast_compaction(in);
  out.model_reached_outer = out.model.back().R_BW_m >= xy.R_out0_m;
  out.t_BW_out_model = out.t0_scaled + out.model.back().t_s / xy.tau_s;
  out.V_BW_model = 1.0 / (out.model.back().t_s / xy.tau_s);
  // The run's BW at mid-ring from its trajectory (a loose ring's BW decelerates: its straight-line
  // fit is not where the BW is), the inner surface then from the nearest field sample.
  out.t_BW_mid_measured = crossing_time(w.BW, 0.5).value_or(std::nan(""));
  const double t_run_mid = out.t_BW_mid_measured;
  out.r_in_mid_measured = std::isfinite(t_run_mid) ? f.r_inner[f.nearest_sample(t_run_mid)] : std::nan("");
  const auto mid = std::find_if(out.model.begin(), out.model.end(),
                                [&xy](const auto& m) { return xy.r_scaled(m.R_BW_m) >= 0.5; });
  out.t_BW_mid_model = mid == out.model.end() ? std::nan("") : out.t0_scaled + mid->t_s / xy.tau_s;
  const auto at_run_mid = std::find_if(out.model.begin(), out.model.end(), [&](const auto& m) {
    return out.t0_scaled + m.t_s / xy.tau_s >= t_run_mid;
  });
  out.r_in_mid_model = at_run_mid == out.model.end() || !std::isfinite(t_run_mid)
                           ? std::nan("")
                           : xy.r_scaled(at_run_mid->R_in_m);
  const double band = f.bands() > 1 ? f.r[1] - f.r[0] : std::nan("");
  const double transit = t_run_mid - out.t0_scaled;
  out.mid_transit_resolution = (band / out.V_BW_measured + dt_sample) / transit;
  out.mid_r_in_resolution = band / out.r_in_mid_measured;
  return out;
}

/// The model's P_d,BW against the BW's r~ over 0.1 <= r~ <= 0.9 (positive values): a power law and
/// an exponential fitted by least squares in log space; the better fit says which decay it is.
inline DynamicPressureDecay dynamic_pressure_decay(const CompactionCheck& check,
                                                   const model::ScaledCoordinates& xy) {
  DynamicPressureDecay out;
  std::vector<double> r, lnP;
  for (const auto& m : check.model)
    if (const double x = xy.r_scaled(m.R_BW_m); x >= 0.1 && x <= 0.9 && m.P_d_BW_Pa > 0.0) {
      r.push_back(x);
      lnP.push_back(std::log(m.P_d_BW_Pa));
      if (!std::isfinite(out.P_d_mid_Pa) && x >= 0.5) {
        out.P_d_mid_Pa = m.P_d_BW_Pa;
        out.P_d_momentum_mid_Pa = m.P_d_BW_Pa * m.u_BW_m_s / m.V_BW_m_s;  // rho_p phi_comp V_BW u -> u^2
      }
    }
  out.samples = int(r.size());
  if (r.size() < 3) return out;
  // R^2 = 1 - (residual variance) / (variance of ln P_d) of each straight-line fit of ln P_d.
  double mean = 0.0, variance = 0.0;
  for (double y : lnP) mean += y / double(lnP.size());
  for (double y : lnP) variance += (y - mean) * (y - mean) / double(lnP.size());
  const auto r2 = [variance](const LineFit& f) {
    return variance > 0.0 ? 1.0 - f.rms_residual * f.rms_residual / variance : 1.0;
  };
  std::vector<double> lnr(r.size());
  std::transform(r.begin(), r.end(), lnr.begin(), [](double x) { return std::log(x); });
  const LineFit power = fit_line(lnr, lnP), exponential = fit_line(r, lnP);
  out.exponent = power.slope;
  out.power_r2 = r2(power);
  out.exponential_r2 = r2(exponential);
  return out;
}

/// Eq. 29: the run's <P_d> averaged over the blast front at each sample with a front.
struct FrontDynamicPressure {
  double t_scaled = 0.0;
  double r_centre_scaled = 0.0;  // (R_BW^+ + R_BW^-) / 2, scaled
  double width_scaled = 0.0;     // Dw = R_BW^+ - R_BW^-, scaled
  double P_d_Pa = 0.0;           // mean <P_d> of the bands inside [R_BW^-, R_BW^+]
  int bands = 0;
};

/// At every front sample; with `bw` (the tracked BW trajectory) only the samples inside its time
/// span whose front centre lies within `max_distance` (r~) of the BW's position then (linear
/// between the trajectory's points): the 10-90 % front of a sample's pressure profile is the BW's
/// only while the BW leads the profile, not once a reflected or expansion wave does.
inline std::vector<FrontDynamicPressure> front_dynamic_pressure_history(
    const SpaceTimeField& f, const std::vector<FrontWidthSample>& fronts, const Trajectory* bw = nullptr,
    double max_distance = 0.1) {
  const auto bw_position = [bw](double t) -> std::optional<double> {
    if (bw == nullptr) return std::nullopt;
    for (std::size_t k = 1; k < bw->size(); ++k)
      if (bw->t[k - 1] <= t && t <= bw->t[k] && bw->t[k] > bw->t[k - 1])
        return bw->r[k - 1] + (bw->r[k] - bw->r[k - 1]) * (t - bw->t[k - 1]) / (bw->t[k] - bw->t[k - 1]);
    return std::nullopt;
  };
  std::vector<FrontDynamicPressure> out;
  for (const auto& front : fronts) {
    if (bw != nullptr) {
      const auto r_bw = bw_position(front.t);
      if (!r_bw || std::abs(*r_bw - front.r_centre) > max_distance) continue;
    }
    const std::size_t it = f.nearest_sample(front.t);
    const double lo = front.r_centre - 0.5 * front.width, hi = front.r_centre + 0.5 * front.width;
    double sum = 0.0;
    int n = 0;
    for (std::size_t ir = 0; ir < f.bands(); ++ir)
      if (f.r[ir] >= lo && f.r[ir] <= hi) {
        sum += f.dynamic_pressure_Pa[f.index(it, ir)];
        ++n;
      }
    if (n > 0) out.push_back({front.t, front.r_centre, front.width, sum / n, n});
  }
  return out;
}

}  // namespace blastgran::diag
