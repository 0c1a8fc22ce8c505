// blastgran pack: fill a system's ring or shell (or a reduced domain of it) by radius expansion;
// write packing.csv (id,x_m,y_m[,z_m],r_m), packing.vtp and summary.json into --out.
#include <blastgran/core/error.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/core/units.hpp>
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/output_folder.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/pack/overlap_statistics.hpp>
#include <blastgran/pack/packing_io.hpp>
#include <blastgran/pack/radius_expansion.hpp>
#include <blastgran/scene/sector.hpp>

#include <fmt/core.h>

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "stop_signals.hpp"

namespace {

using namespace blastgran;
namespace po = boost::program_options;

using SystemLabel = model::SystemLabel;

/// The reduced domain asked for: --sector (given or not), --mirror, --domain (given or not).
struct DomainChoice {
  std::optional<double> sector_deg;
  bool mirror = false;
  std::string domain = "full";
  bool domain_given = false;
};

DomainChoice domain_choice(const po::variables_map& values) {
  DomainChoice c;
  if (values.count("sector")) c.sector_deg = values["sector"].as<double>();
  c.mirror = values.count("mirror") > 0;
  c.domain = values["domain"].as<std::string>();
  c.domain_given = !values["domain"].defaulted();
  require(!c.mirror || c.sector_deg,
          "pack: --mirror needs --sector 180/n deg (the wedge between the two mirror lines)");
  require(!c.sector_deg || !c.domain_given, "pack: give either --sector or --domain, not both");
  return c;
}

/// A sector of the ring (2D) or about the z axis of the shell (3D): 360/n periodic, or 180/n
/// between mirror lines (2D), scene::check_sector_angle; 360 is the whole body.
template <int D>
pack::Domain<D> sector_domain(const SystemLabel& s, double sector_deg, bool mirror) {
  constexpr double deg = std::numbers::pi / 180.0;
  require(D == 2 || !mirror, "pack: --mirror sectors are 2D only; use --domain octant or 1/48 for a shell");
  const int copies = scene::check_sector_angle(sector_deg, scene::pack_sector_rule(mirror), "pack: --sector");
  if (copies == 1) return pack::Domain<D>::annulus(s.R_in_m, s.R_out_m);
  if constexpr (D == 2)
    return pack::Domain<2>::ring_sector(s.R_in_m, s.R_out_m, sector_deg * deg, mirror);
  else
    return pack::Domain<3>::annulus(s.R_in_m, s.R_out_m,
                                    dem::Symmetry<3>::rotational_sector(sector_deg * deg));
}

template <int D>
pack::Domain<D> make_domain(const SystemLabel& s, const DomainChoice& c) {
  if (c.sector_deg) return sector_domain<D>(s, *c.sector_deg, c.mirror);
  const std::string& domain = c.domain;
  if (domain == "full") return pack::Domain<D>::annulus(s.R_in_m, s.R_out_m);
  if constexpr (D == 3) {
    if (domain == "octant") return pack::Domain<3>::shell_octant(s.R_in_m, s.R_out_m);
    if (domain == "1/48") return pack::Domain<3>::shell_fundamental_48(s.R_in_m, s.R_out_m);
  }
  fail("pack: --domain '{}' must be full{} for a {} system", domain, D == 3 ? ", octant or 1/48" : "",
       D == 2 ? "cylindrical (C)" : "spherical (S)");
}

template <int D>
int run_pack(const SystemLabel& s, const std::string& label, const po::variables_map& values) {
  const auto out = std::filesystem::path(values["out"].as<std::string>());
  const double sigma_um = values["sigma-um"].as<double>();
  const double min_sigma_um = pack::SizeDistribution::paper_min_sigma_m() / units::um;
  require(sigma_um >= min_sigma_um && sigma_um < 1e6,
          "pack: --sigma-um {} must lie in [{}, 1e6) (the sizes' moments resolve 1/1000 of the 400-800 um "
          "window)",
          sigma_um, min_sigma_um);
  const double phi_tolerance = values["phi-tolerance"].as<double>();
  require(phi_tolerance >= 0.0 && phi_tolerance < s.phi0,
          "pack: --phi-tolerance {} must lie in [0, phi0 = {})", phi_tolerance, s.phi0);
  const auto domain = make_domain<D>(s, domain_choice(values));
  // sigma_um / 1e6, the double nearest the decimal value (50 um -> 5e-5 m exactly), as run's scene
  // options hold it: so that `run --packing` of this packing is the run that packs itself.
  const auto sizes = pack::SizeDistribution::paper(sigma_um / 1e6);
  const auto seed = values["seed"].as<std::uint64_t>();
  auto options =
      values.count("careful") ? pack::PackingOptions::careful(s.phi0, seed) : pack::PackingOptions{};
  options.phi_target = s.phi0;
  options.seed = seed;
  options.threads = values["threads"].as<int>();
  require(options.threads >= 0 && options.threads <= 1024, "pack: --threads {} must lie in [0, 1024]",
          options.threads);
  options.phi_tolerance = phi_tolerance;
  options.wall_allowance = pack::mirror_wall_allowance(domain, s.phi0, sizes.mean());
  const auto route = values["packing-route"].as<std::string>();
  require(route == "overlap-free" || route == "overlap",
          "pack: --packing-route '{}' must be overlap-free or overlap", route);
  options.route = route == "overlap" ? pack::PackingRoute::overlap : pack::PackingRoute::overlap_free;
  options.max_residual_overlap = values["packing-max-overlap"].as<double>();
  require(options.max_residual_overlap > 0.0 && options.max_residual_overlap <= 0.2,
          "pack: --packing-max-overlap {} d_mean must lie in (0, 0.2]", options.max_residual_overlap);
  const io::FolderLock lock(out);  // one writer per folder

  const bool tty = isatty(fileno(stderr)) != 0;
  options.progress = driver::packing_progress("pack", label, tty, "nothing written");
  WallTimer timer;
  driver::install_stop_handlers();
  const auto packing = pack::pack_radius_expansion<D>(domain, sizes, options);
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) std::signal(signal, SIG_DFL);
  if (const int signal = driver::stop_signal)  // came as the packing finished: stop all the same
    throw Interrupted(signal, fmt::format("pack: interrupted by {} as the packing finished; nothing written",
                                          driver::signal_name(signal)));
  if (tty) fmt::print(stderr, "\r\033[K");
  const double wall_s = timer.seconds();

  // The contacts the packing leaves, with the scene's default contact law (Y = 78 GPa).
  const auto stats =
      pack::overlap_statistics<D>(domain, packing.position, packing.radius, dem::LinearContactParams{});
  const std::string command = fmt::format(
      "blastgran pack --system {} --seed {}{}", label, options.seed,
      route == "overlap"
          ? fmt::format(" --packing-route overlap --packing-max-overlap {}", options.max_residual_overlap)
          : std::string());
  std::vector<std::string> comments{command, domain.describe(), sizes.describe()};
  if (route == "overlap")
    comments.push_back(fmt::format(
        "route overlap: {} contacts, mean overlap {:.5f} d, max {:.5f} d, phi union {:.5f}, Love-Weber "
        "pressure "
        "{:.4g} Pa (Y = 78 GPa)",
        stats.contacts, stats.mean_overlap_d, stats.max_overlap_d, stats.phi_union, stats.mean_pressure_Pa));
  pack::write_packing_csv<D>(out / "packing.csv", packing, comments);
  pack::write_packing_vtp<D>(out / "packing.vtp", packing);

  io::Json summary = io::Json::object();
  summary["system"] = label;
  summary["domain"] = domain.describe();
  summary["copies_in_full_body"] = domain.copies();
  summary["seed"] = options.seed;
  summary["threads"] = options.threads;
  summary["preset"] = values.count("careful") ? "careful" : "fast";
  summary["size_distribution"] = sizes.describe();
  summary["phi0_target"] = s.phi0;
  summary["phi0_achieved"] = packing.phi_achieved;
  summary["phi_tolerance"] = phi_tolerance;
  summary["mirror_wall_allowance"] = options.wall_allowance;  // accepted once every remedy is spent
  summary["particles"] = packing.size();
  summary["particles_full_body"] = double(packing.size()) * domain.copies();
  summary["d_mean_m"] = packing.d_mean_m;
  summary["d_std_m"] = packing.d_std_m;
  summary["d_mean_target_m"] = sizes.mean();
  summary["max_overlap_m"] = packing.max_overlap_m;
  summary["relaxation_steps"] = packing.iterations;
  summary["packing_route"] = route;
  summary["max_overlap_bound_d"] = options.max_residual_overlap;
  summary["contacts"] = stats.contacts;
  summary["contacts_per_grain"] = stats.contacts_per_grain;
  summary["mean_overlap_d"] = stats.mean_overlap_d;
  summary["max_overlap_d"] = stats.max_overlap_d;
  summary["phi_union"] = stats.phi_union;
  summary["mean_contact_pressure_Pa"] = stats.mean_pressure_Pa;
  summary["max_grain_pressure_Pa"] = stats.max_grain_pressure_Pa;
  summary["wall_s"] = wall_s;
  io::write_json_file(out / "summary.json", summary);
  fmt::print(
      "{}: {} grains, phi0 = {:.4f} (target {}), d_mean = {:.2f} um, max overlap {:.2e} m, {:.2f} s -> {}\n",
      label, packing.size(), packing.phi_achieved, s.phi0, packing.d_mean_m / units::um,
      packing.max_overlap_m, wall_s, out.string());
  return 0;
}

int pack_command(const std::vector<std::string>& args) {
  po::options_description options("pack options");
  options.add_options()("system", po::value<std::string>()->required(),
                        "system label C|S-Rin_mm-Rout_mm-phi0")(
      "sector", po::value<double>(),
      "pack a rotationally periodic sector of 360/n deg, n in [1, 64] (360 the whole body; 3D: about z)")(
      "mirror", "with --sector (2D): bound the sector by mirror lines instead (180/n deg, n in [1, 64])")(
      "domain", po::value<std::string>()->default_value("full"), "full | octant | 1/48 (shells)")(
      "seed", po::value<std::uint64_t>()->default_value(1), "random seed (same seed, same packing)")(
      "threads", po::value<int>()->default_value(0),
      "OpenMP threads of the relaxation from 20,000 grains on (0: all cores); they never change the packing")(
      "sigma-um", po::value<double>()->default_value(50.0, "50.0"),
      "std. deviation of the Gaussian sizes [um]")(
      "phi-tolerance", po::value<double>()->default_value(0.005, "0.005"), "accepted shortfall of phi0")(
      "careful", "quasi-static expansion: about 4x slower, phi0 about 0.002 closer near close packing")(
      "packing-route", po::value<std::string>()->default_value("overlap-free"),
      "overlap-free | overlap: past jamming keep the residual pair overlaps (phi0 above random close "
      "packing)")("packing-max-overlap", po::value<double>()->default_value(0.05, "0.05"),
                  "route overlap: largest pair overlap accepted [d_mean]")(
      "out", po::value<std::string>()->required(), "output folder");
  po::variables_map values;
  if (!cli::parse_options("pack", "--system LABEL [--sector DEG | --domain D] --seed S --out DIR", options,
                          args, values))
    return 0;
  const auto label = values["system"].as<std::string>();
  const auto system = model::parse_label(label);
  try {
    return system.dimension == 2 ? run_pack<2>(system, label, values) : run_pack<3>(system, label, values);
  } catch (const Interrupted& stop) {
    fmt::print(stderr, "{}\n", stop.what());
    return stop.exit_code();
  }
}

}  // namespace

static const bool registered = blastgran::cli::register_command(
    {"pack", "fill a ring/shell (or a sector of it) by radius expansion", pack_command});
