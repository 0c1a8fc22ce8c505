// The contact law alone (dem/contact_law.hpp and its sub-models dem/contact/*.hpp), without the
// engine: force and energy of each sub-model against its closed form, the restitution of the
// composed law integrated for an isolated pair, and the Coulomb cap.
// Single evaluations are a few roundings of O(1) numbers: 1e-14 relative (some 50 ulp) is the
// tolerance; a wrong factor or sign is an error of order 1.
#include <blastgran/dem/contact/stored_history.hpp>
#include <blastgran/dem/contact_law.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>

using namespace blastgran;
using namespace blastgran::dem;

namespace {

constexpr double tol = 1e-14;
constexpr double Y = 78e9, G = 32.5e9;  // Pa (glass)

LinearContactParams given(double k_n, double k_t, double xi, double mu) {
  LinearContactParams p;
  p.stiffness = LinearContactParams::Stiffness::given;
  p.k_n = k_n;
  p.k_t = k_t;
  p.damping_ratio = xi;
  p.friction = mu;
  return p;
}

struct Restitution {
  double e, dissipated_J, kinetic_lost_J;
  double deepest_m = 0.0, contact_s = 0.0;  // largest overlap; steps touching x dt
};

/// Velocity Verlet (the engine's scheme) for two grains of mass m on the x axis approaching at v0
/// each, with the composed law alone, from a gap of `gap` [m], at step dt.
template <int D>
Restitution impact(const LinearSpringDashpot<D>& law, double r, double m, double v0, double dt, double gap) {
  const double inv_sum = 2.0 / m;
  double x_a = -r - 0.5 * gap, x_b = r + 0.5 * gap, v_a = v0, v_b = -v0, f_a = 0.0, dissipated = 0.0;
  double deepest = 0.0;
  int touching = 0;
  Vec<D> history = Vec<D>::Zero();
  const double kinetic0 = m * v0 * v0;
  for (int n = 0; n < 100000 && !(x_b - x_a > 2 * r && v_b - v_a > 0.0); ++n) {
    v_a += 0.5 * dt * f_a / m, v_b -= 0.5 * dt * f_a / m;
    x_a += dt * v_a, x_b += dt * v_b;
    f_a = 0.0;
    const double overlap = 2 * r - (x_b - x_a);
    if (overlap > 0.0) {
      ++touching;
      deepest = std::max(deepest, overlap);
      Vec<D> normal = Vec<D>::Zero(), v_rel = Vec<D>::Zero();
      normal[0] = -1.0;  // from b to a
      v_rel[0] = v_a - v_b;
      const auto c = law.evaluate(normal, overlap, v_rel, r, r, inv_sum, history, dt);
      f_a = c.force[0];
      dissipated += c.damping_power * dt;
    }
    v_a += 0.5 * dt * f_a / m, v_b -= 0.5 * dt * f_a / m;
  }
  return {(v_b - v_a) / (2 * v0), dissipated, kinetic0 - 0.5 * m * (v_a * v_a + v_b * v_b), deepest,
          touching * dt};
}

/// The same with `steps` per undamped half period pi / omega0 of the linear spring, the contact
/// starting `phase` of a step after the first.
template <int D>
Restitution collide(const LinearSpringDashpot<D>& law, double r, double m, double v0, double steps,
                    double phase = 0.5) {
  const double m_eff = 0.5 * m;
  const double k = law.normal_stiffness(r, r);
  const double dt = std::numbers::pi / std::sqrt(k / m_eff) / steps;
  return impact(law, r, m, v0, dt, phase * 2.0 * v0 * dt);  // travel to the contact: `phase` of a step
}

}  // namespace

TEST_CASE("normal sub-model (Hooke): stiffness conventions, force k delta, energy k delta^2 / 2") {
  using contact::HookeNormal;
  LinearContactParams moduli;
  moduli.youngs_modulus = Y;
  // 3D: two springs 2 Y d_i in series, 4 Y r_i r_j / (r_i + r_j); 2D: Y per metre of depth.
  CHECK(HookeNormal::stiffness<3>(moduli, 1e-3, 2e-3) == Approx(4 * Y * 2e-6 / 3e-3).epsilon(tol));
  CHECK(HookeNormal::stiffness<3>(moduli, 1e-3, 1e-3) == Approx(Y * 2e-3).epsilon(tol));  // Y d
  CHECK(HookeNormal::stiffness<2>(moduli, 1e-3, 2e-3) == Y);
  CHECK(HookeNormal::stiffness<3>(given(2e7, 8e6, 0.2, 0.7), 1e-3, 2e-3) == 2e7);
  // YR (Yade's FrictPhys, k_n = 2 E1 R1 E2 R2 / (E1 R1 + E2 R2) for one material): half, for k_n
  // and k_t alike, in 3D (Y R for equal spheres) and in 2D (Y / 2 per metre of depth).
  LinearContactParams yade = moduli;
  yade.shear_modulus = G;
  yade.modulus_convention = LinearContactParams::ModulusConvention::YR;
  CHECK(HookeNormal::stiffness<3>(yade, 1e-3, 2e-3) == Approx(2 * Y * 2e-6 / 3e-3).epsilon(tol));
  CHECK(HookeNormal::stiffness<3>(yade, 1e-3, 1e-3) == Approx(Y * 1e-3).epsilon(tol));  // Y R
  CHECK(HookeNormal::stiffness<2>(yade, 1e-3, 2e-3) == 0.5 * Y);
  CHECK(contact::CoulombHistoryTangential::stiffness<3>(yade, 1e-3, 2e-3) ==
        Approx(2 * G * 2e-6 / 3e-3).epsilon(tol));
  CHECK(contact::CoulombHistoryTangential::stiffness<2>(yade, 1e-3, 2e-3) == 0.5 * G);
  // The default is Yd, and Yd's 3D stiffness is the expression it always was (bit for bit).
  CHECK(LinearContactParams().modulus_convention == LinearContactParams::ModulusConvention::Yd);
  CHECK(HookeNormal::stiffness<3>(moduli, 4.1e-4, 2.9e-4) == 4.0 * Y * 4.1e-4 * 2.9e-4 / (4.1e-4 + 2.9e-4));
  CHECK(HookeNormal::force(2e7, 3e-6) == Approx(60.0).epsilon(tol));
  CHECK(HookeNormal::energy(2e7, 3e-6) == Approx(0.5 * 2e7 * 9e-12).epsilon(tol));
  // The composed law at rest: the spring alone, along the normal, no tangential force.
  // (dt = 0: over a step the dashpot would resist the spring's push, see the damping test.)
  const LinearSpringDashpot<3> law(given(2e7, 8e6, 0.2, 0.7));
  Vec<3> history = Vec<3>::Zero();
  const auto c = law.evaluate(Vec<3>(0, 0, 1), 3e-6, Vec<3>::Zero(), 1e-3, 1e-3, 1e6, history, 0.0);
  CHECK((c.force - Vec<3>(0, 0, 60.0)).norm() <= tol * 60.0);
  CHECK(c.damping_power == 0.0);
  CHECK(history.isZero());
  CHECK(law.stored_energy(3e-6, Vec<3>(4e-6, 0, 0), 1e-3, 1e-3) ==
        Approx(0.5 * 2e7 * 9e-12 + 0.5 * 8e6 * 16e-12).epsilon(tol));
}

TEST_CASE("damping sub-model: c_n = 2 xi sqrt(m_eff k_n) or gamma_n m_eff, force -c_n v_n, power c_n v_n^2") {
  using contact::ViscousDamping;
  const double k = 2e7, m_eff = 1.17604e-7;  // peer benchmark: two mean grains
  const auto ratio = given(k, 0.0, 0.2, 0.7);
  CHECK(ViscousDamping::coefficient(ratio, k, m_eff) == Approx(2 * 0.2 * std::sqrt(m_eff * k)).epsilon(tol));
  const LinearSpringDashpot<2> law(ratio);
  CHECK(law.damping_ratio(k, m_eff) == Approx(0.2).epsilon(tol));
  // The peers' gamma_n = 5.216e6 1/s is ratio 0.2 for this pair (PROBLEMS.md section 3): c_n = 0.6135 N s/m.
  const auto peer = LinearContactParams::peer_benchmark();
  CHECK(ViscousDamping::coefficient(peer, k, m_eff) == Approx(5.216e6 * m_eff).epsilon(tol));
  CHECK(ViscousDamping::coefficient(peer, k, m_eff) == Approx(0.6135).epsilon(3e-4));  // 4 digits given
  CHECK(LinearSpringDashpot<2>(peer).damping_ratio(k, m_eff) == Approx(0.2).epsilon(3e-4));
  // With dt = 0 the time-level solve is the identity: F_n = k delta - c_n v_n exactly.
  for (const auto& p : {ratio, peer}) {
    const LinearSpringDashpot<2> l(p);
    const double c_n = ViscousDamping::coefficient(p, k, m_eff), v = -0.7, delta = 1e-6;
    Vec<2> history = Vec<2>::Zero();
    const auto c = l.evaluate(Vec<2>(1, 0), delta, Vec<2>(v, 0), 1e-3, 1e-3, 1.0 / m_eff, history, 0.0);
    CHECK(c.force.x() == Approx(k * delta - c_n * v).epsilon(1e-13));
    CHECK(c.damping_power == Approx(c_n * v * v).epsilon(1e-13));
    // and over a step dt it acts on v_n(t + dt) = (v + (dt/2) k delta / m_eff) / (1 + (dt/2) c_n / m_eff)
    const double dt = 1e-8, v_end = (v + 0.5 * dt * k * delta / m_eff) / (1 + 0.5 * dt * c_n / m_eff);
    const auto d = l.evaluate(Vec<2>(1, 0), delta, Vec<2>(v, 0), 1e-3, 1e-3, 1.0 / m_eff, history, dt);
    CHECK(d.force.x() == Approx(k * delta - c_n * v_end).epsilon(1e-13));
  }
}

TEST_CASE("tangential sub-model: spring -k_t xi_t while it sticks, Coulomb cap mu |F_n| when it slides") {
  const double k_n = 2e7, k_t = 8e6, mu = 0.5, delta = 1e-6, dt = 1e-7;
  const LinearSpringDashpot<3> law(given(k_n, k_t, 0.0, mu));
  const Vec<3> n(0, 0, 1);
  SECTION("stick: F_t = -k_t v_t dt, stored energy k_t |xi|^2 / 2, no loss") {
    Vec<3> history = Vec<3>::Zero();
    const Vec<3> v(0.3, -0.4, 0.0);  // |slip| = 5e-8 m: k_t slip = 0.4 N < mu k_n delta = 10 N
    const auto c = law.evaluate(n, delta, v, 1e-3, 1e-3, 1e6, history, dt);
    CHECK((history - v * dt).norm() <= tol * dt);
    CHECK((c.force - Vec<3>(-k_t * 0.3 * dt, k_t * 0.4 * dt, k_n * delta)).norm() <= tol * k_n * delta);
    CHECK(c.friction_loss == 0.0);
    CHECK(contact::CoulombHistoryTangential::energy<3>(k_t, history) ==
          Approx(0.5 * k_t * 25e-16).epsilon(tol));
  }
  SECTION("the history is kept in the current tangent plane") {
    Vec<3> history(1e-8, 2e-8, 3e-8);  // has a normal part from a rotated contact
    law.evaluate(n, delta, Vec<3>::Zero(), 1e-3, 1e-3, 1e6, history, dt);
    CHECK(history == Vec<3>(1e-8, 2e-8, 0.0));
  }
  SECTION("slide: |F_t| = mu |F_n| against the slip, loss = (cap |slip| - cap^2 / k_t) / 2") {
    Vec<3> history = Vec<3>::Zero();
    const Vec<3> v(60.0, 80.0, 0.0);  // |slip| = 1e-5 m: k_t slip = 80 N > cap = 10 N
    const auto c = law.evaluate(n, delta, v, 1e-3, 1e-3, 1e6, history, dt);
    const double cap = mu * k_n * delta, slip = 100.0 * dt;
    const Vec<3> f_t(c.force.x(), c.force.y(), 0.0);
    CHECK(f_t.norm() == Approx(cap).epsilon(tol));
    CHECK(f_t.normalized().dot(v.normalized()) == Approx(-1.0).epsilon(tol));
    CHECK(history.norm() == Approx(cap / k_t).epsilon(tol));  // the spring shortened to the cap
    CHECK(c.friction_loss == Approx(0.5 * (cap * slip - cap * cap / k_t)).epsilon(1e-13));
  }
  SECTION("the cap uses |F_n| with the dashpot: a pulling normal force still caps by its magnitude") {
    const LinearSpringDashpot<3> damped(given(k_n, k_t, 0.5, mu));
    const double m_eff = 1e-6, v_n = 100.0;  // separating fast: k delta - c_n v_n < 0
    const double c_n = 2 * 0.5 * std::sqrt(m_eff * k_n), f_n = k_n * delta - c_n * v_n;
    REQUIRE(f_n < 0.0);
    Vec<3> history = Vec<3>::Zero();
    const auto c = damped.evaluate(n, delta, Vec<3>(1e3, 0.0, v_n), 1e-3, 1e-3, 1.0 / m_eff, history, 0.0);
    history = Vec<3>(1.0, 0.0, 0.0);  // a long spring, then a step with no slip
    const auto d = damped.evaluate(n, delta, Vec<3>(0.0, 0.0, v_n), 1e-3, 1e-3, 1.0 / m_eff, history, 0.0);
    CHECK(c.force.z() == Approx(f_n).epsilon(1e-13));
    CHECK(std::abs(d.force.x()) == Approx(mu * std::abs(f_n)).epsilon(1e-13));
  }
}

TEST_CASE("composed law, isolated pair: restitution exp(-pi xi / sqrt(1 - xi^2))") {
  // Equal glass spheres (k_n = Y d) and discs (k_n = Y). A single collision carries an O(dt) error
  // that depends on where in a step the contact opens and closes (the dashpot force jumps there);
  // averaged over 16 phases of the contact onset within a step, what is left converges: measured
  // |e - e_exact| <= 3.3e-4 at 50 steps per half period pi / omega0 and <= 4.2e-6 at 400.
  auto averaged = [](auto law, double r, double m, double steps) {
    Restitution mean{0, 0, 0};
    for (int k = 0; k < 16; ++k) {
      const auto one = collide(law, r, m, 1.0, steps, (k + 0.5) / 16);
      mean.e += one.e / 16, mean.dissipated_J += one.dissipated_J / 16,
          mean.kinetic_lost_J += one.kinetic_lost_J / 16;
    }
    return mean;
  };
  const double r = 0.25e-3, m3 = 2500 * 4.0 / 3.0 * std::numbers::pi * r * r * r,
               m2 = 2500 * std::numbers::pi * r * r;
  for (const double xi : {0.05, 0.2, 0.4}) {
    const double exact = std::exp(-std::numbers::pi * xi / std::sqrt(1 - xi * xi));
    LinearContactParams p;
    p.youngs_modulus = Y;
    p.shear_modulus = G;
    p.damping_ratio = xi;
    const auto coarse = averaged(LinearSpringDashpot<3>(p), r, m3, 50);
    const auto fine = averaged(LinearSpringDashpot<3>(p), r, m3, 400);
    const auto disc = averaged(LinearSpringDashpot<2>(p), r, m2, 50);
    INFO("xi = " << xi << ": e = " << coarse.e << ", " << fine.e << " (3D), " << disc.e << " (2D), exact "
                 << exact);
    CHECK(std::abs(coarse.e - exact) < 5e-4);
    CHECK(std::abs(disc.e - exact) < 5e-4);
    CHECK(std::abs(fine.e - exact) < 2e-5);
    // The dashpot's dissipation accounts for the kinetic energy lost (head-on: no friction), to first
    // order in dt (its onset is a jump): 2.5 % at 50 steps for xi = 0.2, eight times less at 400.
    const double miss_coarse = coarse.dissipated_J / coarse.kinetic_lost_J - 1;
    const double miss_fine = fine.dissipated_J / fine.kinetic_lost_J - 1;
    CHECK(std::abs(miss_fine) < 1e-2);
    CHECK(miss_coarse / miss_fine == Approx(8.0).epsilon(0.1));
  }
  SECTION("no damping: e = 1") {
    LinearContactParams p;
    p.damping_ratio = 0.0;
    CHECK(std::abs(averaged(LinearSpringDashpot<3>(p), r, m3, 50).e - 1.0) < 1e-6);  // measured 1.3e-7
  }
}

TEST_CASE(
    "normal sub-model (Hertz): F = k_n delta sqrt(delta / (f R*)), energy its integral; hooke unchanged") {
  using contact::ElasticNormal;
  LinearContactParams p;  // from the moduli, Yd
  const double r_i = 2.9e-4, r_j = 4.1e-4, r_star = r_i * r_j / (r_i + r_j);
  const double k_n = contact::HookeNormal::stiffness<3>(p, r_i, r_j);
  // hooke: the secant is k_n itself and the energy the linear spring's, bit for bit.
  CHECK(ElasticNormal::secant(p, k_n, 3e-6, r_i, r_j) == k_n);
  CHECK(ElasticNormal::energy(p, k_n, 3e-6, r_i, r_j) == contact::HookeNormal::energy(k_n, 3e-6));
  p.normal_law = LinearContactParams::NormalLaw::hertz;
  p.hertz_match_overlap = 0.02;
  const double reference = 0.02 * r_star;  // m
  // Equal to the linear spring at delta_ref, delta^(3/2) about it.
  CHECK(ElasticNormal::secant(p, k_n, reference, r_i, r_j) == Approx(k_n).epsilon(tol));
  for (double delta : {1e-7, 1e-6, 1e-5}) {
    const double f = ElasticNormal::force(ElasticNormal::secant(p, k_n, delta, r_i, r_j), delta);
    CHECK(f == Approx(k_n * std::pow(delta, 1.5) / std::sqrt(reference)).epsilon(1e-13));
    // The energy's derivative is the force (central difference, step 1e-4 delta: error ~1e-8).
    const double h = 1e-4 * delta;
    const double dE = (ElasticNormal::energy(p, k_n, delta + h, r_i, r_j) -
                       ElasticNormal::energy(p, k_n, delta - h, r_i, r_j)) /
                      (2 * h);
    CHECK(dE == Approx(f).epsilon(1e-7));
  }
  // Hertz's size scaling: with k_n = 4 Y R* (Yd), F / (sqrt(R*) delta^(3/2)) is the same for any pair.
  const double f_small = ElasticNormal::force(ElasticNormal::secant(p, k_n, 1e-6, r_i, r_j), 1e-6);
  const double k_big = contact::HookeNormal::stiffness<3>(p, 2 * r_i, 2 * r_j);
  const double f_big = ElasticNormal::force(ElasticNormal::secant(p, k_big, 1e-6, 2 * r_i, 2 * r_j), 1e-6);
  CHECK(f_big / f_small == Approx(std::sqrt(2.0)).epsilon(1e-13));
  p.hertz_match_overlap = 0.0;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("Hertz match overlap 0 R* must lie in (0, 1]"));
}

TEST_CASE("composed law with the Hertz spring, isolated pair: Hertz's largest overlap and contact time") {
  // Undamped head-on impact at relative speed v of two spheres, F = K delta^(3/2) with
  // K = k_n / sqrt(delta_ref): delta_max = (5 m_eff v^2 / (4 K))^(2/5) and the contact lasts
  // t_c = 2 (delta_max / v) int_0^1 (1 - x^(5/2))^(-1/2) dx = (2 delta_max / v) Gamma(2/5)
  // sqrt(pi) / ((5/2) Gamma(9/10)) = 2.9433 delta_max / v (Johnson, Contact Mechanics, sec. 11.4).
  LinearContactParams p;
  p.damping_ratio = 0.0;
  p.friction = 0.0;
  p.normal_law = LinearContactParams::NormalLaw::hertz;
  const LinearSpringDashpot<3> law(p);
  const double r = 2.75e-4, m = 4.0 / 3.0 * std::numbers::pi * r * r * r * 2700.0, m_eff = 0.5 * m;
  const double v0 = 50.0, v = 2 * v0;  // m/s each, relative (blast-wave grain speeds)
  const double K = law.normal_stiffness(r, r) / std::sqrt(p.hertz_match_overlap * 0.5 * r);
  const double delta_max = std::pow(5.0 * m_eff * v * v / (4.0 * K), 0.4);
  const double t_c =
      2.0 * delta_max / v * std::tgamma(0.4) * std::sqrt(std::numbers::pi) / (2.5 * std::tgamma(0.9));
  const auto hit = impact(law, r, m, v0, t_c / 4000.0, 0.0);
  INFO("delta_max " << delta_max << " m, t_c " << t_c << " s");
  CHECK(hit.deepest_m == Approx(delta_max).epsilon(1e-5));   // the peak is flat: sampling error ~1e-7
  CHECK(hit.contact_s == Approx(t_c).epsilon(5e-4));         // +- two steps of 4000
  CHECK(hit.e == Approx(1.0).epsilon(1e-6));                 // undamped: elastic
  CHECK(delta_max > 2.0 * p.hertz_match_overlap * 0.5 * r);  // past delta_ref: the stiff branch is tested
}

namespace {

/// One pair evaluated as the engine's force rows do (dem/engine.hpp, force_rows): the normal,
/// overlap and relative velocity from the two grains' state, seen from grain a.
template <int D, class Law>
ContactForce<D> pair_from(const Law& law, const Vec<D>& x_a, const Vec<D>& v_a, double r_a, double inv_m_a,
                          const Vec<D>& x_b, const Vec<D>& v_b, double r_b, double inv_m_b,
                          StoredHistory<D>& history, double dt) {
  const Vec<D> d = x_a - x_b;
  const double dist = std::sqrt(d.squaredNorm());
  const Vec<D> normal = d * (1.0 / dist);
  return law.evaluate(normal, r_a + r_b - dist, Vec<D>(v_a - v_b), r_a, r_b, inv_m_a + inv_m_b, history, dt);
}

/// Random touching pairs of a polydisperse packing, each stepped `steps` times from both sides:
/// the force seen from j must be exactly minus the force seen from i, and the two stored
/// histories exact negatives, at every step. A halo without a reverse message (each rank
/// evaluates a pair it shares and keeps its own side; docs/design_mpi_scene.md) relies on it.
template <int D>
void check_antisymmetric(const LinearContactParams& params) {
  const LinearSpringDashpot<D> law(params);
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  const auto uniform = [&state](double lo, double hi) {  // splitmix64: the same pairs on every platform
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return lo + (hi - lo) * double(z >> 11) * 0x1.0p-53;
  };
  const double dt = 2e-9;  // s
  std::size_t slid = 0, evaluations = 0;
  for (int pair = 0; pair < 200; ++pair) {
    const double r_i = uniform(2.0e-4, 3.5e-4), r_j = uniform(2.0e-4, 3.5e-4);  // m
    const double rho = 2500.0;  // kg/m^3; masses in kg, per m of depth in 2D
    const auto mass = [rho](double r) { return rho * std::pow(r, D) * (D == 2 ? 3.14159 : 4.18879); };
    const double inv_m_i = 1.0 / mass(r_i), inv_m_j = 1.0 / mass(r_j);
    Vec<D> x_i, x_j, v_i, v_j, direction;
    for (int c = 0; c < D; ++c) {
      x_i[c] = uniform(-0.05, 0.05);
      direction[c] = uniform(-1.0, 1.0);
      v_i[c] = uniform(-40.0, 40.0);  // m/s: blast-wave grain speeds
      v_j[c] = uniform(-40.0, 40.0);
    }
    x_j = x_i + direction.normalized() * ((r_i + r_j) * uniform(0.985, 0.999));
    StoredHistory<D> h_ij = StoredHistory<D>::Zero(), h_ji = StoredHistory<D>::Zero();
    for (int step = 0; step < 50; ++step) {
      const Vec<D> d = x_i - x_j;
      if (d.norm() >= r_i + r_j) break;
      const auto f_ij = pair_from<D>(law, x_i, v_i, r_i, inv_m_i, x_j, v_j, r_j, inv_m_j, h_ij, dt);
      const auto f_ji = pair_from<D>(law, x_j, v_j, r_j, inv_m_j, x_i, v_i, r_i, inv_m_i, h_ji, dt);
      ++evaluations;
      for (int c = 0; c < D; ++c) {
        if (f_ij.force[c] != -f_ji.force[c] || h_ij[c] != -h_ji[c]) {
          FAIL("pair " << pair << " step " << step << " component " << c << ": F_ij " << f_ij.force[c]
                       << " F_ji " << f_ji.force[c] << ", history " << h_ij[c] << " / " << h_ji[c]);
        }
      }
      REQUIRE(f_ij.damping_power == f_ji.damping_power);
      REQUIRE(f_ij.friction_loss == f_ji.friction_loss);
      if (f_ij.friction_loss > 0.0) ++slid;
      // Move the pair as a step would, so that the history grows and slides.
      v_i += f_ij.force * (dt * inv_m_i);
      v_j += f_ji.force * (dt * inv_m_j);
      x_i += v_i * dt;
      x_j += v_j * dt;
    }
  }
  INFO(evaluations << " evaluations, " << slid << " sliding");
  CHECK(evaluations > 2000);  // the pairs stay in contact for most of their steps
  CHECK(slid > 0);            // the Coulomb cap is exercised
}

}  // namespace

TEST_CASE("the law is exactly antisymmetric: F(j, i) == -F(i, j) and the histories negate, bit for bit") {
  LinearContactParams moduli;  // the paper's law: k_n, k_t from Y and G, ratio damping
  moduli.friction = 0.3;
  SECTION("discs, from the moduli") {
    check_antisymmetric<2>(moduli);
  }
  SECTION("spheres, from the moduli (k ∝ r_i r_j / (r_i + r_j))") {
    check_antisymmetric<3>(moduli);
  }
  SECTION("spheres, YR convention and the Hertz spring") {
    LinearContactParams p = moduli;
    p.modulus_convention = LinearContactParams::ModulusConvention::YR;
    p.normal_law = LinearContactParams::NormalLaw::hertz;
    check_antisymmetric<3>(p);
  }
  SECTION("spheres, the peers' given springs and per-mass damping") {
    LinearContactParams p = LinearContactParams::peer_benchmark();
    check_antisymmetric<3>(p);
  }
}
