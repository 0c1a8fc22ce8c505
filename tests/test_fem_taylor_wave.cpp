// The library's exact Taylor wave against the independent Python/scipy solution in
// shared/reference/taylor_{planar,cylindrical,spherical}.csv and the README table.
#include <blastgran/fem/taylor_wave.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace blastgran::fem;

namespace {

struct Row {
  double xi, p, u, rho;
};

std::vector<Row> read_reference(const std::string& name) {
  std::ifstream file(std::string(BLASTGRAN_SHARED_DIR) + "/reference/taylor_" + name + ".csv");
  REQUIRE(file.good());
  std::vector<Row> rows;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    rows.push_back({v[0], v[1], v[2], v[3]});
  }
  return rows;
}

}  // namespace

TEST_CASE("Taylor wave matches the reference profiles", "[fem][taylor]") {
  const Jwl jwl;
  struct Case {
    RadialGeometry g;
    const char* name;
    double xi0, p_core_over_pcj, rho_core, xi_half;
  };
  // README table (class B): xi0, p_core/P_CJ, rho_core, xi at p = P_CJ/2
  const Case cases[] = {{RadialGeometry::planar, "planar", 0.52197, 0.26855, 1460.4, 0.73642},
                        {RadialGeometry::cylindrical, "cylindrical", 0.49071, 0.22463, 1385.6, 0.83992},
                        {RadialGeometry::spherical, "spherical", 0.47093, 0.20068, 1340.3, 0.89297}};
  for (const auto& c : cases) {
    SECTION(c.name) {
      const TaylorWave wave(jwl, c.g);
      const double pcj = wave.cj().P_Pa;
      CHECK(wave.xi_core() == Approx(c.xi0).margin(2e-5));  // printed to 5 decimals
      CHECK(wave.core_pressure() / pcj == Approx(c.p_core_over_pcj).margin(2e-5));
      CHECK(wave.core_density() == Approx(c.rho_core).margin(0.1));
      // half-pressure point by bisection on the library's profile
      double lo = wave.xi_core(), hi = 1.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (wave.at(mid).p_Pa < 0.5 * pcj ? lo : hi) = mid;
      }
      CHECK(lo == Approx(c.xi_half).margin(2e-5));
      // pointwise against the csv: the csv is itself linearly interpolated from its ODE points,
      // so allow 2e-4 relative away from the front and 2e-3 in the last 1 % where p has an
      // infinite slope (j > 0) and any interpolation differs at that level.
      double worst_bulk = 0, worst_front = 0;
      for (const auto& row : read_reference(c.name)) {
        const auto s = wave.at(row.xi);
        const double e = std::abs(s.p_Pa - row.p) / pcj;
        const double eu = std::abs(s.u_m_s - row.u) / wave.cj().u_m_s;
        const double er = std::abs(s.rho_kg_m3 - row.rho) / row.rho;
        (row.xi < 0.99 ? worst_bulk : worst_front) =
            std::max({row.xi < 0.99 ? worst_bulk : worst_front, e, eu, er});
      }
      CHECK(worst_bulk < 2e-4);
      CHECK(worst_front < 2e-3);
      // ahead of the front: unreacted explosive at rest
      CHECK(wave.at(1.001).p_Pa == 0.0);
      CHECK(wave.at(1.001).rho_kg_m3 == 1630.0);
    }
  }
}

TEST_CASE("Taylor-wave comparison of the exact profile with itself is exact", "[fem][taylor]") {
  const Jwl jwl;
  const TaylorWave wave(jwl, RadialGeometry::spherical);
  const double t = 10e-6, front = wave.detonation_velocity() * t;
  std::vector<double> r, vol, p, u, rho;
  const int n = 400;
  for (int i = 0; i < n + 40; ++i) {  // 40 unreacted zones ahead of the front
    const double rc = (i + 0.5) * front / n;
    const auto s = wave.at(rc / front);
    r.push_back(rc);
    vol.push_back(rc * rc);
    p.push_back(s.p_Pa);
    u.push_back(s.u_m_s);
    rho.push_back(s.rho_kg_m3);
  }
  auto cmp = compare_with_taylor_wave(wave, t, r, vol, p, u, rho, front / n);
  CHECK(cmp.l1_pressure == 0.0);
  CHECK(cmp.zones == n);
  CHECK(cmp.core_pressure_error == Approx(0.0).margin(1e-14));
  CHECK(cmp.front_radius_m == Approx(front).margin(2 * front / n));
  // a 1 % pressure bias gives L1 = 1 %
  for (auto& x : p) x *= 1.01;
  cmp = compare_with_taylor_wave(wave, t, r, vol, p, u, rho, front / n);
  CHECK(cmp.l1_pressure == Approx(0.01).epsilon(1e-9));
}
