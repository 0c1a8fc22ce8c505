#pragma once
// Exact self-similar Taylor wave behind a CJ detonation lit at a plane (wall), a line or a
// point, with JWL products (G. I. Taylor, Proc. R. Soc. A 200, 235 (1950); the same ODEs as
// shared/reference/taylor_wave.py, re-derived and integrated here independently), and the
// volume-weighted L1 comparison of a programmed-burn solution with it (recipe of
// shared/reference/README.md, "How to compare a programmed-burn FEM solution").
//
// Behind a steady CJ front the flow is isentropic on the principal isentrope, so the state is one
// function of V. With xi = r/(D t), U = u/D, Cs = c/D:
//   planar (j = 0): centred simple wave, u + int_{V_CJ}^{V} c/V dV = u_CJ, xi = (u + c)/D;
//   j = 1, 2: dxi/dU = -xi [Cs^2 - (xi - U)^2] / (j U Cs^2),  dV/dU = -V (xi - U) / Cs^2,
// integrated from the CJ point (U_CJ, xi = 1, V_CJ) towards U -> 0 in tau = ln U (regular at both
// ends). The flow ends in a stagnant core xi < xi0 = c(V_core)/D.
#include <blastgran/core/error.hpp>
#include <blastgran/fem/jwl.hpp>
#include <blastgran/fem/radial_geometry.hpp>

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace blastgran::fem {

struct TaylorState {
  double p_Pa = 0.0;
  double u_m_s = 0.0;
  double rho_kg_m3 = 0.0;
};

class TaylorWave {
 public:
  explicit TaylorWave(const Jwl& jwl, RadialGeometry geometry, int steps = 6000)
      : cj_(jwl.cj_state()), isentrope_(jwl.isentrope_through(cj_.V, cj_.P_Pa)), rho0_(jwl.rho0()) {
    require(steps >= 100, "Taylor wave steps = {} must be >= 100", steps);
    if (geometry == RadialGeometry::planar)
      build_planar(steps);
    else
      build_curved(exponent(geometry), steps);
    // stored from the front (xi = 1) to the tail; reverse to ascending xi
    std::reverse(xi_.begin(), xi_.end());
    std::reverse(U_.begin(), U_.end());
    std::reverse(V_.begin(), V_.end());
    V_core_ = V_.front();
    xi_core_ = isentrope_.sound_speed(V_core_) / cj_.D_m_s;
  }

  const CjState& cj() const { return cj_; }
  double detonation_velocity() const { return cj_.D_m_s; }
  double xi_core() const { return xi_core_; }
  double core_pressure() const { return isentrope_.pressure(V_core_); }
  double core_density() const { return rho0_ / V_core_; }

  /// State at xi = r/(D t): the stagnant core, the Taylor wave, or the unreacted explosive (xi > 1).
  TaylorState at(double xi) const {
    if (xi > 1.0) return {0.0, 0.0, rho0_};
    double U = 0.0, V = V_core_;
    if (xi > xi_core_) {
      const auto it = std::upper_bound(xi_.begin(), xi_.end(), xi);
      const std::size_t k =
          std::clamp<std::size_t>(static_cast<std::size_t>(it - xi_.begin()), 1, xi_.size() - 1);
      const double w = (xi - xi_[k - 1]) / (xi_[k] - xi_[k - 1]);
      U = (1 - w) * U_[k - 1] + w * U_[k];
      V = (1 - w) * V_[k - 1] + w * V_[k];
    }
    return {isentrope_.pressure(V), U * cj_.D_m_s, rho0_ / V};
  }

 private:
  void push(double xi, double U, double V) {
    xi_.push_back(xi);
    U_.push_back(U);
    V_.push_back(V);
  }

  void build_planar(int steps) {
    // Riemann invariant: phi(V) = int_{V_CJ}^{V} c_s(v)/v dv grows until phi = u_CJ (u = 0 at the wall).
    const double D = cj_.D_m_s;
    auto integrand = [&](double v) { return isentrope_.sound_speed(v) / v; };
    // tail volume is below 2 for any reasonable explosive; step in V with Simpson panels
    const double dV = (2.0 - cj_.V) / steps;
    double V = cj_.V, phi = 0.0;
    push(1.0, cj_.u_m_s / D, V);
    while (true) {
      const double panel = dV / 6.0 * (integrand(V) + 4.0 * integrand(V + 0.5 * dV) + integrand(V + dV));
      if (phi + panel >= cj_.u_m_s) {
        // last partial panel: linear in V is accurate to O(dV^2) on a panel of width ~1e-4
        const double frac = (cj_.u_m_s - phi) / panel;
        const double Vt = V + frac * dV;
        push(isentrope_.sound_speed(Vt) / D, 0.0, Vt);
        return;
      }
      phi += panel;
      V += dV;
      if (V > 10.0) fail<NumericalError>("planar Taylor wave: no stagnant tail found up to V = 10");
      const double u = cj_.u_m_s - phi;
      push((u + isentrope_.sound_speed(V)) / D, u / D, V);
    }
  }

  void build_curved(int j, int steps) {
    const double D = cj_.D_m_s;
    auto rhs = [&](double U, double xi, double V, double& dxi, double& dV) {
      const double Cs = isentrope_.sound_speed(V) / D;
      const double Cs2 = Cs * Cs;
      // derivatives with respect to tau = ln U (U d/dU)
      dxi = -xi * (Cs2 - (xi - U) * (xi - U)) / (j * Cs2);
      dV = -U * V * (xi - U) / Cs2;
    };
    const double tau0 = std::log(cj_.u_m_s / D);
    const double tau1 = tau0 - std::log(1e9);  // U down to 1e-9 U_CJ
    const double h = (tau1 - tau0) / steps;
    double xi = 1.0, V = cj_.V;
    push(xi, std::exp(tau0), V);
    for (int n = 0; n < steps; ++n) {
      const double tau = tau0 + n * h;
      double k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
      rhs(std::exp(tau), xi, V, k1x, k1v);
      rhs(std::exp(tau + 0.5 * h), xi + 0.5 * h * k1x, V + 0.5 * h * k1v, k2x, k2v);
      rhs(std::exp(tau + 0.5 * h), xi + 0.5 * h * k2x, V + 0.5 * h * k2v, k3x, k3v);
      rhs(std::exp(tau + h), xi + h * k3x, V + h * k3v, k4x, k4v);
      xi += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      V += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
      push(xi, std::exp(tau + h), V);
    }
    U_.back() = 0.0;  // 1e-9 U_CJ: the stagnant core
  }

  CjState cj_;
  Isentrope isentrope_;
  double rho0_;
  std::vector<double> xi_, U_, V_;
  double V_core_ = 1.0, xi_core_ = 0.5;
};

/// Result of comparing a radial profile with the Taylor wave at time t.
struct TaylorComparison {
  double l1_pressure = 0.0;          ///< sum |p_h - p_ref| dV / sum p_ref dV over zones with xi <= 1
  double l1_velocity = 0.0;          ///< the same for the radial velocity
  double l1_density = 0.0;           ///< the same for the density
  double core_pressure_error = 0.0;  ///< volume-averaged p / p_core - 1 over xi < 0.9 xi0
  double front_radius_m = 0.0;       ///< steepest pressure drop of the radially binned profile
  double peak_pressure_Pa = 0.0;     ///< largest zone pressure
  int zones = 0;                     ///< zones with xi <= 1
};

/// Compares zones (centroid radius r, current volume, pressure, radial velocity, density) with the
/// Taylor wave at time t (lit at t = 0). `bin_width_m` (about one zone) bins the profile for the
/// front position, so unordered 2D/3D elements work as well as 1D zones.
inline TaylorComparison compare_with_taylor_wave(const TaylorWave& wave, double t_s,
                                                 std::span<const double> r, std::span<const double> volume,
                                                 std::span<const double> p, std::span<const double> u,
                                                 std::span<const double> rho, double bin_width_m) {
  require(t_s > 0.0, "comparison time t = {} s must be > 0", t_s);
  require(r.size() == volume.size() && r.size() == p.size() && r.size() == u.size() && r.size() == rho.size(),
          "profile arrays differ in length ({} radii, {} volumes)", r.size(), volume.size());
  TaylorComparison out;
  const double front = wave.detonation_velocity() * t_s;
  double dp = 0, sp = 0, du = 0, su = 0, drho = 0, srho = 0, core_p = 0, core_v = 0;
  double r_max = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    out.peak_pressure_Pa = std::max(out.peak_pressure_Pa, p[i]);
    r_max = std::max(r_max, r[i]);
    const double xi = r[i] / front;
    if (xi > 1.0) continue;
    const TaylorState ref = wave.at(xi);
    dp += std::abs(p[i] - ref.p_Pa) * volume[i];
    sp += ref.p_Pa * volume[i];
    du += std::abs(u[i] - ref.u_m_s) * volume[i];
    su += std::abs(ref.u_m_s) * volume[i];
    drho += std::abs(rho[i] - ref.rho_kg_m3) * volume[i];
    srho += ref.rho_kg_m3 * volume[i];
    if (xi < 0.9 * wave.xi_core()) {
      core_p += p[i] * volume[i];
      core_v += volume[i];
    }
    ++out.zones;
  }
  out.l1_pressure = sp > 0 ? dp / sp : 0.0;
  out.l1_velocity = su > 0 ? du / su : 0.0;
  out.l1_density = srho > 0 ? drho / srho : 0.0;
  out.core_pressure_error = core_v > 0 ? core_p / core_v / wave.core_pressure() - 1.0 : 0.0;
  // binned profile -> steepest drop
  require(bin_width_m > 0.0, "bin width = {} m must be > 0", bin_width_m);
  const std::size_t bins = static_cast<std::size_t>(r_max / bin_width_m) + 1;
  std::vector<double> pv(bins, 0.0), vv(bins, 0.0);
  for (std::size_t i = 0; i < r.size(); ++i) {
    const auto b = std::min(bins - 1, static_cast<std::size_t>(r[i] / bin_width_m));
    pv[b] += p[i] * volume[i];
    vv[b] += volume[i];
  }
  double steepest = 0.0;
  for (std::size_t b = 0; b + 1 < bins; ++b) {
    if (vv[b] <= 0 || vv[b + 1] <= 0) continue;
    const double drop = pv[b] / vv[b] - pv[b + 1] / vv[b + 1];
    if (drop > steepest) {
      steepest = drop;
      out.front_radius_m = (b + 1) * bin_width_m;
    }
  }
  return out;
}

}  // namespace blastgran::fem
