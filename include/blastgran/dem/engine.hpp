#pragma once
// Engine<D, Law>: soft-sphere DEM for discs (D = 2) and spheres (D = 3) with translational
// degrees of freedom, velocity-Verlet integration, a Verlet neighbour list on a cell grid,
// contact history that survives list rebuilds and particle reordering, planar walls, and
// symmetry boundaries (periodic box, rotationally periodic sector, mirror planes) realised
// with image ghosts.
//
// Pairs with an image ghost are evaluated once per physical contact. A contact between grain
// i and the image T(o) of grain o is kept on the side i < o; its reaction -F acts on the image
// and is carried back to o as -A^T F (A the linear part of T). A grain touching its own image
// under a reflection (T = T^-1) is a contact that the symmetry maps onto itself: the force acts
// on i only and its energy counts half, so that the reduced domain holds exactly its share of
// the full body's energy.
//
// An engine may hold one part of a decomposed scene (docs/design_mpi_scene.md): copies of the
// grains of the neighbouring parts near its edges, its remote ghosts (dem/remote_ghosts.hpp),
// then share the cell grid, and their pairs with owned grains are evaluated on both sides. The
// parts step together through begin_step / prepare_rebuild / end_step, their caller moving the
// ghosts between the phases; step() is the three phases of a whole scene.
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/cell_grid.hpp>
#include <blastgran/dem/contact_law.hpp>
#include <blastgran/dem/contact_list.hpp>
#include <blastgran/dem/ghosts.hpp>
#include <blastgran/dem/history_carry.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/dem/remote_ghosts.hpp>
#include <blastgran/dem/symmetry.hpp>
#include <blastgran/dem/wall.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#ifdef BLASTGRAN_HAVE_OPENMP
#include <omp.h>
#endif

namespace blastgran::dem {

struct EngineSettings {
  double dt_s = 0.0;                  // time step; 0 = pick time_step_fraction * t_c(min)
  double time_step_fraction = 0.02;   // of the shortest binary contact time, when dt_s == 0
  double skin_m = 1e-4;               // Verlet skin: lists rebuilt when a grain moved skin/2
  bool allow_unstable_dt = false;     // permit dt above the stable limit (stability studies)
  double max_overlap_fraction = 0.5;  // stop when an overlap exceeds this fraction of the smaller radius
  int reorder_every = 1;              // reorder grains along the cell grid every N list builds (0 = never)
  int threads = 0;                    // OpenMP threads for the force loop (0 = OMP_NUM_THREADS / all cores)
  // A scene of fewer than twice this many grains runs on one thread: each parallel region of a
  // step costs a futex wake with the driver's passive waits. The default coupled scene on this
  // project's 2-core VM: 6,486 discs 1.23x on two threads (median of five interleaved pairs),
  // 3,243 discs 0.8-1.0x.
  int min_grains_per_thread = 3000;
  // Grain ids lie below this: the whole scene's grain count when the engine holds one part of
  // it (its ids then need not be 0..n-1). 0: the engine's own count, its ids a permutation of
  // 0..n-1 (they index the history carry).
  std::int64_t id_count = 0;
};

/// Energy bookkeeping [J] (2D: J per metre of depth). total() is conserved when all sources
/// and sinks are counted: kinetic + elastic + potential + dissipated - external work.
struct EnergyBudget {
  double kinetic = 0.0;
  double elastic_normal = 0.0;
  double elastic_tangential = 0.0;
  double potential = 0.0;            // in the gravity field, relative to the origin
  double dissipated_damping = 0.0;   // by the normal dashpots, accumulated
  double dissipated_friction = 0.0;  // by Coulomb slip, accumulated
  double external_work = 0.0;        // done on the grains by moving walls and external forces
  double elastic() const { return elastic_normal + elastic_tangential; }
  double dissipated() const { return dissipated_damping + dissipated_friction; }
  double total() const { return kinetic + elastic() + potential + dissipated() - external_work; }
};

/// A contact as seen by diagnostics: the force acts on grain i; partner is a grain index
/// (for a ghost partner, the owner's index), or -1 - wall index for a wall, or
/// -1 - walls - k for remote ghost k (a grain of another part: the force acts on i alone, and
/// the weight 1/2 is this part's share of the pair).
template <int D>
struct ContactView {
  std::uint32_t i;
  std::int64_t partner;
  int transform;  // symmetry transform of the partner image (0 = none)
  Vec<D> normal;  // unit, from partner to i
  double overlap_m;
  Vec<D> force_on_i;  // N
  Vec<D> contact_point;
  double weight;  // 1, or 1/2 for a grain against its own mirror image or a remote ghost
};

template <int D, class Law = LinearSpringDashpot<D>>
class Engine {
 public:
  using VecD = Vec<D>;

  Engine(ParticleSet<D> particles, Law law, EngineSettings settings = {},
         Symmetry<D> symmetry = Symmetry<D>::none(), std::vector<Wall<D>> walls = {})
      : particles_(std::move(particles)),
        law_(std::move(law)),
        settings_(settings),
        symmetry_(std::move(symmetry)),
        walls_(std::move(walls)) {
    validate_setup();
    dt_ = settings_.dt_s > 0.0 ? settings_.dt_s : settings_.time_step_fraction * shortest_contact_time();
    check_time_step(dt_);
    rebuild();
    compute_forces(/*history_dt=*/0.0);
  }

  // ---- state ------------------------------------------------------------------------
  const ParticleSet<D>& particles() const { return particles_; }
  /// Mutable access for couplers and initial conditions; call `invalidate()` after moving grains.
  ParticleSet<D>& particles() { return particles_; }
  const Law& law() const { return law_; }
  const Symmetry<D>& symmetry() const { return symmetry_; }
  const std::vector<Wall<D>>& walls() const { return walls_; }
  double dt() const { return dt_; }
  double time() const { return time_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t list_builds() const { return builds_; }
  /// Threads a step uses: the settings' count, or one for a scene too small to share
  /// (EngineSettings::min_grains_per_thread). Couplers and diagnostics use as many.
  int threads() const { return step_threads(); }
  /// Where the last force evaluation on threads split the rows: the first row of each thread's
  /// block, then the row count (empty on one thread). Blocks of about equal work, not equal rows.
  std::span<const std::uint32_t> force_blocks() const { return force_block_; }
  /// Verlet skin [m]. While list_builds() is unchanged no grain is further than half of it from
  /// where it was at the last build (a coupler may rely on that instead of checking every grain).
  double skin_m() const { return settings_.skin_m; }
  VecD gravity() const { return gravity_; }
  void set_gravity(const VecD& g_m_s2) {
    gravity_ = g_m_s2;
    compute_forces(0.0);
  }
  /// Forces the neighbour list to be rebuilt before the next force evaluation.
  void invalidate() { force_rebuild_ = true; }
  /// Rebuilds the neighbour list now (wrap, reorder, ghosts, lists with history carried over).
  void rebuild_neighbours() { rebuild(); }
  /// Re-evaluates the forces at the current state without advancing the tangential history
  /// (after installing an external-force hook or changing grains by hand).
  void refresh_forces() { compute_forces(0.0); }

  /// Extra forces (e.g. from a coupled solver), called after contact forces each step with
  /// the half-step velocities. It adds to particles().force and returns the power [W] it put in.
  void set_external_forces(std::function<double(ParticleSet<D>&, double time_s)> hook) {
    external_ = std::move(hook);
  }

  /// Changes the time step (checked against the stable limit).
  void set_dt(double dt_s) {
    check_time_step(dt_s);
    dt_ = dt_s;
  }

  // ---- stability ---------------------------------------------------------------------
  /// Stable limit of central differences for the stiffest, lightest pair:
  /// dt_crit = (2 / omega0) (sqrt(1 + xi^2) - xi), omega0 = sqrt(k_n / m_eff).
  double critical_time_step() const { return stiffest_pair().dt_crit; }
  /// Duration pi / (omega0 sqrt(1 - xi^2)) of the shortest binary contact.
  double shortest_contact_time() const { return stiffest_pair().t_contact; }

  // ---- stepping ----------------------------------------------------------------------
  void step() {
    const bool rebuild_lists = begin_step();
    if (rebuild_lists) prepare_rebuild();
    end_step(rebuild_lists);
  }

  // ---- stepping a part of a decomposed scene -------------------------------------------
  // step() = begin_step, prepare_rebuild if the lists are due, end_step. The parts of a scene
  // call the phases in step with each other: the lists are rebuilt on all parts when any part
  // asks (its halo grains may be another part's ghosts), and between the phases the caller hands
  // over the ghosts: new ones (set_remote_ghosts) after prepare_rebuild, else the same ghosts'
  // positions and half-step velocities (update_remote_ghosts).

  /// First half kick and drift (velocity Verlet), walls and clock. Returns whether this engine's
  /// lists are due: a grain moved half the skin from its build position, or invalidate().
  bool begin_step() {
    require(!rebuild_prepared_,
            "a step begun while a list rebuild is half done (end_step(true) finishes it)");
    const double half = 0.5 * dt_;
    auto& p = particles_;
    const std::size_t n = p.size();
    // The kicks use the engine's thread count (never the runtime's default: with --threads 1 on a
    // busy machine, idle OpenMP workers spinning at these barriers cost more than the loops).
    [[maybe_unused]] const int threads = step_threads();
    // The drift also measures how far each grain moved since the list build (one pass, not two).
    const double limit2 = rebuild_distance2();
    bool moved_far = false;
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1) reduction(|| : moved_far)
    for (std::size_t i = 0; i < n; ++i) {
      p.velocity[i] += half * p.inv_mass[i] * p.force[i];
      p.position[i] += dt_ * p.velocity[i];
      const double moved2 = (p.position[i] - build_position_[i].template cast<double>()).squaredNorm();
      moved_far = moved_far || !(moved2 <= limit2);
    }
    for (auto& wall : walls_) wall.advance(dt_);
    time_ += dt_;
    ++steps_;
    if (moved_far) check_finite_positions();
    return force_rebuild_ || moved_far;
  }

  /// The first half of a list rebuild: saves the contact histories, wraps grains into a periodic
  /// domain and reorders them along the cell grid. The grains have their new order afterwards
  /// (a part picks the halo it sends from it); end_step(true) or complete_rebuild() finishes.
  void prepare_rebuild() {
    require(!rebuild_prepared_,
            "a list rebuild prepared twice (complete_rebuild or end_step(true) finishes it)");
    auto& p = particles_;
    const std::size_t n = p.size();
    // 1. Save the tangential history of open contacts, indexed by grain id.
    carry_ = HistoryCarry<D>(p.id, id_count(), grain_list_, image_list_, ghosts_, wall_list_, remote_list_,
                             remote_.id, step_threads());
    // 2. Wrap grains that left a periodic domain; rotate their history along.
    if (symmetry_.kind() == Symmetry<D>::Kind::periodic_box ||
        symmetry_.kind() == Symmetry<D>::Kind::rotational_sector) {
      std::vector<int> wrap_of_id(id_count(), 0);
      for (std::size_t i = 0; i < n; ++i) {
        const int wrap = symmetry_.wrap(p.position[i], p.velocity[i]);
        if (wrap < 0)  // more than one period away: not an image in the table (a blown-up state)
          fail<NumericalError>(
              "grain {} at |x| = {:.6g} m left the periodic domain by more than one period at step {}",
              p.id[i], p.position[i].norm(), steps_);
        wrap_of_id[std::size_t(p.id[i])] = wrap;
      }
      carry_.rewrap(wrap_of_id, symmetry_);
    }
    // 3. Reorder grains along the cell grid for memory locality.
    if (settings_.reorder_every > 0 && builds_ % settings_.reorder_every == 0) {
      CellGrid<D> grid;
      grid.build(std::span<const VecD>(p.position), neighbour_reach());
      p.permute(grid.order());
    }
    rebuild_prepared_ = true;
  }

  /// The grains of other parts near this one's edges, chosen at a list rebuild: between
  /// prepare_rebuild() and end_step(true) (their pairs are listed by the rebuild).
  void set_remote_ghosts(RemoteGhosts<D> ghosts) {
    require_part_of_scene();
    require(rebuild_prepared_, "remote ghosts replaced outside a list rebuild (call prepare_rebuild first)");
    require(ghosts.valid(id_count()),
            "remote ghosts: {} ghosts with arrays of different lengths, an id "
            "not below the scene's {} grains, or a non-finite or non-positive state",
            ghosts.size(), id_count());
    remote_ = std::move(ghosts);
  }

  /// The same remote ghosts' positions [m] and half-step velocities [m/s], in their order, before
  /// end_step(false).
  void update_remote_ghosts(std::span<const VecD> x_m, std::span<const VecD> v_m_s) {
    require(x_m.size() == remote_.size() && v_m_s.size() == remote_.size(),
            "remote ghosts: {} positions and {} velocities for {} ghosts", x_m.size(), v_m_s.size(),
            remote_.size());
    std::copy(x_m.begin(), x_m.end(), remote_.position.begin());
    std::copy(v_m_s.begin(), v_m_s.end(), remote_.velocity.begin());
  }
  const RemoteGhosts<D>& remote_ghosts() const {
    return remote_;
  }

  /// At a list rebuild, after prepare_rebuild and before the halo is chosen: takes out the grains
  /// for which leaves(x) holds (they moved into another part), with the histories they take along.
  Migrants<D> emigrate(const std::function<bool(const VecD&)>& leaves) {
    require_part_of_scene();
    require(rebuild_prepared_, "grains may leave a part only at a list rebuild (call prepare_rebuild first)");
    auto& p = particles_;
    std::vector<std::uint32_t> kept, gone;
    for (std::uint32_t i = 0; i < p.size(); ++i) (leaves(p.position[i]) ? gone : kept).push_back(i);
    Migrants<D> out;
    if (gone.empty()) return out;
    require(!kept.empty(),
            "all {} grains of this part would leave it at step {}: too many parts for the scene", p.size(),
            steps_);
    out.grains = p;
    out.grains.select(gone);
    const std::size_t images_left = carry_.taken_by(out.grains.id, out.history_start, out.histories);
    require(images_left == 0,
            "{} grains leave this part with {} contacts with symmetry images: a cut may not lie within reach "
            "of a symmetry boundary (docs/design_mpi_scene.md)",
            gone.size(), images_left);
    p.select(kept);
    return out;
  }

  /// The grains another part's emigrate() gave this one, at the same rebuild.
  void immigrate(const Migrants<D>& arrivals) {
    require_part_of_scene();
    require(rebuild_prepared_,
            "grains may arrive in a part only at a list rebuild (call prepare_rebuild first)");
    require(arrivals.valid(), "arriving grains: {} grains whose history layout does not hold together",
            arrivals.size());
    if (arrivals.empty()) return;
    const auto& q = arrivals.grains;
    require(q.velocity.size() == q.size() && q.force.size() == q.size() && q.radius.size() == q.size() &&
                q.inv_mass.size() == q.size() && q.id.size() == q.size(),
            "arriving grains: arrays of different lengths");
    std::vector<char> seen(id_count(), 0);
    for (const auto id : particles_.id) seen[std::size_t(id)] = 1;
    for (std::size_t k = 0; k < q.size(); ++k) {
      const auto id = q.id[k];
      require(id >= 0 && std::size_t(id) < id_count() && !seen[std::size_t(id)],
              "arriving grain id {} is already in this part or not below the scene's {} grains", id,
              id_count());
      require(q.radius[k] > 0.0 && std::isfinite(q.radius[k]) && q.inv_mass[k] >= 0.0 &&
                  std::isfinite(q.inv_mass[k]) && q.position[k].allFinite() && q.velocity[k].allFinite(),
              "arriving grain {} has a non-positive size or mass or a non-finite state", id);
      seen[std::size_t(id)] = 1;
    }
    for (const auto& entry : arrivals.histories)
      require(to_double(entry.history).allFinite(), "arriving grains: a contact history is not finite");
    carry_.merge(q.id, arrivals.history_start, arrivals.histories, id_count());
    particles_.append(q);
    check_time_step(dt_);  // a smaller or lighter grain may have arrived
  }

  /// Lists rebuilt (after prepare_rebuild) when `rebuild_lists`, then forces and the second
  /// half kick.
  void end_step(bool rebuild_lists) {
    require(rebuild_lists == rebuild_prepared_, "end_step({}) {} prepare_rebuild", rebuild_lists,
            rebuild_lists ? "without" : "after");
    if (rebuild_lists) complete_rebuild();
    compute_forces(dt_);
    auto& p = particles_;
    const std::size_t n = p.size();
    const double half = 0.5 * dt_;
    [[maybe_unused]] const int threads = step_threads();
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
    for (std::size_t i = 0; i < n; ++i) p.velocity[i] += half * p.inv_mass[i] * p.force[i];
  }

  /// The second half of a list rebuild (images, cell grid, the lists with their carried
  /// histories), after prepare_rebuild() and any set_remote_ghosts(). A part that sets its first
  /// ghosts after construction calls prepare_rebuild, set_remote_ghosts, complete_rebuild and
  /// refresh_forces.
  void complete_rebuild() {
    require(rebuild_prepared_, "list rebuild completed without prepare_rebuild");
    if (!remote_.empty()) {  // a ghost of an owned grain would meet its own copy
      std::vector<char> owned(id_count(), 0);
      for (const auto id : particles_.id) owned[std::size_t(id)] = 1;
      for (const auto id : remote_.id)
        require(!owned[std::size_t(id)], "grain {} is both owned by this part and one of its remote ghosts",
                id);
    }
    build_lists();
    rebuild_prepared_ = false;
    carry_ = HistoryCarry<D>();
  }

  void run(std::int64_t count) {
    for (std::int64_t k = 0; k < count; ++k) step();
  }

  // ---- checkpoint / restart -----------------------------------------------------------
  /// Writes the whole dynamic state (grains, lists and contact history of this very step,
  /// ghosts, walls, clocks, energy tallies). The law, settings and symmetry are inputs: a
  /// restart builds the engine from the same inputs and then calls load().
  template <class Writer>
  void save(Writer& out) const {
    require_lists_current();
    const auto& p = particles_;
    out.template value<std::uint32_t>(D);
    out.vector(p.position);
    out.vector(p.velocity);
    out.vector(p.force);
    out.vector(p.radius);
    out.vector(p.inv_mass);
    out.vector(p.id);
    out.value(time_);
    out.value(steps_);
    out.value(builds_);
    out.value(dt_);
    out.value(gravity_);
    out.value(budget_);
    out.value(force_rebuild_);
    out.vector(build_position_);
    grain_list_.save(out);
    image_list_.save(out);
    ghosts_.save(out);
    wall_list_.save(out);
    remote_.save(out);
    remote_list_.save(out);
    std::vector<VecD> wall_points;
    for (const auto& w : walls_) wall_points.push_back(w.point);
    out.vector(wall_points);
  }

  /// Restores what save() wrote; the result continues bit for bit as the saved run would have.
  template <class Reader>
  void load(Reader& in) {
    require(in.template value<std::uint32_t>() == D, "checkpoint '{}' holds a {}-dimensional DEM state",
            in.source(), D == 2 ? 3 : 2);
    auto& p = particles_;
    in.vector(p.position);
    in.vector(p.velocity);
    in.vector(p.force);
    in.vector(p.radius);
    in.vector(p.inv_mass);
    in.vector(p.id);
    const std::size_t n = p.position.size();
    require(p.velocity.size() == n && p.force.size() == n && p.radius.size() == n && p.inv_mass.size() == n &&
                p.id.size() == n,
            "checkpoint '{}' is corrupt: grain arrays of different lengths", in.source());
    {  // grains: distinct ids below id_count (they index the history carry), sane sizes and state
      const std::size_t ids = id_count();
      std::vector<char> seen(ids, 0);
      bool grains_ok = n > 0;
      for (std::size_t i = 0; i < n && grains_ok; ++i) {
        const auto id = p.id[i];
        grains_ok = id >= 0 && std::size_t(id) < ids && !seen[std::size_t(id)] && p.radius[i] > 0.0 &&
                    std::isfinite(p.radius[i]) && std::isfinite(p.inv_mass[i]) && p.inv_mass[i] >= 0.0 &&
                    p.position[i].allFinite() && p.velocity[i].allFinite() && p.force[i].allFinite();
        if (grains_ok && (symmetry_.kind() == Symmetry<D>::Kind::periodic_box ||
                          symmetry_.kind() == Symmetry<D>::Kind::rotational_sector)) {
          VecD x = p.position[i], v = p.velocity[i];  // within one period of the domain
          grains_ok = symmetry_.wrap(x, v) >= 0;
        }
        if (grains_ok) seen[std::size_t(id)] = 1;
      }
      require(
          grains_ok,
          "checkpoint '{}' is corrupt: grain ids not distinct or not below {} or a grain with a non-positive "
          "size or mass, a non-finite state or a position beyond one period of the domain",
          in.source(), ids);
    }
    time_ = in.template value<double>();
    steps_ = in.template value<std::int64_t>();
    builds_ = in.template value<std::int64_t>();
    dt_ = in.template value<double>();
    gravity_ = in.template value<VecD>();
    budget_ = in.template value<EnergyBudget>();
    force_rebuild_ = in.template value<bool>();
    overflow_build_ = -1;       // the loaded lists are not those the buffers were sized for
    rebuild_prepared_ = false;  // a checkpoint is written between steps
    carry_ = HistoryCarry<D>();
    require(dt_ > 0.0 && std::isfinite(dt_) && std::isfinite(time_) && steps_ >= 0 && gravity_.allFinite(),
            "checkpoint '{}' is corrupt: time step {} s, time {} s, step {} or gravity not valid",
            in.source(), dt_, time_, steps_);
    check_time_step(dt_);  // the same guard as at construction
    in.vector(build_position_);
    grain_list_.load(in);
    image_list_.load(in);
    ghosts_.load(in);
    wall_list_.load(in);
    remote_.load(in);
    remote_list_.load(in);
    std::vector<VecD> wall_points;
    in.vector(wall_points);
    require(wall_points.size() == walls_.size(), "checkpoint '{}' has {} walls, the scene {}", in.source(),
            wall_points.size(), walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w) walls_[w].point = wall_points[w];
    // Cross-check the lists against the grain count so that a damaged file cannot index out of range.
    const bool ok = grain_list_.valid(n, n) && image_list_.valid(n, ghosts_.size()) &&
                    wall_list_.valid(n, walls_.size()) && remote_.valid(id_count()) &&
                    (remote_.empty() ? remote_list_.start.empty() && remote_list_.partner.empty()
                                     : remote_list_.valid(n, remote_.size())) &&
                    build_position_.size() == n && ghosts_.valid(n, symmetry_);
    require(ok, "checkpoint '{}' does not match this scene (lists, ghosts or walls out of range)",
            in.source());
  }

  // ---- diagnostics -------------------------------------------------------------------
  EnergyBudget energy() const {
    require_lists_current();
    EnergyBudget e = budget_;  // its elastic terms are zero: they are sums of the state
    e.kinetic = particles_.kinetic_energy();
    e.potential = 0.0;
    // The springs' energy needs only overlaps and histories: the contacts of for_each_contact, in
    // its order and with its tests (so the sums round alike), without its force evaluation. The
    // rows run in blocks on the engine's threads and the blocks' sums are added in block order: on
    // one thread the serial loop's bits (0 + x = x).
    const auto parts =
        map_blocks<RowEnergy>(particles_.size(), step_threads(), [&](std::size_t begin, std::size_t end) {
          return energy_of_rows(std::uint32_t(begin), std::uint32_t(end));
        });
    for (const auto& part : parts) {
      e.potential += part.potential;
      e.elastic_normal += part.normal;
      e.elastic_tangential += part.tangential;
    }
    return e;
  }

  /// Visits every contact with positive overlap: visit(ContactView, tangential history).
  template <class Visit>
  void for_each_contact(Visit&& visit) const {
    for_each_contact_of_rows(0, std::uint32_t(particles_.size()), visit);
  }
  /// The same for the contacts of rows [begin, end) (the grains in storage order), in the same
  /// order: blocks of rows visited on threads and joined in block order give the serial sequence.
  template <class Visit>
  void for_each_contact_of_rows(std::uint32_t begin, std::uint32_t end, Visit&& visit) const {
    require_lists_current();
    const auto& p = particles_;
    for (std::uint32_t i = begin; i < end; ++i) {
      for (std::uint32_t e = grain_list_.begin(i); e < grain_list_.end(i); ++e) {
        const std::uint32_t j = grain_list_.partner[e];
        emit(i, p.position[j], p.velocity[j], p.radius[j], p.inv_mass[j], std::int64_t(j), 0, 1.0,
             grain_list_.history[e], visit);
      }
      for (std::uint32_t e = image_list_.begin(i); e < image_list_.end(i); ++e) {
        const std::uint32_t g = image_list_.partner[e];
        emit(i, ghosts_.position_of(g, symmetry_, p.position), ghosts_.velocity_of(g, symmetry_, p.velocity),
             p.radius[ghosts_.owner[g]], p.inv_mass[ghosts_.owner[g]], std::int64_t(ghosts_.owner[g]),
             ghosts_.transform[g], ghosts_.weight(g, i, symmetry_), image_list_.history[e], visit);
      }
      for (std::uint32_t e = wall_list_.begin(i); e < wall_list_.end(i); ++e) {
        const auto& wall = walls_[wall_list_.partner[e]];
        const double overlap = p.radius[i] - wall.distance(p.position[i]);
        if (overlap <= 0.0) continue;
        const VecD history = to_double(wall_list_.history[e]);
        VecD scratch = history;
        const VecD v_rel = p.velocity[i] - wall.velocity;
        const VecD force = law_.evaluate(wall.normal, overlap, v_rel, p.radius[i], Wall<D>::radius_m,
                                         p.inv_mass[i], scratch, 0.0)
                               .force;
        visit(ContactView<D>{i, -1 - std::int64_t(wall_list_.partner[e]), 0, wall.normal, overlap, force,
                             VecD(p.position[i] - (p.radius[i] - overlap) * wall.normal), 1.0},
              history);
      }
      for (std::uint32_t e = remote_begin(i); e < remote_end(i); ++e) {
        const std::uint32_t r = remote_list_.partner[e];
        emit(i, remote_.position[r], remote_.velocity[r], remote_.radius[r], remote_.inv_mass[r],
             -1 - std::int64_t(walls_.size()) - std::int64_t(r), 0, 0.5, remote_list_.history[e], visit);
      }
    }
  }

  /// Contacts (with positive overlap) per grain, counting both partners of a grain-grain pair.
  double coordination_number() const {
    double count = 0.0;
    for_each_contact(
        [&](const ContactView<D>& c, const VecD&) { count += c.partner >= 0 ? 2.0 * c.weight : 1.0; });
    return particles_.empty() ? 0.0 : count / double(particles_.size());
  }

  std::size_t neighbour_pairs() const {
    return grain_list_.size() + image_list_.size() + remote_list_.size();
  }
  std::size_t ghosts() const {
    return ghosts_.size();
  }
  /// Bytes held per grain by the engine's arrays between list builds: grains, the three lists
  /// with their histories, build positions, images and the threads' overflow buffers (a build
  /// holds its cell grid, the carried histories and a copy of the positions for its duration).
  double bytes_per_particle() const {
    const double n = std::max<double>(1.0, double(particles_.size()));
    double bytes = double(particles_.size()) * (3 * sizeof(VecD) + 2 * sizeof(double) + sizeof(std::int64_t));
    for (const auto* list : {&grain_list_, &image_list_, &wall_list_, &remote_list_})
      bytes += double(list->partner.capacity() * sizeof(std::uint32_t) +
                      list->history.capacity() * sizeof(StoredHistory<D>));
    bytes += double(build_position_.capacity()) * sizeof(build_position_[0]);
    bytes += double(grain_list_.start.capacity() + image_list_.start.capacity() +
                    wall_list_.start.capacity() + remote_list_.start.capacity()) *
             sizeof(std::uint32_t);
    bytes += double(ghosts_.bytes() + remote_.bytes());
    for (const auto& o : overflow_)
      bytes += double(o.force.capacity() * sizeof(VecD) + o.spill.capacity() * sizeof(o.spill[0]));
    return bytes / n;
  }

 private:
  struct PairLimit {
    double dt_crit, t_contact, k_n, m_eff;
  };

  /// Potential and spring energies [J] of some rows (Engine::energy's blocks).
  struct RowEnergy {
    double potential = 0.0, normal = 0.0, tangential = 0.0;
  };
  RowEnergy energy_of_rows(std::uint32_t begin, std::uint32_t end) const {
    RowEnergy sum;
    const auto& p = particles_;
    for (std::uint32_t i = begin; i < end; ++i)
      if (p.inv_mass[i] > 0.0) sum.potential -= gravity_.dot(p.position[i]) / p.inv_mass[i];
    const auto spring = [&](std::uint32_t i, double r_j, double overlap, double weight,
                            const StoredHistory<D>& history) {
      const double r_i = p.radius[i];
      // weight is 1 or 1/2: scaling by it is exact, so a linear spring's terms keep the bits of
      // weight * 0.5 * k_n * overlap^2.
      sum.normal += weight * law_.normal_energy(overlap, r_i, r_j);
      sum.tangential += weight * 0.5 * law_.tangential_stiffness(r_i, r_j) * to_double(history).squaredNorm();
    };
    for (std::uint32_t i = begin; i < end; ++i) {
      for (std::uint32_t k = grain_list_.begin(i); k < grain_list_.end(i); ++k) {
        const std::uint32_t j = grain_list_.partner[k];
        const double dist = VecD(p.position[i] - p.position[j]).norm();
        const double overlap = p.radius[i] + p.radius[j] - dist;
        if (overlap <= 0.0 || dist <= 0.0) continue;
        spring(i, p.radius[j], overlap, 1.0, grain_list_.history[k]);
      }
      for (std::uint32_t k = image_list_.begin(i); k < image_list_.end(i); ++k) {
        const std::uint32_t g = image_list_.partner[k];
        const double r_j = p.radius[ghosts_.owner[g]];
        const double dist = VecD(p.position[i] - ghosts_.position_of(g, symmetry_, p.position)).norm();
        const double overlap = p.radius[i] + r_j - dist;
        if (overlap <= 0.0 || dist <= 0.0) continue;
        spring(i, r_j, overlap, ghosts_.weight(g, i, symmetry_), image_list_.history[k]);
      }
      for (std::uint32_t k = wall_list_.begin(i); k < wall_list_.end(i); ++k) {
        const double overlap = p.radius[i] - walls_[wall_list_.partner[k]].distance(p.position[i]);
        if (overlap <= 0.0) continue;
        spring(i, Wall<D>::radius_m, overlap, 1.0, wall_list_.history[k]);
      }
      // A pair with a remote ghost: this part's half (the other part counts the other).
      for (std::uint32_t k = remote_begin(i); k < remote_end(i); ++k) {
        const std::uint32_t r = remote_list_.partner[k];
        const double dist = VecD(p.position[i] - remote_.position[r]).norm();
        const double overlap = p.radius[i] + remote_.radius[r] - dist;
        if (overlap <= 0.0 || dist <= 0.0) continue;
        spring(i, remote_.radius[r], overlap, 0.5, remote_list_.history[k]);
      }
    }
    return sum;
  }

  // ---- setup checks -------------------------------------------------------------------
  void validate_setup() {
    const auto& p = particles_;
    require(!p.empty(), "the DEM engine needs at least one grain");
    require(settings_.skin_m > 0.0, "neighbour skin {} m must be positive", settings_.skin_m);
    require(settings_.max_overlap_fraction > 0.0 && settings_.max_overlap_fraction <= 1.0,
            "max_overlap_fraction {} must lie in (0, 1]", settings_.max_overlap_fraction);
    // Identities must be distinct and below id_count (0..N-1 for a whole scene): the history
    // carry is indexed by them.
    require(settings_.id_count == 0 || settings_.id_count >= std::int64_t(p.size()),
            "id_count {} is below the engine's {} grains", settings_.id_count, p.size());
    require(settings_.id_count == 0 || settings_.dt_s > 0.0,
            "a part of a scene (id_count {}) needs the scene's time step dt_s: its own grains would pick "
            "their own",
            settings_.id_count);
    std::vector<char> seen(id_count(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto id = p.id[i];
      if (settings_.id_count == 0)
        require(id >= 0 && std::size_t(id) < p.size() && !seen[std::size_t(id)],
                "grain ids must be a permutation of 0..{} (grain {} has id {})", p.size() - 1, i, id);
      else
        require(id >= 0 && std::size_t(id) < id_count() && !seen[std::size_t(id)],
                "grain ids must be distinct and below id_count {} (grain {} has id {})", id_count(), i, id);
      seen[std::size_t(id)] = 1;
    }
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int d = 0; d < D; ++d)
        require(std::isfinite(p.position[i][d]) && std::isfinite(p.velocity[i][d]),
                "grain {} has a non-finite position or velocity", p.id[i]);
  }

  PairLimit stiffest_pair() const {
    const auto& p = particles_;
    // Candidates: the lightest, heaviest, smallest and largest grains (k/m falls with size in
    // every stiffness convention, but check the combinations rather than assume it).
    std::vector<std::size_t> pick(4, 0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.mass(i) < p.mass(pick[0])) pick[0] = i;
      if (p.mass(i) > p.mass(pick[1])) pick[1] = i;
      if (p.radius[i] < p.radius[pick[2]]) pick[2] = i;
      if (p.radius[i] > p.radius[pick[3]]) pick[3] = i;
    }
    PairLimit worst{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0, 0};
    auto consider = [&](double r_a, double m_a, double r_b, double m_b) {
      if (std::isinf(m_a) && std::isinf(m_b)) return;  // two fixed grains: nothing moves
      const double m_eff = std::isinf(m_b) ? m_a : std::isinf(m_a) ? m_b : m_a * m_b / (m_a + m_b);
      const double k = law_.normal_stiffness(r_a, r_b);
      // The stable limit at the stiffest the spring gets before the overlap guard stops the run
      // (a stiffening spring's tangent; k itself for a linear one); the contact time, which sets
      // the default step, at k.
      const double k_top =
          law_.normal_tangent_stiffness(settings_.max_overlap_fraction * std::min(r_a, r_b), r_a, r_b);
      const double omega = std::sqrt(k / m_eff), omega_top = std::sqrt(k_top / m_eff);
      const double xi = std::min(law_.damping_ratio(k, m_eff), 0.999999);
      const double xi_top = std::min(law_.damping_ratio(k_top, m_eff), 0.999999);
      const double dt_crit = 2.0 / omega_top * (std::sqrt(1.0 + xi_top * xi_top) - xi_top);
      const double t_contact = std::numbers::pi / (omega * std::sqrt(1.0 - xi * xi));
      if (dt_crit < worst.dt_crit) worst = {dt_crit, std::min(worst.t_contact, t_contact), k, m_eff};
      worst.t_contact = std::min(worst.t_contact, t_contact);
    };
    for (auto a : pick) {
      for (auto b : pick) consider(p.radius[a], p.mass(a), p.radius[b], p.mass(b));
      if (!walls_.empty())
        consider(p.radius[a], p.mass(a), Wall<D>::radius_m, std::numeric_limits<double>::infinity());
    }
    return worst;
  }

  void check_time_step(double dt_s) const {
    require(dt_s > 0.0 && std::isfinite(dt_s), "time step {} s must be positive and finite", dt_s);
    const auto limit = stiffest_pair();
    if (dt_s > limit.dt_crit && !settings_.allow_unstable_dt)
      fail(
          "time step {:.4g} s exceeds the stable limit {:.4g} s of the stiffest contact (k_n = {:.4g} N/m, "
          "m_eff = {:.4g} kg); lower it, or allow_unstable_dt for a stability study",
          dt_s, limit.dt_crit, limit.k_n, limit.m_eff);
  }

  // ---- neighbour list -----------------------------------------------------------------
  /// Square of the distance [m^2] a grain may move from its position at the list build before
  /// the lists must be rebuilt: half the skin, less a margin for the single-precision copy of the
  /// build positions.
  double rebuild_distance2() const {
    const double half_skin = 0.5 * settings_.skin_m * (1.0 - 1e-3);
    return half_skin * half_skin;
  }
  /// Between prepare_rebuild and the lists' rebuild the grains have moved in their arrays (and in
  /// and out of a part) under the old lists: only the halo and migration calls may run then.
  /// Row i of the remote list ([begin, end) empty when the list has no rows: a whole scene).
  std::uint32_t remote_begin(std::uint32_t i) const {
    return remote_list_.start.empty() ? 0 : remote_list_.begin(i);
  }
  std::uint32_t remote_end(std::uint32_t i) const {
    return remote_list_.start.empty() ? 0 : remote_list_.end(i);
  }
  /// The calls that move grains or ghosts between parts need the scene's ids (id_count).
  void require_part_of_scene() const {
    require(settings_.id_count > 0,
            "this engine holds a whole scene: set EngineSettings::id_count to the "
            "scene's grain count to hold one part of it");
  }
  void require_lists_current() const {
    require(!rebuild_prepared_, "contacts read between prepare_rebuild and the end of the list rebuild");
  }
  /// Stops at the first grain (in storage order) whose position is not finite.
  void check_finite_positions() const {
    const auto& p = particles_;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.position[i].allFinite()) report_non_finite(i);
  }
  /// Threads of a step's loops: the engine's count, or one for a scene too small to share.
  int step_threads() const {
    return particles_.size() >= std::size_t(settings_.min_grains_per_thread) * 2 ? thread_count() : 1;
  }

  [[noreturn]] void report_non_finite(std::size_t i) const {
    fail<NumericalError>("grain {} has a non-finite position or velocity at step {} (t = {:.6g} s)",
                         particles_.id[i], steps_, time_);
  }

  void rebuild() {
    prepare_rebuild();
    complete_rebuild();
  }

  /// Cell size and image reach [m]: the largest pair's contact distance plus the skin (remote
  /// ghosts included: a neighbour's grains may be larger).
  double neighbour_reach() const {
    double r_max = particles_.max_radius();
    for (const double r : remote_.radius) r_max = std::max(r_max, r);
    return 2.0 * r_max + settings_.skin_m;
  }

  /// Ids lie below this (EngineSettings::id_count).
  std::size_t id_count() const {
    return settings_.id_count > 0 ? std::size_t(settings_.id_count) : particles_.size();
  }

  /// Images, cell grid and lists of a prepared rebuild (the histories from carry_).
  void build_lists() {
    auto& p = particles_;
    const std::size_t n = p.size();
    const double reach = neighbour_reach();
    // 4. Ghost images near the symmetry boundaries.
    ghosts_.make(symmetry_, p.position, reach, step_threads());
    // 5. Bin grains, images and remote ghosts together (the grid lives for the build only); build
    //    the half list (grain pairs), the image list, the wall list and the remote list, carrying
    //    the history over.
    std::vector<VecD> all;
    all.reserve(n + ghosts_.size() + remote_.size());
    all.insert(all.end(), p.position.begin(), p.position.end());
    for (std::size_t g = 0; g < ghosts_.size(); ++g)
      all.push_back(ghosts_.position_of(g, symmetry_, p.position));
    all.insert(all.end(), remote_.position.begin(), remote_.position.end());
    CellGrid<D> grid;
    grid.build(std::span<const VecD>(all), reach);
    // Rows are built in contiguous blocks, one per thread (the carry, grid and images are only
    // read); the blocks are joined in order, so the lists are those of one thread, bit for bit.
    const int threads = step_threads();
    const auto rows = [&](int t) { return block_begin(t, threads); };
    const std::array<ContactList<D>*, 4> lists{&grain_list_, &image_list_, &wall_list_, &remote_list_};
    for (auto* list : lists) list->reset(rows(1));
    std::vector<std::array<ContactList<D>, 4>> pieces(std::size_t(threads - 1));
#pragma omp parallel for schedule(static, 1) num_threads(threads) if (threads > 1)
    for (int t = 0; t < threads; ++t) {
      if (t == 0) {
        build_rows(0, rows(1), grid, all, grain_list_, image_list_, wall_list_, remote_list_);
      } else {
        auto& piece = pieces[std::size_t(t - 1)];
        for (auto& list : piece) list.reset(rows(t + 1) - rows(t));
        build_rows(rows(t), rows(t + 1), grid, all, piece[0], piece[1], piece[2], piece[3]);
      }
    }
    for (const auto& piece : pieces)
      for (std::size_t k = 0; k < lists.size(); ++k) lists[k]->append(piece[k]);
    for (auto* list : lists) list->trim();
    if (remote_.empty()) remote_list_ = ContactList<D>{};  // a whole scene keeps no rows (4 bytes a grain)
    build_position_.resize(n);
    for (std::size_t i = 0; i < n; ++i) build_position_[i] = p.position[i].template cast<float>();
    force_rebuild_ = false;
    ++builds_;
  }

  /// Rows [begin, end) of the four lists (grain pairs within the skin, grain-image pairs,
  /// walls, remote ghosts), with the carried histories, appended to `grains`, `images`, `walls`
  /// and `remote` as their rows from 0. `all` holds the grains' positions, then the images', then
  /// the remote ghosts' (as binned in `grid`).
  void build_rows(std::uint32_t begin, std::uint32_t end, const CellGrid<D>& grid,
                  const std::vector<VecD>& all, ContactList<D>& grains, ContactList<D>& images,
                  ContactList<D>& walls, ContactList<D>& remote) const {
    const auto& p = particles_;
    const auto& carry = carry_;
    const std::size_t n = p.size();
    const std::size_t first_remote = n + ghosts_.size();
    const double skin = settings_.skin_m;
    for (std::uint32_t i = begin; i < end; ++i) {
      const VecD xi = p.position[i];
      const double ri = p.radius[i];
      const auto id_i = p.id[i];
      const std::size_t rr_begin = grains.partner.size();
      grid.for_each_near(xi, [&](std::uint32_t k) {
        if (k < n) {
          if (k <= i) return;
          const double cut = ri + p.radius[k] + skin;
          if ((xi - p.position[k]).squaredNorm() < cut * cut) grains.partner.push_back(k);
        } else if (k >= first_remote) {
          const std::size_t r = k - first_remote;
          const double cut = ri + remote_.radius[r] + skin;
          if ((xi - all[k]).squaredNorm() >= cut * cut) return;
          remote.partner.push_back(std::uint32_t(r));
          remote.history.push_back(carry.find(id_i, remote_.id[r], 0, symmetry_));
        } else {
          const std::uint32_t g = k - std::uint32_t(n);
          const std::uint32_t o = ghosts_.owner[g];
          const int t = ghosts_.transform[g];
          if (o < i) return;
          if (o == i && !symmetry_.is_involution(t) && t > symmetry_.transforms()[std::size_t(t)].inverse)
            return;
          const double cut = ri + p.radius[o] + skin;
          if ((xi - all[k]).squaredNorm() >= cut * cut) return;
          images.partner.push_back(g);
          images.history.push_back(carry.find(id_i, p.id[o], t, symmetry_));
        }
      });
      // Sorted partners walk memory forwards; history follows the sort.
      std::sort(grains.partner.begin() + std::ptrdiff_t(rr_begin), grains.partner.end());
      for (std::size_t e = rr_begin; e < grains.partner.size(); ++e)
        grains.history.push_back(carry.find(id_i, p.id[grains.partner[e]], 0, symmetry_));
      grains.close_row(i - begin);
      images.close_row(i - begin);
      remote.close_row(i - begin);
      for (std::uint32_t w = 0; w < walls_.size(); ++w) {
        if (walls_[w].distance(xi) < ri + skin) {
          walls.partner.push_back(w);
          walls.history.push_back(carry.find(id_i, -1 - std::int64_t(w), 0, symmetry_));
        }
      }
      walls.close_row(i - begin);
    }
  }

  double partner_radius(const ContactView<D>& c) const {
    return particles_.radius[std::size_t(c.partner)];
  }

  // Reports one grain contact; the force is re-evaluated (elastic + damping, with the current
  // velocities) without advancing the history, so no per-contact force array is kept.
  template <class Visit>
  void emit(std::uint32_t i, const VecD& x_j, const VecD& v_j, double r_j, double inv_m_j,
            std::int64_t partner, int transform, double weight, const StoredHistory<D>& stored,
            Visit& visit) const {
    const auto& p = particles_;
    const VecD d = p.position[i] - x_j;
    const double dist = d.norm();
    const double overlap = p.radius[i] + r_j - dist;
    if (overlap <= 0.0 || dist <= 0.0) return;
    const VecD normal = d / dist;
    const VecD point = p.position[i] - (p.radius[i] - 0.5 * overlap) * normal;
    const VecD history = to_double(stored);
    VecD scratch = history;
    const VecD v_rel = p.velocity[i] - v_j;
    const VecD force =
        law_.evaluate(normal, overlap, v_rel, p.radius[i], r_j, p.inv_mass[i] + inv_m_j, scratch, 0.0).force;
    visit(ContactView<D>{i, partner, transform, normal, overlap, force, point, weight}, history);
  }

  // ---- forces -----------------------------------------------------------------------
  /// What one thread's share of the contacts adds up to besides forces.
  struct Tally {
    double damping_power = 0.0, friction_loss = 0.0, wall_power = 0.0;
    double worst_overlap = 0.0;  // largest overlap / smaller radius above the limit
    std::int64_t worst_i = -1, worst_j = -1;
    void track(double overlap, double r_small, std::int64_t a, std::int64_t b) {
      const double ratio = overlap / r_small;
      if (ratio > worst_overlap) worst_overlap = ratio, worst_i = a, worst_j = b;
    }
  };

  void compute_forces(double history_dt) {
    require_lists_current();
    auto& p = particles_;
    const std::size_t n = p.size();
    require(std::isfinite(gravity_.squaredNorm()), "gravity must be finite");
    // Rows are split into contiguous blocks, one per thread, of about equal work (plan_blocks),
    // and only thread t writes the forces of its own block. The half lists name partners after
    // the row (j > i, image owners o >= i), so a thread's reactions on later grains go to its
    // overflow (dem::Engine::Overflow), which the later blocks' threads add after a barrier, in
    // thread order: deterministic for a given thread count.
    const int threads = step_threads();
    std::vector<Tally> tallies(static_cast<std::size_t>(threads));
    if (threads == 1) {
      overflow_.clear();
      start_forces(0, std::uint32_t(n));
      Overflow none;
      force_rows(0, std::uint32_t(n), p.force.data(), none, tallies[0], history_dt);
    } else {
      plan_blocks(threads);
#ifdef BLASTGRAN_HAVE_OPENMP
#pragma omp parallel num_threads(threads)
      {
        // OpenMP may grant fewer threads than asked (OMP_THREAD_LIMIT, or a caller's parallel
        // region without nesting): a thread then takes every team-th block. What a block computes
        // does not depend on the thread that runs it, so the forces are a full team's, bit for bit.
        const int team = omp_get_num_threads();
        for (int t = omp_get_thread_num(); t < threads; t += team) {
          const std::uint32_t begin = force_block_[std::size_t(t)], end = force_block_[std::size_t(t) + 1];
          start_forces(begin, end);
          Overflow none;
          Overflow& mine = t + 1 < threads ? overflow_[std::size_t(t)] : none;
          force_rows(begin, end, p.force.data(), mine, tallies[std::size_t(t)], history_dt);
        }
#pragma omp barrier
        for (int t = omp_get_thread_num(); t < threads; t += team) {
          const std::uint32_t begin = force_block_[std::size_t(t)], end = force_block_[std::size_t(t) + 1];
          for (int s = 0; s < t; ++s) {  // the earlier blocks' reactions on this block
            auto& from = overflow_[std::size_t(s)];
            const std::uint32_t lo = std::max(begin, from.first), hi = std::min(end, from.last());
            for (std::uint32_t i = lo; i < hi; ++i) {
              p.force[i] += from.force[i - from.first];
              from.force[i - from.first].setZero();
            }
          }
        }
      }
#endif
      for (auto& o : overflow_) {  // image reactions beyond a buffer, in thread and row order
        for (const auto& [j, f] : o.spill) p.force[j] += f;
        o.spill.clear();
      }
    }
    Tally total;
    for (const auto& t : tallies) {
      total.damping_power += t.damping_power;
      total.friction_loss += t.friction_loss;
      total.wall_power += t.wall_power;
      if (t.worst_overlap > total.worst_overlap) total.track(t.worst_overlap, 1.0, t.worst_i, t.worst_j);
    }
    if (total.worst_i >= 0) report_overlap(total.worst_overlap, total.worst_i, total.worst_j);
    double external_power = 0.0;
    if (external_) external_power = external_(p, time_);
    // Dissipation during the step just taken (power at the half-step velocities).
    budget_.dissipated_damping += total.damping_power * history_dt;
    budget_.dissipated_friction += total.friction_loss;
    budget_.external_work += (total.wall_power + external_power) * history_dt;
  }

  int thread_count() const {
    return resolved_threads(settings_.threads);
  }

  /// Where the reactions of one thread's rows on grains after its block go: a buffer over
  /// [first, last()), the grains its rows' grain pairs reach (sized at each list build), and a
  /// spill list for the rare image contact whose owner lies further on. The default (first =
  /// UINT32_MAX) sends everything to the force array: the single-thread case and the last block.
  struct Overflow {
    std::uint32_t first = std::numeric_limits<std::uint32_t>::max();
    std::vector<VecD> force;                            // N, indexed from `first`
    std::vector<std::pair<std::uint32_t, VecD>> spill;  // (grain, force on it [N])
    std::uint32_t last() const { return first + std::uint32_t(force.size()); }
  };

  /// First row of thread t's block when the rows are split evenly over `threads`.
  std::uint32_t block_begin(int t, int threads) const {
    return std::uint32_t(blastgran::block_begin(particles_.size(), t, threads));
  }

  /// A touching grain pair costs the force loop about this many candidate pairs that do not touch
  /// (the law, the history update and the reaction, against a distance test). Measured on
  /// C-12-220-0.84 at 2 threads, where the blast front's contacts crowd the first rows: with 4 the
  /// first block still took 28 % longer than the second, with 6 the second 8 % longer than the first.
  static constexpr double touching_pair_cost = 5.0;

  /// Splits the rows into one block per thread of about equal force-loop work, and sizes each
  /// thread's overflow buffer to the grains its rows' grain pairs reach (the grains are in cell
  /// order, so that is a few layers of cells past the block). Done once per list build. A row's
  /// work is its candidates plus touching_pair_cost per grain pair that touched at the build
  /// (from the build positions, which a checkpoint keeps: a restart makes the same split).
  void plan_blocks(int threads) {
    if (overflow_build_ == builds_ && overflow_.size() == std::size_t(threads - 1)) return;
    const auto& p = particles_;
    std::vector<double> work(p.size());
    const std::uint32_t n = std::uint32_t(p.size());
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
    for (std::uint32_t i = 0; i < n; ++i) {
      const Vec<D> xi = build_position_[i].template cast<double>();
      double touching = 0.0;
      for (std::uint32_t e = grain_list_.begin(i); e < grain_list_.end(i); ++e) {
        const std::uint32_t j = grain_list_.partner[e];
        const double rsum = p.radius[i] + p.radius[j];
        if ((xi - build_position_[j].template cast<double>()).squaredNorm() < rsum * rsum) touching += 1.0;
      }
      const double candidates = double(grain_list_.end(i) - grain_list_.begin(i)) +
                                double(image_list_.end(i) - image_list_.begin(i)) +
                                double(wall_list_.end(i) - wall_list_.begin(i)) +
                                double(remote_end(i) - remote_begin(i));
      work[i] = 1.0 + candidates + touching_pair_cost * touching;  // 1: the row's own loads and stores
    }
    const auto bounds = balanced_blocks(work, threads);
    force_block_.assign(bounds.begin(), bounds.end());
    overflow_.resize(std::size_t(threads - 1));
    for (int t = 0; t + 1 < threads; ++t) {
      const std::uint32_t begin = force_block_[std::size_t(t)], end = force_block_[std::size_t(t) + 1];
      std::uint32_t reach = end;
      for (std::uint32_t e = grain_list_.begin(begin); e < grain_list_.begin(end); ++e)
        reach = std::max(reach, grain_list_.partner[e] + 1);
      auto& o = overflow_[std::size_t(t)];
      o.first = end;
      o.force.assign(reach - end, VecD::Zero());
      o.force.shrink_to_fit();
      o.spill.clear();
    }
    overflow_build_ = builds_;
  }

  /// Starts the forces of grains [begin, end) at their weight (free grains only: a fixed grain,
  /// of inverse mass 0, takes contact forces that are never applied).
  void start_forces(std::uint32_t begin, std::uint32_t end) {
    auto& p = particles_;
    const bool weightless = (gravity_.array() == 0.0).all();
    for (std::uint32_t i = begin; i < end; ++i)
      p.force[i] = weightless || p.inv_mass[i] <= 0.0 ? VecD::Zero() : VecD(gravity_ / p.inv_mass[i]);
  }

  /// Contact forces of rows [begin, end): grain pairs, grain-image pairs and walls. Forces on
  /// the rows' grains and reactions on partners before `overflow.first` go to `force`, the
  /// reactions on later partners to the overflow buffer.
  void force_rows(std::uint32_t begin, std::uint32_t end, VecD* force, Overflow& overflow, Tally& tally,
                  double history_dt) {
    auto& p = particles_;
    const double limit = settings_.max_overlap_fraction;
    VecD* const buffer = overflow.force.data();
    const std::uint32_t first = overflow.first, last = overflow.last();
    // Grain pairs (half list): the hot loop.
    for (std::uint32_t i = begin; i < end; ++i) {
      const VecD xi = p.position[i], vi = p.velocity[i];
      const double ri = p.radius[i], inv_mi = p.inv_mass[i];
      VecD fi = VecD::Zero();
      for (std::uint32_t e = grain_list_.begin(i); e < grain_list_.end(i); ++e) {
        const std::uint32_t j = grain_list_.partner[e];
        const VecD d = xi - p.position[j];
        const double r2 = d.squaredNorm();
        const double rsum = ri + p.radius[j];
        if (r2 >= rsum * rsum) {
          grain_list_.history[e].setZero();
          continue;
        }
        const double dist = std::sqrt(r2);
        if (dist <= 0.0) {  // coincident centres: no normal; reported after the loop
          tally.track(std::numeric_limits<double>::infinity(), 1.0, i, j);
          continue;
        }
        const VecD normal = d * (1.0 / dist);
        const double overlap = rsum - dist;
        if (overlap > limit * std::min(ri, p.radius[j]))
          tally.track(overlap, std::min(ri, p.radius[j]), i, j);
        const auto c = law_.evaluate(normal, overlap, vi - p.velocity[j], ri, p.radius[j],
                                     inv_mi + p.inv_mass[j], grain_list_.history[e], history_dt);
        fi += c.force;
        (j < first ? force[j] : buffer[j - first]) -= c.force;  // j < last by the buffer's sizing
        tally.damping_power += c.damping_power;
        tally.friction_loss += c.friction_loss;
      }
      force[i] += fi;
    }
    // Grain-image pairs.
    const auto& table = symmetry_.transforms();
    for (std::uint32_t i = begin; i < end; ++i) {
      for (std::uint32_t e = image_list_.begin(i); e < image_list_.end(i); ++e) {
        const std::uint32_t g = image_list_.partner[e];
        const std::uint32_t o = ghosts_.owner[g];
        const auto& image = table[std::size_t(ghosts_.transform[g])];
        const VecD d = p.position[i] - image.apply(p.position[o]);
        const double r2 = d.squaredNorm();
        const double rsum = p.radius[i] + p.radius[o];
        if (r2 >= rsum * rsum) {
          image_list_.history[e].setZero();
          continue;
        }
        const double dist = std::sqrt(r2);
        const VecD normal = d * (1.0 / dist);
        const double overlap = rsum - dist;
        if (overlap > limit * std::min(p.radius[i], p.radius[o]))
          tally.track(overlap, std::min(p.radius[i], p.radius[o]), i, o);
        const bool self_mirror = ghosts_.self_mirror(g, i, symmetry_);
        const auto c =
            law_.evaluate(normal, overlap, VecD(p.velocity[i] - image.linear * p.velocity[o]), p.radius[i],
                          p.radius[o], p.inv_mass[i] + p.inv_mass[o], image_list_.history[e], history_dt);
        force[i] += c.force;
        if (!self_mirror) {
          const VecD reaction = -(image.linear.transpose() * c.force);
          if (o < first)
            force[o] += reaction;
          else if (o < last)
            buffer[o - first] += reaction;
          else
            overflow.spill.emplace_back(o, reaction);
        }
        const double weight = self_mirror ? 0.5 : 1.0;
        tally.damping_power += weight * c.damping_power;
        tally.friction_loss += weight * c.friction_loss;
      }
    }
    // Pairs with remote ghosts: the force on the owned grain only (the other part evaluates the
    // pair too, for its grain), and half the dissipation each. A whole scene has no remote rows and
    // skips the pass.
    const bool remote_rows = !remote_list_.start.empty();
    for (std::uint32_t i = begin; remote_rows && i < end; ++i) {
      for (std::uint32_t e = remote_list_.begin(i); e < remote_list_.end(i); ++e) {
        const std::uint32_t r = remote_list_.partner[e];
        const VecD d = p.position[i] - remote_.position[r];
        const double r2 = d.squaredNorm();
        const double rsum = p.radius[i] + remote_.radius[r];
        if (r2 >= rsum * rsum) {
          remote_list_.history[e].setZero();
          continue;
        }
        const double dist = std::sqrt(r2);
        if (dist <= 0.0) {
          tally.track(std::numeric_limits<double>::infinity(), 1.0, i, std::int64_t(p.size() + r));
          continue;
        }
        const double overlap = rsum - dist;
        const double r_small = std::min(p.radius[i], remote_.radius[r]);
        if (overlap > limit * r_small) tally.track(overlap, r_small, i, std::int64_t(p.size() + r));
        const auto c = law_.evaluate(d * (1.0 / dist), overlap, VecD(p.velocity[i] - remote_.velocity[r]),
                                     p.radius[i], remote_.radius[r], p.inv_mass[i] + remote_.inv_mass[r],
                                     remote_list_.history[e], history_dt);
        force[i] += c.force;
        tally.damping_power += 0.5 * c.damping_power;
        tally.friction_loss += 0.5 * c.friction_loss;
      }
    }
    // Walls.
    for (std::uint32_t i = begin; i < end; ++i) {
      for (std::uint32_t e = wall_list_.begin(i); e < wall_list_.end(i); ++e) {
        const auto& wall = walls_[wall_list_.partner[e]];
        const double overlap = p.radius[i] - wall.distance(p.position[i]);
        if (overlap <= 0.0) {
          wall_list_.history[e].setZero();
          continue;
        }
        if (overlap > limit * p.radius[i])
          tally.track(overlap, p.radius[i], i, -1 - std::int64_t(wall_list_.partner[e]));
        const auto c = law_.evaluate(wall.normal, overlap, p.velocity[i] - wall.velocity, p.radius[i],
                                     Wall<D>::radius_m, p.inv_mass[i], wall_list_.history[e], history_dt);
        force[i] += c.force;
        tally.wall_power += c.force.dot(wall.velocity);  // the wall pushes the grain along its motion
        tally.damping_power += c.damping_power;
        tally.friction_loss += c.friction_loss;
      }
    }
  }

  [[noreturn]] void report_overlap(double ratio, std::int64_t i, std::int64_t j) const {
    const auto& p = particles_;
    const VecD x = p.position[std::size_t(i)];
    // j: a grain index, n + k for remote ghost k, or -1 - wall index.
    const std::size_t n = p.size();
    std::string partner = j < 0 ? fmt::format("wall {}", -1 - j)
                          : std::size_t(j) < n
                              ? fmt::format("grain {}", p.id[std::size_t(j)])
                              : fmt::format("grain {} (of another part)", remote_.id[std::size_t(j) - n]);
    fail<NumericalError>(
        "overlap of grain {} with {} is {:.3g} of the smaller radius, above the limit {:.3g} "
        "(at x = {:.6g} m, step {}, t = {:.6g} s): the time step is too large or the grains too soft",
        p.id[std::size_t(i)], partner, ratio, settings_.max_overlap_fraction, x[0], steps_, time_);
  }

  ParticleSet<D> particles_;
  Law law_;
  EngineSettings settings_;
  Symmetry<D> symmetry_;
  std::vector<Wall<D>> walls_;
  VecD gravity_ = VecD::Zero();
  std::function<double(ParticleSet<D>&, double)> external_;
  std::vector<Overflow> overflow_;          // threads 0..T-2: reactions on later blocks (compute_forces)
  std::int64_t overflow_build_ = -1;        // the list build the blocks and overflow buffers were planned for
  std::vector<std::uint32_t> force_block_;  // first row of each thread's block, then the row count

  double dt_ = 0.0, time_ = 0.0;
  std::int64_t steps_ = 0, builds_ = 0;
  bool force_rebuild_ = false;
  EnergyBudget budget_;

  // Positions at the last list build, in single precision (only compared with skin/2 = 50 um;
  // float resolves 1e-8 m at 0.1 m): 12 bytes a grain saved.
  std::vector<Eigen::Matrix<float, D, 1>> build_position_;
  // Candidate contacts by row i, with their tangential history: grain pairs (half list,
  // partner j > i), grain-image pairs (partner a ghost index) and walls (partner a wall index).
  ContactList<D> grain_list_, image_list_, wall_list_;
  GhostImages<D> ghosts_;  // images of the grains near the symmetry boundaries
  // Part of a decomposed scene: the other parts' grains near this one, and the candidate
  // contacts of owned grains with them (partner a remote ghost index). Empty for a whole scene.
  RemoteGhosts<D> remote_;
  ContactList<D> remote_list_;  // no rows at all while there are no remote ghosts
  // Between prepare_rebuild and complete_rebuild: the histories saved and the grains reordered.
  HistoryCarry<D> carry_;
  bool rebuild_prepared_ = false;
};

}  // namespace blastgran::dem
