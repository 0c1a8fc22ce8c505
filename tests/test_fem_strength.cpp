// Mohr-Coulomb ideal elastic-plastic strength of the unreacted solid: the stateless kernels against
// closed forms, and a standing shear wave in the mesh solver against sqrt(G / rho).
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/solid_strength.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/fem/taylor_wave.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

using namespace blastgran::fem;
using blastgran::Mat;
using blastgran::Vec;

TEST_CASE("Jaumann update: uniaxial strain and rigid rotation", "[fem][strength]") {
  const double G = 3e9, rate = -100.0, dt = 1e-8;
  Mat<3> L = Mat<3>::Zero();
  L(0, 0) = rate;  // uniaxial strain rate along x
  Mat<3> S = Mat<3>::Zero();
  for (int k = 0; k < 100; ++k) S = jaumann_update(S, L, G, dt);
  const double strain = rate * 100 * dt;
  // S = 2 G dev(eps): S_xx = 4/3 G eps, S_yy = S_zz = -2/3 G eps (linear, exact to round-off)
  CHECK(S(0, 0) == Approx(4.0 / 3.0 * G * strain).epsilon(1e-12));
  CHECK(S(1, 1) == Approx(-2.0 / 3.0 * G * strain).epsilon(1e-12));
  CHECK(S(2, 2) == Approx(-2.0 / 3.0 * G * strain).epsilon(1e-12));
  CHECK(std::abs(S.trace()) < 1e-6);
  // a spin alone rotates the stress and keeps its invariants; the explicit update grows the norm
  // by (1 + (omega dt)^2) per step, so over 1000 steps of omega dt = 1e-3 the norm changes 1e-3
  Mat<3> spin = Mat<3>::Zero();
  spin(0, 1) = -1e5;
  spin(1, 0) = 1e5;  // omega = 1e5 rad/s about z
  Mat<3> R = S;
  for (int k = 0; k < 1000; ++k) R = jaumann_update(R, spin, G, 1e-8);
  CHECK(R.norm() == Approx(S.norm()).epsilon(2e-3));
  CHECK(std::abs(R.trace()) < 1e-6 * S.norm());
  // a spin about z leaves the zz component untouched
  CHECK(R(2, 2) == Approx(S(2, 2)).epsilon(1e-12));
}

TEST_CASE("Mohr-Coulomb return lands on the yield surface", "[fem][strength]") {
  MohrCoulombStrength mc{3e9, 20e6, 30.0};
  Mat<3> S = Mat<3>::Zero();
  S(0, 0) = 200e6;
  S(1, 1) = -50e6;
  S(2, 2) = -150e6;
  S(0, 1) = S(1, 0) = 40e6;
  const double mean = -100e6;  // 100 MPa confinement
  CHECK(mohr_coulomb_yield(S, mean, mc) > 0.0);
  const Mat<3> R = mohr_coulomb_return(S, mean, mc);
  CHECK(std::abs(mohr_coulomb_yield(R, mean, mc)) < 1e-6 * 20e6);
  // radial: same direction (Lode angle) in the deviatoric plane, trace still zero
  CHECK((R / R.norm() - S / S.norm()).norm() < 1e-12);
  CHECK(std::abs(R.trace()) < 1e-6);
  // closed form for a pure shear S = diag(t, 0, -t): yield at t = c cos(phi) - mean sin(phi)
  const double phi = 30.0 * std::numbers::pi / 180.0;
  Mat<3> shear = Mat<3>::Zero();
  shear(0, 0) = 1e9;
  shear(2, 2) = -1e9;
  CHECK(mohr_coulomb_return(shear, mean, mc)(0, 0) == Approx(20e6 * std::cos(phi) + 100e6 * std::sin(phi)));
  // inside: untouched; beyond the tensile apex: no deviatoric stress
  const Mat<3> small = 1e-3 * S;
  CHECK(mohr_coulomb_return(small, mean, mc) == small);
  CHECK(mohr_coulomb_return(S, 1e9, mc).isZero());
}

namespace {

// A strip of n x 1 square elements whose nodes may move only along y (rollers with normal x on
// every node) and whose ends are fixed: a standing shear wave u_y = U sin(pi x / L) cos(omega t)
// with omega = pi c_s / L, c_s = sqrt(G / rho).
Solver2 shear_strip(const MohrCoulombStrength& strength, int n, double L, double U) {
  const double h = L / n;
  Mesh<2> strip;
  for (int i = 0; i <= n; ++i) strip.nodes.emplace_back(i * h, 0.0);
  for (int i = 0; i <= n; ++i) strip.nodes.emplace_back(i * h, h);
  for (int i = 0; i < n; ++i) strip.elements.push_back({i, i + 1, n + 1 + i + 1, n + 1 + i});
  for (int k = 0; k < 2 * (n + 1); ++k) strip.symmetry.push_back({k, Vec<2>(1, 0)});
  for (int k : {0, n, n + 1, 2 * n + 1}) strip.symmetry.push_back({k, Vec<2>(0, 1)});  // fixed ends
  SolverOptions<2> o;
  o.solid.strength = strength;
  o.detonation_point = Vec<2>(1e6, 0.0);  // never lit: the strip stays unreacted solid
  Solver2 solver(strip, o);
  std::vector<Vec<2>> u(strip.nodes.size());
  for (int k = 0; k < 2 * (n + 1); ++k)
    u[k] = Vec<2>(0.0, U * std::sin(std::numbers::pi * strip.nodes[k].x() / L));
  solver.set_velocities(u);
  return solver;
}

}  // namespace

TEST_CASE("Elastic solid carries a standing shear wave at sqrt(G / rho)", "[fem][strength][solver]") {
  const double G = 3e9, rho = 1630.0, L = 0.1, U = 0.1;  // 0.1 m/s: strain 7e-5, elastic
  const int n = 100;
  MohrCoulombStrength elastic{G, 1e9, 30.0};  // cohesion high enough to stay elastic
  Solver2 solver = shear_strip(elastic, n, L, U);
  const double c_s = std::sqrt(G / rho);
  const double period = 2.0 * L / c_s;
  const int mid = n / 2;
  const double ke0 = solver.kinetic_energy();
  solver.advance_to(0.25 * period);
  // quarter period: all energy is elastic. The sine is an exact discrete eigenmode of the lumped
  // strip; its frequency is low by (k h)^2/24 = 4e-5, so kinetic energy ~ (pi 4e-5 / 2)^2 ke0 remains
  CHECK(solver.kinetic_energy() < 1e-6 * ke0);
  CHECK(solver.element_deviatoric_stress(mid)(0, 1) != 0.0);
  solver.advance_to(0.5 * period);
  // half period: the velocity has reversed, with the amplitude kept (the stress is advanced with
  // the same time-centred velocities as the positions; measured error 1.2e-7)
  CHECK(solver.velocities()[mid].y() == Approx(-U).epsilon(1e-5));
  CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);
}

TEST_CASE("A weak solid yields and dissipates the shear wave", "[fem][strength][solver]") {
  const double G = 3e9, L = 0.1, U = 10.0;  // strain 7e-3: S_xy would reach 22 MPa
  MohrCoulombStrength weak{G, 1e6, 0.0};    // Tresca-like limit, max shear 1 MPa
  Solver2 solver = shear_strip(weak, 100, L, U);
  const double ke0 = solver.kinetic_energy();
  const double period = 2.0 * L / std::sqrt(G / 1630.0);
  solver.advance_to(0.5 * period);
  double s_max = 0;
  for (int e = 0; e < solver.element_count(); ++e) {
    const Mat<3> S = solver.element_deviatoric_stress(e);
    Eigen::SelfAdjointEigenSolver<Mat<3>> eig(S);
    s_max = std::max(s_max, 0.5 * (eig.eigenvalues()(2) - eig.eigenvalues()(0)));
  }
  CHECK(s_max <= 1e6 * (1 + 1e-9));             // the Tresca limit holds
  CHECK(solver.kinetic_energy() < 0.95 * ke0);  // plastic work left the wave
  CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);  // into heat
}

TEST_CASE("Strength of the unreacted solid leaves the detonation unchanged", "[fem][strength][solver]") {
  // The solid ahead of a CJ front is unloaded and burnt zones carry no deviatoric stress, so a
  // Mohr-Coulomb solid changes the Taylor-wave comparison only through the few zones inside the
  // smeared front. Illustrative values (the paper's are unavailable): G = 3.2 GPa (Poisson 0.3 for
  // K = 9.4 GPa), c = 10 MPa, phi = 30 deg.
  DiscMeshOptions mo;
  mo.cells_per_radius = 50;
  mo.sector_angle_deg = 90;
  const auto mesh = disc_mesh(mo);
  auto l1 = [&](const MohrCoulombStrength& strength) {
    SolverOptions<2> o;
    o.solid.strength = strength;
    Solver2 solver(mesh, o);
    const double t = 0.9 * mo.radius_m / solver.material().detonation_velocity();
    solver.advance_to(t);
    const auto p = solver.profile();
    const TaylorWave wave(Jwl{}, RadialGeometry::cylindrical);
    CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);
    return compare_with_taylor_wave(wave, t, p.r_m, p.volume, p.p_Pa, p.u_m_s, p.rho_kg_m3, mo.radius_m / 50)
        .l1_pressure;
  };
  const double bulk_only = l1({}), with_strength = l1({3.2e9, 10e6, 30.0});
  INFO("L1(p) bulk-only " << bulk_only << ", with strength " << with_strength);
  CHECK(with_strength == Approx(bulk_only).epsilon(0.005));  // measured 0.13 %
}
