#pragma once
// Explicit Lagrangian FEM for the charge: 2D plane strain with 4-node quadrilaterals (D = 2) or 3D
// with 8-node hexahedra (D = 3); one-point integration, Flanagan-Belytschko viscous hourglass
// control (plus Caramana-Shashkov subzonal pressures in 2D, see below), lumped masses, the JWL products /
// programmed burn / unreacted solid of fem/charge_material.hpp, von Neumann-Richtmyer bulk viscosity and a
// CFL-limited step. Products carry pressure only; the unreacted solid is elastic in bulk and, if
// UnreactedSolid::strength is set, Mohr-Coulomb ideal elastic-plastic in shear (fem/solid_strength.hpp),
// scaled by (1 - F).
//
// Time integration: the compatible predictor scheme of fem/radial_charge.hpp, one force
// evaluation per cycle at the mid-step geometry x_h = x + dt/2 u:
//   corner forces  f_a = sigma dV/dx_a + f_a^hourglass + f_a^subzonal   (sigma = p + q, V volume)
//   u' = P (u + dt (f + f_ext) / m),   ubar = (u + u')/2,   x' = x + dt ubar
//   E' = E - dt sum_a f_a . ubar_a / V0                         (V0 reference volume)
// P projects out the normal velocity of symmetry (roller) nodes and zeroes fixed nodes. Because
// the energy update uses the very forces and velocities of the momentum update, internal +
// kinetic energy minus the work of the external forces is conserved to round-off; with no
// external forces and no constraints the element forces sum to zero, so momentum is conserved to
// round-off too.
//
// Subzonal pressures (2D). One-point quads see only the element area, so node motions that keep every
// element area are resisted by nothing but the hourglass viscosity. The O-grid's kite corner P2 (a
// valence-3 node on the diagonal) joins three non-parallelogram elements (129, 115, 115 deg at P2),
// where neither the one-point pressure forces nor the Flanagan-Belytschko gamma vectors are blind to
// the smooth but non-linear radial flow. Measured (N = 100, rigid wall, first 6 us): the hourglass
// forces pushed P2 and its diagonal neighbours outward relative to the off-diagonal nodes beside them
// (an impulse of +20 to +30 m/s), the pressure forces the next diagonal nodes (+10 to +20 m/s). The
// diagonal node row then slid outward along the diagonal (a shear that does no work in an inviscid
// fluid) by an h-independent distance (0.17 mm = 1.4 h at N = 100 by 16 us), until the elements beside
// it degenerated (issue 13: negative internal energy at 18 us for N = 200 with a rigid wall, 8 us for
// N = 400; the stable step fell tenfold first). Following E. J. Caramana and M. J. Shashkov, J. Comput. Phys.
// 142, 521 (1998), every quad is split into four subzones (corner, two edge midpoints, centre) of fixed mass
// m_s = rho0 A_s0; a subzone whose density rho_s = m_s / A_s departs from the element's rho carries the extra
// pressure dp_s = merit F c^2 (rho_s - rho) (merit 1: the linearised EOS), and f_a += sum_s dp_s dA_s/dx_a.
// F is the burn fraction: the subzonal pressures act in the products, where the drift happens, and
// not on the unreacted solid or inside the burn front, whose steep compression across 1.5 zones is
// resolved flow, not a grid mode (unscaled, they raised the Taylor-wave L1(p) at N = 50 by 3.3 %
// against 0.2 % scaled, and made the solid's strength change it by 3.6 %).
// Sum_s A_s = A, so every linear velocity field (uniform compression, shear) compresses all subzones alike
// and gets no subzonal force, while the corner motions above and the hourglass modes meet a pressure. The
// forces derive from the subzone areas like the pressure forces from the element area, so they enter the
// compatible energy update and total energy is still conserved to round-off. 3D hexahedra keep the hourglass
// viscosity alone.
//
// ---- Coupling API (for a grain-charge penalty contact) ----------------------------------------
//   solver.outer_boundary()   facets on the outer surface (edges in 2D: node ids a -> b with the
//                             outward normal n = (t_y, -t_x), t = x_b - x_a; quads in 3D: corners
//                             counter-clockwise seen from outside) and the owning element
//   solver.positions(), solver.velocities(), solver.node_masses()   current nodal state
//   solver.external_force()   nodal forces [N per m of depth in 2D, N in 3D] added in the next
//                             step(); consumed (reset to zero) by step(): set them every cycle
//   solver.external_work()    accumulated work of the external forces [J per m, J]
//   solver.stable_time_step() limit for the next step (CFL = 1); step(dt) throws above it
//
// ---- Checkpoint / restart -----------------------------------------------------------------------
//   solver.save(writer) / solver.load(reader)   the whole state that later steps read (io/checkpoint.hpp
//                             BinaryWriter / BinaryReader); the mesh and options are inputs: build the
//                             solver from the same ones, then load()
//   solver.check_finite()     NumericalError naming the first node / element with a NaN or Inf
// ------------------------------------------------------------------------------------------------
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/fem/charge_material.hpp>
#include <blastgran/fem/element_geometry.hpp>
#include <blastgran/fem/mesh.hpp>
#include <blastgran/fem/radial_charge.hpp>
#include <blastgran/io/checkpoint.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#if defined(BLASTGRAN_HAVE_OPENMP)
#define BLASTGRAN_FEM_PARALLEL_FOR \
  _Pragma("omp parallel for schedule(static) num_threads(threads) if (threads > 1)")
#else
#define BLASTGRAN_FEM_PARALLEL_FOR
#endif

namespace blastgran::fem {

template <int D>
struct SolverOptions {
  double cfl = 0.5;        ///< fraction of the stable step used by advance_to()
  double hourglass = 0.1;  ///< Flanagan-Belytschko viscous coefficient (LS-DYNA default 0.1)
  /// Merit factor of the Caramana-Shashkov subzonal pressures (2D only; 0 = off; see the header).
  /// 1 is the linearised EOS of the subzone (dp = c^2 d rho); 0.5 and 1 both keep the rigid-wall
  /// quadrant at N = 200 regular to 30 us.
  double subzonal = 0.5;
  OuterBoundary boundary = OuterBoundary::free;  ///< rigid: outer-boundary nodes are fixed
  Vec<D> detonation_point = Vec<D>::Zero();      ///< lighting times t_b = |x_c - x_det| / D
  bool detonate = true;  ///< false: the charge starts as burnt products at V = 1, E = E0
  /// OpenMP threads for the element and node loops of meshes with >= 4096 elements (ignored without
  /// OpenMP). Serial by default: on a shared or oversubscribed machine spinning threads cost more than
  /// they give. Any count gives bitwise identical results.
  int threads = 1;
  JwlParameters jwl = JwlParameters::llnl_tnt();
  UnreactedSolid solid{};
  BurnParameters burn{};
  ViscosityParameters viscosity{};

  void validate() const {
    require(cfl > 0.0 && cfl <= 1.0, "CFL = {} must lie in (0, 1]", cfl);
    require(hourglass >= 0.0 && hourglass <= 1.0, "hourglass coefficient = {} must lie in [0, 1]", hourglass);
    require(subzonal >= 0.0 && subzonal <= 4.0, "subzonal pressure merit = {} must lie in [0, 4]", subzonal);
    require(threads >= 1 && threads <= 1024, "threads = {} must lie in [1, 1024]", threads);
    viscosity.validate();
  }
};

/// Element-centred profile for comparisons: centroid distance from the detonation point, volume,
/// EOS pressure, radial velocity (node average projected on the radius), density.

template <int D>
requires SpatialDimension<D>
class Solver {
 public:
  using VD = Vec<D>;
  static constexpr int kNodes = ElementShape<D>::nodes;
  /// Meshes with at least this many elements run their loops on options.threads OpenMP threads
  /// (when built with OpenMP); results are bitwise identical to the serial run (gather, no scatter).
  static constexpr int kParallelElements = 4096;
  using Corners = std::array<VD, kNodes>;

  Solver(Mesh<D> mesh, const SolverOptions<D>& options)
      : opt_((options.validate(), options)),
        material_(opt_.jwl, opt_.solid, opt_.burn),
        mesh_(std::move(mesh)) {
    validate(mesh_);
    const int nn = mesh_.node_count(), ne = mesh_.element_count();
    x_ = mesh_.nodes;
    u_.assign(nn, VD::Zero());
    x_half_.assign(nn, VD::Zero());
    u_bar_.assign(nn, VD::Zero());
    external_.assign(nn, VD::Zero());
    node_mass_.assign(nn, 0.0);
    vol_.resize(ne);
    vol0_.resize(ne);
    mass_.resize(ne);
    E_.assign(ne, material_.jwl().E0());
    F_.assign(ne, opt_.detonate ? 0.0 : 1.0);
    sigma_.assign(ne, 0.0);
    t_light_.resize(ne);
    l0_.resize(ne);
    corner_.resize(ne);
    dt_stable_ = std::numeric_limits<double>::infinity();
    for (int e = 0; e < ne; ++e) {
      const auto g = element_geometry(gather(x_, e));
      vol_[e] = vol0_[e] = g.volume;
      mass_[e] = material_.rho0() * vol0_[e];
      for (int n : mesh_.elements[e]) node_mass_[n] += mass_[e] / kNodes;
      if constexpr (D == 2) subzone_area0_.push_back(subzone_geometry(gather(x_, e)).area);
      t_light_[e] = (element_centroid(e) - opt_.detonation_point).norm() / material_.detonation_velocity();
      l0_[e] = element_size(vol0_[e]);
      const ZoneState s = material_.state(1.0, E_[e], F_[e]);
      sigma_[e] = s.pressure_Pa;
      const double dt_e = zone_stable_time_step(opt_.viscosity, g.length,
                                                material_.signal_speed(s.sound_speed_m_s, F_[e]), 0.0);
      if (dt_e < dt_stable_) {
        dt_stable_ = dt_e;
        dt_element_index_ = e;
      }
    }
    build_constraints();
    // node -> corner lists for the gather
    node_offset_.assign(nn + 1, 0);
    for (const auto& q : mesh_.elements)
      for (int n : q) ++node_offset_[n + 1];
    for (int i = 0; i < nn; ++i) node_offset_[i + 1] += node_offset_[i];
    node_corner_.resize(node_offset_[nn]);
    std::vector<int> fill(node_offset_.begin(), node_offset_.end() - 1);
    for (int e = 0; e < ne; ++e)
      for (int a = 0; a < kNodes; ++a) node_corner_[fill[mesh_.elements[e][a]]++] = e * kNodes + a;
    dt_element_.assign(ne, dt_stable_);
    threads_ = ne >= kParallelElements ? opt_.threads : 1;
    strength_ = material_.solid().strength.enabled();
    if (strength_) deviatoric_.assign(ne, Mat<3>::Zero());
    initial_energy_ = total_energy();
  }

  // ---- mesh and coupling ------------------------------------------------------------------
  const Mesh<D>& mesh() const { return mesh_; }
  const SolverOptions<D>& options() const { return opt_; }
  const ChargeMaterial& material() const { return material_; }
  std::span<const typename Mesh<D>::Facet> outer_boundary() const { return mesh_.outer_boundary; }
  std::span<const VD> positions() const { return x_; }
  std::span<const VD> velocities() const { return u_; }
  std::span<const double> node_masses() const { return node_mass_; }
  std::span<VD> external_force() { return external_; }
  double external_work() const { return external_work_; }

  // ---- lumped outer shell (Gurney's thin shell with no strength) ----------------------------
  /// Lumps a shell of total mass `mass_kg` [kg per m of depth in 2D, kg in 3D; for the meshed
  /// domain, e.g. a quarter of the ring for a 90-degree wedge] on the outer-boundary nodes, shared
  /// by reference facet length (2D) or area (3D), each facet's share split equally among its
  /// nodes. The shell has no strength and moves with the charge surface; its kinetic energy is
  /// part of kinetic_energy(), so the energy balance is unchanged. Before the first step only;
  /// the lumped masses are part of save() / load().
  void add_outer_shell_mass(double mass_kg) {
    require(steps_ == 0, "outer shell mass must be added before the first step (at step {})", steps_);
    require(std::isfinite(mass_kg) && mass_kg >= 0.0, "outer shell mass {} kg must be finite and >= 0",
            mass_kg);
    require(!mesh_.outer_boundary.empty(), "outer shell mass: the mesh has no outer boundary ({} facets)",
            mesh_.outer_boundary.size());
    std::vector<double> measure(mesh_.outer_boundary.size());
    double total = 0.0;
    for (std::size_t f = 0; f < measure.size(); ++f) {
      const auto& n = mesh_.outer_boundary[f].nodes;
      if constexpr (D == 2) {
        measure[f] = (mesh_.nodes[n[1]] - mesh_.nodes[n[0]]).norm();
      } else {
        // planar-quad area from the diagonals (exact for a plane quadrilateral)
        const VD d1 = mesh_.nodes[n[2]] - mesh_.nodes[n[0]], d2 = mesh_.nodes[n[3]] - mesh_.nodes[n[1]];
        measure[f] = 0.5 * d1.cross(d2).norm();
      }
      total += measure[f];
    }
    shell_mass_.resize(x_.size(), 0.0);
    for (std::size_t f = 0; f < measure.size(); ++f)
      for (int n : mesh_.outer_boundary[f].nodes) {
        const double share = mass_kg * measure[f] / total / double(mesh_.outer_boundary[f].nodes.size());
        shell_mass_[n] += share;
        node_mass_[n] += share;
      }
    initial_energy_ = total_energy();
  }
  /// Total lumped shell mass [kg per m in 2D, kg in 3D].
  double outer_shell_mass() const {
    double s = 0.0;
    for (double m : shell_mass_) s += m;
    return s;
  }
  /// Kinetic energy of the lumped shell [J per m in 2D, J in 3D].
  double outer_shell_kinetic_energy() const {
    double s = 0.0;
    for (std::size_t i = 0; i < shell_mass_.size(); ++i) s += 0.5 * shell_mass_[i] * u_[i].squaredNorm();
    return s;
  }
  /// Mass-weighted mean radial velocity of the shell (about the detonation point) [m/s].
  double outer_shell_radial_velocity() const {
    double m = 0.0, p = 0.0;
    for (std::size_t i = 0; i < shell_mass_.size(); ++i) {
      const VD d = x_[i] - opt_.detonation_point;
      if (shell_mass_[i] <= 0.0 || !(d.norm() > 0.0)) continue;
      m += shell_mass_[i];
      p += shell_mass_[i] * u_[i].dot(d) / d.norm();
    }
    return m > 0.0 ? p / m : 0.0;
  }

  // ---- state --------------------------------------------------------------------------------
  double time() const { return t_; }
  long steps() const { return steps_; }
  int element_count() const { return mesh_.element_count(); }
  int cell_count() const { return element_count(); }
  /// The outer surface: the mean over its facets of the first node's radius and radial velocity
  /// and of the facet element's pressure.
  ChargeSurface surface() const {
    ChargeSurface s;
    int facets = 0;
    for (const auto& f : outer_boundary()) {
      const VD& x = positions()[f.nodes[0]];
      s.r_m += x.norm();
      s.u_m_s += velocities()[f.nodes[0]].dot(x) / x.norm();
      s.p_Pa += element_pressure(f.element);
      ++facets;
    }
    if (facets > 0) s = {s.r_m / facets, s.u_m_s / facets, s.p_Pa / facets};
    return s;
  }
  double element_volume(int e) const { return vol_[e]; }
  double element_area(int e) const { return vol_[e]; }
  double element_relative_volume(int e) const { return vol_[e] / vol0_[e]; }
  double element_energy(int e) const { return E_[e]; }  ///< per unit initial volume [J/m^3]
  double element_burn_fraction(int e) const { return F_[e]; }
  double element_density(int e) const { return mass_[e] / vol_[e]; }
  /// Deviatoric stress of the unreacted solid (zero without strength) [Pa].
  Mat<3> element_deviatoric_stress(int e) const { return strength_ ? deviatoric_[e] : Mat<3>::Zero(); }
  double element_pressure(int e) const {
    return material_.state(element_relative_volume(e), E_[e], F_[e]).pressure_Pa;
  }
  VD element_centroid(int e) const {
    VD c = VD::Zero();
    for (int n : mesh_.elements[e]) c += x_[n];
    return c / kNodes;
  }
  VD element_velocity(int e) const {
    VD c = VD::Zero();
    for (int n : mesh_.elements[e]) c += u_[n];
    return c / kNodes;
  }

  ChargeProfile profile() const {
    ChargeProfile p;
    for (int e = 0; e < element_count(); ++e) {
      const VD d = element_centroid(e) - opt_.detonation_point;
      const double r = d.norm();
      p.r_m.push_back(r);
      p.volume.push_back(vol_[e]);
      p.p_Pa.push_back(element_pressure(e));
      p.u_m_s.push_back(r > 0 ? element_velocity(e).dot(d) / r : 0.0);
      p.rho_kg_m3.push_back(element_density(e));
    }
    return p;
  }

  // ---- invariants [per m of depth in 2D] ----------------------------------------------------
  double internal_energy() const {
    double s = 0;
    for (int e = 0; e < element_count(); ++e) s += E_[e] * vol0_[e];
    return s;
  }
  double kinetic_energy() const {
    double s = 0;
    for (std::size_t i = 0; i < u_.size(); ++i) s += 0.5 * node_mass_[i] * u_[i].squaredNorm();
    return s;
  }
  double total_energy() const { return internal_energy() + kinetic_energy(); }
  double initial_energy() const { return initial_energy_; }
  VD momentum() const {
    VD s = VD::Zero();
    for (std::size_t i = 0; i < u_.size(); ++i) s += node_mass_[i] * u_[i];
    return s;
  }
  /// sum of m |u|, the scale against which momentum round-off is judged
  double momentum_scale() const {
    double s = 0;
    for (std::size_t i = 0; i < u_.size(); ++i) s += node_mass_[i] * u_[i].norm();
    return s;
  }

  // ---- time stepping ------------------------------------------------------------------------
  double stable_time_step() const { return dt_stable_; }

  /// One cycle; throws NumericalError on a step above the stable limit, an inverted or
  /// zero-volume element, negative internal energy or a non-finite value. The state of a failed
  /// cycle is kept for inspection.
  void step(double dt) {
    if (!(dt > 0.0)) fail<NumericalError>("FEM charge: time step {} s must be > 0 at t = {} s", dt, t_);
    if (dt > dt_stable_ * (1.0 + 1e-12))
      fail<NumericalError>(
          "FEM charge: time step {:.6g} s exceeds the stable limit {:.6g} s set by element {} at {} m, "
          "t = {:.6g} s",
          dt, dt_stable_, dt_element_index_, where(element_centroid(dt_element_index_)), t_);
    const int nn = static_cast<int>(x_.size()), ne = element_count();
    const double t_mid = t_ + 0.5 * dt;
    const int threads = threads_;
    (void)threads;  // used by the OpenMP pragmas only
    BLASTGRAN_FEM_PARALLEL_FOR
    for (int i = 0; i < nn; ++i) x_half_[i] = x_[i] + 0.5 * dt * u_[i];
    element_loop(t_mid, dt);
    // serial scan in element order: the same element is reported whatever the thread count
    double dt_min = std::numeric_limits<double>::infinity();
    int dt_element = 0;
    for (int e = 0; e < ne; ++e) {
      if (std::isnan(dt_element_[e]))
        fail_inverted(e, element_geometry(gather(x_half_, e)).volume, t_mid, x_half_);
      if (dt_element_[e] < dt_min) {
        dt_min = dt_element_[e];
        dt_element = e;
      }
    }
    // nodes gather their corner forces (no scatter: thread-safe and bitwise reproducible)
    BLASTGRAN_FEM_PARALLEL_FOR
    for (int i = 0; i < nn; ++i) {
      VD force = external_[i];
      for (int k = node_offset_[i]; k < node_offset_[i + 1]; ++k)
        force += corner_[node_corner_[k] / kNodes][node_corner_[k] % kNodes];
      VD u_new = u_[i] + dt * force / node_mass_[i];
      apply_constraint(i, u_new);
      u_bar_[i] = 0.5 * (u_[i] + u_new);
      x_[i] += dt * u_bar_[i];
      u_[i] = u_new;
    }
    for (int i = 0; i < nn; ++i) external_work_ += dt * external_[i].dot(u_bar_[i]);
    std::fill(external_.begin(), external_.end(), VD::Zero());
    t_ += dt;
    ++steps_;
    dt_stable_ = dt_min;
    dt_element_index_ = dt_element;
    BLASTGRAN_FEM_PARALLEL_FOR
    for (int e = 0; e < ne; ++e) {
      const auto& q = mesh_.elements[e];
      double work = 0;
      for (int a = 0; a < kNodes; ++a) work += corner_[e][a].dot(u_bar_[q[a]]);
      E_[e] -= dt * work / vol0_[e];
      const ElementGeometry<D> g = element_geometry(gather(x_, e));
      vol_[e] = g.volume;
      if (strength_) update_deviatoric_stress(e, g, dt);
    }
    for (int e = 0; e < ne; ++e) {
      if (!(vol_[e] > 0.0)) fail_inverted(e, vol_[e], t_, x_);
      if (!(E_[e] >= 0.0))
        fail<NumericalError>(
            "FEM charge: element {} at {} m has negative internal energy E = {:.6g} J/m^3 (limit 0) at t = "
            "{:.6g} s",
            e, where(element_centroid(e)), E_[e], t_);
    }
  }

  template <class Observer>
  void advance_to(double t_end, Observer&& observer) {
    while (t_ < t_end * (1.0 - 1e-14)) {
      step(std::min(opt_.cfl * dt_stable_, t_end - t_));
      observer(*this);
    }
  }
  void advance_to(double t_end) {
    advance_to(t_end, [](const Solver&) {});
  }

  /// The element force loop alone at the current state (for benchmarks; it updates the burn
  /// fractions and stresses as a cycle would). Returns the stable step.
  double evaluate_forces(double dt) {
    const int nn = static_cast<int>(x_.size());
    const int threads = threads_;
    (void)threads;
    BLASTGRAN_FEM_PARALLEL_FOR
    for (int i = 0; i < nn; ++i) x_half_[i] = x_[i] + 0.5 * dt * u_[i];
    element_loop(t_ + 0.5 * dt, dt);
    return *std::min_element(dt_element_.begin(), dt_element_.end());
  }

  // ---- checkpoint / restart -----------------------------------------------------------------
  /// Writes every array and scalar a later step reads (positions, velocities, pending external
  /// forces, element energy, burn fraction, stress and viscosity history sigma_, volumes, stable-step
  /// bookkeeping, clocks and energy tallies). Derived data (masses, reference volumes, lighting
  /// times, constraints) are rebuilt from the mesh, which is fingerprinted so that a checkpoint of
  /// another mesh is refused.
  template <class Writer>
  void save(Writer& out) const {
    out.template value<std::uint32_t>(D);
    out.template value<std::uint64_t>(mesh_fingerprint());
    out.vector(x_);
    out.vector(u_);
    out.vector(external_);
    out.vector(node_mass_);  // (with any lumped outer-shell mass)
    out.vector(shell_mass_);
    out.vector(E_);
    out.vector(F_);
    out.vector(sigma_);
    out.vector(vol_);
    out.vector(dt_element_);
    out.vector(deviatoric_);
    out.value(t_);
    out.value(steps_);
    out.value(dt_stable_);
    out.value(dt_element_index_);
    out.value(initial_energy_);
    out.value(external_work_);
  }

  /// Restores what save() wrote into a solver built from the same mesh and options; the result
  /// continues bit for bit as the saved run would have.
  template <class Reader>
  void load(Reader& in) {
    require(in.template value<std::uint32_t>() == D, "checkpoint '{}' holds a {}-dimensional charge state",
            in.source(), D == 2 ? 3 : 2);
    require(in.template value<std::uint64_t>() == mesh_fingerprint(),
            "checkpoint '{}' holds the charge state of another mesh ({} nodes, {} elements here)",
            in.source(), x_.size(), element_count());
    const std::size_t nn = x_.size(), ne = std::size_t(element_count());
    auto read = [&](auto& v, std::size_t n, const char* what) {
      in.vector(v);
      require(v.size() == n, "checkpoint '{}' is corrupt: {} {} entries for {}", in.source(), v.size(), what,
              n);
    };
    read(x_, nn, "node position");
    read(u_, nn, "node velocity");
    read(external_, nn, "external force");
    read(node_mass_, nn, "node mass");
    in.vector(shell_mass_);
    require(shell_mass_.empty() || shell_mass_.size() == nn,
            "checkpoint '{}' is corrupt: {} shell masses for {} nodes", in.source(), shell_mass_.size(), nn);
    read(E_, ne, "element energy");
    read(F_, ne, "burn fraction");
    read(sigma_, ne, "element stress");
    read(vol_, ne, "element volume");
    read(dt_element_, ne, "element time step");
    read(deviatoric_, strength_ ? ne : 0, "deviatoric stress");
    t_ = in.template value<double>();
    steps_ = in.template value<long>();
    dt_stable_ = in.template value<double>();
    dt_element_index_ = in.template value<int>();
    initial_energy_ = in.template value<double>();
    external_work_ = in.template value<double>();
    require(dt_element_index_ >= 0 && dt_element_index_ < element_count(),
            "checkpoint '{}' is corrupt: stable-step element {} of {}", in.source(), dt_element_index_,
            element_count());
  }

  /// Cheap scan for NaN / Inf in the nodal and element state; throws NumericalError naming the
  /// first offender (node or element id, its position, the step and time).
  void check_finite() const {
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (!x_[i].allFinite() || !u_[i].allFinite())
        fail<NumericalError>(
            "FEM charge: node {} (initially at {} m) has a non-finite {} (limit: finite) at step {}, t = "
            "{:.6g} s",
            i, where(mesh_.nodes[i]), x_[i].allFinite() ? "velocity" : "position", steps_, t_);
    for (int e = 0; e < element_count(); ++e)
      if (!std::isfinite(E_[e]) || !std::isfinite(vol_[e]) || !std::isfinite(F_[e]) ||
          !std::isfinite(sigma_[e]))
        fail<NumericalError>(
            "FEM charge: element {} at {} m has a non-finite state (E = {:.6g} J/m^3, volume {:.6g}, burn "
            "fraction {:.6g}, stress {:.6g} Pa; limit: finite) at step {}, t = {:.6g} s",
            e, where(element_centroid(e)), E_[e], vol_[e], F_[e], sigma_[e], steps_, t_);
  }

  /// Sets the internal energy per unit initial volume of one element (initial conditions, tests).
  void set_element_energy(int e, double E_J_m3) {
    require(e >= 0 && e < element_count(), "element {} out of range (have {})", e, element_count());
    E_[e] = E_J_m3;
    sigma_[e] = element_pressure(e);
    initial_energy_ = total_energy();
  }

  /// Replaces the velocity of every node (for tests and initial conditions); constraints apply.
  void set_velocities(std::span<const VD> u) {
    require(u.size() == u_.size(), "velocity array has {} entries for {} nodes", u.size(), u_.size());
    for (std::size_t i = 0; i < u_.size(); ++i) {
      u_[i] = u[i];
      apply_constraint(static_cast<int>(i), u_[i]);
    }
    initial_energy_ = total_energy();
  }

 private:
  Corners gather(const std::vector<VD>& x, int e) const {
    Corners c;
    const auto& q = mesh_.elements[e];
    for (int a = 0; a < kNodes; ++a) c[a] = x[q[a]];
    return c;
  }

  /// FNV-1a of the reference mesh (nodes and connectivity): a checkpoint fits only its own mesh.
  std::uint64_t mesh_fingerprint() const {
    io::BinaryWriter bytes;
    bytes.vector(mesh_.nodes);
    bytes.vector(mesh_.elements);
    return io::fnv1a64(bytes.bytes());
  }

  /// Edge length of the square / cube of the same volume [m].
  static double element_size(double volume) {
    if constexpr (D == 2)
      return std::sqrt(volume);
    else
      return std::cbrt(volume);
  }

  static std::string where(const VD& c) {
    if constexpr (D == 2)
      return fmt::format("({:.6g}, {:.6g})", c.x(), c.y());
    else
      return fmt::format("({:.6g}, {:.6g}, {:.6g})", c.x(), c.y(), c.z());
  }

  /// Velocity gradient L = (1/V) sum_a u_a (dV/dx_a)^T, padded to 3x3 (plane strain) [1/s].
  static Mat<3> velocity_gradient(const Corners& u, const ElementGeometry<D>& g) {
    Mat<3> L = Mat<3>::Zero();
    for (int a = 0; a < kNodes; ++a) L.template topLeftCorner<D, D>() += u[a] * g.gradient[a].transpose();
    return L / g.volume;
  }

  /// Full-step deviatoric stress with the time-centred velocities ubar (consistent with
  /// x' = x + dt ubar, so an elastic oscillation neither grows nor decays).
  void update_deviatoric_stress(int e, const ElementGeometry<D>& g, double dt) {
    Mat<3>& S = deviatoric_[e];
    if (F_[e] >= 1.0 || !(g.volume > 0.0)) {
      S.setZero();
      return;
    }
    const auto& mc = material_.solid().strength;
    const Mat<3> L = velocity_gradient(gather(u_bar_, e), g);
    S = mohr_coulomb_return(jaumann_update(S, L, mc.shear_modulus_Pa, dt),
                            -material_.solid_pressure(g.volume / vol0_[e]), mc);
  }

  /// Runs element_forces over all elements (in parallel for large meshes); results in corner_
  /// and dt_element_ (NaN marks an inverted element).
  void element_loop(double t_mid, double dt) {
    const int ne = element_count();
    const int threads = threads_;
    (void)threads;
    BLASTGRAN_FEM_PARALLEL_FOR
    for (int e = 0; e < ne; ++e) dt_element_[e] = element_forces(e, t_mid, dt);
  }

  /// Corner forces of element e at the mid-step geometry, stored in corner_[e] for the nodal
  /// gather and the energy update; returns the element's stable step, NaN if it is inverted.
  double element_forces(int e, double t_mid, double dt) {
    const Corners x = gather(x_half_, e);
    const Corners u = gather(u_, e);
    const ElementGeometry<D> g = element_geometry(x);
    const double vol = g.volume;
    if (!(vol > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double V = vol / vol0_[e];
    const double E = E_[e] - sigma_[e] * (vol - vol_[e]) / vol0_[e];
    F_[e] = material_.burn_fraction(F_[e], t_mid - t_light_[e], l0_[e], V);
    const ZoneState s = material_.state(V, E, F_[e]);
    double dvol_dt = 0;
    for (int a = 0; a < kNodes; ++a) dvol_dt += g.gradient[a].dot(u[a]);
    const double strain_rate = dvol_dt / vol;
    const double rho = mass_[e] / vol;
    const double size = element_size(vol);
    const double qv = artificial_viscosity(opt_.viscosity, rho, size, s.sound_speed_m_s, strain_rate);
    const double sigma = s.pressure_Pa + qv;
    sigma_[e] = sigma;
    auto& corner = corner_[e];
    for (int a = 0; a < kNodes; ++a) corner[a] = sigma * g.gradient[a];
    double c2_signal = s.sound_speed_m_s * s.sound_speed_m_s;
    if (strength_ && F_[e] < 1.0) {
      // deviatoric stress of the unreacted fraction (1 - F) at mid-step (predicted with u^n; the
      // stored full-step value is updated with ubar in step(), like the positions); the force on
      // node a is -S . dV/dx_a
      const auto& mc = material_.solid().strength;
      const Mat<3> S_mid = mohr_coulomb_return(
          jaumann_update(deviatoric_[e], velocity_gradient(u, g), mc.shear_modulus_Pa, 0.5 * dt),
          -material_.solid_pressure(V), mc);
      const Mat<D> Sd = (1.0 - F_[e]) * S_mid.template topLeftCorner<D, D>();
      for (int a = 0; a < kNodes; ++a) corner[a] -= Sd * g.gradient[a];
      c2_signal += (1.0 - F_[e]) * 4.0 / 3.0 * mc.shear_modulus_Pa / rho;
    }
    // Flanagan-Belytschko hourglass shape vectors gamma_a = h_a - (h . x) . dV/dx_a / V, orthogonal
    // to every linear velocity field (D. P. Flanagan and T. Belytschko, IJNME 17, 679 (1981));
    // viscous force f_a = -(kappa / 2^D) rho c V^((D-1)/D) sum_modes (sum_b gamma_b u_b) gamma_a.
    const double coefficient = opt_.hourglass * rho * s.sound_speed_m_s * vol / size / (1 << D);
    for (const auto& h : ElementShape<D>::hourglass) {
      VD hx = VD::Zero();
      for (int a = 0; a < kNodes; ++a) hx += h[a] * x[a];
      std::array<double, kNodes> gamma;
      VD rate = VD::Zero();
      for (int a = 0; a < kNodes; ++a) {
        gamma[a] = h[a] - hx.dot(g.gradient[a]) / vol;
        rate += gamma[a] * u[a];
      }
      const VD f = -coefficient * rate;
      for (int a = 0; a < kNodes; ++a) corner[a] += gamma[a] * f;
    }
    if constexpr (D == 2)
      if (opt_.subzonal > 0.0 && F_[e] > 0.0)
        add_subzonal_forces(e, x, rho, s.sound_speed_m_s, F_[e], corner);
    return zone_stable_time_step(opt_.viscosity, g.length,
                                 material_.signal_speed(std::sqrt(c2_signal), F_[e]), strain_rate);
  }

  /// Caramana-Shashkov subzonal pressure forces of element e (2D; see the header): subzone s of
  /// fixed mass m_s = m_e A_s0 / A_e0 at density rho_s = m_s / A_s carries dp_s = merit F c^2 (rho_s -
  /// rho) [Pa] with rho the element density [kg/m^3], c its sound speed [m/s] and F its burn fraction;
  /// corner forces f_b += sum_s dp_s dA_s/dx_b [N per m of depth].
  void add_subzonal_forces(int e, const Corners& x, double rho, double c_m_s, double F, Corners& corner) const
      requires(D == 2) {
    const SubzoneGeometry sub = subzone_geometry(x);
    const double stiffness = opt_.subzonal * F * c_m_s * c_m_s;  // [m^2/s^2]
    const double rho0 = mass_[e] / vol0_[e];
    for (int a = 0; a < kNodes; ++a) {
      const double rho_sub = rho0 * subzone_area0_[e][a] / sub.area[a];
      const double dp = stiffness * (rho_sub - rho);
      for (int b = 0; b < kNodes; ++b) corner[b] += dp * sub.gradient[a][b];
    }
  }

  void build_constraints() {
    const int nn = static_cast<int>(x_.size());
    std::vector<std::vector<VD>> normals(nn);
    for (const auto& s : mesh_.symmetry) normals[s.node].push_back(s.normal);
    if (opt_.boundary == OuterBoundary::rigid)
      for (const auto& f : mesh_.outer_boundary)
        for (int n : f.nodes)
          for (int d = 0; d < D; ++d) normals[n].push_back(VD::Unit(d));
    projector_index_.assign(nn, -1);
    for (int i = 0; i < nn; ++i) {
      if (normals[i].empty()) continue;
      // orthonormal basis of the constrained directions (Gram-Schmidt); P = I - sum n n^T
      Mat<D> P = Mat<D>::Identity();
      std::vector<VD> basis;
      for (VD n : normals[i]) {
        for (const VD& b : basis) n -= n.dot(b) * b;
        if (n.norm() > 1e-8) {
          n.normalize();
          basis.push_back(n);
          P -= n * n.transpose();
        }
      }
      projector_index_[i] = static_cast<int>(projectors_.size());
      projectors_.push_back(P);
    }
  }

  void apply_constraint(int i, VD& u) const {
    if (projector_index_[i] >= 0) u = projectors_[projector_index_[i]] * u;
  }

  [[noreturn]] void fail_inverted(int e, double volume, double t, const std::vector<VD>& x) const {
    VD c = VD::Zero();
    for (int n : mesh_.elements[e]) c += x[n];
    fail<NumericalError>(
        "FEM charge: element {} at {} m is inverted or has zero {} ({} {:.6g}, limit > 0) at t = {:.6g} s", e,
        where(c / kNodes), D == 2 ? "area" : "volume", D == 2 ? "area" : "volume", volume, t);
  }

  SolverOptions<D> opt_;
  ChargeMaterial material_;
  Mesh<D> mesh_;
  std::vector<VD> x_, u_, x_half_, u_bar_, external_;
  std::vector<int> node_offset_, node_corner_;  // node -> (element * kNodes + corner), CSR
  std::vector<double> dt_element_;              // per-element stable step of the last loop
  std::vector<double> node_mass_;
  std::vector<double> shell_mass_;  // lumped outer shell mass per node (empty: none)
  std::vector<double> vol_, vol0_, mass_, E_, F_, sigma_, t_light_, l0_;
  std::vector<Corners> corner_;
  std::vector<std::array<double, 4>> subzone_area0_;  // 2D: reference subzone areas [m^2]
  std::vector<int> projector_index_;
  std::vector<Mat<D>> projectors_;
  double t_ = 0.0;
  long steps_ = 0;
  double dt_stable_ = 0.0;
  int dt_element_index_ = 0;
  double initial_energy_ = 0.0;
  double external_work_ = 0.0;
  int threads_ = 1;                 // OpenMP threads of the loops (1 below kParallelElements)
  bool strength_ = false;           // Mohr-Coulomb deviatoric strength of the unreacted solid
  std::vector<Mat<3>> deviatoric_;  // deviatoric stress S per element (strength only)
};

using Solver2 = Solver<2>;
using Solver3 = Solver<3>;

}  // namespace blastgran::fem
