// Binary collisions against the closed-form linear spring-dashpot solution:
// delta(t) = (v0 / omega_d) exp(-xi omega0 t) sin(omega_d t), contact time pi / omega_d and
// restitution e = exp(-pi xi / sqrt(1 - xi^2)) for every pair, whatever the sizes.
#include <blastgran/dem/engine.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>

using namespace blastgran;
using namespace blastgran::dem;

namespace {

template <int D>
struct CollisionResult {
  double restitution, contact_time_s, expected_restitution, expected_contact_time_s;
};

template <int D>
CollisionResult<D> head_on(double r_a, double r_b, double xi, double steps_per_contact, double speed_m_s) {
  LinearContactParams params;
  params.damping_ratio = xi;
  params.friction = 0.7;
  const LinearSpringDashpot<D> law(params);
  ParticleSet<D> grains;
  const double rho = 2700.0;
  Vec<D> x = Vec<D>::Zero(), v = Vec<D>::Zero();
  x[0] = -r_a - 1e-6;
  v[0] = speed_m_s;
  v[1] = 0.0;
  grains.add(x, v, r_a, grain_mass<D>(r_a, rho));
  x[0] = r_b + 1e-6;
  v[0] = -speed_m_s;
  grains.add(x, v, r_b, grain_mass<D>(r_b, rho));
  const double m_eff = grains.mass(0) * grains.mass(1) / (grains.mass(0) + grains.mass(1));
  const double k = law.normal_stiffness(r_a, r_b);
  const double omega0 = std::sqrt(k / m_eff);
  const double t_c = std::numbers::pi / (omega0 * std::sqrt(1.0 - xi * xi));
  EngineSettings settings;
  settings.dt_s = t_c / steps_per_contact;
  settings.skin_m = 0.2 * r_a;
  Engine<D> engine(grains, law, settings);
  auto overlap = [&] {
    const auto& p = engine.particles();
    return p.radius[0] + p.radius[1] - (p.position[0] - p.position[1]).norm();
  };
  auto relative_speed = [&] {
    const auto& p = engine.particles();
    const std::size_t a = p.id[0] == 0 ? 0 : 1, b = 1 - a;
    return (p.velocity[a] - p.velocity[b])[0];
  };
  const double v_before = relative_speed();
  double t_start = -1.0, t_end = -1.0;
  double previous = overlap();
  for (int step = 0; step < 100000 && t_end < 0.0; ++step) {
    engine.step();
    const double now = overlap();
    // Linear interpolation of the zero crossings of the overlap.
    if (previous <= 0.0 && now > 0.0) t_start = engine.time() - engine.dt() * now / (now - previous);
    if (previous > 0.0 && now <= 0.0) t_end = engine.time() - engine.dt() * now / (now - previous);
    previous = now;
  }
  REQUIRE(t_end > t_start);
  return {-relative_speed() / v_before, t_end - t_start,
          std::exp(-std::numbers::pi * xi / std::sqrt(1 - xi * xi)), t_c};
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("head-on collision matches the damped oscillator", "[dem][collision]", ((int D), D), 2,
                       3) {
  for (double xi : {0.0, 0.1, 0.2, 0.3, 0.4}) {
    for (auto [r_a, r_b] : {std::pair{200e-6, 200e-6}, std::pair{200e-6, 400e-6}}) {
      const auto r = head_on<D>(r_a, r_b, xi, 50.0, 1.0);
      INFO("D = " << D << ", xi = " << xi << ", r = " << r_a << ", " << r_b);
      // Restitution within 0.1 % and contact time within 1 % at 50 steps per contact (issue 2),
      // over the damping ratios 0.1-0.4 that the paper explores (the error grows as xi (omega dt)^2).
      CHECK(r.restitution == Approx(r.expected_restitution).epsilon(1e-3));
      CHECK(r.contact_time_s == Approx(r.expected_contact_time_s).epsilon(1e-2));
    }
  }
}

TEST_CASE("contact time of two 400 um grains matches the reference table", "[dem][collision]") {
  // shared/reference/dem_timestep.md: 2D k_n = Y per unit depth -> 149.53 ns; 3D k_n = Y d -> 122.09 ns.
  const auto r2 = head_on<2>(200e-6, 200e-6, 0.2, 100.0, 2.0);
  const auto r3 = head_on<3>(200e-6, 200e-6, 0.2, 100.0, 2.0);
  CHECK(r2.contact_time_s == Approx(149.53e-9).epsilon(1e-2));
  CHECK(r3.contact_time_s == Approx(122.09e-9).epsilon(1e-2));
  CHECK(r2.restitution == Approx(0.5266).epsilon(1e-2));
}

TEMPLATE_TEST_CASE_SIG("a grain falling onto a fixed grain bounces with the law's restitution",
                       "[dem][collision][fixed]", ((int D), D), 2, 3) {
  // A fixed grain (infinite mass, documented in ParticleSet::add) at the origin, a free one above
  // it falling at 1 m/s under gravity: the pair's m_eff is the free grain's mass, so it rebounds
  // with e = exp(-pi xi / sqrt(1 - xi^2)); the fixed grain stays exactly put (its gravity force
  // would be inf * 0 = NaN).
  const double r = 250e-6, xi = 0.2, g = 9.81, speed_m_s = 1.0;
  const auto law = [&] {
    LinearContactParams params;
    params.damping_ratio = xi;
    params.friction = 0.7;
    return LinearSpringDashpot<D>(params);
  }();
  ParticleSet<D> grains;
  Vec<D> x = Vec<D>::Zero(), v = Vec<D>::Zero();
  grains.add(x, v, r, std::numeric_limits<double>::infinity());  // id 0: fixed
  x[1] = 2.0 * r + 1e-6;
  v[1] = -speed_m_s;
  grains.add(x, v, r, grain_mass<D>(r, 2700.0));  // id 1: falling
  REQUIRE(grains.inv_mass[0] == 0.0);
  const double m = grains.mass(1);
  const double t_c =
      std::numbers::pi / (std::sqrt(law.normal_stiffness(r, r) / m) * std::sqrt(1.0 - xi * xi));
  EngineSettings settings;
  // 200 steps per contact: the dissipation integral of a single collision converges at first
  // order in dt (its onset is a jump of the dashpot force): 2.5 % of the dissipated energy at 50
  // steps per contact, 0.64 % at 200, the same for two free grains of this m_eff.
  settings.dt_s = t_c / 200.0;
  settings.skin_m = 0.2 * r;
  Engine<D> engine(grains, law, settings);
  Vec<D> gravity = Vec<D>::Zero();
  gravity[1] = -g;
  engine.set_gravity(gravity);
  CHECK(engine.critical_time_step() > settings.dt_s);  // the limit of the free grain on the fixed one
  const double e0 = engine.energy().total();
  const auto slot = [&](std::int64_t id) { return engine.particles().id[0] == id ? 0u : 1u; };
  bool touched = false;
  for (int step = 0; step < 20000; ++step) {
    engine.step();
    const auto& p = engine.particles();
    const double gap = (p.position[slot(1)] - p.position[slot(0)]).norm() - 2.0 * r;
    touched = touched || gap < 0.0;
    if (touched && gap > 0.0) break;
  }
  const auto& p = engine.particles();
  REQUIRE(touched);
  CHECK(p.position[slot(0)] == Vec<D>::Zero());  // exactly put
  CHECK(p.velocity[slot(0)] == Vec<D>::Zero());
  CHECK(p.force[slot(0)].allFinite());
  const double rebound = p.velocity[slot(1)][1] / speed_m_s;  // gravity changes it by g t_c ~ 1e-6
  CHECK(rebound == Approx(std::exp(-std::numbers::pi * xi / std::sqrt(1.0 - xi * xi))).epsilon(1e-3));
  const auto e = engine.energy();
  INFO("energy balance error " << (e.total() - e0) / e0);
  // kinetic + potential + dissipated (the fixed grain has none) within 1 % of the dissipated energy
  CHECK(std::abs(e.total() - e0) < 0.01 * e.dissipated());
  CHECK(e.dissipated_damping == Approx((1.0 - rebound * rebound) * e0).epsilon(1e-2));
}
