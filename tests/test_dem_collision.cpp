// Binary collisions against the closed-form linear spring-dashpot solution:
// delta(t) = (v0 / omega_d) exp(-xi omega0 t) sin(omega_d t), contact time pi / omega_d and
// restitution e = exp(-pi xi / sqrt(1 - xi^2)) for every pair, whatever the sizes.
#include <blastgran/dem/engine.hpp>

#include <catch2/catch.hpp>

#include <cmath>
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
  const double m_eff = grains.mass[0] * grains.mass[1] / (grains.mass[0] + grains.mass[1]);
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
