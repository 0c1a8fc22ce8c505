// 2D plane-strain Lagrangian FEM charge: cylinder detonation against the exact Taylor wave and
// against the 1D radial charge, conservation of energy and momentum, rest state, the coupling
// API, and the failure modes.
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/fem/taylor_wave.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

using namespace blastgran::fem;
using blastgran::NumericalError;
using blastgran::Vec;

namespace {

constexpr double kRadius_m = 0.012;

Mesh<2> disc(int cells, double sector_deg) {
  DiscMeshOptions o;
  o.radius_m = kRadius_m;
  o.cells_per_radius = cells;
  o.sector_angle_deg = sector_deg;
  return disc_mesh(o);
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (at <= x.front()) return y.front();
  if (at >= x.back()) return y.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), at) - x.begin());
  const double w = (at - x[k - 1]) / (x[k] - x[k - 1]);
  return (1 - w) * y[k - 1] + w * y[k];
}

struct Detonation {
  TaylorComparison cmp;
  double energy_error;
  double l1_vs_radial;  // sum |p_2D - p_1D(r)| dA / sum p_1D dA over r <= D t
};

/// Detonates `solver` (a disc quadrant or a ball octant of radius kRadius_m) from the centre to
/// t = 0.9 R/D; compares with the exact Taylor wave and with the 1D radial charge of `cells`.
template <int D>
Detonation detonate(Solver<D>& solver, int cells) {
  constexpr auto geometry = D == 2 ? RadialGeometry::cylindrical : RadialGeometry::spherical;
  const double t = 0.9 * kRadius_m / solver.material().detonation_velocity();
  solver.advance_to(t);
  const auto p = solver.profile();
  const TaylorWave wave(Jwl{}, geometry);
  Detonation d;
  d.cmp = compare_with_taylor_wave(wave, t, p.r_m, p.volume, p.p_Pa, p.u_m_s, p.rho_kg_m3, kRadius_m / cells);
  d.energy_error = solver.total_energy() / solver.initial_energy() - 1.0;
  RadialChargeOptions ro;
  ro.geometry = geometry;
  ro.cells = cells;
  ro.radius_m = kRadius_m;
  RadialCharge radial(ro);
  radial.advance_to(t);
  const auto q = radial.profile();
  double diff = 0, norm = 0;
  for (std::size_t e = 0; e < p.r_m.size(); ++e) {
    if (p.r_m[e] > 0.9 * kRadius_m) continue;
    const double p1 = interpolate(q.r_m, q.p_Pa, p.r_m[e]);
    diff += std::abs(p.p_Pa[e] - p1) * p.volume[e];
    norm += p1 * p.volume[e];
  }
  d.l1_vs_radial = diff / norm;
  return d;
}

Detonation detonate_quadrant(int cells) {
  Solver2 solver(disc(cells, 90), SolverOptions<2>{});
  return detonate<2>(solver, cells);
}

}  // namespace

TEST_CASE("2D cylinder detonation converges to the Taylor wave and agrees with the 1D charge",
          "[fem][solver][taylor]") {
  std::map<int, Detonation> runs;
  for (int n : {50, 100, 200}) runs[n] = detonate_quadrant(n);
  for (const auto& [n, d] : runs) {
    INFO(n << " cells/radius: L1(p) = " << d.cmp.l1_pressure << " L1(u) = " << d.cmp.l1_velocity << " core "
           << d.cmp.core_pressure_error
           << " front - Dt = " << (d.cmp.front_radius_m - 0.9 * kRadius_m) * n / kRadius_m
           << " h, 2D vs 1D L1 = " << d.l1_vs_radial);
    CHECK(std::abs(d.energy_error) < 1e-12);  // compatible update: round-off over < 1000 cycles
    CHECK(std::abs(d.cmp.core_pressure_error) < 0.02);
    CHECK(std::abs(d.cmp.front_radius_m - 0.9 * kRadius_m) <= 2.0 * kRadius_m / n + 1e-12);
    // Same problem, same zone size along the radius: the 2D and 1D solutions differ by less than
    // either differs from the exact wave (both smear the front the same way).
    CHECK(d.l1_vs_radial < 0.3 * d.cmp.l1_pressure);  // measured 0.14-0.19
  }
  CHECK(runs[200].cmp.l1_pressure <= 0.05);  // README pass bar at 200 elements per radius
  for (int n : {50, 100}) {
    const double order = std::log2(runs[n].cmp.l1_pressure / runs[2 * n].cmp.l1_pressure);
    INFO("observed order " << n << " -> " << 2 * n << ": " << order);
    CHECK(order > 0.8);
    CHECK(order < 1.5);
  }
}

// 120 000 elements, about 10 s: run with `test_fem_solver "[.slow]"`.
TEST_CASE("2D cylinder detonation at 400 elements per radius", "[.slow][fem][solver][taylor]") {
  const auto d = detonate_quadrant(400);
  INFO("L1(p) = " << d.cmp.l1_pressure << ", 2D vs 1D " << d.l1_vs_radial);
  CHECK(d.cmp.l1_pressure <= 0.025);
  CHECK(std::abs(d.energy_error) < 1e-11);
}

TEST_CASE("Full disc conserves momentum and energy through detonation and expansion",
          "[fem][solver][energy]") {
  Solver2 solver(disc(30, 360), SolverOptions<2>{});
  // 3 R/D: detonation, reflection at the free surface, expansion to about twice the radius
  solver.advance_to(3.0 * kRadius_m / solver.material().detonation_velocity());
  const auto P = solver.momentum();
  INFO("momentum " << P.transpose() << " vs scale " << solver.momentum_scale() << ", steps "
                   << solver.steps());
  CHECK(P.norm() < 1e-13 * solver.momentum_scale());  // round-off
  CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);
  CHECK(solver.kinetic_energy() > 0.3 * solver.initial_energy());
  double r_max = 0;
  for (const auto& x : solver.positions()) r_max = std::max(r_max, x.norm());
  CHECK(r_max > 1.5 * kRadius_m);
}

TEST_CASE("Uniform products in a rigid box stay at rest", "[fem][solver][rest]") {
  for (double sector : {360.0, 90.0}) {
    SolverOptions<2> o;
    o.detonate = false;  // burnt products at V = 1, E = E0: p = 8.3841 GPa everywhere
    o.boundary = OuterBoundary::rigid;
    Solver2 box(disc(20, sector), o);
    for (int k = 0; k < 1000; ++k) box.step(o.cfl * box.stable_time_step());
    double u_max = 0;
    for (const auto& u : box.velocities()) u_max = std::max(u_max, u.norm());
    INFO("sector " << sector << ": max |u| = " << u_max << " m/s after 1000 steps");
    // nodal pressure forces cancel up to round-off of p dA/dx ~ 1e-16 p h; 1e-6 m/s vs c ~ 4 km/s
    CHECK(u_max < 1e-6);
    CHECK(box.element_pressure(0) == Approx(8.3841e9).epsilon(1e-4));
  }
}

TEST_CASE("Threaded and serial runs are bitwise identical", "[fem][solver][threads]") {
  // 4800 elements: above Solver::kParallelElements, so with threads = 2 the loops run on two OpenMP
  // threads when built with OpenMP. Nodes gather their corner forces in a fixed order, so the thread count
  // cannot change a single bit.
  auto run = [](int threads) {
    SolverOptions<2> o;
    o.threads = threads;
    Solver2 solver(disc(80, 90), o);
    for (int k = 0; k < 10; ++k) solver.step(0.5 * solver.stable_time_step());
    return std::pair{solver.kinetic_energy(), solver.positions()[1234]};
  };
  const auto serial = run(1), threaded = run(2);
  CHECK(serial.first == threaded.first);
  CHECK(serial.second == threaded.second);
}

TEST_CASE("Hourglass control damps the zero-energy mode of one-point quads", "[fem][solver][hourglass]") {
  // A box of n x n square elements (rollers on the walls) filled with uniform products at rest,
  // plus the hourglass (checkerboard) velocity u_x = U (-1)^(i+j) on the interior nodes. One-point
  // integration sees no strain rate in this mode, so without hourglass control its kinetic energy
  // stays; the Flanagan-Belytschko viscosity turns it into internal energy at the rate
  // kappa c / h (e-folding ~20 steps here).
  const int n = 10;
  const double h = 1e-3;
  Mesh<2> box;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) box.nodes.emplace_back(i * h, j * h);
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      box.elements.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  for (int k = 0; k <= n; ++k) {
    box.symmetry.push_back({id(k, 0), Vec<2>(0, 1)});
    box.symmetry.push_back({id(k, n), Vec<2>(0, 1)});
    box.symmetry.push_back({id(0, k), Vec<2>(1, 0)});
    box.symmetry.push_back({id(n, k), Vec<2>(1, 0)});
  }
  std::vector<Vec<2>> u(box.nodes.size(), Vec<2>::Zero());
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) u[id(i, j)] = Vec<2>(((i + j) % 2 ? -1.0 : 1.0) * 10.0, 0.0);  // 10 m/s
  auto run = [&](double kappa) {
    SolverOptions<2> o;
    o.detonate = false;
    o.hourglass = kappa;
    o.subzonal = 0.0;  // the viscosity alone (subzonal pressures resist the mode elastically too)
    Solver2 solver(box, o);
    solver.set_velocities(u);
    const double ke0 = solver.kinetic_energy();
    for (int k = 0; k < 100; ++k) solver.step(o.cfl * solver.stable_time_step());
    CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);
    return solver.kinetic_energy() / ke0;
  };
  const double undamped = run(0.0), damped = run(0.1);
  INFO("kinetic energy left after 100 steps: " << undamped << " (kappa = 0), " << damped << " (kappa = 0.1)");
  // measured 0.91: the 8 GPa pressure acting on the distorted elements exchanges a little energy
  // with the mode at second order; the hourglass viscosity removes 99.97 %
  CHECK(undamped > 0.8);
  CHECK(damped < 0.01);
}

// ---- issue 13: the O-grid kite corner in a long reverberation ------------------------------------

namespace {

/// The interior node that joins three elements only: the kite corner P2 of a quadrant O-grid.
int kite_corner_node(const Mesh<2>& mesh) {
  std::vector<int> valence(mesh.nodes.size(), 0);
  for (const auto& q : mesh.elements)
    for (int n : q) ++valence[n];
  for (int i = 0; i < mesh.node_count(); ++i) {
    const Vec<2>& x = mesh.nodes[i];
    if (valence[i] == 3 && x.x() > 0.0 && x.y() > 0.0 && x.norm() < 0.99 * kRadius_m) return i;
  }
  return -1;
}

/// Largest radial slip |(|x_d| - |x_n|) - (|X_d| - |X_n|)| [m] between a node d on the diagonal x = y
/// and its tangential neighbour n (the off-diagonal node of a shared edge nearest in radius).
double diagonal_slip(const Solver2& solver) {
  const auto& mesh = solver.mesh();
  const auto& X = mesh.nodes;
  const auto x = solver.positions();
  std::vector<std::vector<int>> neighbours(X.size());
  for (const auto& q : mesh.elements)
    for (int a = 0; a < 4; ++a) {
      neighbours[q[a]].push_back(q[(a + 1) % 4]);
      neighbours[q[(a + 1) % 4]].push_back(q[a]);
    }
  const double tol = 1e-9 * kRadius_m;
  double slip = 0;
  for (int d = 0; d < mesh.node_count(); ++d) {
    if (std::abs(X[d].x() - X[d].y()) > tol || X[d].norm() < tol) continue;
    int best = -1;
    for (int n : neighbours[d])
      if (X[n].x() - X[n].y() > tol &&
          (best < 0 || std::abs(X[n].norm() - X[d].norm()) < std::abs(X[best].norm() - X[d].norm())))
        best = n;
    if (best < 0) continue;
    slip = std::max(slip, std::abs((x[d].norm() - x[best].norm()) - (X[d].norm() - X[best].norm())));
  }
  return slip;
}

}  // namespace

// Issue 13. The quadrant's kite corner P2 (valence 3, on the diagonal) joins three non-parallelogram
// elements. With one-point quads alone the node row on the diagonal slid outward along it on every
// pass of the reverberating waves, at a speed independent of h, until the elements beside it
// degenerated: with a rigid wall the old code stopped with negative internal energy at 18.07 us at
// N = 200 (element 22001, beside the diagonal 20 layers outside P2; the stable step had fallen from
// 8 ns to 0.7 ns; at N = 100 the slip of the diagonal row reaches 1.4 h by 16 us). The subzonal pressures
// (fem/solver.hpp) hold the row. This is the cheapest reproduction: the quadrant at N = 200 (30 000 elements)
// to 19 us.
TEST_CASE("The O-grid kite corner stays regular through a long rigid-wall reverberation",
          "[fem][solver][long][corner]") {
  const int n = 200;
  const double h = kRadius_m / n;
  SolverOptions<2> o;
  o.boundary = OuterBoundary::rigid;
  Solver2 solver(disc(n, 90), o);
  const int corner = kite_corner_node(solver.mesh());
  REQUIRE(corner >= 0);
  std::vector<int> corner_elements;
  for (int e = 0; e < solver.element_count(); ++e)
    for (int node : solver.mesh().elements[e])
      if (node == corner) corner_elements.push_back(e);
  REQUIRE(corner_elements.size() == 3);
  // the stable step once the charge has burnt (the front has reached the wall at R/D)
  solver.advance_to(2.0 * kRadius_m / solver.material().detonation_velocity());
  const double dt_burnt = solver.stable_time_step();
  const double t_end = 19e-6;
  REQUIRE_NOTHROW(solver.advance_to(t_end));
  const double slip = diagonal_slip(solver);
  INFO("steps " << solver.steps() << ", stable step " << solver.stable_time_step()
                << " s (burnt: " << dt_burnt << " s), diagonal slip " << slip / h << " h");
  CHECK(solver.time() == Approx(t_end).epsilon(1e-12));
  CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);
  // no element has degenerated: the old code's step fell tenfold; measured 8.29 ns against 7.81 ns
  CHECK(solver.stable_time_step() > 0.5 * dt_burnt);
  // the diagonal row stays with its neighbours; measured 0.11 h
  CHECK(slip < 0.5 * h);
  // the corner elements are no outliers: their pressure against the elements at the same radius
  // (centroids within h/2), whose spread (0.8 % measured) is set by the radial gradient across the
  // band; the corner is within 1e-4 of the band mean (measured); 2 % is 2.5 times the band's spread
  for (int c : corner_elements) {
    const double r = solver.element_centroid(c).norm();
    double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = -lo;
    int count = 0;
    for (int e = 0; e < solver.element_count(); ++e) {
      if (std::find(corner_elements.begin(), corner_elements.end(), e) != corner_elements.end() ||
          std::abs(solver.element_centroid(e).norm() - r) > 0.5 * h)
        continue;
      const double p = solver.element_pressure(e);
      sum += p;
      lo = std::min(lo, p);
      hi = std::max(hi, p);
      ++count;
    }
    const double mean = sum / count;
    INFO("corner element " << c << " at r = " << r * 1e3 << " mm: p = " << solver.element_pressure(c)
                           << " Pa, ring of " << count << " mean " << mean << " [" << lo << ", " << hi
                           << "]");
    REQUIRE(count > 100);
    CHECK(solver.element_pressure(c) >= lo - 0.5 * (hi - lo));
    CHECK(solver.element_pressure(c) <= hi + 0.5 * (hi - lo));
    CHECK(std::abs(solver.element_pressure(c) / mean - 1.0) < 0.02);
  }
}

TEST_CASE("External nodal forces: impulse and work are accounted for", "[fem][solver][coupling]") {
  SolverOptions<2> o;
  o.detonate = false;
  Solver2 solver(disc(12, 360), o);
  const double E0 = solver.total_energy();
  // push every outer-boundary node inward with 1e6 N/m along the facet normals, for 50 cycles
  Vec<2> impulse = Vec<2>::Zero();
  for (int k = 0; k < 50; ++k) {
    const double dt = 0.5 * solver.stable_time_step();
    for (const auto& f : solver.outer_boundary()) {
      const Vec<2> a = solver.positions()[f.nodes[0]], b = solver.positions()[f.nodes[1]];
      const Vec<2> t = b - a, outward(t.y(), -t.x());
      const Vec<2> push = -1e6 * outward.normalized() + Vec<2>(2e5, 0.0);  // plus a net x force
      for (int n : f.nodes) {
        solver.external_force()[n] += 0.5 * push;
        impulse += 0.5 * push * dt;
      }
    }
    solver.step(dt);
    for (const auto& fe : solver.external_force()) REQUIRE(fe.isZero());  // consumed by step()
  }
  CHECK((solver.momentum() - impulse).norm() < 1e-10 * impulse.norm());
  CHECK(std::abs(solver.total_energy() - E0 - solver.external_work()) < 1e-12 * E0);
  CHECK(solver.external_work() != 0.0);
}

TEST_CASE("FEM charge stops on a step above the stable limit", "[fem][solver][failure]") {
  Solver2 solver(disc(10, 90), SolverOptions<2>{});
  solver.advance_to(0.5e-6);
  const double limit = solver.stable_time_step();
  CHECK_THROWS_AS(solver.step(2.0 * limit), NumericalError);
  CHECK_THROWS_WITH(solver.step(2.0 * limit), Catch::Contains("exceeds the stable limit") &&
                                                  Catch::Contains("element") &&
                                                  Catch::Contains("t = 5e-07 s"));
  CHECK_NOTHROW(solver.step(limit));
}

TEST_CASE("FEM charge stops on an inverted element", "[fem][solver][failure]") {
  SolverOptions<2> o;
  o.detonate = false;
  Solver2 solver(disc(10, 90), o);
  // throw one boundary node inward at 1e6 m/s: it crosses its element within one step
  const int node = solver.outer_boundary()[3].nodes[0];
  std::vector<Vec<2>> u(solver.positions().size(), Vec<2>::Zero());
  u[node] = -1e6 * solver.positions()[node].normalized();
  solver.set_velocities(u);
  CHECK_THROWS_WITH(solver.step(solver.stable_time_step()),
                    Catch::Contains("element") && Catch::Contains("inverted or has zero area") &&
                        Catch::Contains("limit > 0") && Catch::Contains(") m"));
}

TEST_CASE("FEM charge stops on negative internal energy", "[fem][solver][failure]") {
  SolverOptions<2> o;
  o.detonate = false;
  Solver2 solver(disc(8, 90), o);
  for (int e = 0; e < solver.element_count(); ++e) solver.set_element_energy(e, 0.0);  // cold products
  bool thrown = false;
  try {
    solver.advance_to(1e-5);
  } catch (const NumericalError& error) {
    thrown = true;
    CHECK_THAT(error.what(), Catch::Contains("negative internal energy") && Catch::Contains("limit 0"));
  }
  CHECK(thrown);
  double E_min = 0;
  for (int e = 0; e < solver.element_count(); ++e) E_min = std::min(E_min, solver.element_energy(e));
  CHECK(E_min < 0.0);  // the failed state is kept for inspection
}

// ---- 3D hexahedra ----------------------------------------------------------------------------

namespace {

Mesh<3> ball(int cells, bool octant) {
  BallMeshOptions o;
  o.radius_m = kRadius_m;
  o.cells_per_radius = cells;
  o.octant = octant;
  return ball_mesh(o);
}

Detonation detonate_octant(int cells) {
  Solver3 solver(ball(cells, true), SolverOptions<3>{});
  return detonate<3>(solver, cells);
}

}  // namespace

TEST_CASE("3D sphere detonation approaches the Taylor wave and the 1D charge", "[fem][solver3][taylor]") {
  std::map<int, Detonation> runs;
  for (int n : {12, 25}) runs[n] = detonate_octant(n);
  for (const auto& [n, d] : runs) {
    INFO(n << " cells/radius: L1(p) = " << d.cmp.l1_pressure << " L1(u) = " << d.cmp.l1_velocity << " core "
           << d.cmp.core_pressure_error
           << " front - Dt = " << (d.cmp.front_radius_m - 0.9 * kRadius_m) * n / kRadius_m
           << " h, 3D vs 1D L1 = " << d.l1_vs_radial);
    CHECK(std::abs(d.energy_error) < 1e-12);
    CHECK(std::abs(d.cmp.front_radius_m - 0.9 * kRadius_m) <= 2.0 * kRadius_m / n + 1e-12);
    // the hex octant and the 1D spherical charge solve the same problem: their difference is a
    // fraction of their distance to the exact wave (measured 0.19 at 12 and 0.23 at 25 cells)
    CHECK(d.l1_vs_radial < 0.3 * d.cmp.l1_pressure);
  }
  // first-order convergence 12 -> 25 cells (the measured order is 1.1)
  CHECK(std::log(runs[12].cmp.l1_pressure / runs[25].cmp.l1_pressure) / std::log(25.0 / 12.0) > 0.8);
}

// Radial grading redistributes the N - n_c layers outside the core (fem/mesh_generators.hpp). At the
// same N (same elements, same core cells) the front is smeared over about the same number of
// zones, so the Taylor-wave error must stay that of the uniform mesh and keep its first order.
// Measured (L1(p), graded 0.5 / uniform / graded 2): 2D N = 50 0.099 / 0.106 / 0.105, N = 100
// 0.053 / 0.053 / 0.049, N = 200 0.025 / 0.025 / 0.029; 3D N = 24 0.277 / 0.259 / 0.257.
TEST_CASE("Radially graded charges keep the uniform mesh's Taylor-wave error",
          "[fem][solver][taylor][grading]") {
  auto largest_layer = [](int N, double grading) {  // the largest radial layer outside the core
    const int nc = static_cast<int>(std::lround(0.5 * N)), nr = N - nc;
    const double outside = kRadius_m - nc * kRadius_m / N;
    const double first = outside * detail::graded_layer(1, nr, grading);
    const double last = outside * (1.0 - detail::graded_layer(nr - 1, nr, grading));
    return std::max(first, last);
  };
  std::map<std::pair<int, double>, Detonation> runs;
  for (int n : {50, 100})
    for (double g : {0.5, 1.0, 2.0}) {
      DiscMeshOptions o;
      o.radius_m = kRadius_m;
      o.cells_per_radius = n;
      o.sector_angle_deg = 90;
      o.radial_grading = g;
      Solver2 solver(disc_mesh(o), SolverOptions<2>{});
      runs[{n, g}] = detonate<2>(solver, n);
    }
  for (const auto& [key, d] : runs) {
    const auto [n, g] = key;
    const double l1_uniform = runs[std::pair(n, 1.0)].cmp.l1_pressure;
    INFO(n << " cells/radius, grading " << g << ": L1(p) = " << d.cmp.l1_pressure << " (uniform "
           << l1_uniform << "), core " << d.cmp.core_pressure_error);
    CHECK(std::abs(d.energy_error) < 1e-12);
    CHECK(std::abs(d.cmp.core_pressure_error) < 0.02);
    CHECK(std::abs(d.cmp.front_radius_m - 0.9 * kRadius_m) <= 2.0 * largest_layer(n, g) + 1e-12);
    // within 20 % of the uniform mesh (measured -7 .. +14 % at N = 50, 100, 200)
    CHECK(d.cmp.l1_pressure / l1_uniform == Approx(1.0).margin(0.2));
  }
  for (double g : {0.5, 2.0}) {
    const double order =
        std::log2(runs[std::pair(50, g)].cmp.l1_pressure / runs[std::pair(100, g)].cmp.l1_pressure);
    INFO("grading " << g << ": observed order 50 -> 100 " << order);
    CHECK(order > 0.7);  // measured 0.89 (0.5) and 1.08 (2)
    CHECK(order < 1.5);
  }
  // 3D octant: the same statement at N = 24
  BallMeshOptions o;
  o.radius_m = kRadius_m;
  o.cells_per_radius = 24;
  o.octant = true;
  Solver3 uniform(ball_mesh(o), SolverOptions<3>{});
  o.radial_grading = 2.0;
  Solver3 graded(ball_mesh(o), SolverOptions<3>{});
  const auto du = detonate<3>(uniform, 24), dg = detonate<3>(graded, 24);
  INFO("3D N = 24: L1(p) graded " << dg.cmp.l1_pressure << ", uniform " << du.cmp.l1_pressure);
  CHECK(dg.cmp.l1_pressure / du.cmp.l1_pressure == Approx(1.0).margin(0.2));
  CHECK(std::abs(dg.energy_error) < 1e-12);
}

// 62 500 hexes, about 8 s: run with `test_fem_solver "[.slow]"`.
TEST_CASE("3D sphere detonation at 50 cells per radius", "[.slow][fem][solver3][taylor]") {
  const auto d = detonate_octant(50);
  INFO("L1(p) = " << d.cmp.l1_pressure << ", core " << d.cmp.core_pressure_error << ", 3D vs 1D "
                  << d.l1_vs_radial);
  CHECK(std::abs(d.cmp.core_pressure_error) < 0.02);
  CHECK(d.l1_vs_radial < 0.3 * d.cmp.l1_pressure);
  CHECK(d.cmp.l1_pressure < 0.17);  // the 1D spherical charge has 0.136 at 50 zones
  CHECK(std::abs(d.energy_error) < 1e-11);
}

TEST_CASE("Full ball conserves momentum and energy through detonation and expansion",
          "[fem][solver3][energy]") {
  Solver3 solver(ball(6, false), SolverOptions<3>{});
  solver.advance_to(3.0 * kRadius_m / solver.material().detonation_velocity());
  const auto P = solver.momentum();
  INFO("momentum " << P.transpose() << " vs scale " << solver.momentum_scale() << ", steps "
                   << solver.steps());
  CHECK(P.norm() < 1e-13 * solver.momentum_scale());
  CHECK(std::abs(solver.total_energy() / solver.initial_energy() - 1.0) < 1e-12);
  CHECK(solver.kinetic_energy() > 0.3 * solver.initial_energy());
}

TEST_CASE("2D and 3D expansion after breakout agree with the 1D charge",
          "[fem][solver][solver3][expansion]") {
  // After the front reaches the free surface (t = R/D) the products expand into vacuum; at
  // t = 3 R/D compare the mean surface radius and the kinetic-energy fraction with the 1D charge
  // of the same zone size.
  const int n = 20;
  const double t = 3.0 * kRadius_m / Jwl{}.cj_state().D_m_s;
  auto radial = [&](RadialGeometry g) {
    RadialChargeOptions o;
    o.geometry = g;
    o.cells = n;
    o.radius_m = kRadius_m;
    RadialCharge c(o);
    c.advance_to(t);
    return std::pair{c.outer_radius(), c.kinetic_energy() / c.initial_energy()};
  };
  auto mesh = [&](auto& solver) {
    solver.advance_to(t);
    double r = 0;
    for (const auto& f : solver.outer_boundary()) r += solver.positions()[f.nodes[0]].norm();
    return std::pair{r / solver.outer_boundary().size(), solver.kinetic_energy() / solver.initial_energy()};
  };
  Solver2 s2(disc(n, 90), SolverOptions<2>{});
  Solver3 s3(ball(n, true), SolverOptions<3>{});
  const auto [r1c, k1c] = radial(RadialGeometry::cylindrical);
  const auto [r1s, k1s] = radial(RadialGeometry::spherical);
  const auto [r2, k2] = mesh(s2);
  const auto [r3, k3] = mesh(s3);
  INFO("cylinder: r " << r2 / r1c - 1 << " KE/E0 " << k2 << " vs " << k1c << "; sphere: r " << r3 / r1s - 1
                      << " KE/E0 " << k3 << " vs " << k1s);
  CHECK(std::abs(r2 / r1c - 1) < 0.02);     // measured 1.0 % (the outermost zone resolves the vacuum front)
  CHECK(std::abs(r3 / r1s - 1) < 0.03);     // measured 1.8 %
  CHECK(k2 == Approx(k1c).epsilon(0.005));  // measured 0.18 %
  CHECK(k3 == Approx(k1s).epsilon(0.005));  // measured 0.01 %
}

TEST_CASE("Uniform products in a rigid octant stay at rest", "[fem][solver3][rest]") {
  SolverOptions<3> o;
  o.detonate = false;
  o.boundary = OuterBoundary::rigid;
  Solver3 box(ball(6, true), o);
  for (int k = 0; k < 500; ++k) box.step(o.cfl * box.stable_time_step());
  double u_max = 0;
  for (const auto& u : box.velocities()) u_max = std::max(u_max, u.norm());
  INFO("max |u| = " << u_max << " m/s after 500 steps");
  CHECK(u_max < 1e-6);  // round-off, as in 2D
}

TEST_CASE("3D FEM charge stops on an inverted element", "[fem][solver3][failure]") {
  SolverOptions<3> o;
  o.detonate = false;
  Solver3 solver(ball(4, true), o);
  const int node = solver.outer_boundary()[0].nodes[2];
  std::vector<Vec<3>> u(solver.positions().size(), Vec<3>::Zero());
  u[node] = -1e6 * solver.positions()[node].normalized();
  solver.set_velocities(u);
  CHECK_THROWS_WITH(solver.step(solver.stable_time_step()), Catch::Contains("inverted or has zero volume") &&
                                                                Catch::Matches(".*at \\(.*, .*, .*\\) m.*"));
}

// ---- reduced domains: narrow wedges and the 1/48 ball ---------------------------------------

namespace {

struct Reduced {
  Detonation at_front;      // t = 0.9 R/D, against the Taylor wave and the 1D charge
  double surface_velocity;  // mean radial velocity of the outer-boundary nodes at 1.5 R/D [m/s]
  double energy_error;      // through 1.5 R/D
  double plane_drift;       // max |x . n| / R over the roller nodes at 1.5 R/D
  double kinetic_fraction;  // KE / E0 at 1.5 R/D
};

template <int D>
Reduced detonate_reduced(Mesh<D> mesh, int cells) {
  Solver<D> solver(std::move(mesh), SolverOptions<D>{});
  const double D_cj = solver.material().detonation_velocity();
  Reduced r;
  r.at_front = detonate<D>(solver, cells);  // to 0.9 R/D
  solver.advance_to(1.5 * kRadius_m / D_cj);
  r.energy_error = solver.total_energy() / solver.initial_energy() - 1.0;
  r.kinetic_fraction = solver.kinetic_energy() / solver.initial_energy();
  std::vector<char> seen(solver.positions().size(), 0);
  double u = 0;
  int count = 0;
  for (const auto& f : solver.outer_boundary())
    for (int n : f.nodes) {
      if (seen[n]) continue;
      seen[n] = 1;
      const auto x = solver.positions()[n];
      u += solver.velocities()[n].dot(x) / x.norm();
      ++count;
    }
  r.surface_velocity = u / count;
  r.plane_drift = 0;
  for (const auto& s : solver.mesh().symmetry)
    r.plane_drift = std::max(r.plane_drift, std::abs(solver.positions()[s.node].dot(s.normal)) / kRadius_m);
  return r;
}

}  // namespace

// Tolerances. The reduced and the larger mesh are two discretisations of the same problem with
// the same spacing h along the symmetry lines but different tangential layouts, so they may differ
// by a discretisation error, not more: the surface velocity and kinetic energy after breakout must
// be closer to the larger mesh's than the larger mesh at h is to itself at 2h (the size of its own
// discretisation error); the pressure-profile error against the exact Taylor wave, which is the
// front smeared over about two zones, may differ by 25 % (the layouts' radial zone sizes differ by
// up to 20 %: 0.82 h on the quadrant's kite diagonal).
TEST_CASE("A 22.5-degree wedge detonates like the 90-degree wedge", "[fem][solver][wedge]") {
  const int n = 50;
  const auto quadrant = detonate_reduced(disc(n, 90), n);
  const auto coarse = detonate_reduced(disc(n / 2, 90), n / 2);
  const double du = std::abs(quadrant.surface_velocity - coarse.surface_velocity);
  const double dk = std::abs(quadrant.kinetic_fraction - coarse.kinetic_fraction);
  for (double theta : {22.5, 11.25}) {
    const auto wedge = detonate_reduced(disc(n, theta), n);
    INFO(theta << " deg: L1(p) " << wedge.at_front.cmp.l1_pressure << " vs "
               << quadrant.at_front.cmp.l1_pressure << ", vs 1D " << wedge.at_front.l1_vs_radial << " vs "
               << quadrant.at_front.l1_vs_radial << "; surface u " << wedge.surface_velocity << " vs "
               << quadrant.surface_velocity << " (2h: " << coarse.surface_velocity << ") m/s, KE/E0 "
               << wedge.kinetic_fraction << " vs " << quadrant.kinetic_fraction
               << " (2h: " << coarse.kinetic_fraction << "), energy error " << wedge.energy_error
               << ", plane drift " << wedge.plane_drift);
    // compatible update with orthogonal roller projections: energy to round-off, as the quadrant
    CHECK(std::abs(wedge.energy_error) < 1e-12);
    CHECK(std::abs(quadrant.energy_error) < 1e-12);
    // rollers keep the ray nodes on their rays to round-off
    CHECK(wedge.plane_drift < 1e-14);
    CHECK(std::abs(wedge.at_front.cmp.l1_pressure / quadrant.at_front.cmp.l1_pressure - 1) < 0.25);
    // the distance to the 1D charge of the same zone size: the fraction the quadrant test admits
    CHECK(wedge.at_front.l1_vs_radial < 0.3 * wedge.at_front.cmp.l1_pressure);
    CHECK(std::abs(wedge.at_front.cmp.core_pressure_error) < 0.02);
    CHECK(std::abs(wedge.surface_velocity - quadrant.surface_velocity) < du);
    CHECK(std::abs(wedge.kinetic_fraction - quadrant.kinetic_fraction) < dk);
  }
}

TEST_CASE("The 1/48 ball detonates like the octant", "[fem][solver3][ball48]") {
  auto octant_of = [](int n) { return detonate_reduced(ball(n, true), n); };
  for (int n : {12, 24}) {
    BallMeshOptions o;
    o.radius_m = kRadius_m;
    o.cells_per_radius = n;
    o.fundamental_48 = true;
    const auto reduced = detonate_reduced(ball_mesh(o), n);
    const auto octant = octant_of(n);
    const auto coarse = octant_of(n / 2);
    INFO(n << " cells: L1(p) " << reduced.at_front.cmp.l1_pressure << " vs "
           << octant.at_front.cmp.l1_pressure << ", vs 1D " << reduced.at_front.l1_vs_radial << " vs "
           << octant.at_front.l1_vs_radial << "; surface u " << reduced.surface_velocity << " vs "
           << octant.surface_velocity << " (2h: " << coarse.surface_velocity << ") m/s, KE/E0 "
           << reduced.kinetic_fraction << " vs " << octant.kinetic_fraction
           << " (2h: " << coarse.kinetic_fraction << "), energy error " << reduced.energy_error << " vs "
           << octant.energy_error << ", plane drift " << reduced.plane_drift);
    CHECK(std::abs(reduced.energy_error) < 1e-12);
    CHECK(std::abs(octant.energy_error) < 1e-12);
    // nodes on one plane, on two (the edge lines) and the fixed origin stay put to round-off
    CHECK(reduced.plane_drift < 1e-14);
    CHECK(std::abs(reduced.at_front.cmp.l1_pressure / octant.at_front.cmp.l1_pressure - 1) < 0.25);
    CHECK(reduced.at_front.l1_vs_radial < 0.3 * reduced.at_front.cmp.l1_pressure);
    CHECK(std::abs(reduced.surface_velocity - octant.surface_velocity) <
          std::abs(octant.surface_velocity - coarse.surface_velocity));
    CHECK(std::abs(reduced.kinetic_fraction - octant.kinetic_fraction) <
          std::abs(octant.kinetic_fraction - coarse.kinetic_fraction));
  }
}
