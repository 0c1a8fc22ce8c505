#pragma once
// Circumferential (2D annulus) / spherical-shell (3D) band averages of the grain state, the
// <P>, <P_d>, <u_p> and <phi_p> of the paper (Appendix I, Eqs. 32-33).
//
//  <P>     = sum V_i P_i / sum V_i         phase average weighted by grain volume (Eq. 32)
//  <u_p>   = sum V_i (v_i . e_r) / sum V_i radial grain velocity, same weights
//  <phi_p> = sum V_i / V_band              solid fraction of the band
//  <P_d>   = sum m_i |v_i|^2 / V_band      Eq. 33: a mixture (band-volume) average, like Eq. 29
// Grains belong to the band that holds their centre. V_band is the annulus area pi (R2^2 - R1^2)
// or shell volume 4/3 pi (R2^3 - R1^3), times the domain fraction for a reduced model (a 2D
// sector of angle Theta: Theta / 2 pi; a 3D octant: 1/8; the 1/48 domain: 1/48).
//
// Check of Eq. 33 (brief, issue 6). In 2D, m_i = rho pi d^2/4 and V_band = 2 pi r Dr exactly
// for r the band centre, so sum m v^2 / V_band = sum rho d^2 v^2 / (8 r Dr) as printed. In 3D,
// m_i = rho pi d^3/6 and V_band = 4 pi r^2 Dr (thin shell), so the sum is
// sum rho d^3 v^2 / (24 r^2 Dr): the printed denominator 6 r^2 Dr is 4 times too small. We use
// the exact band volume, not the thin-shell form.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/particle_set.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

namespace blastgran::diag {

/// Equal-width radial bands [R_min, R_min + count * width).
struct RadialBands {
  double R_min_m = 0.0;
  double width_m = 1.0;
  std::size_t count = 0;

  RadialBands() = default;
  RadialBands(double R_min, double width, std::size_t n) : R_min_m(R_min), width_m(width), count(n) {
    require(R_min >= 0.0, "radial bands: inner radius {} m must be >= 0", R_min);
    require(width > 0.0, "radial bands: width {} m must be positive", width);
    require(n > 0, "radial bands: need at least one band");
  }
  /// Bands of width 2 d_p (Eq. 32) covering [R_min, R_max].
  static RadialBands paper(double R_min, double R_max, double mean_diameter_m) {
    require(mean_diameter_m > 0.0, "radial bands: mean grain diameter {} m must be positive",
            mean_diameter_m);
    require(R_max > R_min, "radial bands: outer radius {} m must exceed inner radius {} m", R_max, R_min);
    const double width = 2.0 * mean_diameter_m;
    return RadialBands(R_min, width, static_cast<std::size_t>(std::ceil((R_max - R_min) / width)));
  }

  double inner(std::size_t k) const { return R_min_m + double(k) * width_m; }
  double outer(std::size_t k) const { return inner(k) + width_m; }
  double centre(std::size_t k) const { return inner(k) + 0.5 * width_m; }
  std::optional<std::size_t> index(double R_m) const {
    const double x = (R_m - R_min_m) / width_m;
    if (!(x >= 0.0) || x >= double(count)) return std::nullopt;
    return static_cast<std::size_t>(x);
  }
};

/// Share of the full ring/shell that a reduced model holds.
struct DomainFraction {
  double value = 1.0;

  static DomainFraction full() { return {1.0}; }
  /// 2D sector of opening angle theta [rad].
  static DomainFraction sector(double angle_rad) {
    require(angle_rad > 0.0 && angle_rad <= 2.0 * std::numbers::pi,
            "domain fraction: sector angle {} rad must lie in (0, 2 pi]", angle_rad);
    return {angle_rad / (2.0 * std::numbers::pi)};
  }
  /// 3D domain of solid angle omega [sr] (octant: pi/2, 1/48 domain: pi/12).
  static DomainFraction solid_angle(double omega_sr) {
    require(omega_sr > 0.0 && omega_sr <= 4.0 * std::numbers::pi,
            "domain fraction: solid angle {} sr must lie in (0, 4 pi]", omega_sr);
    return {omega_sr / (4.0 * std::numbers::pi)};
  }
};

/// Volume [m^3; 2D: m^2 per unit depth] of the shell R_lo <= R < R_hi in the (reduced) domain.
template <int D>
double shell_volume(double R_lo_m, double R_hi_m, DomainFraction domain = {}) {
  if constexpr (D == 2)
    return domain.value * std::numbers::pi * (R_hi_m * R_hi_m - R_lo_m * R_lo_m);
  else
    return domain.value * 4.0 / 3.0 * std::numbers::pi *
           (R_hi_m * R_hi_m * R_hi_m - R_lo_m * R_lo_m * R_lo_m);
}

/// Volume of band k in the (reduced) domain.
template <int D>
double band_volume(const RadialBands& bands, std::size_t k, DomainFraction domain = {}) {
  return shell_volume<D>(bands.inner(k), bands.outer(k), domain);
}

struct BandAverages {
  std::vector<double> radius_m;             // band centres
  std::vector<double> pressure_Pa;          // <P>, Eq. 32 (NaN in an empty band)
  std::vector<double> dynamic_pressure_Pa;  // <P_d>, Eq. 33
  std::vector<double> radial_velocity_m_s;  // <u_p> (NaN in an empty band)
  std::vector<double> volume_fraction;      // <phi_p>
  std::vector<std::size_t> grains;          // grains per band
  std::size_t size() const { return radius_m.size(); }
};

/// The grain state the band averages read (spans over live engine arrays or saved columns).
template <int D>
struct GrainState {
  std::span<const Vec<D>> position_m;
  std::span<const Vec<D>> velocity_m_s;
  std::span<const double> radius_m;
  std::span<const double> mass_kg;
  std::span<const double> pressure_Pa;  // per-grain quasistatic pressure; empty = not averaged
};

template <int D>
BandAverages band_averages(const GrainState<D>& g, const RadialBands& bands, DomainFraction domain = {},
                           const Vec<D>& centre = Vec<D>::Zero()) {
  const std::size_t n = g.position_m.size();
  require(g.velocity_m_s.size() == n && g.radius_m.size() == n && g.mass_kg.size() == n,
          "band averages: {} positions, {} velocities, {} radii and {} masses must match", n,
          g.velocity_m_s.size(), g.radius_m.size(), g.mass_kg.size());
  require(g.pressure_Pa.empty() || g.pressure_Pa.size() == n, "band averages: {} pressures for {} grains",
          g.pressure_Pa.size(), n);
  require(domain.value > 0.0 && domain.value <= 1.0, "band averages: domain fraction {} must lie in (0, 1]",
          domain.value);
  const std::size_t m = bands.count;
  std::vector<double> volume(m, 0.0), pressure(m, 0.0), velocity(m, 0.0), momentum_flux(m, 0.0);
  BandAverages out;
  out.grains.assign(m, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec<D> offset = g.position_m[i] - centre;
    const double R = offset.norm();
    const auto k = bands.index(R);
    if (!k) continue;
    const double V = dem::grain_volume<D>(g.radius_m[i]);
    volume[*k] += V;
    if (!g.pressure_Pa.empty()) pressure[*k] += V * g.pressure_Pa[i];
    if (R > 0.0) velocity[*k] += V * g.velocity_m_s[i].dot(offset) / R;
    momentum_flux[*k] += g.mass_kg[i] * g.velocity_m_s[i].squaredNorm();
    ++out.grains[*k];
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < m; ++k) {
    const double V_band = band_volume<D>(bands, k, domain);
    out.radius_m.push_back(bands.centre(k));
    const bool empty = volume[k] <= 0.0;
    out.pressure_Pa.push_back(empty || g.pressure_Pa.empty() ? nan : pressure[k] / volume[k]);
    out.radial_velocity_m_s.push_back(empty ? nan : velocity[k] / volume[k]);
    out.volume_fraction.push_back(volume[k] / V_band);
    out.dynamic_pressure_Pa.push_back(momentum_flux[k] / V_band);
  }
  return out;
}

/// Dynamic pressure averaged over the blast front R_BW^- <= R < R_BW^+ (paper Eq. 29):
/// sum m_i |v_i|^2 / V_front, which in 2D is the printed sum d_i^2 P_d,i / (4 (R+^2 - R-^2))
/// with P_d,i = rho_p |v_i|^2. A volume (mixture) average, like Eq. 33.
template <int D>
double front_dynamic_pressure(const GrainState<D>& g, double R_minus_m, double R_plus_m,
                              DomainFraction domain = {}, const Vec<D>& centre = Vec<D>::Zero()) {
  require(R_plus_m > R_minus_m && R_minus_m >= 0.0, "front dynamic pressure: need 0 <= R- ({} m) < R+ ({} m)",
          R_minus_m, R_plus_m);
  require(g.velocity_m_s.size() == g.position_m.size() && g.mass_kg.size() == g.position_m.size(),
          "front dynamic pressure: {} positions, {} velocities and {} masses must match", g.position_m.size(),
          g.velocity_m_s.size(), g.mass_kg.size());
  double flux = 0.0;
  for (std::size_t i = 0; i < g.position_m.size(); ++i) {
    const double R = (g.position_m[i] - centre).norm();
    if (R >= R_minus_m && R < R_plus_m) flux += g.mass_kg[i] * g.velocity_m_s[i].squaredNorm();
  }
  return flux / shell_volume<D>(R_minus_m, R_plus_m, domain);
}

}  // namespace blastgran::diag
