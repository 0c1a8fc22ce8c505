// The paper's Fig. 2 study (section 2): the quasistatic uniaxial compression test that calibrates
// the grains' Young's modulus Y and friction mu. A column of glass spheres (400-800 um, mean
// 550 um, rho = 2700 kg/m^3, initial fill fraction 0.60) is compressed by a top wall moving down at
// a constant speed; the axial stress s_zz against the axial strain e_zz for several (Y, mu).
//
//   fig02_uniaxial_compression [OUTDIR] [--small] [--seed S] [--width-mm L] [--e-max E]
//                              [--rate R] [--rate-factor F] [--xi X]   (default OUTDIR = fig02_out)
//     --small   a 2.5 x 2.5 x 5 mm column (about 210 grains) to e_zz = 0.3 %, Y = 39/78/156 GPa at
//               mu = 0.7 and the fast rate at 78 GPa: seconds (CI: tests/cli/fig02_uniaxial.sh)
//     defaults  a 4 x 4 x 5 mm column (545 grains) to e_zz = 2.2 %, e_dot = 20 and 80 /s, xi = 0.2
//   python3 scripts/plot_fig02.py OUTDIR   -> OUTDIR/fig02_uniaxial_compression.png (run at the end)
//
// The column. The experiment's column is D = 80 mm wide and h = 5 mm high (h/D = 1/16, 9 mean
// grain diameters high, about 170 thousand grains). We keep its height and replace the container
// by periodic lateral boundaries (a square L x L cell, periodic in x and y) between two planar
// walls at z = 0 and z = h: the lateral strain is then exactly zero (uniaxial strain, the
// oedometric condition a rigid container imposes), and the column stands for the middle of a
// container of any width. What it leaves out is the container's side-wall friction, which carries
// part of the load (Janssen): the side area is 4h/D = 1/4 of the loaded area, so with a wall
// friction mu_w ~ 0.3 and a lateral stress ratio K ~ 0.5 it takes about mu_w K 4h/D ~ 4 % of the
// axial load. (The engine's walls are planar; a cylinder wall would need a new wall type.)
//
// The loading. The paper compresses at 1e-3 /s; with the grains' real stiffness (contact times of
// 120-350 ns) that is 1e10 steps, so we compress faster but still quasistatically: the inertial
// number I = e_dot d sqrt(rho / p) stays below 1e-3 once p exceeds 1 MPa at the slow rate (10 MPa
// at 4x), and two rates a factor --rate-factor apart give the same curve (summary.json:
// rate_check). The radius-expansion packing has no overlaps, but at 0.60 it is already at contact
// (it carries load within e_zz ~ 1e-5); the grains start with the affine velocity v_z = -e_dot z
// of the imposed strain, so the column is not struck by the wall's start and closes its last gaps
// uniformly rather than in a front running down from the wall. Gravity is left out: rho phi g h =
// 80 Pa at the base, small against the MPa of interest.
//
// The stress, two ways: the Love-Weber (Satake) average over the grains, s = (1/V) sum_p V_p
// sigma_p (diag/particle_stress.hpp, wall contacts included, V = L^2 h the current cell), and the
// force of the grains on the top and on the bottom wall per area. In equilibrium the two agree
// exactly (the average of sum_c x_c f_c over the grains is the boundary traction); they differ
// by the grains' inertia, small when the loading is quasistatic, and by the dashpot's bias of
// statically loaded contacts (below, time_step_fraction; docs/results/fig02_uniaxial/README.md).
//
// Writes OUTDIR/curves.csv (one row per sample and run, units in the column names),
// OUTDIR/summary.json (per run: s_zz at e_zz = 1 % and 2 %, the jamming strain, the largest
// inertial number, the wall-Love mismatch, the energy budget's error, the cost; per material:
// the two rates' difference) and the plot.
#include <blastgran/core/error.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/diag/contact_adapter.hpp>
#include <blastgran/diag/particle_stress.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/pack/radius_expansion.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "../common/plot_script.hpp"

namespace {

using namespace blastgran;
namespace fs = std::filesystem;

constexpr double mm = 1e-3;
constexpr double GPa = 1e9;
constexpr double rho_glass_kg_m3 = 2700.0;
constexpr double shear_over_young = 32.5 / 78.0;  // the paper's G / Y for glass
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

struct Options {
  fs::path out = "fig02_out";
  bool small = false;
  std::uint64_t seed = 1;
  double width_m = 4.0 * mm;    // periodic cell L x L
  double height_m = 5.0 * mm;   // the experiment's h
  double e_max = 0.022;         // final axial strain (past 2 %)
  double rate_1_s = 20.0;       // e_dot of the slow runs
  double rate_factor = 4.0;     // the fast runs: rate_factor x rate_1_s
  double sample_strain = 5e-5;  // strain between two samples
  double xi = 0.2;              // damping ratio (the paper's)
  // Of the shortest contact time (stable limit 0.51 at xi = 0.2). The dashpot's time-level solve
  // (dem/contact_law.hpp) treats each pair as alone, so a statically loaded contact feels a
  // spurious -c_n (dt/2) k_n delta / m_eff: its force is low by h_c / (1 + h_c), h_c = dt xi omega0
  // (3.1 % for the stiffest pair at 0.05, 6 % at 0.1), while the diagnostics re-evaluate the
  // force without it. 0.05 keeps that below the tolerances of the checks at half the cost of 0.02.
  double time_step_fraction = 0.05;
};

struct Material {
  double Y_Pa, mu;
};

/// Columns of curves.csv.
struct Curves {
  std::vector<double> run, Y_GPa, mu, rate, t, e_zz, s_love, s_love_xx, s_love_yy, s_top, s_bottom, p, I, phi,
      Z, E_kin, E_el, E_damp, E_fric, W_wall;
};

struct Sample {
  double e_zz, s_love, s_love_xx, s_love_yy, s_top, s_bottom, p, I, phi, Z;
  dem::EnergyBudget energy;
};

struct RunResult {
  Material material;
  double rate = 0.0, v_wall = 0.0, dt = 0.0, wall_s = 0.0;
  std::int64_t steps = 0;
  std::vector<Sample> samples;
};

using Law = dem::LinearSpringDashpot<3>;

/// s_zz (or another column) at strain e by linear interpolation; NaN outside the record.
template <class Get>
double at_strain(const std::vector<Sample>& s, double e, Get get) {
  for (std::size_t k = 1; k < s.size(); ++k)
    if (s[k - 1].e_zz <= e && e <= s[k].e_zz) {
      const double w = (e - s[k - 1].e_zz) / std::max(1e-300, s[k].e_zz - s[k - 1].e_zz);
      return (1.0 - w) * get(s[k - 1]) + w * get(s[k]);
    }
  return not_a_number;
}

Sample measure(const dem::Engine<3, Law>& engine, const Options& o, double rate, double d_mean) {
  const auto& p = engine.particles();
  const double area = o.width_m * o.width_m;
  const double h = engine.walls()[1].point.z() - engine.walls()[0].point.z();
  const double volume = area * h;
  // Love-Weber average: sum_p V_p sigma_p / V (compression positive).
  const auto contacts = diag::engine_contacts(engine);
  const auto stress = diag::particle_stress<3>(contacts, p.radius);
  Mat<3> total = Mat<3>::Zero();
  double grain_volume = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double v = dem::grain_volume<3>(p.radius[k]);
    total += v * stress[k];
    grain_volume += v;
  }
  total /= volume;
  // The grains' force on each wall (minus the walls' force on the grains).
  Vec<3> on_wall[2] = {Vec<3>::Zero(), Vec<3>::Zero()};
  engine.for_each_contact([&](const dem::ContactView<3>& c, const Vec<3>&) {
    if (c.partner < 0) on_wall[-1 - c.partner] -= c.force_on_i;
  });
  Sample s;
  s.e_zz = 1.0 - h / o.height_m;
  s.s_love = total(2, 2);
  s.s_love_xx = total(0, 0);
  s.s_love_yy = total(1, 1);
  s.s_top = on_wall[1].z() / area;      // pushed up (+z) in compression
  s.s_bottom = -on_wall[0].z() / area;  // pushed down (-z)
  s.p = total.trace() / 3.0;
  s.I = s.p > 0.0 ? rate * d_mean * std::sqrt(rho_glass_kg_m3 / s.p) : not_a_number;
  s.phi = grain_volume / volume;
  s.Z = engine.coordination_number();
  s.energy = engine.energy();
  return s;
}

RunResult compress(const pack::Packing<3>& packing, const pack::Domain<3>& domain, const Material& m,
                   double rate, const Options& o) {
  dem::ParticleSet<3> grains;
  grains.reserve(packing.size());
  for (std::size_t k = 0; k < packing.size(); ++k) {
    // The affine velocity of the imposed strain: the bottom wall at rest, the top at -e_dot h.
    const Vec<3> v(0.0, 0.0, -rate * packing.position[k].z());
    grains.add(packing.position[k], v, packing.radius[k],
               dem::grain_mass<3>(packing.radius[k], rho_glass_kg_m3));
  }
  dem::LinearContactParams params;
  params.youngs_modulus = m.Y_Pa;
  params.shear_modulus = shear_over_young * m.Y_Pa;
  params.friction = m.mu;
  params.damping_ratio = o.xi;  // the paper's 0.2 (it does not affect the quasistatic curve)
  dem::EngineSettings settings;
  settings.time_step_fraction = o.time_step_fraction;
  settings.threads = 1;
  RunResult r;
  r.material = m;
  r.rate = rate;
  r.v_wall = rate * o.height_m;
  std::vector<dem::Wall<3>> walls{
      dem::Wall<3>(Vec<3>::Zero(), Vec<3>(0, 0, 1)),
      dem::Wall<3>(Vec<3>(0, 0, o.height_m), Vec<3>(0, 0, -1), Vec<3>(0, 0, -r.v_wall))};
  WallTimer timer;
  dem::Engine<3, Law> engine(std::move(grains), Law(params), settings, domain.symmetry(), std::move(walls));
  r.dt = engine.dt();
  // Samples every sample_strain, ten times as often over the first 20 of them: the packing is
  // at contact from the start and reaches the experiment's MPa within e_zz ~ 1e-4.
  const auto per_sample = std::max<std::int64_t>(1, std::llround(o.sample_strain / (rate * r.dt)));
  const auto per_early_sample = std::max<std::int64_t>(1, per_sample / 10);
  const auto early_steps = 20 * per_sample;
  const auto total_steps = std::llround(o.e_max / (rate * r.dt));
  r.samples.push_back(measure(engine, o, rate, packing.d_mean_m));
  while (engine.steps() < total_steps) {
    const auto stride = engine.steps() < early_steps ? per_early_sample : per_sample;
    engine.run(std::min<std::int64_t>(stride, total_steps - engine.steps()));
    r.samples.push_back(measure(engine, o, rate, packing.d_mean_m));
  }
  r.steps = engine.steps();
  r.wall_s = timer.seconds();
  return r;
}

double parse_number(const std::string& flag, const char* text) {
  std::size_t used = 0;
  double value = not_a_number;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
  }
  require(used > 0 && text[used] == '\0' && std::isfinite(value), "{} takes a number, got '{}'", flag, text);
  return value;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    auto next = [&]() {
      require(k + 1 < argc, "{} needs a value", arg);
      return parse_number(arg, argv[++k]);
    };
    if (arg == "--small") {
      o.small = true;
      o.width_m = 2.5 * mm;  // the experiment's height kept (a shorter column does not pack to 0.60)
      o.e_max = 0.003;
      o.sample_strain = 1e-4;
    } else if (arg == "--seed") {
      const double seed = next();
      require(seed >= 0.0 && seed <= 1e15 && seed == std::floor(seed),
              "--seed {} must be a whole number >= 0", seed);
      o.seed = std::uint64_t(seed);
    } else if (arg == "--width-mm") {
      o.width_m = next() * mm;
    } else if (arg == "--e-max") {
      o.e_max = next();
    } else if (arg == "--rate") {
      o.rate_1_s = next();
    } else if (arg == "--rate-factor") {
      o.rate_factor = next();
    } else if (arg == "--xi") {
      o.xi = next();
    } else if (!arg.empty() && arg[0] == '-') {
      fail(
          "unknown option '{}' (fig02_uniaxial_compression [OUTDIR] [--small] [--seed S] [--width-mm L] "
          "[--e-max E] [--rate R] [--rate-factor F] [--xi X])",
          arg);
    } else {
      o.out = arg;
    }
  }
  // The periodic cell must hold a grain and its images apart (reach 2 r_max + skin = 0.9 mm).
  require(o.width_m >= 2.0 * mm && o.width_m <= 40.0 * mm, "--width-mm {} must lie in [2, 40]",
          o.width_m / mm);
  require(o.e_max > 0.0 && o.e_max <= 0.1, "--e-max {} must lie in (0, 0.1]", o.e_max);
  require(o.rate_1_s > 0.0 && o.rate_1_s <= 1e4, "--rate {} /s must lie in (0, 1e4]", o.rate_1_s);
  require(o.xi >= 0.0 && o.xi < 1.0, "--xi {} must lie in [0, 1)", o.xi);
  require(o.rate_factor >= 1.0 && o.rate_factor <= 16.0, "--rate-factor {} must lie in [1, 16]",
          o.rate_factor);
  return o;
}

}  // namespace

int main(int argc, char** argv) try {
  const Options o = parse(argc, argv);
  io::ensure_folder(o.out);
  WallTimer total;
  // The column: periodic in x and y, walls at z = 0 and z = h.
  const auto domain =
      pack::Domain<3>::box(Vec<3>::Zero(), Vec<3>(o.width_m, o.width_m, o.height_m), {true, true, false});
  pack::PackingOptions pack_options;
  pack_options.phi_target = 0.60;
  pack_options.seed = o.seed;
  const auto packing = pack::pack_radius_expansion<3>(domain, pack::SizeDistribution::paper(), pack_options);
  fmt::print(
      "column {:.2f} x {:.2f} x {:.2f} mm (periodic in x, y): {} grains, phi0 = {:.4f}, d = {:.1f} +- "
      "{:.1f} um, packed in {:.1f} s\n",
      o.width_m / mm, o.width_m / mm, o.height_m / mm, packing.size(), packing.phi_achieved,
      packing.d_mean_m / 1e-6, packing.d_std_m / 1e-6, packing.wall_s);

  // (Y, mu): Y in {39, 78, 156} GPa at mu = 0.7, mu in {0.3, 0.7, 1.0} at Y = 78 GPa; the small
  // variant keeps what the CI checks need (Y ordering, and two rates at the paper's set).
  std::vector<Material> materials = {
      {78 * GPa, 0.7}, {39 * GPa, 0.7}, {156 * GPa, 0.7}, {78 * GPa, 0.3}, {78 * GPa, 1.0}};
  if (o.small) materials = {{78 * GPa, 0.7}, {39 * GPa, 0.7}, {156 * GPa, 0.7}};
  std::vector<RunResult> runs;
  for (const auto& m : materials) {
    for (int fast = 0; fast < 2; ++fast) {
      if (o.small && fast && m.Y_Pa != 78 * GPa) continue;
      const double rate = fast ? o.rate_factor * o.rate_1_s : o.rate_1_s;
      runs.push_back(compress(packing, domain, m, rate, o));
      const auto& r = runs.back();
      const auto s1 = at_strain(r.samples, 0.01, [](const Sample& s) { return s.s_love; });
      fmt::print(
          "Y = {:5.1f} GPa, mu = {:.1f}, e_dot = {:6.1f} /s: {} steps (dt = {:.3g} ns) in {:.1f} s; "
          "s_zz(1 %) = {:.4g} MPa, final s_zz = {:.4g} MPa at e_zz = {:.4f}\n",
          m.Y_Pa / GPa, m.mu, rate, r.steps, r.dt / 1e-9, r.wall_s, s1 / 1e6, r.samples.back().s_love / 1e6,
          r.samples.back().e_zz);
    }
  }

  // curves.csv
  Curves c;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    for (const auto& s : r.samples) {
      c.run.push_back(double(k));
      c.Y_GPa.push_back(r.material.Y_Pa / GPa);
      c.mu.push_back(r.material.mu);
      c.rate.push_back(r.rate);
      c.t.push_back(s.e_zz / r.rate);
      c.e_zz.push_back(s.e_zz);
      c.s_love.push_back(s.s_love);
      c.s_love_xx.push_back(s.s_love_xx);
      c.s_love_yy.push_back(s.s_love_yy);
      c.s_top.push_back(s.s_top);
      c.s_bottom.push_back(s.s_bottom);
      c.p.push_back(s.p);
      c.I.push_back(s.I);
      c.phi.push_back(s.phi);
      c.Z.push_back(s.Z);
      c.E_kin.push_back(s.energy.kinetic);
      c.E_el.push_back(s.energy.elastic());
      c.E_damp.push_back(s.energy.dissipated_damping);
      c.E_fric.push_back(s.energy.dissipated_friction);
      c.W_wall.push_back(s.energy.external_work);
    }
  }
  io::CsvTable table;
  table.add_column("run", c.run);
  table.add_column("Y_GPa", c.Y_GPa);
  table.add_column("mu", c.mu);
  table.add_column("strain_rate_1_s", c.rate);
  table.add_column("t_s", c.t);
  table.add_column("e_zz", c.e_zz);
  table.add_column("s_zz_love_Pa", c.s_love);
  table.add_column("s_xx_love_Pa", c.s_love_xx);
  table.add_column("s_yy_love_Pa", c.s_love_yy);
  table.add_column("s_zz_top_wall_Pa", c.s_top);
  table.add_column("s_zz_bottom_wall_Pa", c.s_bottom);
  table.add_column("p_love_Pa", c.p);
  table.add_column("inertial_number", c.I);
  table.add_column("phi", c.phi);
  table.add_column("coordination", c.Z);
  table.add_column("E_kinetic_J", c.E_kin);
  table.add_column("E_elastic_J", c.E_el);
  table.add_column("E_damping_J", c.E_damp);
  table.add_column("E_friction_J", c.E_fric);
  table.add_column("W_wall_J", c.W_wall);
  io::write_csv(o.out / "curves.csv", table);

  // summary.json
  io::Json summary = io::Json::object();
  summary["grains"] = packing.size();
  summary["phi0"] = packing.phi_achieved;
  summary["width_m"] = o.width_m;
  summary["height_m"] = o.height_m;
  summary["d_mean_m"] = packing.d_mean_m;
  summary["seed"] = o.seed;
  summary["rate_factor"] = o.rate_factor;
  summary["xi"] = o.xi;
  summary["time_step_fraction"] = o.time_step_fraction;
  io::Json list = io::Json::array();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const auto& r = runs[k];
    io::Json j = io::Json::object();
    j["run"] = k;
    j["Y_GPa"] = r.material.Y_Pa / GPa;
    j["G_GPa"] = shear_over_young * r.material.Y_Pa / GPa;
    j["mu"] = r.material.mu;
    j["strain_rate_1_s"] = r.rate;
    j["wall_speed_m_s"] = r.v_wall;
    j["dt_s"] = r.dt;
    j["steps"] = r.steps;
    j["wall_s"] = r.wall_s;
    const auto love = [](const Sample& s) { return s.s_love; };
    const auto walls = [](const Sample& s) { return 0.5 * (s.s_top + s.s_bottom); };
    j["s_zz_love_at_1pc_Pa"] = at_strain(r.samples, 0.01, love);
    j["s_zz_love_at_2pc_Pa"] = at_strain(r.samples, 0.02, love);
    j["s_zz_walls_at_1pc_Pa"] = at_strain(r.samples, 0.01, walls);
    j["s_zz_walls_at_2pc_Pa"] = at_strain(r.samples, 0.02, walls);
    double e_jam = not_a_number, I_max = 0.0, mismatch = 0.0, top_bottom = 0.0, energy_error = 0.0;
    const double e0 = r.samples.front().energy.total();
    for (const auto& s : r.samples) {
      if (std::isnan(e_jam) && s.s_love > 1e4) e_jam = s.e_zz;  // 10 kPa: the column carries load
      if (s.s_love > 1e6) {  // quasistatic checks where the stress is in the experiment's range
        I_max = std::max(I_max, s.I);
        const double wall_mean = 0.5 * (s.s_top + s.s_bottom);
        mismatch = std::max(mismatch, std::abs(s.s_love - wall_mean) / wall_mean);
        top_bottom = std::max(top_bottom, std::abs(s.s_top - s.s_bottom) / wall_mean);
      }
      if (s.energy.external_work > 0.0)
        energy_error = std::max(energy_error, std::abs(s.energy.total() - e0) / s.energy.external_work);
    }
    j["e_zz_jam"] = e_jam;
    // The strain at which the column reaches the experiment's stress range.
    for (const double level : {1e6, 5e6}) {
      double e_at = not_a_number;
      for (std::size_t q = 1; q < r.samples.size() && std::isnan(e_at); ++q)
        if (r.samples[q].s_love >= level) {
          const auto &lo = r.samples[q - 1], &hi = r.samples[q];
          e_at = lo.e_zz + (level - lo.s_love) / (hi.s_love - lo.s_love) * (hi.e_zz - lo.e_zz);
        }
      j[level == 1e6 ? "e_zz_at_1MPa" : "e_zz_at_5MPa"] = e_at;
    }
    j["inertial_number_max_above_1MPa"] = I_max;
    j["love_vs_walls_max_rel_above_1MPa"] = mismatch;
    j["top_vs_bottom_max_rel_above_1MPa"] = top_bottom;
    j["energy_balance_error_max"] = energy_error;
    j["energy_balance_error_end"] =
        std::abs(r.samples.back().energy.total() - e0) / r.samples.back().energy.external_work;
    // The lateral stress ratio K0 = s_xx / s_zz of uniaxial strain (x and y averaged).
    j["K0_at_1pc"] = at_strain(r.samples, 0.01,
                               [](const Sample& s) { return 0.5 * (s.s_love_xx + s.s_love_yy) / s.s_love; });
    j["phi_end"] = r.samples.back().phi;
    j["coordination_end"] = r.samples.back().Z;
    list.push_back(j);
  }
  summary["runs"] = list;
  // Quasistatic check: the fast run against the slow one of the same material, at the fast run's
  // samples where the slow curve exceeds 1 MPa.
  io::Json checks = io::Json::array();
  for (std::size_t k = 0; k < runs.size(); ++k)
    for (std::size_t f = 0; f < runs.size(); ++f) {
      const auto& slow = runs[k];
      const auto& fast = runs[f];
      if (fast.rate <= slow.rate || fast.material.Y_Pa != slow.material.Y_Pa ||
          fast.material.mu != slow.material.mu)
        continue;
      double worst = 0.0, worst_10 = 0.0, worst_1pc = 0.0;
      for (const auto& s : fast.samples) {
        const double ref = at_strain(slow.samples, s.e_zz, [](const Sample& x) { return x.s_love; });
        const double difference = std::abs(s.s_love - ref) / ref;
        if (ref > 1e6) worst = std::max(worst, difference);
        if (ref > 1e7) worst_10 = std::max(worst_10, difference);
        if (s.e_zz >= 0.01 && ref > 0.0) worst_1pc = std::max(worst_1pc, difference);
      }
      io::Json j = io::Json::object();
      j["Y_GPa"] = slow.material.Y_Pa / GPa;
      j["mu"] = slow.material.mu;
      j["slow_run"] = k;
      j["fast_run"] = f;
      j["rate_ratio"] = fast.rate / slow.rate;
      j["max_rel_difference_above_1MPa"] = worst;
      j["max_rel_difference_above_10MPa"] = worst_10;
      j["max_rel_difference_beyond_1pc"] = worst_1pc;
      checks.push_back(j);
    }
  summary["rate_check"] = checks;
  summary["total_wall_s"] = total.seconds();
  io::write_json_file(o.out / "summary.json", summary);
  fmt::print("fig02_uniaxial_compression: {} runs in {:.1f} s -> {}\n", runs.size(), total.seconds(),
             o.out.string());
  if (examples::render_plot("plot_fig02.py", o.out, "fig02_uniaxial_compression"))
    fmt::print("  plot: {}\n", (o.out / "fig02_uniaxial_compression.png").string());
  return 0;
} catch (const std::exception& e) {
  fmt::print(stderr, "fig02_uniaxial_compression: {}\n", e.what());
  return 1;
}
