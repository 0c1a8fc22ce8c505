#pragma once
// SI throughout. These helpers only make unit conversions at the edges (labels in mm,
// grain sizes in micrometres, times in microseconds) explicit.
namespace blastgran::units {

inline constexpr double mm = 1e-3;        // m
inline constexpr double um = 1e-6;        // m
inline constexpr double us = 1e-6;        // s
inline constexpr double ns = 1e-9;        // s
inline constexpr double GPa = 1e9;        // Pa
inline constexpr double MJ_per_kg = 1e6;  // J/kg

}  // namespace blastgran::units
