#pragma once
// Least-squares straight lines and power laws: the average wave velocities of Appendix II
// (Eqs. 34-37) and the decay laws of the pressure peaks (Fig. 12, Fig. 20).
#include <blastgran/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

namespace blastgran::diag {

/// y = intercept + slope x.
struct LineFit {
  double slope = std::numeric_limits<double>::quiet_NaN();
  double intercept = std::numeric_limits<double>::quiet_NaN();
  double rms_residual = std::numeric_limits<double>::quiet_NaN();
  std::size_t points = 0;

  bool valid() const { return points >= 2 && std::isfinite(slope); }
  double at(double x) const { return intercept + slope * x; }
  /// x where the line reaches y.
  double solve(double y) const { return (y - intercept) / slope; }
};

inline LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  require(x.size() == y.size(), "line fit: {} x values for {} y values", x.size(), y.size());
  LineFit fit;
  fit.points = x.size();
  if (x.size() < 2) return fit;
  double mx = 0.0, my = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k];
    my += y[k];
  }
  mx /= double(x.size());
  my /= double(x.size());
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0)) return fit;
  fit.slope = sxy / sxx;
  fit.intercept = my - fit.slope * mx;
  double ss = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) ss += std::pow(y[k] - fit.at(x[k]), 2);
  fit.rms_residual = std::sqrt(ss / double(x.size()));
  return fit;
}

/// Least squares with outlier rejection: points farther from the line than `k` robust standard
/// deviations (1.4826 x the median absolute residual) are dropped and the line refitted, until
/// none is dropped. A single mis-detected arrival then cannot tilt a trajectory's fit.
struct RobustLineFit {
  LineFit fit;
  std::vector<bool> kept;
};

inline RobustLineFit fit_line_robust(std::span<const double> x, std::span<const double> y, double k = 4.0) {
  require(x.size() == y.size(), "line fit: {} x values for {} y values", x.size(), y.size());
  RobustLineFit out{fit_line(x, y), std::vector<bool>(x.size(), true)};
  for (int pass = 0; pass < 5 && out.fit.valid() && x.size() >= 4; ++pass) {
    std::vector<double> residuals;
    for (std::size_t i = 0; i < x.size(); ++i)
      if (out.kept[i]) residuals.push_back(std::abs(y[i] - out.fit.at(x[i])));
    std::sort(residuals.begin(), residuals.end());
    const double mad = residuals[residuals.size() / 2];
    const double limit = k * 1.4826 * mad + 1e-12 * (std::abs(out.fit.intercept) + 1.0);
    std::vector<double> xs, ys;
    bool dropped = false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const bool keep = std::abs(y[i] - out.fit.at(x[i])) <= limit;
      dropped = dropped || (out.kept[i] && !keep);
      out.kept[i] = keep;
      if (keep) {
        xs.push_back(x[i]);
        ys.push_back(y[i]);
      }
    }
    if (!dropped || xs.size() < 2) break;
    out.fit = fit_line(xs, ys);
  }
  return out;
}

/// y = prefactor x^exponent, fitted in log-log space (x, y > 0).
struct PowerLawFit {
  double prefactor = std::numeric_limits<double>::quiet_NaN();
  double exponent = std::numeric_limits<double>::quiet_NaN();
  double at(double x) const { return prefactor * std::pow(x, exponent); }
};

inline PowerLawFit fit_power_law(std::span<const double> x, std::span<const double> y) {
  require(x.size() == y.size(), "power-law fit: {} x values for {} y values", x.size(), y.size());
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < x.size(); ++k) {
    require(x[k] > 0.0 && y[k] > 0.0, "power-law fit: point {} ({}, {}) must have x > 0 and y > 0", k, x[k],
            y[k]);
    lx.push_back(std::log(x[k]));
    ly.push_back(std::log(y[k]));
  }
  const LineFit line = fit_line(lx, ly);
  return {std::exp(line.intercept), line.slope};
}

}  // namespace blastgran::diag
