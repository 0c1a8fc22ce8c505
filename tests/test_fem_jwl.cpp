// JWL EOS, CJ state and principal isentrope of LLNL TNT against shared/reference/tnt_jwl.md
// (numbers printed by shared/reference/tnt_jwl.py, an independent Python/scipy implementation).
#include <blastgran/fem/jwl.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using blastgran::fem::Jwl;
using blastgran::fem::JwlParameters;

TEST_CASE("JWL pressure of the constant-volume explosion state", "[fem][jwl]") {
  const Jwl jwl;
  // tnt_jwl.md: p(V=1, E=E0) = 8.3841 GPa, class A (closed form). The printed digits are 5;
  // evaluate the closed form independently here and compare to 1e-9 relative.
  const double w = 0.30;
  const double expected =
      371.2e9 * (1 - w / 4.15) * std::exp(-4.15) + 3.231e9 * (1 - w / 0.95) * std::exp(-0.95) + w * 7.0e9;
  CHECK(jwl.pressure(1.0, 7.0e9) == Approx(expected).epsilon(1e-12));
  CHECK(jwl.pressure(1.0, 7.0e9) == Approx(8.3841e9).epsilon(0.5e-4));  // printed digits
  // E0/rho0 = 4.2945 MJ/kg (class A, printed digits)
  CHECK(jwl.E0() / jwl.rho0() == Approx(4.2945e6).epsilon(2e-5));
}

TEST_CASE("JWL derivatives agree with finite differences", "[fem][jwl]") {
  const Jwl jwl;
  for (double V : {0.7, 1.0, 2.5, 7.0}) {
    const double E = 5e9 / V;
    const double h = 1e-6 * V;
    const double fd = (jwl.pressure(V + h, E) - jwl.pressure(V - h, E)) / (2 * h);
    // central difference, truncation ~ h^2 p''' ~ 1e-12 relative; round-off ~ 1e-16 p / h
    CHECK(jwl.dp_dV(V, E) == Approx(fd).epsilon(1e-7));
  }
}

TEST_CASE("CJ state of LLNL TNT from Rayleigh-line / Hugoniot tangency", "[fem][jwl]") {
  const Jwl jwl;
  const auto cj = jwl.cj_state();
  // tnt_jwl.md tolerances: V_CJ 1e-5 abs, D 0.1 m/s, P_CJ 1e-4 rel, u and c 0.5 m/s, gamma 1e-4.
  CHECK(cj.V == Approx(0.73169).margin(1e-5));
  CHECK(cj.D_m_s == Approx(6929.4).margin(0.1));
  CHECK(cj.P_Pa == Approx(20.9997e9).epsilon(1e-4));
  CHECK(cj.u_m_s == Approx(1859.2).margin(0.5));
  CHECK(cj.c_m_s == Approx(5070.1).margin(0.5));
  CHECK(cj.gamma == Approx(2.7270).margin(1e-4));
  CHECK(cj.E_J_m3 == Approx(9.8172e9).epsilon(2e-5));
  // Sonic condition c = D - u at CJ (to 0.1 m/s per the reference; here it is the root condition).
  CHECK(cj.c_m_s == Approx(cj.D_m_s - cj.u_m_s).margin(0.1));
  // Issue 4 bar against the tabulated handbook values: P within 2 %, D within 1 %.
  CHECK(cj.P_Pa == Approx(jwl.parameters().P_cj_table_Pa).epsilon(0.02));
  CHECK(cj.D_m_s == Approx(jwl.parameters().D_table_m_s).epsilon(0.01));
  // Tangency = minimum of the Rayleigh velocity over the Hugoniot: independent of the sonic root.
  for (double dV : {-0.02, -0.005, 0.005, 0.02}) CHECK(jwl.rayleigh_velocity(cj.V + dV) > cj.D_m_s);
}

TEST_CASE("Principal isentrope of LLNL TNT", "[fem][jwl]") {
  const Jwl jwl;
  const auto cj = jwl.cj_state();
  const auto s = jwl.principal_isentrope();
  CHECK(s.C_Pa == Approx(1.04523e9).epsilon(1e-5));  // class B, 1e-5 rel
  CHECK(s.pressure(1.0) == Approx(8.147e9).epsilon(1e-4));
  CHECK(s.energy(1.0) == Approx(6.209e9).epsilon(1e-4));
  // E_s(V_CJ) equals the Hugoniot energy E_CJ: not imposed by the construction of C.
  CHECK(s.energy(cj.V) == Approx(cj.E_J_m3).epsilon(1e-6));
  // Expansion work per mass, tnt_jwl.md: 4.0716 MJ/kg at V=2.2, 4.8279 at V=7 (printed digits).
  CHECK((s.energy(cj.V) - s.energy(2.2)) / jwl.rho0() == Approx(4.0716e6).epsilon(3e-5));
  CHECK((s.energy(cj.V) - s.energy(7.0)) / jwl.rho0() == Approx(4.8279e6).epsilon(3e-5));
  // On the isentrope the JWL p(V, E_s(V)) equals p_s(V) (consistency of the two forms).
  for (double V : {0.8, 1.5, 4.0, 10.0})
    CHECK(jwl.pressure(V, s.energy(V)) == Approx(s.pressure(V)).epsilon(1e-10));
  // The EOS sound speed on the isentrope equals the isentrope's -V^2/rho0 dp_s/dV.
  for (double V : {0.8, 1.5, 4.0})
    CHECK(jwl.sound_speed(V, s.energy(V)) == Approx(s.sound_speed(V)).epsilon(1e-10));
}

TEST_CASE("Principal isentrope against the tabulated reference csv", "[fem][jwl]") {
  std::ifstream file(std::string(BLASTGRAN_SHARED_DIR) + "/reference/tnt_jwl_isentrope.csv");
  REQUIRE(file.good());
  const Jwl jwl;
  const auto s = jwl.principal_isentrope();
  std::string line;
  int rows = 0;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'V') continue;
    std::stringstream ss(line);
    std::vector<double> v;
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    REQUIRE(v.size() == 6);
    // csv printed with 7 significant digits (p, E) and V with 6 decimals: 2e-6 relative covers both.
    CHECK(s.pressure(v[0]) == Approx(v[2]).epsilon(1e-5));
    CHECK(s.energy(v[0]) == Approx(v[3]).epsilon(1e-5));
    CHECK(s.sound_speed(v[0]) == Approx(v[4]).epsilon(1e-5));
    ++rows;
  }
  CHECK(rows > 60);
}

TEST_CASE("JWL rejects unphysical parameters", "[fem][jwl]") {
  auto bad = JwlParameters::llnl_tnt();
  bad.omega = 1.5;
  CHECK_THROWS_AS(Jwl(bad), blastgran::InputError);
  CHECK_THROWS_WITH(Jwl(bad), Catch::Contains("omega = 1.5"));
}
