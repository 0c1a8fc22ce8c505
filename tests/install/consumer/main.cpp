// An outside project using the installed blastgran: a head-on collision of two grains must
// come apart with the restitution coefficient of the damping ratio.
#include <blastgran/blastgran.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

int main() {
  using namespace blastgran;
  dem::LinearContactParams params;
  params.damping_ratio = 0.2;
  dem::ParticleSet<3> grains;
  const double r = 275e-6;
  grains.add(Vec<3>(-r - 1e-7, 0, 0), Vec<3>(1, 0, 0), r, dem::grain_mass<3>(r, 2700.0));
  grains.add(Vec<3>(r + 1e-7, 0, 0), Vec<3>(-1, 0, 0), r, dem::grain_mass<3>(r, 2700.0));
  dem::Engine<3> engine(grains, dem::LinearSpringDashpot<3>(params));
  engine.run(2000);
  const auto& p = engine.particles();
  const double e = std::abs((p.velocity[0] - p.velocity[1])[0]) / 2.0;
  const double expected = std::exp(-std::numbers::pi * 0.2 / std::sqrt(1 - 0.04));
  std::printf("blastgran %s: restitution %.4f (expected %.4f)\n", version_string, e, expected);
  return std::abs(e / expected - 1.0) < 2e-3 ? 0 : 1;
}
