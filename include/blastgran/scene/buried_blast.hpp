#pragma once
// BuriedBlast<D>: the paper's system (section 3, Fig. 3): a TNT charge of radius R_in (FEM,
// JWL products, programmed burn from the centre) inside a ring (2D) or shell (3D) of grains
// packed to phi0 between R_in and R_out, coupled by penalty contact. A system label
// "C-12-50-0.84" fixes the geometry (or SceneOptions' geometry fields, scene/scene_options.hpp);
// every other parameter has the paper's value by default.
//
// Reductions (model no more than the scene needs): in 2D a wedge of the ring of 180/n deg bounded
// by mirror lines with the matching FEM wedge (rollers on its straight edges; polar layout below
// 45 deg); in 3D the octant or the 1/48 fundamental domain 0 <= z <= y <= x with mirror planes for
// the grains and rollers for the charge (dem::Symmetry<3>::fundamental_48, fem::ball_mesh with
// fundamental_48). The penalty contact sees the charge's images under the same transforms.
//
// The charge model (SceneOptions::charge_model): "mesh", the FEM mesh above, or "radial", the 1D
// charge (fem/radial_charge.hpp) coupled through its smooth outer surface (couple/radial_penalty.hpp).
// The 1D charge is the whole charge; on a reduced domain the grains are 1/n of the ring, so the
// reaction they exert is scaled by n (the domain's share of the full circle / sphere, 1/n) before
// it is applied to the 1D surface node, and the charge's energies enter the scene's budget times
// 1/n, as the mesh wedge's would.
//
// Time stepping: one step size for both (the DEM's, t_c/50, far below the FEM's CFL limit). The
// 1D charge's zones are thinner than the mesh's; where its stable step (CFL 0.5) is below the
// DEM's it takes equal substeps under the same grain load instead of slowing the grains down.
// The FEM advances first with the penalty forces of the current time level, then the DEM,
// whose force evaluation at the new level computes the penalty forces for both sides.
//
// Checkpoint / restart: save() writes the options, the packing and the whole dynamic state;
// BuriedBlast(reader) rebuilds the scene from them without packing again and continues bit for
// bit as the saved run would have. check_finite() / check_state() stop a run whose state went bad
// (NaN / Inf in any array, energy growing without a source).
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/couple/penalty_contact.hpp>
#include <blastgran/couple/radial_penalty.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/fem/mesh_generators.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/fem/solver.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/model/label.hpp>
#include <blastgran/model/run_length.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/pack/radius_expansion.hpp>
#include <blastgran/pack/size_distribution.hpp>
#include <blastgran/scene/scene_options.hpp>
#include <blastgran/scene/sector.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

namespace blastgran::scene {

/// Target length of the charge's surface facets in mean grain diameters when the mesh is chosen
/// automatically: inside the paper's converged range 3-10 (section 2), near its fine end.
inline constexpr double auto_charge_facet_diameters = 4.0;
/// The paper's converged range of facet lengths [mean grain diameters] (section 2).
inline constexpr double auto_facet_range_low = 3.0, auto_facet_range_high = 10.0;

/// 2D charge wedges narrower than this [deg] get the polar mesh (fem/mesh_generators.hpp), which
/// has no core block: SceneOptions::charge_inner_fraction does not apply to them.
inline constexpr double polar_wedge_below_deg = 45.0;

inline bool polar_charge_wedge(double sector_deg) {
  return sector_deg < polar_wedge_below_deg;
}

/// Refuses a charge inner fraction (core block size) for a 2D polar wedge (< 45 deg), whose mesh
/// has no core block (its tangential facets follow the grains through the arc width instead).
inline void check_charge_inner_fraction_applies(const SceneOptions& o) {
  require(o.charge_inner_fraction == 0.0 || !polar_charge_wedge(o.sector_deg),
          "charge inner fraction {} is not used by the polar charge mesh of a {} deg wedge (below {} deg the "
          "mesh has no core block): leave it 0 (auto) or use a wedge of at least {} deg",
          o.charge_inner_fraction, o.sector_deg, polar_wedge_below_deg, polar_wedge_below_deg);
}

/// Refuses domain options that do not apply to the system instead of ignoring them: a sector
/// (`sector_given`) for a spherical (S) system, a domain (`domain_given`) for a cylindrical (C)
/// one, and a charge inner fraction on a polar wedge (< 45 deg), whose mesh has no core block.
/// `given` means set by the user (the driver knows; SceneOptions holds defaults for both).
inline void check_domain_options(const SceneOptions& o, const model::SystemLabel& label, bool sector_given,
                                 bool domain_given) {
  if (label.dimension == 3)
    require(!sector_given,
            "--sector {} deg applies to cylindrical (C) systems only; {} is spherical (S): give --domain "
            "octant, 1/48 or full",
            o.sector_deg, o.system_name());
  else
    require(!domain_given,
            "--domain '{}' applies to spherical (S) systems only; {} is cylindrical (C): give --sector (360 "
            "or 180/n deg)",
            o.domain, o.system_name());
  o.validate();
  if (label.dimension == 2) check_charge_inner_fraction_applies(o);
}

/// Zones of the 1D radial charge when charge_cells is 0: 200, the 1D model's own default (its
/// cost is nothing next to the grains'; Taylor-wave L1 error a few per cent, 1.5 % at 400).
inline constexpr int radial_charge_default_zones = 200;

/// Charge cells per radius N of a scene: the option, or for 0 radial layers about one mean grain
/// diameter thick (the nominal mean of the size distribution, so every seed gets the same mesh);
/// for the radial charge model radial_charge_default_zones.
inline int charge_cells_per_radius(const SceneOptions& o, const model::SystemLabel& label) {
  if (o.charge_cells > 0) return o.charge_cells;
  if (o.charge_model == "radial") return radial_charge_default_zones;
  const double d_mean_m = o.size_distribution().mean();
  return std::clamp(static_cast<int>(std::lround(label.R_in_m / d_mean_m)), 5, 2000);
}

/// The automatic run length of a scene (model/run_length.hpp with its charge's radial zones).
inline model::RunLength automatic_run_length(const SceneOptions& o, const model::RunLengthModel& m = {}) {
  const model::SystemLabel label = o.geometry();
  return model::run_length(label.R_in_m, label.R_out_m, label.phi0,
                           label.R_in_m / charge_cells_per_radius(o, label), m);
}

/// Sets t_end_tau = 0 (auto) to the automatic run length and marks it (t_end_auto); a given
/// t_end is kept. Idempotent: a resolved or resumed scene keeps its t_end.
inline SceneOptions resolve_run_length(SceneOptions o) {
  if (o.t_end_tau == 0.0) {
    o.t_end_tau = automatic_run_length(o).t_end_tau;
    o.t_end_auto = true;
  }
  return o;
}

/// One sample of the run's time series (SI; 2D extensive values per metre of depth).
struct Sample {
  double t_s, t_over_tau;
  double mean_ring_velocity_m_s;  // mass-weighted mean radial grain velocity
  double inner_radius_m;          // mean radius of the charge's outer boundary nodes
  double inner_velocity_m_s;      // their mean radial velocity
  double gas_pressure_Pa;         // volume-weighted pressure of the elements on the boundary
  double energy_balance_error;    // |E(t) - E(0)| / E_chemical
  double grain_kinetic_J, products_internal_J, products_kinetic_J, dissipated_J, elastic_J;
  std::size_t charge_contacts;
};

template <int D>
class BuriedBlast {
 public:
  /// Packs the grains and builds the scene. `progress` (optional) is called during the packing
  /// (pack::PackProgress; it may throw to cancel, e.g. blastgran::Interrupted); the packing is
  /// the same bit for bit with or without it.
  explicit BuriedBlast(const SceneOptions& options, pack::PackProgressCallback progress = {})
      : BuriedBlast(resolved(options), make_packing(resolved(options), std::move(progress)), nullptr) {}

  /// Builds the scene around a packing made elsewhere (blastgran pack's CSV, a LAMMPS data file):
  /// InputError unless it fits the geometry (check_packing_fits). Its phi, overlap and size
  /// statistics are recomputed as the packer computes them, so a packing written by `blastgran
  /// pack` and read back gives the same run bit for bit as packing inside the scene.
  BuriedBlast(const SceneOptions& options, pack::Packing<D> packing)
      : BuriedBlast(resolved(options), fitted_packing(resolved(options), std::move(packing)), nullptr) {}

  /// Rebuilds a scene from what save() wrote (options, packing, state) without packing again;
  /// `threads` >= 0 replaces the stored thread count (results on one thread are bitwise the same).
  explicit BuriedBlast(io::BinaryReader& in, int threads = -1) : BuriedBlast(read_options(in, threads), in) {}

  /// The options with the geometry fields taken from the label (SceneOptions::resolve_geometry)
  /// and the run length resolved (resolve_run_length: t_end 0 = automatic).
  static SceneOptions resolved(SceneOptions o) {
    o.resolve_geometry();
    return resolve_run_length(o);
  }

  /// The packing domain of the options: the ring / shell reduced by the scene's symmetry.
  static pack::Domain<D> packing_domain(const SceneOptions& o) {
    const auto g = o.geometry();
    return pack::Domain<D>::annulus(g.R_in_m, g.R_out_m, grain_symmetry(o));
  }

  /// Largest accepted |phi - phi0| of a packing given to the scene (the packer's own shortfall
  /// tolerance is 0.005: more is a packing made for another system).
  static constexpr double packing_phi_tolerance = 0.02;

  /// Refuses a packing that does not fit the options' geometry: a grain outside the ring / shell
  /// (beyond 1 % of its radius: the packer leaves at most 1e-6 d_mean), outside the sector /
  /// domain, across one of its mirror lines / planes by more than the packer's overlap route can
  /// leave, or a fraction more than packing_phi_tolerance from phi0. Names the grain.
  static void check_packing_fits(const SceneOptions& o, const pack::Packing<D>& p,
                                 const std::string& source) {
    o.validate();
    const auto g = o.geometry();
    require(g.dimension == D, "packing '{}' is {}D but system {} is {}D", source, D, o.system_name(),
            g.dimension);
    require(!p.position.empty() && p.radius.size() == p.position.size(), "packing '{}' holds no grains",
            source);
    const auto domain = packing_domain(o);
    // Half the largest self-image overlap the packer may leave: 0.1 d_mean, about 20 % of a radius.
    double diameter_sum_m = 0.0;
    std::size_t sized = 0;
    for (double r : p.radius)
      if (r > 0.0 && std::isfinite(r)) diameter_sum_m += 2.0 * r, ++sized;
    const double allowed_crossing_m =
        0.5 * pack::largest_residual_overlap * diameter_sum_m / double(std::max<std::size_t>(sized, 1));
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = p.radius[i], rho = p.position[i].norm();
      require(r > 0.0 && std::isfinite(r) && p.position[i].allFinite(),
              "packing '{}', grain {}: radius {} m must be positive and the position finite", source, i, r);
      require(
          domain.wall_depth(p.position[i]) >= 0.99 * r,
          "packing '{}', grain {} at radius {:.6g} mm (r = {:.4g} mm) is outside the ring [{}, {}] mm of {}",
          source, i, rho / units::mm, r / units::mm, g.R_in_m / units::mm, g.R_out_m / units::mm,
          o.system_name());
      require(domain.symmetry().depth_inside(p.position[i]) >= -1e-9 * g.R_out_m,
              "packing '{}', grain {} at {} m is outside the {} of the scene", source, i,
              where(p.position[i]),
              D == 2 ? fmt::format("{} deg wedge", o.sector_deg) : o.domain + " domain");
      // A grain across a mirror line overlaps its own image by twice the crossing. The packer's
      // overlap route leaves pair overlaps, self-image ones included, up to its bound
      // (pack::largest_residual_overlap d_mean at most); a packing made for a periodic sector
      // (`pack --sector A` without --mirror) has grains straddling the seam by up to their radius,
      // which the run would meet as an overlap at its first step, blaming the time step.
      const double depth = domain.symmetry().depth_inside(p.position[i]);
      require(
          domain.symmetry().kind() != dem::Symmetry<D>::Kind::mirror || r - depth <= allowed_crossing_m,
          "packing '{}', grain {} at {} m (r = {:.4g} mm) crosses a mirror {} of the {} by {:.4g} mm (the "
          "packer leaves at most {:.4g} mm), so it overlaps its own image; the scene's {} are "
          "mirror-bounded: pack it with {}",
          source, i, where(p.position[i]), r / units::mm, D == 2 ? "line" : "plane",
          D == 2 ? fmt::format("{} deg wedge", o.sector_deg) : o.domain + " domain", (r - depth) / units::mm,
          allowed_crossing_m / units::mm, D == 2 ? "wedges" : "domains",
          D == 2 ? fmt::format("`blastgran pack --sector {} --mirror`", o.sector_deg)
                 : fmt::format("`blastgran pack --domain {}`", o.domain));
    }
    const double phi = pack::packing_fraction<D>(domain, p.radius);
    require(std::abs(phi - g.phi0) <= packing_phi_tolerance,
            "packing '{}' fills {:.4f} of the {}, not phi0 = {} of {} (tolerance {})", source, phi,
            D == 2 ? (o.sector_deg == 360.0 ? std::string("ring") : fmt::format("{} deg wedge", o.sector_deg))
                   : o.domain + " domain",
            g.phi0, o.system_name(), packing_phi_tolerance);
  }

  // The DEM's force hook points at this object: it stays where it was made.
  BuriedBlast(const BuriedBlast&) = delete;
  BuriedBlast& operator=(const BuriedBlast&) = delete;

 private:
  BuriedBlast(const SceneOptions& options, io::BinaryReader& in)
      : BuriedBlast(options, read_packing(in), &in) {}

  /// Builds the scene around a packing; with `state`, loads the dynamic state instead of starting.
  BuriedBlast(const SceneOptions& options, pack::Packing<D>&& packing, io::BinaryReader* state)
      : options_(options),
        label_(options.geometry()),
        numbers_(model::system_numbers(label_, options.grain_density, options.charge_parameters())),
        packing_(std::move(packing)),
        dem_(make_dem(options, packing_)),
        contact_(penalty_stiffness(), options.skin_m) {
    require(label_.dimension == D, "system {} is {}D but this scene is {}D", options.system_name(),
            label_.dimension, D);
    if (options.charge_model == "radial") {
      radial_ = std::make_unique<fem::RadialCharge>(radial_options(options, label_));
      domain_share_ = 1.0 / dem_.symmetry().copies();
      dem_.set_external_forces([this](dem::ParticleSet<D>& grains, double) {
        const auto r = couple::apply_radial_penalty<D>(grains, grains.force, radial_->outer_radius(),
                                                       contact_.stiffness(), dem_.threads());
        // The 1D charge is the whole charge and these grains are its share of the ring / shell:
        // the whole surface feels their push, and its stiffness, divided by that share.
        radial_force_N_ = r.inward_force_N / domain_share_;
        radial_stiffness_N_m_ = r.stiffness_N_m / domain_share_;
        radial_grain_rate_N_s_ = r.grain_rate_N_s / domain_share_;
        radial_->set_outer_force(radial_force_N_);
        last_contact_ = r.grains;
        return r.grains.power_into_grains_W;
      });
    } else {
      fem_ = std::make_unique<fem::Solver<D>>(make_fem(options, label_));
      for (const auto& f : fem_->outer_boundary()) facets_.push_back({f.nodes});
      dem_.set_external_forces([this](dem::ParticleSet<D>& grains, double) {
        const auto r =
            contact_.apply(facets_, fem_->positions(), grains, grains.force, fem_->external_force(),
                           dem_.symmetry().transforms(), {dem_.list_builds(), dem_.skin_m(), dem_.threads()});
        last_contact_ = r;
        return r.power_into_grains_W;
      });
    }
    if (state) {
      load_state(*state);
      return;
    }
    dem_.refresh_forces();
    initial_energy_ = total_energy();
    chemical_energy_ = radial_ ? domain_share_ * radial_->initial_energy() : fem_->initial_energy();
  }

 public:
  const SceneOptions& options() const { return options_; }
  const model::SystemLabel& label() const { return label_; }
  const model::SystemNumbers& numbers() const { return numbers_; }
  const pack::Packing<D>& packing() const { return packing_; }
  const dem::Engine<D>& dem() const { return dem_; }
  /// The charge mesh (charge_model mesh); InputError naming the option for the radial model.
  const fem::Solver<D>& charge() const {
    require(fem_ != nullptr,
            "this scene's charge is the 1D radial model (--charge-model radial): it has no mesh; use "
            "--charge-model mesh for what reads the charge's elements");
    return *fem_;
  }
  /// The charge is the 1D radial model (charge_model radial).
  bool radial_charge_model() const { return radial_ != nullptr; }
  /// The 1D radial charge (charge_model radial; InputError for the mesh). It is the whole charge:
  /// its energies are those of the full circle / sphere (domain_share() of them are the domain's).
  const fem::RadialCharge& radial_charge() const {
    require(radial_ != nullptr,
            "this scene's charge is the mesh (--charge-model mesh), not the 1D radial model");
    return *radial_;
  }
  /// Fraction of the full ring / shell the scene's domain holds (1 / symmetry copies) when the
  /// charge is radial; 1 for the mesh, which is itself reduced.
  double domain_share() const { return domain_share_; }
  /// The radial charge's load from the grains at the last force evaluation: their summed push
  /// k delta on the whole surface [N per m (2D), N (3D); inward positive], and its stiffness
  /// d(push)/dR_s [N/m per m, N/m]. 0 for the mesh.
  double charge_surface_force_N() const { return radial_force_N_; }
  double charge_surface_stiffness_N_m() const { return radial_stiffness_N_m_; }
  /// d(push)/dt from the grains' own motion (sum of k v.n over the share) [N/s per m, N/s].
  double charge_surface_relaxation_N_s() const { return radial_grain_rate_N_s_; }
  /// Elements of the mesh or zones of the radial charge.
  int charge_cell_count() const { return radial_ ? radial_->zones() : fem_->element_count(); }
  /// The charge's outer surface (mean radius, radial velocity, pressure of the cells on it).
  fem::ChargeSurface charge_surface() const { return radial_ ? radial_->surface() : fem_->surface(); }
  /// k_n,p-e of the charge-grain penalty contact [N/m; per metre of depth in 2D].
  double charge_contact_stiffness() const { return contact_.stiffness(); }
  double time() const { return dem_.time(); }
  double dt() const { return dem_.dt(); }
  double tau() const { return numbers_.tau_s; }
  double end_time() const { return options_.t_end_tau * numbers_.tau_s; }
  /// Moves the run's end (resuming a run further than it was set up for).
  void set_end_time_tau(double t_end_tau) {
    require(t_end_tau > time() / tau() && t_end_tau <= 100.0,
            "t_end = {} tau must lie after the current t/tau = {:.6g} and at most 100", t_end_tau,
            time() / tau());
    options_.t_end_tau = t_end_tau;
  }
  std::int64_t steps() const { return dem_.steps(); }

  /// One coupled step. A NumericalError (unstable step, inverted element, overlap, ...) is rethrown
  /// with the scene's step and t/tau appended.
  void step() {
    try {
      if (radial_)
        step_radial(dem_.dt());
      else
        fem_->step(dem_.dt());
      dem_.step();
    } catch (const NumericalError& error) {
      fail<NumericalError>("{} [step {}, t/tau = {:.6g}]", error.what(), steps() + 1, time() / tau());
    }
  }

  // ---- checkpoint / restart and health checks -------------------------------------------------
  /// Writes the options, the packing and the whole dynamic state (grains, charge, the penalty
  /// contact's last result, the energy references). The penalty contact's candidate list is a
  /// cache whose content does not change the forces, so it is rebuilt after a load.
  void save(io::BinaryWriter& out) const {
    out.string(scene_tag);
    out.value<std::uint32_t>(D);
    write_options(out, options_);
    out.vector(packing_.position);
    out.vector(packing_.radius);
    out.value(packing_.phi_target);
    out.value(packing_.phi_achieved);
    out.value(packing_.max_overlap_m);
    out.value(packing_.d_mean_m);
    out.value(packing_.d_std_m);
    out.value(packing_.wall_s);
    out.value(packing_.iterations);
    out.value(packing_.expansions);
    out.value(packing_.neighbour_builds);
    dem_.save(out);
    if (radial_)
      radial_->save(out);
    else
      fem_->save(out);
    out.value(last_contact_);
    if (radial_) {
      out.value(radial_force_N_);
      out.value(radial_stiffness_N_m_);
      out.value(radial_grain_rate_N_s_);
    }
    out.value(initial_energy_);
    out.value(chemical_energy_);
  }

  /// NaN / Inf in any grain or charge array: NumericalError naming the grain (its id and initial
  /// position) or the node / element, the step and t/tau. Costs one pass over the arrays, on the
  /// DEM's threads; the grain named is the first in storage order, as on one thread.
  void check_finite() const {
    const auto& g = dem_.particles();
    map_blocks<char>(g.size(), dem_.threads(), [&](std::size_t begin, std::size_t end) {
      for (std::size_t i = begin; i < end; ++i) {
        const char* what = !g.position[i].allFinite()   ? "position"
                           : !g.velocity[i].allFinite() ? "velocity"
                           : !g.force[i].allFinite()    ? "force"
                                                        : nullptr;
        if (what)
          fail<NumericalError>(
              "grain {} (initially at {} m) has a non-finite {} (limit: finite) at step {}, t/tau = {:.6g}",
              g.id[i], where(packing_.position[std::size_t(g.id[i])]), what, steps(), time() / tau());
      }
      return char(0);
    });
    try {
      if (radial_)
        radial_->check_finite();
      else
        fem_->check_finite();
    } catch (const NumericalError& error) {
      fail<NumericalError>("{} [t/tau = {:.6g}]", error.what(), time() / tau());
    }
  }

  /// check_finite() and the energy balance of the sample `s` (taken at the current state) against
  /// options().max_energy_error: energy growing without a source means an unstable step.
  void check_state(const Sample& s) const {
    check_finite();
    if (s.energy_balance_error <= options_.max_energy_error) return;
    const auto& g = dem_.particles();
    std::size_t fastest = 0;
    for (std::size_t i = 1; i < g.size(); ++i)
      if (g.velocity[i].squaredNorm() > g.velocity[fastest].squaredNorm()) fastest = i;
    fail<NumericalError>(
        "energy balance error |E(t) - E(0)| / E_chemical = {:.4g} exceeds the limit {:.4g} (energy grows "
        "without a source) at step {}, t/tau = {:.6g}; fastest grain {} at {} m, {:.4g} m/s",
        s.energy_balance_error, options_.max_energy_error, steps(), time() / tau(), g.id[fastest],
        where(g.position[fastest]), g.velocity[fastest].norm());
  }

  /// Charge cells per radius N of the mesh in use (SceneOptions::charge_cells resolved).
  int charge_cells() const { return scene::charge_cells_per_radius(options_, label_); }

  /// Core block fraction a/R of the mesh in use (SceneOptions::charge_inner_fraction resolved);
  /// NaN where the mesh has none: a 2D polar wedge (< polar_wedge_below_deg), whose tangential
  /// cells follow from the arc width (charge_polar_arc_width()) instead.
  double charge_inner_fraction() const {
    if (radial_ || polar_mesh()) return std::numeric_limits<double>::quiet_NaN();
    return charge_core_fraction(options_, label_, charge_cells());
  }

  /// Arc width of the polar wedge's cells [radial cell sizes] (fem::DiscMeshOptions::
  /// polar_min_arc_width); NaN for a mesh with a core block.
  double charge_polar_arc_width() const {
    if (radial_ || !polar_mesh()) return std::numeric_limits<double>::quiet_NaN();
    return polar_arc_width(options_, label_, charge_cells());
  }

  /// The charge mesh is a 2D polar wedge (no core block).
  bool polar_mesh() const { return !radial_ && D == 2 && polar_charge_wedge(options_.sector_deg); }

  /// Boundary facet size over the mean grain diameter (the paper's converged range is 3-10); NaN
  /// for the radial charge, whose surface is smooth.
  double facet_to_grain_ratio() const {
    if (radial_) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0.0;
    const auto x = fem_->positions();
    for (const auto& f : facets_) {
      if constexpr (D == 2)
        sum += (x[std::size_t(f.nodes[1])] - x[std::size_t(f.nodes[0])]).norm();
      else
        sum += std::sqrt(couple::facet_normal<3>(f, x).norm() * 0.5);
    }
    return facets_.empty() ? 0.0 : sum / double(facets_.size()) / packing_.d_mean_m;
  }

  double total_energy() const { return total_energy(dem_.energy()); }

  /// The charge's and the grains' surfaces where they meet (what the observer samples).
  struct InnerSurface {
    double radius_m;         // mean radius of the charge's outer boundary nodes
    double velocity_m_s;     // their mean radial velocity
    double gas_pressure_Pa;  // volume-weighted pressure of the elements on the boundary
  };

  InnerSurface inner_surface() const {
    InnerSurface s{};
    if (radial_) {  // the smooth surface and its outer zone
      s.radius_m = radial_->outer_radius();
      s.velocity_m_s = radial_->outer_velocity();
      s.gas_pressure_Pa = radial_->zone_pressure(radial_->zones() - 1);
      return s;
    }
    // The charge's outer boundary nodes.
    const auto x = fem_->positions();
    const auto u = fem_->velocities();
    std::vector<char> seen(x.size(), 0);
    double radius = 0.0, speed = 0.0;
    int count = 0;
    for (const auto& f : facets_)
      for (int n : f.nodes) {
        if (seen[std::size_t(n)]) continue;
        seen[std::size_t(n)] = 1;
        const double r = x[std::size_t(n)].norm();
        radius += r;
        speed += r > 0.0 ? u[std::size_t(n)].dot(x[std::size_t(n)]) / r : 0.0;
        ++count;
      }
    s.radius_m = count ? radius / count : 0.0;
    s.velocity_m_s = count ? speed / count : 0.0;
    double pv = 0.0, v = 0.0;
    for (const auto& f : fem_->outer_boundary()) {
      pv += fem_->element_pressure(f.element) * fem_->element_volume(f.element);
      v += fem_->element_volume(f.element);
    }
    s.gas_pressure_Pa = v > 0.0 ? pv / v : 0.0;
    return s;
  }

  Sample sample() const {
    Sample s{};
    s.t_s = time();
    s.t_over_tau = time() / tau();
    const auto& g = dem_.particles();
    double mass = 0.0, momentum = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double r = g.position[i].norm();
      if (r <= 0.0) continue;
      mass += g.mass(i);
      momentum += g.mass(i) * g.velocity[i].dot(g.position[i]) / r;
    }
    s.mean_ring_velocity_m_s = mass > 0.0 ? momentum / mass : 0.0;
    const auto inner = inner_surface();
    s.inner_radius_m = inner.radius_m;
    s.inner_velocity_m_s = inner.velocity_m_s;
    s.gas_pressure_Pa = inner.gas_pressure_Pa;
    const auto e = dem_.energy();  // once: its contact sum is most of a sample's cost
    s.grain_kinetic_J = e.kinetic;
    s.elastic_J = e.elastic() + last_contact_.stored_energy_J;
    s.dissipated_J = e.dissipated();
    if (radial_) {  // the domain's share of the whole 1D charge's energies
      s.products_internal_J = domain_share_ * radial_->internal_energy();
      s.products_kinetic_J = domain_share_ * radial_->kinetic_energy();
    } else {
      s.products_internal_J = fem_->internal_energy();
      s.products_kinetic_J = fem_->kinetic_energy();
    }
    s.energy_balance_error = std::abs(total_energy(e) - initial_energy_) / chemical_energy_;
    s.charge_contacts = last_contact_.contacts;
    return s;
  }

  /// The charge's internal + kinetic energy in the scene's domain [J; J/m in 2D].
  double charge_energy() const {
    return radial_ ? domain_share_ * radial_->total_energy() : fem_->total_energy();
  }

  /// The charge frame of a ParaView snapshot: the mesh, or for the radial charge its zones drawn
  /// on the mesh the scene would have had (each node moved radially to where the 1D charge has
  /// its reference radius now, each cell the pressure of the zone at its centre's reference radius).
  void charge_frame(std::vector<Vec<D>>& nodes, std::vector<std::int64_t>& cells,
                    std::vector<double>& pressure) const {
    const auto& mesh = radial_ ? display_mesh() : fem_->mesh();
    nodes.clear();
    cells.clear();
    pressure.clear();
    for (int e = 0; e < mesh.element_count(); ++e) {
      for (int n : mesh.elements[std::size_t(e)]) cells.push_back(n);
      pressure.push_back(radial_ ? radial_->zone_pressure(radial_zone_at(fem::element_center(mesh, e).norm()))
                                 : fem_->element_pressure(e));
    }
    if (!radial_) {
      const auto x = fem_->positions();
      nodes.assign(x.begin(), x.end());
      return;
    }
    for (const auto& x0 : mesh.nodes) {
      const double rho = x0.norm();
      nodes.push_back(rho > 0.0 ? Vec<D>(x0 * (radial_radius_at(rho) / rho)) : x0);
    }
  }
  /// Nodes and cells of charge_frame().
  std::pair<std::size_t, std::size_t> charge_frame_size() const {
    const auto& mesh = radial_ ? display_mesh() : fem_->mesh();
    return {mesh.nodes.size(), std::size_t(mesh.element_count())};
  }

 private:
  static constexpr std::string_view scene_tag = "blastgran-scene";

  /// The total energy with the grains' budget `e` (dem_.energy(), a sum over every contact).
  double total_energy(const dem::EnergyBudget& e) const {
    return charge_energy() + e.kinetic + e.elastic() + e.dissipated() + last_contact_.stored_energy_J;
  }

  static std::string where(const Vec<D>& x) {
    if constexpr (D == 2)
      return fmt::format("({:.6g}, {:.6g})", x.x(), x.y());
    else
      return fmt::format("({:.6g}, {:.6g}, {:.6g})", x.x(), x.y(), x.z());
  }

  // The options section: every field of scene_option_table() by name (scene/option_table.hpp).
  static void write_options(io::BinaryWriter& out, const SceneOptions& o) {
    write_option_section(out, scene_option_table(), o);
  }

  static SceneOptions read_options(io::BinaryReader& in, int threads) {
    require(in.string() == scene_tag, "checkpoint '{}' holds no scene (section '{}' expected)", in.source(),
            scene_tag);
    const auto dimension = in.value<std::uint32_t>();
    require(dimension == D, "checkpoint '{}' holds a {}D scene, not {}D", in.source(), dimension, D);
    SceneOptions o;
    read_option_section(in, scene_option_table(), o, "scene");
    if (threads >= 0) o.threads = threads;
    o.validate();
    require(o.geometry().dimension == D, "checkpoint '{}' is corrupt: a {}D scene of a {}D system",
            in.source(), D, o.geometry().dimension);
    return o;
  }

  static pack::Packing<D> read_packing(io::BinaryReader& in) {
    pack::Packing<D> p;
    in.vector(p.position);
    in.vector(p.radius);
    require(!p.position.empty() && p.radius.size() == p.position.size(),
            "checkpoint '{}' is corrupt: {} packing positions, {} radii", in.source(), p.position.size(),
            p.radius.size());
    p.phi_target = in.value<double>();
    p.phi_achieved = in.value<double>();
    p.max_overlap_m = in.value<double>();
    p.d_mean_m = in.value<double>();
    p.d_std_m = in.value<double>();
    p.wall_s = in.value<double>();
    p.iterations = in.value<std::size_t>();
    p.expansions = in.value<std::size_t>();
    p.neighbour_builds = in.value<std::size_t>();
    return p;
  }

  void load_state(io::BinaryReader& in) {
    dem_.load(in);
    require(dem_.particles().size() == packing_.size(),
            "checkpoint '{}' is corrupt: {} grains for a packing of {}", in.source(), dem_.particles().size(),
            packing_.size());
    for (auto id : dem_.particles().id)
      require(id >= 0 && std::size_t(id) < packing_.size(), "checkpoint '{}' is corrupt: grain id {} of {}",
              in.source(), id, packing_.size());
    if (radial_)
      radial_->load(in);
    else
      fem_->load(in);
    last_contact_ = in.value<couple::PenaltyResult>();
    if (radial_) {
      radial_force_N_ = in.value<double>();
      radial_stiffness_N_m_ = in.value<double>();
      radial_grain_rate_N_s_ = in.value<double>();
    }
    initial_energy_ = in.value<double>();
    chemical_energy_ = in.value<double>();
    require(std::isfinite(initial_energy_) && chemical_energy_ > 0.0,
            "checkpoint '{}' is corrupt: energy references {} J, {} J", in.source(), initial_energy_,
            chemical_energy_);
    try {  // never written by a run (it checks before saving): a damaged file
      check_finite();
    } catch (const NumericalError& error) {
      fail("checkpoint '{}' is corrupt: {}", in.source(), error.what());
    }
  }

  static pack::Packing<D> make_packing(const SceneOptions& o, pack::PackProgressCallback progress) {
    o.validate();
    if constexpr (D == 2) check_charge_inner_fraction_applies(o);
    pack::PackingOptions p;
    const auto domain = packing_domain(o);
    const auto sizes = o.size_distribution();
    p.phi_target = o.geometry().phi0;
    p.phi_tolerance = o.phi_tolerance;
    p.seed = o.seed;
    p.threads = o.threads;  // the run's threads (0: all cores) relax the packing; they never change it
    p.route = o.packing_route == "overlap" ? pack::PackingRoute::overlap : pack::PackingRoute::overlap_free;
    p.max_residual_overlap = o.packing_max_overlap;
    p.progress = std::move(progress);
    p.wall_allowance = pack::mirror_wall_allowance(domain, p.phi_target, sizes.mean());
    return pack::pack_radius_expansion(domain, sizes, p);
  }

  /// A packing from elsewhere, checked, with the statistics the packer would have computed.
  static pack::Packing<D> fitted_packing(const SceneOptions& o, pack::Packing<D> p) {
    if constexpr (D == 2) check_charge_inner_fraction_applies(o);
    check_packing_fits(o, p, "given");
    p.phi_target = o.geometry().phi0;
    pack::measure_packing<D>(packing_domain(o), p);
    return p;
  }

  static dem::Symmetry<D> grain_symmetry(const SceneOptions& o) {
    if constexpr (D == 2) {
      // 360 or 180/n, n in [2, 64] (the charge wedge mesh takes at most 90 deg)
      if (check_sector_angle(o.sector_deg, scene_sector_rule) == 1) return dem::Symmetry<D>::none();
      // Mirror lines, not a rotationally periodic seam: the charge wedge has rollers on its
      // straight edges (a mirror condition), and only mirrors keep the two consistent. With a
      // periodic seam the wedge's two edge nodes, loaded by different grains, drift apart and
      // leave a step in the charge surface where the seam joins them.
      return dem::Symmetry<D>::mirror_wedge(o.sector_deg * std::numbers::pi / 180.0);
    } else {
      if (o.domain == "full") return dem::Symmetry<D>::none();
      if (o.domain == "1/48") return dem::Symmetry<D>::fundamental_48();
      require(o.domain == "octant", "3D domain '{}' must be octant, 1/48 or full", o.domain);
      return dem::Symmetry<D>::octant();
    }
  }

  static dem::LinearContactParams contact_params(const SceneOptions& o) { return o.contact_params(); }

  static dem::Engine<D> make_dem(const SceneOptions& o, const pack::Packing<D>& packing) {
    dem::EngineSettings s;
    s.time_step_fraction = o.dt_fraction;
    s.skin_m = o.skin_m;
    s.max_overlap_fraction = o.max_overlap_fraction;
    s.threads = o.threads;
    return dem::Engine<D>(packing.to_particles(o.grain_density),
                          dem::LinearSpringDashpot<D>(contact_params(o)), s, grain_symmetry(o));
  }

  static double nominal_grain_diameter(const SceneOptions& o) { return o.size_distribution().mean(); }

  /// Facet length the automatic charge mesh aims at [m].
  static double auto_facet_m(const SceneOptions& o) {
    return auto_charge_facet_diameters * nominal_grain_diameter(o);
  }

  /// Core block fraction a/R = n_c / N whose n_c tangential cells per block side give facets of
  /// about auto_charge_facet_diameters grains: R theta / (2 n_c) on a kite wedge of angle theta
  /// (quadrants for a full or half ring), 0.72 R / n_c on a ball octant (its outer surface split
  /// into 3 n_c^2 facets; the 1/48 domain has the same facet area).
  static double charge_core_fraction(const SceneOptions& o, const model::SystemLabel& label, int N) {
    if (o.charge_inner_fraction > 0.0) return o.charge_inner_fraction;
    const double facet_m = auto_facet_m(o);
    double span_m = std::sqrt(std::numbers::pi / 6.0) * label.R_in_m;  // 3D: sqrt(octant area / 3)
    if constexpr (D == 2)
      span_m = 0.5 * label.R_in_m * (o.sector_deg >= 180.0 ? 0.5 : o.sector_deg / 180.0) * std::numbers::pi;
    const double nc = std::max(1.0, std::round(span_m / facet_m));
    return std::clamp(nc / N, 0.05, 0.8);
  }

  /// Polar wedges: the arc count triples outward (M = 2, 6, 18, ... cells across the wedge,
  /// fem/mesh_generators.hpp), so the surface facets can only be R theta / (2 3^k); aiming the
  /// arc width at 4 d_mean alone gave 2.38 d_mean for C-20-60-0.7 at 22.5 deg, where M = 2 gives
  /// 7.1 d_mean. The width chosen is the one whose mesh has the facets nearest 4 d_mean (in ratio)
  /// among those inside the paper's converged 3-10 d_mean, else nearest that range; each candidate
  /// sits in the middle (sqrt 3) of the widths giving M cells at the surface, and its mesh is built
  /// to measure it (a few hundred elements). A polar wedge has no core block, so a charge inner
  /// fraction is refused there; checkpoints of runs made before that kept the mesh's default
  /// width with one, and resume with it.
  static double polar_arc_width(const SceneOptions& o, const model::SystemLabel& label, int N) {
    if (o.charge_inner_fraction != 0.0) return fem::DiscMeshOptions{}.polar_min_arc_width;
    if (!polar_charge_wedge(o.sector_deg))  // not used by the kite layout
      return std::clamp(auto_facet_m(o) * N / (std::sqrt(3.0) * label.R_in_m), 0.55, 10.0);
    const double theta = o.sector_deg * std::numbers::pi / 180.0, h = label.R_in_m / N;
    const double d = nominal_grain_diameter(o);
    double best_w = 0.55, best_score = std::numeric_limits<double>::infinity();
    for (double M = 2.0; label.R_in_m * theta / M > 0.5 * d || M == 2.0; M *= 3.0) {
      const double w = std::clamp((label.R_in_m - h) * theta / (std::sqrt(3.0) * M * h), 0.55, 10.0);
      fem::DiscMeshOptions m = polar_mesh_options(o, label, N, w);
      const auto facets = double(fem::disc_mesh(m).outer_boundary.size());
      const double ratio = label.R_in_m * theta / facets / d;
      const double outside = ratio < auto_facet_range_low    ? auto_facet_range_low / ratio
                             : ratio > auto_facet_range_high ? ratio / auto_facet_range_high
                                                             : 1.0;
      const double score = (outside > 1.0 ? 1e3 * std::log(outside) : 0.0) +
                           std::abs(std::log(ratio / auto_charge_facet_diameters));
      if (score < best_score) best_score = score, best_w = w;
    }
    return best_w;
  }

  static fem::DiscMeshOptions polar_mesh_options(const SceneOptions& o, const model::SystemLabel& label,
                                                 int N, double arc_width) {
    fem::DiscMeshOptions m;
    m.radius_m = label.R_in_m;
    m.cells_per_radius = N;
    m.sector_angle_deg = o.sector_deg;
    m.inner_fraction = charge_core_fraction(o, label, N);
    m.polar_min_arc_width = arc_width;
    m.radial_grading = o.charge_grading;
    return m;
  }

  static fem::Solver<D> make_fem(const SceneOptions& o, const model::SystemLabel& label) {
    fem::SolverOptions<D> s;
    s.threads = std::max(1, o.threads);
    s.jwl = o.jwl();
    if constexpr (D == 2) {
      fem::DiscMeshOptions m;
      m.radius_m = label.R_in_m;
      m.cells_per_radius = scene::charge_cells_per_radius(o, label);
      m.sector_angle_deg = o.sector_deg;  // 360 or 180/n <= 90 (validated)
      m.inner_fraction = charge_core_fraction(o, label, m.cells_per_radius);
      m.polar_min_arc_width = polar_arc_width(o, label, m.cells_per_radius);
      m.radial_grading = o.charge_grading;
      return fem::Solver<D>(fem::disc_mesh(m), s);
    } else {
      fem::BallMeshOptions m;
      m.radius_m = label.R_in_m;
      m.cells_per_radius = scene::charge_cells_per_radius(o, label);
      m.octant = o.domain == "octant";
      m.fundamental_48 = o.domain == "1/48";
      m.inner_fraction = charge_core_fraction(o, label, m.cells_per_radius);
      m.radial_grading = o.charge_grading;
      return fem::Solver<D>(fem::ball_mesh(m), s);
    }
  }

  static fem::RadialChargeOptions radial_options(const SceneOptions& o, const model::SystemLabel& label) {
    fem::RadialChargeOptions r;
    r.geometry = D == 2 ? fem::RadialGeometry::cylindrical : fem::RadialGeometry::spherical;
    r.radius_m = label.R_in_m;
    r.cells = scene::charge_cells_per_radius(o, label);
    r.jwl = o.jwl();
    return r;
  }

  /// One step of the radial charge under the grains' load of the current time level: equal
  /// substeps at most its CFL fraction of the stable step (fem::RadialChargeOptions::cfl). The
  /// load is the grains' push predicted where the charge's scheme evaluates its forces, at the
  /// substep's mid-point: F_n + K (r_h - R_n) - G (t_h - t_n), with K = d(push)/dR_s (k per contact)
  /// and G the relaxation by the grains' own half-step motion (sum of k v.n), all over the
  /// domain's share. Held at F_n, the light outer node of 200 zones and the penalty springs made
  /// an oscillator that the 1D scheme integrates with determinant 1 + (omega dt)^2 / 2: the
  /// balance error of C-12-24-0.8 (45 deg, 5 tau) was 2.8e-3 against the mesh's 1.5e-3; with K
  /// alone (ignoring the grains' motion) 8.5e-3; with K and G 1.4e-3 (tests/test_scene_radial).
  void step_radial(double dt) {
    const double limit = radial_->options().cfl * radial_->stable_time_step();
    const double n = std::max(1.0, std::ceil(dt / limit));
    if (n > 1000.0)
      fail<NumericalError>(
          "radial charge: the step {:.4g} s needs {} substeps of its stable step {:.4g} s (limit 1000): "
          "fewer "
          "--cells",
          dt, n, radial_->stable_time_step());
    const double R_n = radial_->outer_radius(), h = dt / n;
    for (int k = 0; k < int(n); ++k) {
      const double r_h = radial_->outer_radius() + 0.5 * h * radial_->outer_velocity();
      radial_->set_outer_force(radial_force_N_ + radial_stiffness_N_m_ * (r_h - R_n) -
                               radial_grain_rate_N_s_ * (k + 0.5) * h);
      radial_->step(h);
    }
  }

  /// The mesh the mesh model would have had: the radial model's ParaView frames draw on it.
  const fem::Mesh<D>& display_mesh() const {
    if (display_mesh_.nodes.empty()) {
      SceneOptions mesh_options = options_;
      mesh_options.charge_model = "mesh";
      mesh_options.charge_cells = 0;  // the mesh's own resolution: the picture need not be finer
      display_mesh_ = make_fem(mesh_options, label_).mesh();
    }
    return display_mesh_;
  }
  /// Current radius of the 1D charge's material at reference radius rho (linear between nodes).
  double radial_radius_at(double rho) const {
    const int n = radial_->zones();
    const double h = label_.R_in_m / n, s = std::clamp(rho / h, 0.0, double(n));
    const int i = std::min(int(s), n - 1);
    const double w = s - i;
    return (1.0 - w) * radial_->node_radius(i) + w * radial_->node_radius(i + 1);
  }
  int radial_zone_at(double rho) const {
    const int n = radial_->zones();
    return std::clamp(int(rho / (label_.R_in_m / n)), 0, n - 1);
  }

  /// Penalty stiffness: that of a grain of the mean size against a wall (dem/contact_law.hpp).
  double penalty_stiffness() const {
    const dem::LinearSpringDashpot<D> law(contact_params(options_));
    return options_.penalty_factor * law.normal_stiffness(0.5 * packing_.d_mean_m, dem::Wall<D>::radius_m);
  }

  SceneOptions options_;
  model::SystemLabel label_;
  model::SystemNumbers numbers_;
  pack::Packing<D> packing_;
  dem::Engine<D> dem_;
  std::unique_ptr<fem::Solver<D>> fem_;        // charge_model mesh
  std::unique_ptr<fem::RadialCharge> radial_;  // charge_model radial
  double domain_share_ = 1.0;                  // radial: the domain's share of the whole charge
  double radial_force_N_ = 0.0;                // radial: the grains' push on the whole surface ...
  double radial_stiffness_N_m_ = 0.0;
  double radial_grain_rate_N_s_ = 0.0;  // radial: d(push)/dt from the grains' own (half-step) motion // ...
                                        // and its stiffness d(push)/dR_s, at the last forces
  mutable fem::Mesh<D> display_mesh_;   // radial: built on the first frame
  couple::PenaltyContact<D> contact_;
  std::vector<couple::BoundaryFacet<D>> facets_;
  couple::PenaltyResult last_contact_;
  double initial_energy_ = 0.0, chemical_energy_ = 1.0;
};

}  // namespace blastgran::scene
