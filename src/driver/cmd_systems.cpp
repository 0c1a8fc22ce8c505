// blastgran systems: the paper's 23 systems (model/paper_systems.hpp) with their closed-form
// numbers (M/C Eq. 1, tau Eq. 5, V_G,phi Eq. 2), the automatic run length (model/run_length.hpp)
// and the default domain of `blastgran run` with its grain count estimate; --csv for machines.
#include <blastgran/model/paper_systems.hpp>
#include <blastgran/model/run_length.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/pack/size_distribution.hpp>
#include <blastgran/scene/buried_blast.hpp>

#include <fmt/core.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

using namespace blastgran;

struct Row {
  std::string label, status, domain;
  double M_over_C, tau_us, V_G_phi, t_bw_out, t_rw_in, t_end, grains_full, grains_domain;
};

/// Grains of the full ring/shell: phi0 x its area (volume) / the mean grain area (volume) of the
/// paper's sizes (shared/reference/systems.csv's N_full, good to about 5 %).
double grains_full_body(const model::SystemLabel& s, const pack::SizeDistribution& sizes) {
  const double ro = s.R_out_m, ri = s.R_in_m;
  if (s.dimension == 2) return s.phi0 * std::numbers::pi * (ro * ro - ri * ri) / sizes.mean_grain_volume<2>();
  return s.phi0 * 4.0 / 3.0 * std::numbers::pi * (ro * ro * ro - ri * ri * ri) / sizes.mean_grain_volume<3>();
}

Row make_row(const model::PaperSystem& p) {
  scene::SceneOptions o;  // the defaults of `blastgran run`: 90-degree wedge, octant
  o.label = std::string(p.label);
  const auto label = model::parse_label(o.label);
  const auto numbers = model::system_numbers(label, o.grain_density);
  const auto length = scene::automatic_run_length(o);
  const auto sizes = pack::SizeDistribution::paper(o.psd_sigma_m);
  Row r;
  r.label = o.label;
  r.status = std::string(p.status);
  r.M_over_C = numbers.mass_ratio;
  r.tau_us = numbers.tau_s * 1e6;
  r.V_G_phi = numbers.V_G_phi_m_s;
  r.t_bw_out = length.bw_out_tau;
  r.t_rw_in = length.rw_in_tau;
  r.t_end = length.t_end_tau;
  r.grains_full = grains_full_body(label, sizes);
  r.domain = label.dimension == 2 ? fmt::format("{:g} deg", o.sector_deg) : o.domain;
  r.grains_domain = r.grains_full / (label.dimension == 2 ? 360.0 / o.sector_deg : 8.0);
  return r;
}

int systems(const std::vector<std::string>& args) {
  namespace po = cli::po;
  po::options_description described("systems");
  described.add_options()("csv", po::bool_switch(), "comma-separated output (one header line)");
  po::variables_map values;
  if (!cli::parse_options("systems", "[--csv]", described, args, values)) return 0;
  std::vector<Row> rows;
  for (const auto& p : model::paper_systems) rows.push_back(make_row(p));
  if (values["csv"].as<bool>()) {
    fmt::print(
        "label,status,M_over_C,tau_us,V_G_phi_m_s,t_BW_out_over_tau,t_RW_in_over_tau,t_end_auto_over_tau,"
        "default_domain,grains_default_domain,grains_full\n");
    for (const auto& r : rows)
      fmt::print("{},{},{:.4f},{:.5f},{:.2f},{:.3f},{:.3f},{:.1f},{},{:.0f},{:.0f}\n", r.label, r.status,
                 r.M_over_C, r.tau_us, r.V_G_phi, r.t_bw_out, r.t_rw_in, r.t_end, r.domain, r.grains_domain,
                 r.grains_full);
    return 0;
  }
  fmt::print(
      "The paper's 23 systems (shared/reference/README.md, scenario B); defaults of `blastgran run`.\n");
  fmt::print(
      "t_BW,out and t_RW,in: the automatic run length's lower-bound wave speeds (model/run_length.hpp)\n\n");
  fmt::print("{:<15} {:<11} {:>8} {:>8} {:>9} {:>8} {:>8} {:>7} {:>8} {:>9} {:>9}\n", "label", "status",
             "M/C", "tau", "V_G,phi", "t_BW,out", "t_RW,in", "t_end", "domain", "grains", "full");
  fmt::print("{:<15} {:<11} {:>8} {:>8} {:>9} {:>8} {:>8} {:>7} {:>8} {:>9} {:>9}\n", "", "", "", "[us]",
             "[m/s]", "[tau]", "[tau]", "[tau]", "", "(domain)", "(body)");
  for (const auto& r : rows)
    fmt::print(
        "{:<15} {:<11} {:>8.2f} {:>8.3f} {:>9.1f} {:>8.2f} {:>8.2f} {:>7.1f} {:>8} {:>9.0f} {:>9.0f}\n",
        r.label, r.status, r.M_over_C, r.tau_us, r.V_G_phi, r.t_bw_out, r.t_rw_in, r.t_end, r.domain,
        r.grains_domain, r.grains_full);
  return 0;
}

const bool registered = cli::register_command(
    {"systems", "list the paper's 23 systems: M/C, tau, V_G,phi, automatic t_end, grain counts", systems});

}  // namespace
