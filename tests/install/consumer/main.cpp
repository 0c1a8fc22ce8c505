#include <blastgran/blastgran.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>

// A glass sphere thrown at the x = 0 mirror plane of an octant meets its own image, as two
// spheres meet head on: it leaves with the restitution coefficient of the damping ratio.
int main() {
  using namespace blastgran;
  dem::LinearContactParams params;  // the paper's glass: Y = 78 GPa, G = 32.5 GPa, mu = 0.7
  params.damping_ratio = 0.2;
  const double r = 275e-6;  // m
  dem::ParticleSet<3> grains;
  grains.add(Vec<3>(r + 1e-7, 2 * r, 2 * r), Vec<3>(-1, 0, 0), r, dem::grain_mass<3>(r, 2700.0));
  dem::EngineSettings settings;  // dt = 0.02 of the shortest contact time
  dem::Engine<3> engine(grains, dem::LinearSpringDashpot<3>(params), settings, dem::Symmetry<3>::octant());
  engine.run(2000);
  const double e = engine.particles().velocity[0].x();  // m/s, out of 1 m/s in
  const double expected = std::exp(-std::numbers::pi * 0.2 / std::sqrt(1 - 0.04));
  std::printf("blastgran %s: restitution %.4f (expected %.4f)\n", version_string, e, expected);
  return std::abs(e / expected - 1.0) < 2e-3 ? 0 : 1;
}
