// The paper's Fig. 3 study: packings of a ring and of a shell sector by radius expansion,
// coloured by local (Voronoi) volume fraction, with the size distribution f(d), P(d) against the
// target, the radial phi profile and the bond-orientational order.
//
//   fig03_packing [OUTDIR] [--full]     (default OUTDIR = fig03_out)
//   python3 scripts/plot_fig03.py OUTDIR    -> OUTDIR/fig03.png
//
// (a) C-12-50-0.84 as its 22.5 deg periodic sector (1/16, the paper's reduction; --full packs
//     the whole ring, about 26 thousand discs); (b) S-12-24 in its 1/48 fundamental domain.
//     The paper's 3D phi0 = 0.68 is above random close packing for this narrow size
//     distribution (the packer jams near 0.64 in bulk, ~0.61 in this thin shell), so (b) uses
//     0.60 and reports the highest fraction the packer reaches for 0.68.
#include <blastgran/core/timer.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/pack/packing_io.hpp>
#include <blastgran/pack/radius_expansion.hpp>
#include <blastgran/diag/structure.hpp>
#include <blastgran/diag/voronoi.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

using namespace blastgran;
namespace fs = std::filesystem;

namespace {

constexpr double mm = 1e-3;

template <int D>
io::Json study(const std::string& name, const pack::Domain<D>& domain, double phi, const fs::path& out) {
  const auto sizes = pack::SizeDistribution::paper();
  pack::PackingOptions options;
  options.phi_target = phi;
  options.seed = 1;
  const auto packing = pack::pack_radius_expansion<D>(domain, sizes, options);
  WallTimer timer;
  const auto phi_local =
      diag::local_volume_fraction<D>(domain, packing.position, packing.radius, D == 2 ? 12 : 8);
  const auto order = diag::bond_order<D>(domain, packing.position, packing.radius);
  const double d_mean = sizes.mean();
  const auto profile = diag::radial_profile<D>(domain, packing.position, packing.radius, domain.r_in(),
                                               domain.r_out(), d_mean / 4);
  const auto histogram = diag::size_histogram(packing.radius, sizes);
  const double diagnostics_s = timer.seconds();

  auto grains = pack::packing_table<D>(packing.position, packing.radius);
  grains.add_column("phi_local", phi_local);
  grains.add_column(D == 2 ? "psi6" : "q6", order.local);
  io::write_csv(out / (name + "_grains.csv"), grains);
  io::CsvTable radial;
  std::vector<double> r_tilde;
  for (double r : profile.r_m) r_tilde.push_back((r - domain.r_in()) / (domain.r_out() - domain.r_in()));
  radial.add_column("r_m", profile.r_m);
  radial.add_column("r_tilde", r_tilde);
  radial.add_column("phi", profile.phi);
  io::write_csv(out / (name + "_radial.csv"), radial);
  io::CsvTable size_table;
  size_table.add_column("d_m", histogram.d_m);
  size_table.add_column("f_per_m", histogram.f);
  size_table.add_column("f_target_per_m", histogram.f_target);
  size_table.add_column("P", histogram.P);
  size_table.add_column("P_target", histogram.P_target);
  io::write_csv(out / (name + "_sizes.csv"), size_table);
  pack::write_packing_vtp<D>(out / (name + ".vtp"), packing, {io::VtkField::scalar("phi_local", phi_local)});

  double mean_local = 0.0;
  for (double p : phi_local) mean_local += p / double(phi_local.size());
  io::Json j = io::Json::object();
  j["domain"] = domain.describe();
  j["phi0_target"] = phi;
  j["phi0_achieved"] = packing.phi_achieved;
  j["particles"] = packing.size();
  j["particles_full_body"] = double(packing.size()) * domain.copies();
  j["d_mean_m"] = packing.d_mean_m;
  j["d_std_m"] = packing.d_std_m;
  j["max_overlap_m"] = packing.max_overlap_m;
  j["mean_local_phi"] = mean_local;
  j[D == 2 ? "psi6_mean_local" : "q6_mean_local"] = order.mean_local;
  j[D == 2 ? "psi6_global" : "Q6_global"] = order.global;
  j["ks_statistic"] = histogram.ks_statistic;
  j["ks_critical_0.001"] = 1.9495 / std::sqrt(double(packing.size()));
  j["pack_wall_s"] = packing.wall_s;
  j["diagnostics_wall_s"] = diagnostics_s;
  fmt::print(
      "{}: {} grains, phi0 = {:.4f} (target {}), {:.2f} s; <phi_local> = {:.4f}, order {:.3f} (global "
      "{:.3f})\n",
      name, packing.size(), packing.phi_achieved, phi, packing.wall_s, mean_local, order.mean_local,
      order.global);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    fs::path out = "fig03_out";
    bool full = false;
    for (int k = 1; k < argc; ++k) {
      const std::string arg = argv[k];
      if (arg == "--full")
        full = true;
      else
        out = arg;
    }
    io::ensure_folder(out);
    io::Json summary = io::Json::object();
    const auto ring = full ? pack::Domain<2>::annulus(12 * mm, 50 * mm)
                           : pack::Domain<2>::ring_sector(12 * mm, 50 * mm, 22.5 * std::numbers::pi / 180);
    summary["ring"] = study<2>("ring", ring, 0.84, out);
    const auto shell = pack::Domain<3>::shell_fundamental_48(12 * mm, 24 * mm);
    summary["shell"] = study<3>("shell", shell, 0.60, out);
    try {  // the paper's 0.68: report how far the packer gets
      pack::PackingOptions options;
      options.phi_target = 0.68;
      options.max_shakes = 3;
      pack::pack_radius_expansion<3>(shell, pack::SizeDistribution::paper(), options);
      summary["shell_0.68"] = "reached";
    } catch (const InputError& e) {
      summary["shell_0.68"] = e.what();
      fmt::print("S-12-24-0.68: {}\n", e.what());
    }
    io::write_json_file(out / "summary.json", summary);
    fmt::print("wrote {}; plot with: python3 scripts/plot_fig03.py {}\n", out.string(), out.string());
    return 0;
  } catch (const std::exception& e) {
    fmt::print(stderr, "fig03_packing: {}\n", e.what());
    return 1;
  }
}
