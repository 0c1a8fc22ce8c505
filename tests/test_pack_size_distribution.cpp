// pack/size_distribution.hpp: moments against the reference README, KS tests of the sampler.
#include <blastgran/pack/size_distribution.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

using namespace blastgran;
using pack::SizeDistribution;

namespace {

// Independent CDF of N(mu, sigma) truncated to [lo, hi], written from the definition.
double truncated_normal_cdf(double d, double mu, double sigma, double lo, double hi) {
  const auto Phi = [](double z) { return 0.5 * (1.0 + std::erf(z / std::sqrt(2.0))); };
  if (d <= lo) return 0.0;
  if (d >= hi) return 1.0;
  return (Phi((d - mu) / sigma) - Phi((lo - mu) / sigma)) / (Phi((hi - mu) / sigma) - Phi((lo - mu) / sigma));
}

// Kolmogorov-Smirnov statistic D_n = sup |F_n(d) - F(d)| of sorted samples against cdf.
template <class Cdf>
double ks_statistic(std::vector<double> samples, Cdf cdf) {
  std::sort(samples.begin(), samples.end());
  const double n = double(samples.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double f = cdf(samples[i]);
    worst = std::max({worst, std::abs(double(i + 1) / n - f), std::abs(f - double(i) / n)});
  }
  return worst;
}

// Critical value of D_n at significance 0.001 (asymptotic Kolmogorov distribution:
// P(sqrt(n) D_n > 1.9495) = 0.001). A correct sampler fails this once in a thousand seeds; the
// seeds below are fixed, so the test is deterministic.
double ks_critical_0001(std::size_t n) {
  return 1.9495 / std::sqrt(double(n));
}

}  // namespace

TEST_CASE("paper distribution: truncated mean 550 um with sigma 50 um (reference README)") {
  const auto psd = SizeDistribution::paper();
  CHECK(psd.mean() == Approx(550e-6).epsilon(1e-10));
  // Reference: mu = 549.78 um (printed to 0.01 um), mean disc area 0.23952 mm^2, mean sphere
  // volume 0.08925 mm^3 (both printed to 5 digits: tolerance half a unit of the last digit).
  CHECK(psd.parent_mean() == Approx(549.78e-6).margin(0.005e-6));
  CHECK(psd.mean_grain_volume<2>() == Approx(0.23952e-6).margin(0.000005e-6));
  CHECK(psd.mean_grain_volume<3>() == Approx(0.08925e-9).margin(0.000005e-9));
  // The sigma = 100 um alternative of the README: mu = 533.05 um, 0.24305 mm^2, 0.09324 mm^3.
  const auto wide = SizeDistribution::paper(100e-6);
  CHECK(wide.parent_mean() == Approx(533.05e-6).margin(0.005e-6));
  CHECK(wide.mean_grain_volume<2>() == Approx(0.24305e-6).margin(0.000005e-6));
  CHECK(wide.mean_grain_volume<3>() == Approx(0.09324e-9).margin(0.000005e-9));
}

TEST_CASE("truncated Gaussian samples pass a KS test against the exact truncated CDF") {
  const auto psd = SizeDistribution::paper();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Rng rng(seed);
    std::vector<double> d(20000);
    for (auto& x : d) x = psd.sample(rng);
    CHECK(*std::min_element(d.begin(), d.end()) >= 400e-6);
    CHECK(*std::max_element(d.begin(), d.end()) <= 800e-6);
    const double stat = ks_statistic(
        d, [&](double x) { return truncated_normal_cdf(x, psd.parent_mean(), 50e-6, 400e-6, 800e-6); });
    CHECK(stat < ks_critical_0001(d.size()));
  }
  // And the library's own cdf agrees with the independent one.
  for (double x = 390e-6; x < 810e-6; x += 7e-6)
    CHECK(psd.cdf(x) ==
          Approx(truncated_normal_cdf(x, psd.parent_mean(), 50e-6, 400e-6, 800e-6)).margin(1e-12));
}

TEST_CASE("the KS test has power: a shifted distribution fails it") {
  const auto psd = SizeDistribution::paper();
  Rng rng(4);
  std::vector<double> d(20000);
  for (auto& x : d) x = psd.sample(rng) + 3e-6;  // 3 um shift, 6 % of sigma
  const double stat = ks_statistic(d, [&](double x) { return psd.cdf(x); });
  CHECK(stat > ks_critical_0001(d.size()));
}

TEST_CASE("uniform, monodisperse and table distributions") {
  const auto uniform = SizeDistribution::uniform(400e-6, 800e-6);
  Rng rng(5);
  std::vector<double> d(20000);
  for (auto& x : d) x = uniform.sample(rng);
  CHECK(ks_statistic(d, [](double x) { return std::clamp((x - 400e-6) / 400e-6, 0.0, 1.0); }) <
        ks_critical_0001(d.size()));
  CHECK(uniform.moment(3) ==
        Approx((std::pow(800e-6, 4) - std::pow(400e-6, 4)) / (4 * 400e-6)).epsilon(1e-12));

  const auto mono = SizeDistribution::monodisperse(550e-6);
  CHECK(mono.sample(rng) == 550e-6);
  CHECK(mono.stddev() == 0.0);

  // A table of two sizes in proportion 1:3: the sampled fraction of the small size is
  // binomial, mean 0.25, sigma = sqrt(0.25 * 0.75 / 20000) = 0.0031; allow 4 sigma.
  const auto table = SizeDistribution::table({400e-6, 600e-6, 600e-6, 600e-6});
  std::size_t small = 0;
  for (int i = 0; i < 20000; ++i) small += table.sample(rng) == 400e-6;
  CHECK(double(small) / 20000 == Approx(0.25).margin(4 * 0.0031));
  CHECK(table.mean() == Approx(550e-6).epsilon(1e-12));
  CHECK(table.cdf(500e-6) == 0.25);
  CHECK_THROWS_AS(SizeDistribution::uniform(800e-6, 400e-6), InputError);
  CHECK_THROWS_AS(SizeDistribution::table({}), InputError);
}

TEST_CASE("sampling is bit-reproducible from the seed") {
  const auto psd = SizeDistribution::paper();
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = psd.sample(a);
    CHECK(x == psd.sample(b));
    differs = differs || x != psd.sample(c);
  }
  CHECK(differs);
}
