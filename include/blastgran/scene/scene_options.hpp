#pragma once
// SceneOptions: everything that defines a buried-blast scene (scene/buried_blast.hpp), and its
// one description (scene_option_table(), scene/option_table.hpp) from which the driver's
// command line, the TOML scene file, the summary's echo of the inputs and the checkpoint's
// options section are made.
//
// Geometry: a system label ("C-12-50-0.84", model/label.hpp) is a shorthand for the paper's
// systems; resolve_geometry() derives the geometry fields from it. With an empty label the
// fields are the geometry. The charge fills the ring's inner radius (no air gap: refused).
// Explosive: JWL products (the FEM) and the numbers of the closed-form models (tau: P_CJ,
// rho_exp, M_exp; V_G,phi: E_G; t_DW: D); TNT by default (fem/jwl.hpp, model/charge.hpp).
#include <blastgran/core/error.hpp>
#include <blastgran/core/units.hpp>
#include <blastgran/dem/contact/params.hpp>
#include <blastgran/fem/jwl.hpp>
#include <blastgran/model/charge.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/pack/size_distribution.hpp>
#include <blastgran/scene/option_table.hpp>
#include <blastgran/scene/sector.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace blastgran::scene {

struct SceneOptions {
  std::string label = "C-12-50-0.84";  // system label; "" = the geometry fields below
  // Geometry (derived from the label when there is one: resolve_geometry()).
  int dimension = 2;                        // 2: ring of discs, 3: shell of spheres
  double charge_radius_m = 12 * units::mm;  // R_c: must equal inner_radius_m (no air gap)
  double inner_radius_m = 12 * units::mm;   // R_in,0 of the ring / shell
  double outer_radius_m = 50 * units::mm;   // R_out,0
  double phi0 = 0.84;                       // initial solid volume fraction
  std::uint64_t seed = 1;
  double sector_deg = 90.0;       // 2D: mirror-bounded wedge of the ring, 180/n deg (360 = full)
  std::string domain = "octant";  // 3D: octant or 1/48 (0 <= z <= y <= x; mirror planes) or full
  double grain_density = 2700.0;  // kg/m^3 (paper)
  double youngs_modulus = 78e9;   // Pa (paper, section 2)
  double shear_modulus = 32.5e9;  // Pa
  double damping_ratio = 0.2;     // xi (paper, section 4)
  double friction = 0.7;          // mu
  // k_n and k_t from Y and G (dem/contact/params.hpp): "Yd" (k_n = Y d for equal spheres, Y per
  // unit depth for discs) or "YR" (half: Yade's Y R). The paper does not say which (section 2).
  std::string stiffness_convention = "Yd";
  // The normal spring (dem/contact/normal_elastic.hpp): "hooke" (the paper's linear spring) or
  // "hertz" (F ∝ delta^(3/2), equal to the linear one at hertz_match_overlap R*): a sensitivity
  // level for the TEW_t's speed (docs/results/tew_t), not the paper's law.
  std::string normal_law = "hooke";
  double hertz_match_overlap = 0.01;  // delta_ref / R*
  // Grain sizes: the paper's truncated Gaussian by default (pack/size_distribution.hpp).
  std::string psd_kind = "gaussian";      // gaussian | uniform | table
  double psd_mean_m = 550.0 * units::um;  // truncated mean (gaussian)
  double psd_sigma_m = 50e-6;             // width of the truncated Gaussian (reference README)
  double psd_min_m = pack::SizeDistribution::paper_d_min_m;  // gaussian, uniform
  double psd_max_m = pack::SizeDistribution::paper_d_max_m;
  std::vector<double> psd_table_d_m;       // table: diameters [m] ...
  std::vector<double> psd_table_fraction;  // ... and their number fractions
  // The charge mesh (fem/mesh_generators.hpp). The paper wants the facets in contact with grains
  // 3-10 grain diameters long (section 2); the detonation wants thin radial layers: a coarse
  // mesh delays the breakout by about half its burn ramp (1.5 zones / D), which at 5 cells per
  // 12 mm left the ring 16 % slow at 3 tau in C-12-24-0.8 and 24 % in S-12-24 (examples/
  // charge_resolution). The defaults (0: auto) give both for any charge radius and domain:
  // N = round(R / d_mean) radial layers, and a tangential count that makes the facets about
  // 4 d_mean (auto_charge_facet_diameters), through the core block size a/R on kite wedges and
  // balls, through the arc width on polar wedges (< 45 deg; at least 2 cells across the wedge).
  int charge_cells = 0;                // FEM cells per charge radius N (0: round(R / d_mean))
  double charge_inner_fraction = 0.0;  // core block size a/R, sets the facets (0: facets ~4 d_mean)
  double charge_grading = 1.0;         // outermost / innermost radial layer outside the core block
  // The charge model: "mesh", the 2D/3D Lagrangian elements above (fem/solver.hpp), or "radial",
  // the 1D charge of fem/radial_charge.hpp (charge_cells zones, 0: radial_charge_default_zones),
  // coupled to the grains through its smooth outer circle / sphere (couple/radial_penalty.hpp):
  // exact for a centrally detonated charge as long as the grains load it symmetrically.
  std::string charge_model = "mesh";
  // Explosive: LLNL TNT (fem::JwlParameters::llnl_tnt, model::tnt).
  double explosive_density = 1630.0;        // rho_exp [kg/m^3]
  double jwl_A = 371.2e9, jwl_B = 3.231e9;  // [Pa]
  double jwl_R1 = 4.15, jwl_R2 = 0.95, jwl_omega = 0.30;
  double jwl_E0 = 7.0e9;                // detonation energy per unit initial volume [J/m^3]
  double detonation_velocity = 6930.0;  // D_CJ [m/s] (t_DW; checked against the JWL's)
  double cj_pressure = 21.0e9;          // P_CJ [Pa] (tau, Eq. 5)
  double mach_number = 3.22;            // M_exp of Eq. 5
  double gurney_energy = 2.8e6;         // E_G [J/kg] (V_G,phi, Eq. 2)
  double dt_fraction = 0.02;            // DEM step as a fraction of the shortest contact time
  // Run length in units of tau (Eq. 5); 0: automatic, from the system's wave timing
  // (model/run_length.hpp: breakout, BW at the outer surface, RW back at the inner one), set by
  // resolve_run_length() (scene/buried_blast.hpp), which also sets t_end_auto. A fixed 5 tau
  // ended thin rings before their grains moved (C-12-15-0.8: the detonation reaches them at 6.7 tau).
  double t_end_tau = 0.0;
  bool t_end_auto = false;  // t_end_tau was chosen by resolve_run_length (reported in summary.json)
  // Accepted shortfall of the packing's fraction below phi0 (pack::PackingOptions::phi_tolerance).
  double phi_tolerance = 0.005;
  // How the packer ends (pack::PackingRoute): "overlap-free" (default) or "overlap", which keeps
  // the residual pair overlaps past jamming, up to packing_max_overlap d_mean (issue 15: the
  // shells at 0.68; their overlaps store GPa of contact pressure, docs/results/spherical_068).
  std::string packing_route = "overlap-free";
  double packing_max_overlap = 0.05;
  // k_n,p-e as a multiple of the grain-wall stiffness. At 1, grains of loose packings (phi0 0.40
  // and 0.52: C-12-50-0.4, C-12-50-0.52, C-48-150-0.52) struck by the breakout went through the
  // facets within 0.7-0.8 tau; at 2 they hold, and the default scene moves by 0.3 % (V_mean at
  // 5 tau) and 0.06 % (V_BW). The facet contact stays resolved: 1/sqrt(2) of the grain-grain
  // contact time is still about 35 steps at dt_fraction 0.02.
  double penalty_factor = 2.0;
  double skin_m = 1e-4;  // neighbour skin [m]
  // The blast loads the inner layers to overlaps of tens of percent of the radius with the
  // paper's linear law (P_CJ d / k_n = 0.15 mm for 550 um discs); stop only where a centre would
  // reach its neighbour's surface.
  double max_overlap_fraction = 1.0;
  // Stop when |E(t) - E(0)| / E_chemical exceeds this (energy growing without a source: an
  // unstable step). Normal runs stay near 1e-3 (C-12-50-0.84 wedge to 5 tau: 2e-3), so 0.05 is
  // far above round-off and discretisation and far below a blow-up.
  double max_energy_error = 0.05;
  int threads = 0;  // OpenMP threads (0: the DEM's default); not physics: results on 1 thread are reference

  /// The label's geometry into the geometry fields (nothing without a label).
  void resolve_geometry() {
    if (label.empty()) return;
    const auto g = model::parse_label(label);
    dimension = g.dimension;
    charge_radius_m = inner_radius_m = g.R_in_m;
    outer_radius_m = g.R_out_m;
    phi0 = g.phi0;
  }

  /// The geometry as a SystemLabel: the label's when there is one (it wins over the fields),
  /// else the fields (checked).
  model::SystemLabel geometry() const {
    if (!label.empty()) return model::parse_label(label);
    check_geometry();
    return {dimension, inner_radius_m, outer_radius_m, phi0};
  }

  /// The label, or for a geometry without one its canonical label (radii to 6 digits).
  std::string system_name() const { return label.empty() ? format_label(geometry()) : label; }

  /// The grain size distribution (a truncated Gaussian of truncated mean psd_mean_m by default).
  pack::SizeDistribution size_distribution() const {
    check_sizes();
    if (psd_kind == "uniform") return pack::SizeDistribution::uniform(psd_min_m, psd_max_m);
    if (psd_kind == "table") return pack::SizeDistribution::table(psd_table_d_m, psd_table_fraction);
    return pack::SizeDistribution::truncated_gaussian_with_mean(psd_mean_m, psd_sigma_m, psd_min_m,
                                                                psd_max_m);
  }

  /// The grains' contact law (linear spring-dashpot with Coulomb friction) from Y, G, xi, mu and
  /// the stiffness convention.
  dem::LinearContactParams contact_params() const {
    dem::LinearContactParams p;
    p.youngs_modulus = youngs_modulus;
    p.shear_modulus = shear_modulus;
    p.damping_ratio = damping_ratio;
    p.friction = friction;
    p.modulus_convention = stiffness_convention == "YR" ? dem::LinearContactParams::ModulusConvention::YR
                                                        : dem::LinearContactParams::ModulusConvention::Yd;
    p.normal_law = normal_law == "hertz" ? dem::LinearContactParams::NormalLaw::hertz
                                         : dem::LinearContactParams::NormalLaw::hooke;
    p.hertz_match_overlap = hertz_match_overlap;
    return p;
  }

  /// The explosive's numbers for the closed-form models (tau, M/C, V_G,phi, t_DW).
  model::ChargeParameters charge_parameters() const {
    return {explosive_density, cj_pressure, mach_number, gurney_energy, detonation_velocity};
  }

  /// The explosive's JWL products for the FEM.
  fem::JwlParameters jwl() const {
    const bool tnt = *this == tnt_explosive(*this);
    return {tnt ? fem::JwlParameters::llnl_tnt().name : std::string("JWL (scene options)"),
            explosive_density,
            jwl_A,
            jwl_B,
            jwl_R1,
            jwl_R2,
            jwl_omega,
            jwl_E0,
            detonation_velocity,
            cj_pressure};
  }

  /// Checks every field for finiteness and a physical range; the message names the option, the
  /// value and the limit. The sector angle is checked as the 2D scene takes it (360 or a mirror
  /// wedge 180/n, scene_sector_rule) and the domain as the 3D scene does, whatever the dimension
  /// (the defaults are valid for both; check_domain_options refuses one given for the wrong one).
  void validate() const {
    if (label.empty())
      check_geometry();
    else
      model::parse_label(label);  // the label wins over the geometry fields (resolve_geometry() copies it)
    check_sector_angle(sector_deg, scene_sector_rule);
    require(domain == "octant" || domain == "1/48" || domain == "full",
            "3D domain '{}' must be octant, 1/48 or full", domain);
    check_materials();
    check_sizes();
    check_charge_mesh();
    check_explosive();
    require(dt_fraction > 0.0 && dt_fraction <= 0.2,
            "dt fraction {} of the contact time must lie in (0, 0.2]", dt_fraction);
    require(t_end_tau >= 0.0 && t_end_tau <= 100.0, "t_end = {} tau must be 0 (auto) or lie in (0, 100]",
            t_end_tau);
    require(phi_tolerance >= 0.0 && phi_tolerance <= 0.1, "phi tolerance {} must lie in [0, 0.1]",
            phi_tolerance);
    require(packing_route == "overlap-free" || packing_route == "overlap",
            "packing route '{}' must be overlap-free or overlap", packing_route);
    require(packing_max_overlap > 0.0 && packing_max_overlap <= 0.2,
            "packing overlap bound {} d_mean must lie in (0, 0.2]", packing_max_overlap);
    require(penalty_factor > 0.0 && penalty_factor <= 100.0,
            "penalty factor {} must be positive and at most 100", penalty_factor);
    require(skin_m > 0.0 && skin_m <= 1e-2, "skin {} m must be positive and at most 0.01 m", skin_m);
    require(max_overlap_fraction > 0.0 && max_overlap_fraction <= 1.0,
            "overlap limit {} of the smaller radius must lie in (0, 1]", max_overlap_fraction);
    require(max_energy_error > 0.0 && max_energy_error <= 1e3,
            "energy balance limit {} must be positive and at most 1000", max_energy_error);
    require(threads >= 0 && threads <= 1024, "threads = {} must lie in [0, 1024]", threads);
  }

  bool operator==(const SceneOptions&) const = default;

 private:
  /// `o` with the explosive fields of the defaults (TNT): equal to `o` iff `o` is TNT.
  static SceneOptions tnt_explosive(SceneOptions o) {
    const SceneOptions d;
    o.explosive_density = d.explosive_density, o.jwl_A = d.jwl_A, o.jwl_B = d.jwl_B, o.jwl_R1 = d.jwl_R1;
    o.jwl_R2 = d.jwl_R2, o.jwl_omega = d.jwl_omega, o.jwl_E0 = d.jwl_E0;
    o.detonation_velocity = d.detonation_velocity, o.cj_pressure = d.cj_pressure;
    o.mach_number = d.mach_number, o.gurney_energy = d.gurney_energy;
    return o;
  }

  void check_geometry() const {
    require(dimension == 2 || dimension == 3,
            "dimension {} must be 2 (ring of discs) or 3 (shell of spheres)", dimension);
    require(inner_radius_m > 0.0 && inner_radius_m <= 10.0, "inner radius {} mm must lie in (0, 1e4] mm",
            inner_radius_m / units::mm);
    require(outer_radius_m > inner_radius_m && outer_radius_m <= 10.0,
            "outer radius {} mm must exceed the inner radius {} mm and be at most 1e4 mm",
            outer_radius_m / units::mm, inner_radius_m / units::mm);
    require(phi0 > 0.0 && phi0 < 1.0, "volume fraction phi0 = {} must lie in (0, 1)", phi0);
    require(charge_radius_m == inner_radius_m,
            "charge radius {} mm differs from the inner radius {} mm: an air gap between the charge and "
            "the grains is not supported (the grains rest on the charge); make them equal",
            charge_radius_m / units::mm, inner_radius_m / units::mm);
  }

  /// Grain material and contact law: finite, in ranges that real grains span with room to spare.
  void check_materials() const {
    require(grain_density > 0.0 && grain_density <= 1e5,
            "grain density {} kg/m^3 must be positive and at most 1e5 (range (0, 1e5])", grain_density);
    require(youngs_modulus > 0.0 && youngs_modulus <= 1e13,
            "Young's modulus {} Pa must be positive and at most 1e13 Pa (range (0, 1e13])", youngs_modulus);
    require(shear_modulus >= 0.0 && shear_modulus <= 1e13, "shear modulus {} Pa must lie in [0, 1e13] Pa",
            shear_modulus);
    require(damping_ratio >= 0.0 && damping_ratio < 1.0, "damping ratio xi = {} must lie in [0, 1)",
            damping_ratio);
    require(stiffness_convention == "Yd" || stiffness_convention == "YR",
            "stiffness convention '{}' must be Yd or YR", io::printable(stiffness_convention));
    require(normal_law == "hooke" || normal_law == "hertz", "normal law '{}' must be hooke or hertz",
            io::printable(normal_law));
    require(hertz_match_overlap > 0.0 && hertz_match_overlap <= 1.0,
            "Hertz match overlap {} R* must lie in (0, 1]", hertz_match_overlap);
    require(friction >= 0.0 && friction <= 100.0, "friction mu = {} must be >= 0 and finite (range [0, 100])",
            friction);
  }

  void check_sizes() const {
    require(psd_kind == "gaussian" || psd_kind == "uniform" || psd_kind == "table",
            "size distribution '{}' must be gaussian, uniform or table", io::printable(psd_kind));
    const auto diameter = [](double d, const char* what) {
      require(d > 0.0 && d <= 0.1, "grain diameter {} {} m must lie in (0, 0.1] m", what, d);
    };
    if (psd_kind == "table") {
      require(!psd_table_d_m.empty() && psd_table_d_m.size() <= 10000,
              "size table of {} diameters must hold 1 to 10000", psd_table_d_m.size());
      for (double d : psd_table_d_m) diameter(d, "(table)");
      require(psd_table_fraction.size() == psd_table_d_m.size(),
              "size table: {} number fractions for {} diameters", psd_table_fraction.size(),
              psd_table_d_m.size());
      double total = 0.0;
      for (double f : psd_table_fraction) {
        require(f >= 0.0 && f <= 1e6, "size table number fraction {} must lie in [0, 1e6]", f);
        total += f;
      }
      require(total > 0.0, "size table number fractions sum to {}: give at least one positive", total);
      return;
    }
    diameter(psd_min_m, "d_min");
    diameter(psd_max_m, "d_max");
    require(psd_max_m > psd_min_m, "grain diameter d_max {} m must exceed d_min {} m", psd_max_m, psd_min_m);
    if (psd_kind != "gaussian") return;
    const double min_sigma_m = pack::SizeDistribution::min_sigma_of_window * (psd_max_m - psd_min_m);
    require(psd_sigma_m >= min_sigma_m && psd_sigma_m < 1.0, "grain size sigma {} m must lie in [{}, 1) m",
            psd_sigma_m, min_sigma_m);
    require(psd_mean_m > psd_min_m && psd_mean_m < psd_max_m,
            "grain mean diameter {} m must lie in ({}, {}) m", psd_mean_m, psd_min_m, psd_max_m);
  }

  void check_charge_mesh() const {
    require(charge_cells == 0 || (charge_cells >= 2 && charge_cells <= 2000),
            "charge cells per radius {} must be 0 (auto) or lie in [2, 2000]", charge_cells);
    require(charge_inner_fraction == 0.0 || (charge_inner_fraction >= 0.05 && charge_inner_fraction <= 0.8),
            "charge inner fraction {} must be 0 (auto) or lie in [0.05, 0.8]", charge_inner_fraction);
    require(charge_grading >= 0.1 && charge_grading <= 10.0, "charge grading {} must lie in [0.1, 10]",
            charge_grading);
    require(charge_model == "mesh" || charge_model == "radial", "--charge-model '{}' must be mesh or radial",
            charge_model);
    if (charge_model != "radial") return;
    require(charge_cells == 0 || charge_cells >= 4,
            "charge cells per radius {} must be 0 (auto: 200 zones) or at least 4 for --charge-model radial",
            charge_cells);
    require(charge_inner_fraction == 0.0 && charge_grading == 1.0,
            "--charge-inner-fraction {} and --charge-grading {} shape the charge mesh and do not apply to "
            "--charge-model radial: leave them 0 and 1",
            charge_inner_fraction, charge_grading);
  }

  /// JWL constants in physical ranges, and the detonation velocity within 2 % of the JWL's own
  /// CJ point (LLNL TNT: 0.009 %; a mismatch means one of them is not the explosive meant).
  void check_explosive() const {
    require(explosive_density > 0.0 && explosive_density <= 1e5,
            "explosive density {} kg/m^3 must lie in (0, 1e5]", explosive_density);
    require(jwl_A >= 0.0 && jwl_A <= 1e13, "JWL A = {} Pa must lie in [0, 1e13]", jwl_A);
    require(jwl_B >= 0.0 && jwl_B <= 1e13, "JWL B = {} Pa must lie in [0, 1e13]", jwl_B);
    require(jwl_R1 > 0.0 && jwl_R1 <= 100.0, "JWL R1 = {} must lie in (0, 100]", jwl_R1);
    require(jwl_R2 > 0.0 && jwl_R2 <= 100.0, "JWL R2 = {} must lie in (0, 100]", jwl_R2);
    require(jwl_omega > 0.0 && jwl_omega < 1.0, "JWL omega = {} must lie in (0, 1)", jwl_omega);
    require(jwl_E0 > 0.0 && jwl_E0 <= 1e12, "JWL energy E0 = {} J/m^3 must lie in (0, 1e12]", jwl_E0);
    require(detonation_velocity > 0.0 && detonation_velocity <= 2e4,
            "detonation velocity {} m/s must lie in (0, 2e4]", detonation_velocity);
    require(cj_pressure > 0.0 && cj_pressure <= 1e12, "CJ pressure {} Pa must lie in (0, 1e12]", cj_pressure);
    require(mach_number > 0.0 && mach_number <= 100.0, "Mach number M_exp = {} must lie in (0, 100]",
            mach_number);
    require(gurney_energy > 0.0 && gurney_energy <= 1e8, "Gurney energy {} J/kg must lie in (0, 1e8]",
            gurney_energy);
    if (*this == tnt_explosive(*this)) return;  // the reference set (tests/test_fem_jwl.cpp)
    const double D_jwl = fem::Jwl(jwl()).cj_state().D_m_s;
    require(std::abs(detonation_velocity - D_jwl) <= 0.02 * D_jwl,
            "detonation velocity {} m/s differs from the JWL's CJ velocity {:.6g} m/s by more than 2 %",
            detonation_velocity, D_jwl);
  }
};

/// The one description of SceneOptions: scene-file section and key, unit, range, help, and the
/// command-line name where `blastgran run` has one (today's names and help texts).
// Designated initializers leave the fields a row does not name at their defaults, on purpose.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
inline const OptionTable<SceneOptions>& scene_option_table() {
  using O = SceneOptions;
  static const OptionTable<O> table = {
      {.section = "geometry",
       .key = "system",
       .member = &O::label,
       .choices = {},
       .help = "system label, e.g. C-12-50-0.84 (a shorthand for the geometry keys below; \"\": use them)",
       .cli = "system",
       .json = {}},
      {.section = "geometry",
       .key = "dimension",
       .member = &O::dimension,
       .range = closed(2, 3),
       .help = "2: ring of discs (cylindrical charge), 3: shell of spheres"},
      {.section = "geometry",
       .key = "charge_radius_mm",
       .member = &O::charge_radius_m,
       .scale = units::mm,
       .unit = "mm",
       .range = open_closed(0, 1e4),
       .help = "charge radius (equal to inner_radius_mm: no air gap)"},
      {.section = "geometry",
       .key = "inner_radius_mm",
       .member = &O::inner_radius_m,
       .scale = units::mm,
       .unit = "mm",
       .range = open_closed(0, 1e4),
       .help = "inner radius R_in,0 of the ring / shell"},
      {.section = "geometry",
       .key = "outer_radius_mm",
       .member = &O::outer_radius_m,
       .scale = units::mm,
       .unit = "mm",
       .range = open_closed(0, 1e4),
       .help = "outer radius R_out,0 (above the inner radius)"},
      {.section = "geometry",
       .key = "phi0",
       .member = &O::phi0,
       .range = open(0, 1),
       .help = "initial solid volume fraction of the grains"},
      {.section = "geometry",
       .key = "sector_deg",
       .member = &O::sector_deg,
       .unit = "deg",
       .range = open_closed(0, 360),
       .help =
           "2D (C systems only): sector angle [deg]: 360 (full ring) or a mirror wedge 180/n, n = 2..64 (90, "
           "60, 45, 36, 30, 22.5, ..., 2.8125; below 45 the charge mesh is polar and "
           "--charge-inner-fraction does not apply)",
       .cli = "sector"},
      {.section = "geometry",
       .key = "domain",
       .member = &O::domain,
       .choices = {"octant", "1/48", "full"},
       .help = "3D (S systems only): octant | 1/48 | full",
       .cli = "domain"},
      {.section = "grains",
       .key = "youngs_modulus_Pa",
       .member = &O::youngs_modulus,
       .unit = "Pa",
       .range = open_closed(0, 1e13),
       .help = "grain Y [Pa]",
       .cli = "youngs-modulus",
       .json = "youngs_modulus_Pa"},
      {.section = "grains",
       .key = "shear_modulus_Pa",
       .member = &O::shear_modulus,
       .unit = "Pa",
       .range = closed(0, 1e13),
       .help = "grain G [Pa]",
       .cli = "shear-modulus",
       .json = "shear_modulus_Pa"},
      {.section = "grains",
       .key = "density_kg_m3",
       .member = &O::grain_density,
       .unit = "kg/m^3",
       .range = open_closed(0, 1e5),
       .help = "grain density [kg/m^3]",
       .cli = "density",
       .json = "grain_density_kg_m3"},
      {.section = "grains",
       .key = "friction",
       .member = &O::friction,
       .range = closed(0, 100),
       .help = "friction coefficient",
       .cli = "mu",
       .json = "friction"},
      {.section = "grains",
       .key = "damping_ratio",
       .member = &O::damping_ratio,
       .range = closed_open(0, 1),
       .help = "damping ratio of the grain contacts",
       .cli = "xi",
       .json = "damping_ratio"},
      {.section = "grains",
       .key = "stiffness_convention",
       .member = &O::stiffness_convention,
       .choices = {"Yd", "YR"},
       .help = "k_n, k_t from Y, G: Yd (4 Y r_i r_j / (r_i + r_j) = Y d for spheres, Y per unit depth for "
               "discs) or YR (half of that: Yade's Y R)",
       .cli = "stiffness-convention"},
      {.section = "grains",
       .key = "normal_law",
       .member = &O::normal_law,
       .choices = {"hooke", "hertz"},
       .help =
           "normal spring: hooke (the paper's linear k_n delta) or hertz (k_n delta sqrt(delta / delta_ref), "
           "delta_ref = hertz_match_overlap R*; a sensitivity level)",
       .cli = "normal-law"},
      {.section = "grains",
       .key = "hertz_match_overlap",
       .member = &O::hertz_match_overlap,
       .range = open_closed(0, 1),
       .help = "overlap [R* = r_i r_j / (r_i + r_j)] where the hertz spring equals the linear k_n",
       .cli = "hertz-match-overlap"},
      {.section = "grains",
       .key = "size_distribution",
       .member = &O::psd_kind,
       .choices = {"gaussian", "uniform", "table"},
       .help =
           "grain diameters: truncated Gaussian (d_mean, d_sigma, d_min, d_max), uniform on [d_min, d_max], "
           "or a table (table_diameters_um, table_fractions)"},
      {.section = "grains",
       .key = "d_mean_um",
       .member = &O::psd_mean_m,
       .scale = units::um,
       .unit = "um",
       .range = open_closed(0, 1e5),
       .help = "gaussian: truncated mean diameter (inside (d_min, d_max))"},
      {.section = "grains",
       .key = "d_sigma_um",
       .member = &O::psd_sigma_m,
       .divisor = 1e6,
       .unit = "um",
       .range = closed_open(0, 1e6),
       .help = "gaussian: width sigma (at least (d_max - d_min) / 1000)"},
      {.section = "grains",
       .key = "d_min_um",
       .member = &O::psd_min_m,
       .scale = units::um,
       .unit = "um",
       .range = open_closed(0, 1e5),
       .help = "gaussian, uniform: smallest diameter"},
      {.section = "grains",
       .key = "d_max_um",
       .member = &O::psd_max_m,
       .scale = units::um,
       .unit = "um",
       .range = open_closed(0, 1e5),
       .help = "gaussian, uniform: largest diameter"},
      {.section = "grains",
       .key = "table_diameters_um",
       .member = &O::psd_table_d_m,
       .scale = units::um,
       .unit = "um",
       .range = open_closed(0, 1e5),
       .help = "table: diameters"},
      {.section = "grains",
       .key = "table_fractions",
       .member = &O::psd_table_fraction,
       .range = closed(0, 1e6),
       .help = "table: number fraction of each diameter (normalised)"},
      {.section = "charge",
       .key = "cells_per_radius",
       .member = &O::charge_cells,
       .range = {2, 2000, false, false, true},
       .help = "charge cells per radius (0: about one grain diameter per layer)",
       .cli = "cells"},
      {.section = "charge",
       .key = "inner_fraction",
       .member = &O::charge_inner_fraction,
       .range = {0.05, 0.8, false, false, true},
       .help = "charge mesh core block a/R: fewer, longer surface facets when smaller (0: facets ~4 grain "
               "diameters)",
       .cli = "charge-inner-fraction"},
      {.section = "charge",
       .key = "grading",
       .member = &O::charge_grading,
       .range = closed(0.1, 10),
       .help = "charge mesh: outermost / innermost radial layer outside the core (1: uniform)",
       .cli = "charge-grading",
       .json = "charge_grading"},
      {.section = "charge",
       .key = "model",
       .member = &O::charge_model,
       .choices = {"mesh", "radial"},
       .help = "charge model: mesh (2D/3D elements) | radial (1D zones, smooth surface; symmetric loading)",
       .cli = "charge-model"},
      {.section = "charge",
       .key = "penalty_factor",
       .member = &O::penalty_factor,
       .range = open_closed(0, 100),
       .help = "charge-grain penalty stiffness / grain-wall stiffness",
       .cli = "penalty-factor"},
      {.section = "explosive",
       .key = "density_kg_m3",
       .member = &O::explosive_density,
       .unit = "kg/m^3",
       .range = open_closed(0, 1e5),
       .help = "explosive density rho_exp (JWL rho0; M/C, tau)"},
      {.section = "explosive",
       .key = "A_Pa",
       .member = &O::jwl_A,
       .unit = "Pa",
       .range = closed(0, 1e13),
       .help = "JWL A"},
      {.section = "explosive",
       .key = "B_Pa",
       .member = &O::jwl_B,
       .unit = "Pa",
       .range = closed(0, 1e13),
       .help = "JWL B"},
      {.section = "explosive",
       .key = "R1",
       .member = &O::jwl_R1,
       .range = open_closed(0, 100),
       .help = "JWL R1"},
      {.section = "explosive",
       .key = "R2",
       .member = &O::jwl_R2,
       .range = open_closed(0, 100),
       .help = "JWL R2"},
      {.section = "explosive",
       .key = "omega",
       .member = &O::jwl_omega,
       .range = open(0, 1),
       .help = "JWL Grueneisen coefficient omega"},
      {.section = "explosive",
       .key = "energy_J_m3",
       .member = &O::jwl_E0,
       .unit = "J/m^3",
       .range = open_closed(0, 1e12),
       .help = "JWL E0: detonation energy per unit initial volume"},
      {.section = "explosive",
       .key = "detonation_velocity_m_s",
       .member = &O::detonation_velocity,
       .unit = "m/s",
       .range = open_closed(0, 2e4),
       .help = "D_CJ (t_DW = R_in / D); within 2 % of the JWL's CJ velocity"},
      {.section = "explosive",
       .key = "cj_pressure_Pa",
       .member = &O::cj_pressure,
       .unit = "Pa",
       .range = open_closed(0, 1e12),
       .help = "P_CJ of Eq. 5 (tau)"},
      {.section = "explosive",
       .key = "mach_number",
       .member = &O::mach_number,
       .range = open_closed(0, 100),
       .help = "M_exp of Eq. 5 (tau)"},
      {.section = "explosive",
       .key = "gurney_energy_J_kg",
       .member = &O::gurney_energy,
       .unit = "J/kg",
       .range = open_closed(0, 1e8),
       .help = "Gurney energy E_G (V_G,phi, Eq. 2)"},
      {.section = "run",
       .key = "t_end_tau",
       .member = &O::t_end_tau,
       .unit = "tau",
       .range = closed(0, 100),
       .help = "run length in units of tau (Eq. 5); 0: automatic, past the BW's arrival at the outer surface "
               "and the RW's return to the inner one (see `blastgran systems`)",
       .cli = "t-end",
       .json = "t_end_over_tau"},
      {.section = "",
       .key = "t_end_auto",
       .member = &O::t_end_auto,
       .help = "t_end_tau was chosen automatically (--t-end 0)",
       .json = "t_end_auto"},
      {.section = "grains",
       .key = "phi_tolerance",
       .member = &O::phi_tolerance,
       .range = closed(0, 0.1),
       .help = "accepted shortfall of the packing's fraction below phi0",
       .cli = "phi-tolerance",
       .json = "phi_tolerance"},
      {.section = "grains",
       .key = "packing_route",
       .member = &O::packing_route,
       .choices = {"overlap-free", "overlap"},
       .help =
           "overlap-free | overlap: past jamming keep the residual pair overlaps (phi0 above random close "
           "packing; they store contact stress)",
       .cli = "packing-route",
       .json = "packing_route"},
      {.section = "grains",
       .key = "packing_max_overlap_d",
       .member = &O::packing_max_overlap,
       .unit = "d_mean",
       .range = open_closed(0, 0.2),
       .help = "packing route overlap: largest pair overlap accepted [d_mean]",
       .cli = "packing-max-overlap",
       .json = "packing_max_overlap_d"},
      {.section = "run",
       .key = "seed",
       .member = &O::seed,
       .range = closed(0, 9223372036854775807.0),
       .help = "packing seed (a realization)",
       .cli = "seed"},
      {.section = "run",
       .key = "dt_fraction",
       .member = &O::dt_fraction,
       .range = open_closed(0, 0.2),
       .help = "DEM step / shortest contact time",
       .cli = "dt-fraction"},
      {.section = "run",
       .key = "skin_m",
       .member = &O::skin_m,
       .unit = "m",
       .range = open_closed(0, 0.01),
       .help = "neighbour-list skin"},
      {.section = "run",
       .key = "max_overlap_fraction",
       .member = &O::max_overlap_fraction,
       .range = open_closed(0, 1),
       .help = "stop at an overlap of this fraction of the smaller radius"},
      {.section = "run",
       .key = "max_energy_error",
       .member = &O::max_energy_error,
       .range = open_closed(0, 1e3),
       .help = "stop when |E(t) - E(0)| / E_chemical exceeds this"},
      {.section = "run",
       .key = "threads",
       .member = &O::threads,
       .range = closed(0, 1024),
       .help = "OpenMP threads (0: default; results on 1 thread are the reference)",
       .cli = "threads"},
  };
  return table;
}

#pragma GCC diagnostic pop

}  // namespace blastgran::scene
