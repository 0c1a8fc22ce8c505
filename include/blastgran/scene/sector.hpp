#pragma once
// Sector angles of reduced 2D domains (and of the rotational sectors the packer takes in 3D): one
// check for every place that takes one, so that the documented ranges and what is accepted agree.
//
//  * mirror wedges (the scene's 2D reduction, `pack --sector A --mirror`): A = 180/n deg, the
//    wedge between two mirror lines; the n reflections generate 2n images, at most 128
//    (dem::Symmetry::mirrors), so n <= 64 (A >= 2.8125 deg);
//  * rotationally periodic sectors (`pack --sector A`): A = 360/n deg, n <= 64 (A >= 5.625 deg).
// 360 deg is the full ring (no reduction) where the rule allows it.
#include <blastgran/core/error.hpp>

#include <fmt/core.h>

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace blastgran::scene {

enum class SectorSymmetry {
  mirror,    // A = 180/n deg between mirror lines
  periodic,  // A = 360/n deg, rotationally periodic
};

/// Which sector angles a domain accepts: base/n deg for n in [min_copies, max_copies] (base 180
/// for mirror wedges, 360 for periodic sectors), and 360 (the full ring) if `full_ring`.
struct SectorRule {
  SectorSymmetry symmetry = SectorSymmetry::mirror;
  int min_copies = 1;
  int max_copies = 64;
  bool full_ring = true;

  double base_deg() const { return symmetry == SectorSymmetry::mirror ? 180.0 : 360.0; }
  double widest_deg() const { return base_deg() / min_copies; }
  double narrowest_deg() const { return base_deg() / max_copies; }
};

/// Largest number of copies of a sector in the full ring (mirror wedges: 2n <= 128 images).
inline constexpr int max_sector_copies = 64;

/// The scene's 2D domain: the full ring or a mirror wedge of 180/n deg, n in [2, 64] (the charge's
/// wedge mesh takes at most 90 deg; below 45 deg its layout is polar).
inline constexpr SectorRule scene_sector_rule{SectorSymmetry::mirror, 2, max_sector_copies, true};

/// `pack --sector`: mirror wedges 180/n (n in [1, 64]) with --mirror, else periodic 360/n.
constexpr SectorRule pack_sector_rule(bool mirror) {
  return {mirror ? SectorSymmetry::mirror : SectorSymmetry::periodic, 1, max_sector_copies, true};
}

namespace detail {

/// base/n within round-off of `sector_deg`, or 0 if none.
inline int sector_copies_of(double sector_deg, double base_deg) {
  const double n = base_deg / sector_deg;
  const double rounded = std::round(n);
  return std::abs(n - rounded) <= 1e-9 * rounded ? static_cast<int>(rounded) : 0;
}

/// The accepted angles next to `sector_deg` below and above it, with their form:
/// "90 (180/2) or 360 (full ring)", "2.8125 (180/64)".
inline std::string neighbouring_sectors(double sector_deg, const SectorRule& rule) {
  std::string below, above;
  const auto consider = [&](double candidate_deg, const std::string& form) {
    const std::string text = fmt::format("{} ({})", candidate_deg, form);
    if (candidate_deg < sector_deg && below.empty()) below = text;  // candidates come widest first
    if (candidate_deg > sector_deg) above = text;
  };
  if (rule.full_ring) consider(360.0, "full ring");
  for (int n = rule.min_copies; n <= rule.max_copies; ++n)
    if (!(rule.full_ring && rule.base_deg() / n == 360.0))
      consider(rule.base_deg() / n, fmt::format("{}/{}", rule.base_deg(), n));
  if (below.empty() || above.empty()) return below + above;
  return below + " or " + above;
}

/// "360 (full ring) or 180/n (mirror wedge) with n in [2, 64]: 90, 60, 45, 36, 30, ..., 2.8125".
inline std::string describe_sector_rule(const SectorRule& rule) {
  const bool mirror = rule.symmetry == SectorSymmetry::mirror;
  std::string text = fmt::format("{}/n ({}) with n in [{}, {}]:", mirror ? "180" : "360",
                                 mirror ? "mirror wedge" : "periodic", rule.min_copies, rule.max_copies);
  for (int n = rule.min_copies; n < rule.min_copies + 5 && n <= rule.max_copies; ++n)
    text += fmt::format(" {},", rule.base_deg() / n);
  text += fmt::format(" ..., {}", rule.narrowest_deg());
  const bool full_listed = rule.symmetry == SectorSymmetry::periodic && rule.min_copies == 1;
  return rule.full_ring && !full_listed ? "360 (full ring) or " + text : text;
}

}  // namespace detail

/// Checks a sector angle [deg] against `rule`: finite, in (0, 360], and of the form the domain
/// needs. Returns the number of copies n of the sector in the full ring (1 for 360). Throws
/// InputError naming `what` (e.g. "sector angle", "pack: --sector"), the value, the allowed
/// form and the allowed values next to it.
inline int check_sector_angle(double sector_deg, const SectorRule& rule,
                              std::string_view what = "sector angle") {
  const bool in_range = std::isfinite(sector_deg) && sector_deg > 0.0 && sector_deg <= 360.0;
  if (in_range && rule.full_ring && sector_deg == 360.0) return 1;
  const int n = in_range ? detail::sector_copies_of(sector_deg, rule.base_deg()) : 0;
  if (n >= rule.min_copies && n <= rule.max_copies)
    return rule.symmetry == SectorSymmetry::mirror ? 2 * n : n;
  const std::string nearest =
      std::isnan(sector_deg)
          ? std::string()
          : fmt::format("; nearest allowed: {}", detail::neighbouring_sectors(sector_deg, rule));
  fail("{} {} deg must be {}{}", what, sector_deg, detail::describe_sector_rule(rule), nearest);
}

}  // namespace blastgran::scene
