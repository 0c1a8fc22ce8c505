#pragma once
// Planar, cylindrical and spherical symmetry: the exponent j = 0, 1, 2 of dVol = a(r) dr with
// a(r) = 1 (per unit area), 2 pi r (per unit length), 4 pi r^2.
#include <blastgran/core/error.hpp>

#include <numbers>
#include <string>

namespace blastgran::fem {

enum class RadialGeometry { planar = 0, cylindrical = 1, spherical = 2 };

inline int exponent(RadialGeometry g) {
  return static_cast<int>(g);
}

inline std::string to_string(RadialGeometry g) {
  switch (g) {
    case RadialGeometry::planar:
      return "planar";
    case RadialGeometry::cylindrical:
      return "cylindrical";
    case RadialGeometry::spherical:
      return "spherical";
  }
  return "?";
}

inline RadialGeometry radial_geometry_from_string(const std::string& name) {
  if (name == "planar" || name == "slab") return RadialGeometry::planar;
  if (name == "cylindrical" || name == "cylinder") return RadialGeometry::cylindrical;
  if (name == "spherical" || name == "sphere") return RadialGeometry::spherical;
  fail("geometry '{}' must be planar, cylinder or sphere", name);
}

/// Volume enclosed by radius r [m^3 per m^2 (planar), per m (cylinder), m^3 (sphere)].
inline double enclosed_volume(RadialGeometry g, double r) {
  switch (g) {
    case RadialGeometry::planar:
      return r;
    case RadialGeometry::cylindrical:
      return std::numbers::pi * r * r;
    case RadialGeometry::spherical:
      return 4.0 / 3.0 * std::numbers::pi * r * r * r;
  }
  return 0.0;
}

/// Area of the surface at radius r, d(enclosed_volume)/dr.
inline double surface_area(RadialGeometry g, double r) {
  switch (g) {
    case RadialGeometry::planar:
      return 1.0;
    case RadialGeometry::cylindrical:
      return 2.0 * std::numbers::pi * r;
    case RadialGeometry::spherical:
      return 4.0 * std::numbers::pi * r * r;
  }
  return 0.0;
}

}  // namespace blastgran::fem
