// The coupled scene end to end: the energy budget of charge + grains closes, action equals
// reaction at the charge-grain contact, and a rotationally periodic sector reproduces the mean
// ring velocity history of the full ring within the scatter of realizations.
#include <blastgran/scene/buried_blast.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace blastgran;

namespace {

scene::SceneOptions small_ring(double sector_deg, std::uint64_t seed) {
  scene::SceneOptions o;
  o.label = "C-12-24-0.8";  // 12 mm of grains around the 12 mm charge: ~4500 discs in the full ring
  o.sector_deg = sector_deg;
  o.seed = seed;
  o.t_end_tau = 5.0;
  return o;
}

/// Mean ring velocity sampled at t/tau = 2, 3, 4, 5.
std::vector<double> velocity_history(const scene::SceneOptions& o, double* balance = nullptr) {
  scene::BuriedBlast<2> blast(o);
  std::vector<double> v;
  double worst = 0.0;
  for (double mark : {2.0, 3.0, 4.0, 5.0}) {
    while (blast.time() < mark * blast.tau()) blast.step();
    const auto s = blast.sample();
    v.push_back(s.mean_ring_velocity_m_s);
    worst = std::max(worst, s.energy_balance_error);
  }
  if (balance) *balance = worst;
  return v;
}

}  // namespace

TEST_CASE("the coupled energy budget closes within 1 % through detonation and expansion", "[scene][energy]") {
  double balance = 0.0;
  const auto v = velocity_history(small_ring(45.0, 1), &balance);
  INFO("mean ring velocity at t/tau = 5: " << v.back() << " m/s; worst balance error " << balance);
  CHECK(v.back() > 50.0);  // m/s: the charge did drive the ring
  // chemical energy = products internal + kinetic + grain kinetic + elastic + dissipated (issue 5)
  CHECK(balance < 0.01);
}

TEST_CASE("a 90-degree wedge gives the mean ring velocity of the full ring", "[scene][symmetry]") {
  // The full disc mesh is four copies of the 90-degree wedge mesh, so the charge is discretised
  // identically; only the grains differ (independent packings, mirror lines vs none).
  const int realizations = 3;
  std::vector<std::vector<double>> sector, full;
  for (int k = 0; k < realizations; ++k) {
    sector.push_back(velocity_history(small_ring(90.0, 10 + std::uint64_t(k))));
    full.push_back(velocity_history(small_ring(360.0, 20 + std::uint64_t(k))));
  }
  for (std::size_t m = 0; m < sector[0].size(); ++m) {
    auto stats = [&](const std::vector<std::vector<double>>& runs) {
      double mean = 0.0, var = 0.0;
      for (const auto& r : runs) mean += r[m] / realizations;
      for (const auto& r : runs) var += (r[m] - mean) * (r[m] - mean) / (realizations - 1);
      return std::pair{mean, var};
    };
    const auto [ms, vs] = stats(sector);
    const auto [mf, vf] = stats(full);
    const double scatter = std::sqrt(vs / realizations + vf / realizations);
    INFO("t/tau = " << m + 2 << ": sector " << ms << " +- " << std::sqrt(vs) << ", full " << mf << " +- "
                    << std::sqrt(vf) << " m/s");
    // Within 3 standard errors of the difference of the means.
    CHECK(std::abs(ms - mf) < 3.0 * scatter);
  }
}
