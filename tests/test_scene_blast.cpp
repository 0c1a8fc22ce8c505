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

TEST_CASE("the coupled energy budget closes within 0.3 % through detonation and expansion",
          "[scene][energy]") {
  double balance = 0.0;
  const auto v = velocity_history(small_ring(45.0, 1), &balance);
  INFO("mean ring velocity at t/tau = 5: " << v.back() << " m/s; worst balance error " << balance);
  CHECK(v.back() > 50.0);  // m/s: the charge did drive the ring
  // chemical energy = products internal + kinetic + grain kinetic + elastic + dissipated (issue 5).
  // This run sits at 1.3e-3 (the 22.5-degree wedges below at 1.5e-3, the default scene at 1.7e-3):
  // 3e-3 leaves a factor 2 for seeds and compilers; the former 1 % let a missing term of 0.8 %
  // of the chemical energy pass.
  CHECK(balance < 3e-3);
}

TEST_CASE("with the Hertzian normal spring the coupled budget closes as well", "[scene][energy][hertz]") {
  // The sensitivity level of docs/results/tew_t: the springs store 2 k delta^2 / 5 (k the secant
  // stiffness), the dashpot follows k. A wrong energy (k delta^2 / 2) shows: 9.7e-3 against 1.4e-3.
  auto o = small_ring(45.0, 1);
  o.normal_law = "hertz";
  double balance = 0.0;
  const auto hertz = velocity_history(o, &balance);
  const auto hooke = velocity_history(small_ring(45.0, 1));
  INFO("V_mean at t/tau = 5: hertz " << hertz.back() << " m/s, hooke " << hooke.back() << " m/s; balance "
                                     << balance);
  CHECK(balance < 3e-3);  // the linear law's bound above
  // The same packing and charge: the law changes the ring's response, not the drive's scale.
  CHECK(hertz.back() == Approx(hooke.back()).epsilon(0.3));
  CHECK(hertz.back() != hooke.back());  // and the option does reach the grains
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

// ---- the smaller reductions: 2D wedges below 45 deg, the 3D 1/48 domain ----------------------
//
// At the scenes' default charge resolution (5 cells per radius) the charge meshes of different
// reductions are different coarse discretisations: measured over 4 seeds of C-12-24-0.8, the
// 22.5-degree wedge's mean ring velocity is 51 +- 1 m/s at t = 2 tau against 42 +- 1 m/s for the
// 90-degree wedge (45 deg: 57 +- 1), converging to 572 +- 2 vs 566 +- 1 m/s at 5 tau; at 20 cells
// per radius all three agree (105 m/s at 2 tau, 577-584 m/s at 5 tau). The grain reduction is
// exact in the statistical sense; the charge-mesh difference is a discretisation error of the
// charge. So the equivalence tests below resolve the charge (20 cells in 2D, 12 in 3D), and the
// defaults stay at 90 deg / octant with 5 cells.

namespace {

/// Mean radial grain velocity at the given times [s].
template <int D>
std::vector<double> history(const scene::SceneOptions& o, const std::vector<double>& times_s,
                            double* balance = nullptr) {
  scene::BuriedBlast<D> blast(o);
  std::vector<double> v;
  double worst = 0.0;
  for (double t : times_s) {
    while (blast.time() < t) blast.step();
    const auto s = blast.sample();
    v.push_back(s.mean_ring_velocity_m_s);
    worst = std::max(worst, s.energy_balance_error);
  }
  if (balance) *balance = worst;
  return v;
}

/// Mean and standard error of the mean at each sample over the realizations.
std::vector<std::pair<double, double>> statistics(const std::vector<std::vector<double>>& runs) {
  std::vector<std::pair<double, double>> out;
  const double n = static_cast<double>(runs.size());
  for (std::size_t m = 0; m < runs[0].size(); ++m) {
    double mean = 0.0, var = 0.0;
    for (const auto& r : runs) mean += r[m] / n;
    for (const auto& r : runs) var += (r[m] - mean) * (r[m] - mean) / (n - 1);
    out.push_back({mean, std::sqrt(var / n)});
  }
  return out;
}

/// The reduced and the larger domain agree at every sample within 3 standard errors of the
/// difference of their means (independent packings: the scatter of realizations is the noise).
void check_same_history(const std::vector<std::vector<double>>& reduced,
                        const std::vector<std::vector<double>>& larger, const char* what,
                        double charge_allowance = 0.0) {
  const auto a = statistics(reduced), b = statistics(larger);
  for (std::size_t m = 0; m < a.size(); ++m) {
    const double scatter = std::hypot(a[m].second, b[m].second);
    INFO(what << ", sample " << m << ": " << a[m].first << " +- " << a[m].second << " vs " << b[m].first
              << " +- " << b[m].second << " m/s");
    CHECK(b[m].first > 10.0);  // m/s: the grains are moving (a comparison of rest states proves nothing)
    CHECK(std::abs(a[m].first - b[m].first) < 3.0 * scatter + charge_allowance * b[m].first);
  }
}

}  // namespace

TEST_CASE("a 22.5-degree wedge gives the mean ring velocity of the 90-degree wedge",
          "[scene][symmetry][wedge]") {
  std::vector<std::vector<double>> narrow, quadrant;
  double balance = 0.0;
  std::vector<double> times;
  for (double mark : {2.0, 3.0, 4.0, 5.0})
    times.push_back(mark * 1.0386e-6);  // t/tau for C-12-24: tau = 1.04 us
  for (std::uint64_t k = 0; k < 3; ++k) {
    auto narrow_o = small_ring(22.5, 30 + k), quadrant_o = small_ring(90.0, 40 + k);
    // 20 radial layers; the automatic facets (about 4 grain diameters) on both meshes: the kite
    // quadrant's core block and the polar wedge's arc widths are chosen for the same facet size.
    narrow_o.charge_cells = quadrant_o.charge_cells = 20;
    double b = 0.0;
    narrow.push_back(history<2>(narrow_o, times, &b));
    balance = std::max(balance, b);
    quadrant.push_back(history<2>(quadrant_o, times));
  }
  INFO("worst energy balance error of the 22.5-degree runs " << balance);
  CHECK(balance < 3e-3);  // as the 45-degree wedge (the energy test above); measured 1.5e-3
  check_same_history(narrow, quadrant, "22.5 vs 90 deg");
}

TEST_CASE("the 1/48 domain gives the mean shell velocity of the octant", "[scene][symmetry][ball48]") {
  auto shell = [](const std::string& domain, std::uint64_t seed) {
    scene::SceneOptions o;
    o.label = "S-12-14-0.55";  // a 2 mm shell: ~3500 grains in the octant, ~600 in the 1/48 domain
    o.domain = domain;
    o.seed = seed;
    o.charge_cells = 12;
    o.charge_inner_fraction = 0.5;  // the meshes the 3 % allowance below was measured on
    return o;
  };
  const std::vector<double> times{3e-6, 4e-6, 5e-6};  // s: the detonation reaches R_in at 1.7 us
  std::vector<std::vector<double>> reduced, octant;
  double balance = 0.0;
  for (std::uint64_t k = 0; k < 2; ++k) {
    double b = 0.0;
    reduced.push_back(history<3>(shell("1/48", 50 + k), times, &b));
    balance = std::max(balance, b);
    octant.push_back(history<3>(shell("octant", 60 + k), times));
  }
  INFO("worst energy balance error of the 1/48 runs " << balance);
  CHECK(balance < 5e-4);  // measured 1.0e-4 over two seeds: a factor 5 (the 3D shells sit lower)
  // Not equivalent within the seed scatter: the 1/48 shell moves 2.0-2.6 % slower (1862 +- 3 vs
  // 1901 +- 1 m/s at 3 us over 3 seeds; the thin shell scatters by 0.1 %). That is the charge
  // meshes' difference, not the grains': at 12 cells per radius the bare 1/48 charge carries 1.9 %
  // less kinetic energy than the octant at 1.5 R/D (test_fem_solver [ball48]; 0.3 % at 24 cells,
  // where the scene's facets get smaller than a grain). Admit 3 % for it on top of the scatter.
  check_same_history(reduced, octant, "1/48 vs octant", 0.03);
}
