#pragma once
// When has the mean ring velocity converged? The paper (section 4) reads V~_mean "after the
// initial acceleration phase", when it "begins to converge". The rule used throughout: the
// relative growth of V over the last tau, (V(t) - V(t - tau)) / V(t) per tau, is below a
// threshold (1 %/tau) from some time t_con to the end of the record. The converged value is V at
// t_con; a record that ends while V still grows faster has not converged.
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace blastgran::diag {

struct Convergence {
  bool converged = false;
  double t_over_tau = std::numeric_limits<double>::quiet_NaN();  // t_con [tau]
  double value = std::numeric_limits<double>::quiet_NaN();       // V(t_con)
  double growth_at_end = std::numeric_limits<double>::quiet_NaN();  // relative growth per tau at the end
};

/// Relative growth per tau of v at sample k over the preceding tau (NaN with less than half a tau
/// of record before k, or v[k] <= 0).
inline double growth_per_tau(std::span<const double> t_over_tau, std::span<const double> v, std::size_t k) {
  std::size_t j = k;
  while (j > 0 && t_over_tau[k] - t_over_tau[j] < 1.0) --j;
  const double span = t_over_tau[k] - t_over_tau[j];
  return span > 0.5 && v[k] > 0.0 ? (v[k] - v[j]) / v[k] / span : std::numeric_limits<double>::quiet_NaN();
}

/// The convergence of the series v(t/tau) (samples in time order), by the rule above.
inline Convergence convergence(std::span<const double> t_over_tau, std::span<const double> v,
                               double max_growth_per_tau = 0.01) {
  Convergence c;
  if (t_over_tau.empty() || t_over_tau.size() != v.size()) return c;
  c.growth_at_end = growth_per_tau(t_over_tau, v, v.size() - 1);
  for (std::size_t k = v.size(); k-- > 0;) {
    const double g = growth_per_tau(t_over_tau, v, k);
    if (!(std::isfinite(g) && g < max_growth_per_tau)) break;
    c.converged = true;
    c.t_over_tau = t_over_tau[k];
    c.value = v[k];
  }
  return c;
}

}  // namespace blastgran::diag
