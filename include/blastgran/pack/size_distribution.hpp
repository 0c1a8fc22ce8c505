#pragma once
// Grain size distributions for the packers: monodisperse, uniform, truncated Gaussian and a
// user table of diameters. All sizes are diameters in metres. Sampling uses blastgran::Rng only
// (no std::*_distribution), so the same seed gives the same diameters on every platform.
//
// The paper's distribution (Sec. 2, Fig. 3c): "diameters ranging from 400 to 800 um and a mean
// value of 550 um", a Gaussian f(d_p). The width is not printed. We read it as sigma = 50 um
// (the reference README, shared/reference/README.md): the lower cut then sits at 3 sigma, the
// figure's f(d) falls to about zero at 400 um and is negligible long before 800 um. The parent
// mean mu is solved so that the *truncated* mean is exactly 550 um (mu = 549.78 um).
#include <blastgran/core/error.hpp>
#include <blastgran/core/rng.hpp>
#include <blastgran/core/units.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace blastgran::pack {

class SizeDistribution {
 public:
  enum class Kind { monodisperse, uniform, truncated_gaussian, table };

  static SizeDistribution monodisperse(double d_m) {
    require(d_m > 0.0 && std::isfinite(d_m), "monodisperse diameter {} m must be positive", d_m);
    SizeDistribution s(Kind::monodisperse, d_m, d_m);
    return s;
  }

  /// Diameters uniform on [d_min, d_max].
  static SizeDistribution uniform(double d_min_m, double d_max_m) {
    require(d_min_m > 0.0 && d_max_m > d_min_m, "uniform sizes need 0 < d_min ({} m) < d_max ({} m)", d_min_m,
            d_max_m);
    return SizeDistribution(Kind::uniform, d_min_m, d_max_m);
  }

  /// Normal(mu, sigma) restricted to [d_min, d_max]; mu is the parent (untruncated) mean.
  static SizeDistribution truncated_gaussian(double mu_m, double sigma_m, double d_min_m, double d_max_m) {
    require(d_min_m > 0.0 && d_max_m > d_min_m, "truncated Gaussian needs 0 < d_min ({} m) < d_max ({} m)",
            d_min_m, d_max_m);
    const double min_sigma_m = min_sigma_of_window * (d_max_m - d_min_m);
    require(
        sigma_m >= min_sigma_m && std::isfinite(sigma_m),
        "truncated Gaussian sigma {} m must be finite and at least {} m (1/1000 of the window [{}, {}] m, "
        "which the size moments resolve)",
        sigma_m, min_sigma_m, d_min_m, d_max_m);
    SizeDistribution s(Kind::truncated_gaussian, d_min_m, d_max_m);
    s.mu_ = mu_m;
    s.sigma_ = sigma_m;
    s.mass_ = phi((d_max_m - mu_m) / sigma_m) - phi((d_min_m - mu_m) / sigma_m);
    require(s.mass_ > 1e-6, "truncated Gaussian: [{}, {}] m holds almost none of N({}, {}) m", d_min_m,
            d_max_m, mu_m, sigma_m);
    return s;
  }

  /// Truncated Gaussian whose truncated mean is `mean_m` (the parent mean is solved for).
  static SizeDistribution truncated_gaussian_with_mean(double mean_m, double sigma_m, double d_min_m,
                                                       double d_max_m) {
    require(mean_m > d_min_m && mean_m < d_max_m, "truncated Gaussian mean {} m must lie in ({}, {}) m",
            mean_m, d_min_m, d_max_m);
    // The truncated mean increases monotonically with mu: bisect on a bracket wide enough.
    double lo = d_min_m - 10.0 * sigma_m, hi = d_max_m + 10.0 * sigma_m;
    for (int k = 0; k < 200 && hi - lo > 1e-15 * d_max_m; ++k) {
      const double mid = 0.5 * (lo + hi);
      (truncated_gaussian(mid, sigma_m, d_min_m, d_max_m).mean() < mean_m ? lo : hi) = mid;
    }
    return truncated_gaussian(0.5 * (lo + hi), sigma_m, d_min_m, d_max_m);
  }

  /// Narrowest truncated Gaussian, as a fraction of its window d_max - d_min: moment() integrates
  /// with 4000 Simpson panels, 4 per sigma at this width (a narrower spike falls between nodes).
  static constexpr double min_sigma_of_window = 1e-3;

  /// The paper's sand: 400-800 um, truncated mean 550 um, sigma 50 um (see the file comment).
  static constexpr double paper_d_min_m = 400.0 * units::um, paper_d_max_m = 800.0 * units::um;
  static SizeDistribution paper(double sigma_m = 50.0 * units::um) {
    return truncated_gaussian_with_mean(550.0 * units::um, sigma_m, paper_d_min_m, paper_d_max_m);
  }
  /// Smallest sigma paper() takes [m] (0.4 um).
  static constexpr double paper_min_sigma_m() {
    return min_sigma_of_window * (paper_d_max_m - paper_d_min_m);
  }

  /// Draws uniformly from a given list of diameters (the empirical distribution).
  static SizeDistribution table(std::vector<double> diameters_m) {
    if (diameters_m.empty()) fail("size table is empty: give at least one diameter");
    for (double d : diameters_m)
      require(d > 0.0 && std::isfinite(d), "size table diameter {} m must be positive", d);
    std::sort(diameters_m.begin(), diameters_m.end());
    SizeDistribution s(Kind::table, diameters_m.front(), diameters_m.back());
    s.table_ = std::move(diameters_m);
    return s;
  }

  /// Diameters d_i drawn with number fractions f_i (normalised here; f_i >= 0, some f_i > 0).
  static SizeDistribution table(std::vector<double> diameters_m, const std::vector<double>& fractions) {
    require(fractions.size() == diameters_m.size(), "size table: {} number fractions for {} diameters",
            fractions.size(), diameters_m.size());
    double total = 0.0;
    for (double f : fractions) {
      require(f >= 0.0 && std::isfinite(f), "size table number fraction {} must be >= 0 and finite", f);
      total += f;
    }
    require(total > 0.0, "size table number fractions sum to {}: give at least one positive", total);
    std::vector<std::size_t> order(diameters_m.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](auto a, auto b) { return diameters_m[a] < diameters_m[b]; });
    std::vector<double> sorted, cumulative;
    double sum = 0.0;
    for (auto i : order) {
      sorted.push_back(diameters_m[i]);
      sum += fractions[i] / total;
      cumulative.push_back(sum);
    }
    auto s = table(std::move(sorted));
    s.cumulative_ = std::move(cumulative);
    s.cumulative_.back() = 1.0;
    return s;
  }

  Kind kind() const { return kind_; }
  double d_min() const { return d_min_; }         // m
  double d_max() const { return d_max_; }         // m
  double parent_mean() const { return mu_; }      // m (truncated Gaussian only)
  double parent_sigma() const { return sigma_; }  // m (truncated Gaussian only)

  double sample(Rng& rng) const {
    switch (kind_) {
      case Kind::monodisperse:
        return d_min_;
      case Kind::uniform:
        return rng.uniform(d_min_, d_max_);
      case Kind::truncated_gaussian:
        // Rejection from the parent normal: exact, and cheap for the wide windows used here.
        while (true) {
          const double d = rng.normal(mu_, sigma_);
          if (d >= d_min_ && d <= d_max_) return d;
        }
      case Kind::table: {
        if (!cumulative_.empty()) {  // number fractions
          const double u = rng.uniform();
          const auto k =
              std::size_t(std::upper_bound(cumulative_.begin(), cumulative_.end(), u) - cumulative_.begin());
          return table_[std::min(k, table_.size() - 1)];
        }
        const auto k = std::size_t(rng.uniform() * double(table_.size()));
        return table_[std::min(k, table_.size() - 1)];
      }
    }
    return d_min_;
  }

  /// P(d' <= d).
  double cdf(double d_m) const {
    if (d_m < d_min_) return 0.0;
    if (d_m >= d_max_) return 1.0;
    switch (kind_) {
      case Kind::monodisperse:
        return 1.0;
      case Kind::uniform:
        return (d_m - d_min_) / (d_max_ - d_min_);
      case Kind::truncated_gaussian:
        return (phi((d_m - mu_) / sigma_) - phi((d_min_ - mu_) / sigma_)) / mass_;
      case Kind::table: {
        const auto k = std::size_t(std::upper_bound(table_.begin(), table_.end(), d_m) - table_.begin());
        if (!cumulative_.empty()) return k == 0 ? 0.0 : cumulative_[k - 1];
        return double(k) / double(table_.size());
      }
    }
    return 0.0;
  }

  /// Probability density [1/m] (0 for the discrete kinds, which have no density).
  double pdf(double d_m) const {
    if (d_m < d_min_ || d_m > d_max_) return 0.0;
    if (kind_ == Kind::uniform) return 1.0 / (d_max_ - d_min_);
    if (kind_ == Kind::truncated_gaussian) {
      const double z = (d_m - mu_) / sigma_;
      return std::exp(-0.5 * z * z) / (sigma_ * std::sqrt(2.0 * std::numbers::pi) * mass_);
    }
    return 0.0;
  }

  /// <d^k> [m^k], exact for the discrete kinds and the uniform one; composite Simpson with
  /// 4000 panels for the Gaussian (relative error far below 1e-12 for these smooth integrands).
  double moment(int k) const {
    switch (kind_) {
      case Kind::monodisperse:
        return std::pow(d_min_, k);
      case Kind::uniform:
        return (std::pow(d_max_, k + 1) - std::pow(d_min_, k + 1)) / ((k + 1) * (d_max_ - d_min_));
      case Kind::table: {
        double sum = 0.0;
        for (std::size_t i = 0; i < table_.size(); ++i)
          sum += std::pow(table_[i], k) *
                 (cumulative_.empty() ? 1.0 : cumulative_[i] - (i ? cumulative_[i - 1] : 0.0));
        return cumulative_.empty() ? sum / double(table_.size()) : sum;
      }
      case Kind::truncated_gaussian: {
        const int panels = 4000;
        const double h = (d_max_ - d_min_) / panels;
        double sum = 0.0;
        for (int i = 0; i <= panels; ++i) {
          const double d = d_min_ + i * h;
          const double weight = (i == 0 || i == panels) ? 1.0 : (i % 2 ? 4.0 : 2.0);
          sum += weight * std::pow(d, k) * pdf(d);
        }
        return sum * h / 3.0;
      }
    }
    return 0.0;
  }
  double mean() const { return moment(1); }
  double stddev() const { return std::sqrt(std::max(0.0, moment(2) - mean() * mean())); }

  /// Mean grain volume in D dimensions: disc area pi <d^2>/4 or sphere volume pi <d^3>/6.
  template <int D>
  double mean_grain_volume() const {
    if constexpr (D == 2)
      return std::numbers::pi / 4.0 * moment(2);
    else
      return std::numbers::pi / 6.0 * moment(3);
  }

  std::string describe() const {
    switch (kind_) {
      case Kind::monodisperse:
        return fmt::format("monodisperse d = {:.1f} um", d_min_ / units::um);
      case Kind::uniform:
        return fmt::format("uniform d in [{:.1f}, {:.1f}] um", d_min_ / units::um, d_max_ / units::um);
      case Kind::truncated_gaussian:
        return fmt::format(
            "Gaussian mu = {:.2f} um, sigma = {:.1f} um truncated to [{:.1f}, {:.1f}] um (mean {:.2f} um)",
            mu_ / units::um, sigma_ / units::um, d_min_ / units::um, d_max_ / units::um, mean() / units::um);
      case Kind::table:
        return fmt::format("table of {} diameters", table_.size());
    }
    return {};
  }

 private:
  SizeDistribution(Kind kind, double d_min, double d_max) : kind_(kind), d_min_(d_min), d_max_(d_max) {}
  static double phi(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

  Kind kind_;
  double d_min_, d_max_;
  double mu_ = 0.0, sigma_ = 0.0, mass_ = 1.0;
  std::vector<double> table_;
  std::vector<double> cumulative_;  // table with number fractions: P(d <= table_[i]); empty: equal
};

}  // namespace blastgran::pack
