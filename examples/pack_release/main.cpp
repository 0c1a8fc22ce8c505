// The packing released with no charge (issue 15): the grains of a packing.csv start at rest with
// whatever overlaps the packing left (PackingRoute::overlap) under the scene's default contact
// law (Y = 78 GPa, G = 32.5 GPa, xi = 0.2, mu = 0.7), in the shell's 1/48 domain with free inner
// and outer surfaces, no charge. Prints the mass-weighted mean radial velocity, the rms and
// largest speed, and the mean radial velocity of the inner and outer two-diameter layers, every
// binary contact time t_c: the self-expansion the stored contact stress drives, to set beside
// the blast's velocities (V_G,phi, hundreds of m/s).
//   pack_release PACKING.csv R_IN_MM R_OUT_MM [CONTACT_TIMES=20]
#include <blastgran/core/error.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/pack/packing_io.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

using namespace blastgran;

int main(int argc, char** argv) {
  try {
    require(argc == 4 || argc == 5, "usage: pack_release PACKING.csv R_IN_MM R_OUT_MM [CONTACT_TIMES]");
    const double r_in = std::stod(argv[2]) * 1e-3, r_out = std::stod(argv[3]) * 1e-3;
    const int times = argc == 5 ? std::stoi(argv[4]) : 20;
    require(r_in > 0.0 && r_out > r_in && times >= 1 && times <= 1000,
            "pack_release: radii {} < {} m and contact times {} in [1, 1000]", r_in, r_out, times);
    auto grains = pack::read_packing_csv<3>(argv[1], 2700.0);
    double d_mean = 0.0;
    for (double r : grains.radius) d_mean += 2.0 * r / double(grains.radius.size());
    dem::EngineSettings settings;
    settings.skin_m = 1e-4;  // the scene's
    dem::Engine<3> engine(std::move(grains), dem::LinearSpringDashpot<3>(dem::LinearContactParams{}),
                          settings, dem::Symmetry<3>::fundamental_48());
    const double t_c = engine.shortest_contact_time();
    const auto steps = std::max<std::int64_t>(1, std::llround(t_c / engine.dt()));
    fmt::print("{} grains, dt {:.3e} s, t_c {:.3e} s\n", engine.particles().size(), engine.dt(), t_c);
    fmt::print("t/t_c,t_s,mean_v_r_m_s,rms_v_m_s,max_v_m_s,inner_layer_v_r_m_s,outer_layer_v_r_m_s\n");
    for (int k = 1; k <= times; ++k) {
      engine.run(steps);
      const auto& p = engine.particles();
      double m = 0, mv = 0, mv2 = 0, v_max = 0, m_in = 0, mv_in = 0, m_out = 0, mv_out = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double rho = p.position[i].norm(), v_r = p.velocity[i].dot(p.position[i]) / rho;
        m += p.mass(i);
        mv += p.mass(i) * v_r;
        mv2 += p.mass(i) * p.velocity[i].squaredNorm();
        v_max = std::max(v_max, p.velocity[i].norm());
        if (rho < r_in + 2.0 * d_mean) m_in += p.mass(i), mv_in += p.mass(i) * v_r;
        if (rho > r_out - 2.0 * d_mean) m_out += p.mass(i), mv_out += p.mass(i) * v_r;
      }
      fmt::print("{},{:.4e},{:.3f},{:.3f},{:.3f},{:.3f},{:.3f}\n", k, double(k * steps) * engine.dt(), mv / m,
                 std::sqrt(mv2 / m), v_max, m_in > 0 ? mv_in / m_in : 0.0, m_out > 0 ? mv_out / m_out : 0.0);
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 2;
  }
}
