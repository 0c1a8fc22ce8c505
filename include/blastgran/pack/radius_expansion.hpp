#pragma once
// The radius-expansion packer of the paper (Sec. 3, Fig. 3): "A population of particles, with
// artificially small radii that ensure no particle overlap, is randomly created within the
// specified domain. Then, all particles are expanded until the specified parcel size
// distribution and desired packing fraction, phi_0, are both satisfied. After each incremental
// expansion, we examine the overlap between adjacent particles. For the pairs with an overlap,
// we either assign random small displacements to them or shrink their diameters."
//
// Pipeline (named stages):
//  1. draw target diameters from the size distribution until their volume is phi_0 V (the
//     count N is whatever the distribution gives; the last grain is kept only if that brings
//     the total closer to the target, so |phi - phi_0| <= v_grain / (2 V));
//  2. place the grains uniformly at random with every radius scaled by s0 so that the
//     fraction is phi_start (default 0.25); the first relaxation makes them non-overlapping;
//  3. expand: s -> s (1 + g), then remove the overlaps by displacements. Instead of random
//     trial displacements the grains move down the gradient of the overlap energy
//     E = sum delta^2 / 2 with FIRE (Bitzek et al., PRL 97, 170201, 2006), a DEM-like relaxation
//     (grains pushed apart along their contact normals, with inertia and adaptive damping).
//     An expansion is relaxed until the rms overlap is below stage_tolerance d_mean; the step g
//     adapts to how hard the last relaxation was. Near the target, touching grains exchange
//     sizes where that lowers E (zero-temperature swap moves): a large grain in a tight spot
//     trades with a smaller neighbour, which delays jamming without changing the sizes drawn;
//  4. when a relaxation stalls (jammed), swap again or, if no swap helps, give every grain a
//     random small displacement (the paper's first remedy), up to max_shakes times;
//  5. at s = 1, relax until the largest overlap is below relax_tolerance d_mean (or stalls),
//     then shrink each grain by the largest overlap it still has (the paper's second remedy),
//     which makes the packing overlap-free (to 1e-12 d_mean).
// The achieved fraction must be within phi_tolerance of phi_0 (after shrinking, or when the
// grains jam below s = 1 and every remedy is spent: then all radii carry the factor s < 1,
// which the d_mean_m of the result shows). Otherwise the packer throws InputError with the
// highest fraction reached: the target is above the random close packing of this size
// distribution in this domain (0.84 in a 2D ring is right at it, 0.68 in 3D beyond it).
//
// Route `overlap` (PackingOptions::route; issue 15, the shells at phi0 = 0.68 above random close
// packing): stages 1-4 as above; once the grains jam and every remedy is spent, the radii jump to
// their full size (s = 1) and FIRE takes the grains to the nearest minimum of the overlap energy,
// which spreads the excess volume over all contacts as the smallest residual overlaps this
// configuration allows (the nominal fraction counts the overlapped lenses twice). Grains are then
// shrunk by their overlap with a wall only (walls stay hard: the charge and the free surface), and
// the largest pair overlap must stay below max_residual_overlap d_mean. Below jamming the route
// ends as the default one does, minus the pair shrink. overlap_statistics.hpp reports what it leaves.
//
// Contacts include symmetry images (symmetry_images.hpp), so periodic and mirror boundaries are
// exactly those of the DEM engine; periodic grains wrap. The random draws are sequential
// (blastgran::Rng) and the relaxation's sums have a fixed order on any thread count
// (PackingOptions::threads), so one seed gives one packing, bit for bit.
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/rng.hpp>
#include <blastgran/core/timer.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/pack/domain.hpp>
#include <blastgran/pack/overlap.hpp>
#include <blastgran/pack/size_distribution.hpp>
#include <blastgran/pack/symmetry_images.hpp>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <functional>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace blastgran::pack {

/// Where a packing stands, for a progress display (PackingOptions::progress).
struct PackProgress {
  std::size_t steps = 0;       // relaxation steps so far (Packing::iterations at the end)
  std::size_t expansions = 0;  // expansion steps so far
  double phi = 0.0;            // packing fraction at the current radius scale
  double phi_target = 0.0;     // phi0
  std::size_t grains = 0;
  double wall_s = 0.0;  // since the packing started [s]
};

/// Called during a packing about every PackingOptions::progress_interval_s of wall time; it may
/// throw (e.g. blastgran::Interrupted) to cancel the packing, which then ends by that exception.
using PackProgressCallback = std::function<void(const PackProgress&)>;

/// How the packer ends: overlap-free (the default: shrink the overlapping grains) or with residual
/// pair overlaps at a minimum of the overlap energy (a fraction above jamming, see the header).
enum class PackingRoute { overlap_free, overlap };

/// Largest pair overlap [d_mean] the overlap route may be asked to leave (its bound's upper limit).
inline constexpr double largest_residual_overlap = 0.2;

/// Blocks of rows of a large packing's relaxation (PackingOptions::min_blocked_grains): the most
/// threads it can use.
inline constexpr int packing_blocks = 16;

struct PackingOptions {
  double phi_target = 0.6;  // grain volume / domain volume
  PackingRoute route = PackingRoute::overlap_free;
  double max_residual_overlap = 0.05;       // route overlap: largest pair overlap accepted [d_mean]
  std::size_t overlap_iterations = 20'000;  // route overlap: longest relaxation at full size
  // Route overlap: wall spring / pair spring past jamming, so that the walls take little of the
  // excess volume (shrinking the grains by their wall overlap costs fraction). 16 keeps the FIRE
  // step stable: omega^2 = 16 + z with z ~ 6 contacts, dt_max 0.3 < 2 / omega = 0.43.
  double overlap_wall_stiffness = 16.0;
  std::uint64_t seed = 1;
  // OpenMP threads of the relaxation (0: all cores). They never change the packing: from
  // min_blocked_grains grains on the relaxation runs in packing_blocks blocks of rows, whose
  // partial sums join in block order on any thread count; below it, on one thread, as the serial
  // packer always did (a sweep of fewer grains, about 30 ns each, would not pay for the threads'
  // start and two barriers).
  int threads = 1;
  std::size_t min_blocked_grains = 20'000;
  double phi_start = 0.25;          // fraction of the initial small grains
  double stage_tolerance = 5e-3;    // overlap left between expansion steps [d_mean]
  double relax_tolerance = 1e-4;    // overlap left before the final shrink [d_mean]
  double overlap_tolerance = 1e-6;  // max overlap accepted after packing [d_mean]
  double phi_tolerance = 0.005;     // accepted shortfall of the achieved fraction (issue 3's bound)
  // Further shortfall accepted only once every remedy is spent (so packings that reach
  // phi_tolerance are unchanged): the wall layer of mirror lines, mirror_wall_allowance().
  double wall_allowance = 0.0;
  double skin = 0.0;      // neighbour-list skin [d_mean]; 0: 0.2 in 2D, 0.1 in 3D (3D: 22 % faster than 0.2)
  bool stage_rms = true;  // stage_tolerance bounds the rms overlap, not the largest
  double fire_dt_max = 0.3;                    // largest FIRE step [sqrt(m/k)]
  std::size_t max_iterations = 2'000'000;      // relaxation steps over the whole run
  std::size_t stage_iterations = 3'000;        // relaxation steps without progress = jammed
  std::size_t final_stall_iterations = 1'000;  // the same at full size (then shrinking finishes)
  std::size_t final_iterations = 4'000;        // longest relaxation at full size before shrinking
  int swap_sweeps = 1;                         // swap sweeps per expansion (each stops when none swap)
  double swap_from = 0.8;                      // ... once phi exceeds this fraction of the target
  bool swap_every_expansion = true;            // size swaps after every expansion, not only when jammed
  std::size_t max_shakes = 10;                 // random-displacement rounds allowed when jammed
  double shake_amplitude = 0.05;               // of the random displacements [d_mean]
  std::size_t max_particles = 50'000'000;
  double max_growth = 0.01;      // largest relative radius increase per expansion
  std::size_t easy_steps = 50;   // a relaxation this short speeds the expansion up
  std::size_t hard_steps = 500;  // one this long slows it down
  /// Progress report, called from the relaxation loop (the clock is read every
  /// progress_check_steps steps); nothing it does changes the packing, bit for bit.
  PackProgressCallback progress;
  double progress_interval_s = 0.5;       // wall time between two calls [s]
  std::size_t progress_check_steps = 16;  // relaxation steps between two looks at the clock

  /// Quasi-static preset: every expansion relaxed until the largest overlap (not the rms) is
  /// below 2e-3 d_mean, longer final relaxation. C-12-50-0.84 (1/16 sector, 6 seeds): phi0
  /// 0.8382 (min 0.8371) in 28 thousand steps, against 0.8364 (min 0.8353) in 7 thousand with
  /// the defaults: about 4x the time for +0.002 in phi0 near random close packing.
  static PackingOptions careful(double phi0, std::uint64_t seed = 1) {
    PackingOptions o;
    o.phi_target = phi0;
    o.seed = seed;
    o.stage_rms = false;
    o.stage_tolerance = 2e-3;
    o.hard_steps = 1000;
    o.final_iterations = 8000;
    o.final_stall_iterations = 2000;
    return o;
  }
};

template <int D>
struct Packing {
  std::vector<Vec<D>> position;  // m
  std::vector<double> radius;    // m
  double phi_target = 0.0;
  double phi_achieved = 0.0;   // sum of grain volumes / domain volume
  double max_overlap_m = 0.0;  // largest overlap (0 if none), images and walls included
  double d_mean_m = 0.0, d_std_m = 0.0;
  double wall_s = 0.0;
  std::size_t iterations = 0, expansions = 0, neighbour_builds = 0;

  std::size_t size() const { return position.size(); }

  /// The grains as a ParticleSet at rest, with masses for material density rho [kg/m^3].
  dem::ParticleSet<D> to_particles(double density_kg_m3, bool sphere_mass_in_2d = false) const {
    dem::ParticleSet<D> set;
    set.reserve(size());
    for (std::size_t i = 0; i < size(); ++i)
      set.add(position[i], Vec<D>::Zero(), radius[i],
              dem::grain_mass<D>(radius[i], density_kg_m3, sphere_mass_in_2d), std::int64_t(i));
    return set;
  }
};

/// Sum of grain volumes over the domain volume.
template <int D>
double packing_fraction(const Domain<D>& domain, std::span<const double> radius) {
  double volume = 0.0;
  for (double r : radius) volume += dem::grain_volume<D>(r);
  return volume / domain.volume();
}

/// The statistics the packer reports of a packing in `domain`: its fraction, largest overlap
/// (images and walls included) and the mean and sample standard deviation of the diameters. Also
/// for packings made elsewhere (scene::BuriedBlast(options, packing)), so they compare bit for bit.
template <int D>
void measure_packing(const Domain<D>& domain, Packing<D>& p) {
  p.phi_achieved = packing_fraction<D>(domain, p.radius);
  p.max_overlap_m = std::max(0.0, max_overlap<D>(domain, p.position, p.radius));
  double sum = 0.0, sum2 = 0.0;
  for (double r : p.radius) {
    sum += 2.0 * r;
    sum2 += 4.0 * r * r;
  }
  const double n = double(p.radius.size());
  p.d_mean_m = sum / n;
  p.d_std_m = std::sqrt(std::max(0.0, sum2 / n - p.d_mean_m * p.d_mean_m) * n / std::max(1.0, n - 1));
}

/// Thickness of the wall layer's missing fraction at a mirror line [mean grain diameters]: a
/// mirror line acts on the grains as a frictionless wall (a grain cannot straddle its image), and
/// the grains next to it pack less densely. Measured on C-12-50-0.84 (22.5 deg, seed 1): a
/// rotationally periodic sector reached 0.8359, the mirror wedge 0.8316 at the same settings, a
/// deficit of 0.058 d_mean x phi0 per unit length of mirror line (C-12-84-0.84: about 0.045),
/// while the wedge's interior (3 d from every wall) is at 0.85; 0.08 keeps a third above the largest.
inline constexpr double mirror_wall_layer_diameters = 0.08;

/// The shortfall the mirror lines of a 2D ring wedge add to the full ring's: phi0 x 0.08 d_mean
/// x their length 2 (R_out - R_in) / the wedge's area (0 for other domains; 3D mirror planes are
/// not covered: their shells fail for another reason, phi0 above random close packing).
template <int D>
double mirror_wall_allowance(const Domain<D>& domain, double phi0, double d_mean_m) {
  if constexpr (D == 2) {
    if (domain.shape() == Domain<D>::Shape::annulus &&
        domain.symmetry().kind() == dem::Symmetry<D>::Kind::mirror)
      return phi0 * mirror_wall_layer_diameters * d_mean_m * 2.0 * (domain.r_out() - domain.r_in()) /
             domain.volume();
  }
  return 0.0;
}

namespace detail {

template <int D>
class RadiusExpansion {
 public:
  RadiusExpansion(const Domain<D>& domain, const SizeDistribution& sizes, const PackingOptions& options)
      : domain_(domain), options_(options), rng_(options.seed) {
    require(options.threads >= 0 && options.threads <= 1024, "packing threads = {} must lie in [0, 1024]",
            options.threads);
    draw_sizes(sizes);
    place();
  }

  /// What one sweep and the moving sweep after it give (SweepCheck).
  struct SweepCheck {
    std::vector<std::uint32_t> pair_start, partner;  // the real pairs' rows
    std::size_t image_pairs = 0;
    std::vector<Vec<D>> force, moved_x, moved_force;  // N (unit stiffness), m, N
    double energy2 = 0.0, moved_energy2 = 0.0;        // m^2
    double worst = 0.0, power = 0.0, f2 = 0.0, v2 = 0.0, moved2 = 0.0;
  };
  /// For the tests of the blocked sweep against the serial rows: from the grains as they are
  /// (after construction: the random start, full of overlaps), a fresh list, one sweep, then a
  /// moving sweep with the FIRE move (keep, mix, dt).
  SweepCheck check_sweep(double keep, double mix, double dt) {
    rebuild();
    for (auto& f : force_) f.setZero();
    SweepCheck c;
    c.pair_start = pair_start_, c.partner = partner_, c.image_pairs = image_pairs_.size();
    sweep<false>(Move{});
    c.force = force_;
    c.energy2 = energy2_;
    const Sweep moved = sweep<true>(Move{keep, mix, dt});
    c.moved_x = x_, c.moved_force = force_, c.moved_energy2 = energy2_, c.moved2 = moved2_;
    c.worst = moved.worst, c.power = moved.power, c.f2 = moved.f2, c.v2 = moved.v2;
    return c;
  }

  Packing<D> run() {
    WallTimer timer;
    double growth = 0.01;  // relative radius increase per expansion
    while (true) {
      const bool last = scale_ >= 1.0;
      const auto [converged, steps] =
          last ? relax(options_.relax_tolerance, false, options_.final_stall_iterations,
                       overlap_route() ? options_.overlap_iterations : options_.final_iterations)
               : relax(options_.stage_tolerance, options_.stage_rms, options_.stage_iterations);
      if (!converged) {
        // Jammed. At full size with small overlaps left, shrinking finishes the packing (the
        // overlap route keeps them: it ends at the minimum the relaxation found).
        if (last && (overlap_route() || finish_acceptable())) break;
        // Otherwise the paper's remedies: trade sizes between neighbours (swap_sizes) or, when
        // no trade helps, random small displacements; then relax again.
        if (shakes_ < options_.max_shakes && iterations_ < options_.max_iterations) {
          if (swap_sizes() == 0) shake();
          ++shakes_;
          continue;
        }
        // Out of remedies: accept if within phi_tolerance + wall_allowance, else report; the
        // overlap route goes to full size at once and relaxes there.
        if (overlap_route()) {
          wall_stiffness_ = options_.overlap_wall_stiffness;
          set_scale(1.0);
          ++expansions_;
          continue;
        }
        if (finish_acceptable(options_.wall_allowance)) break;
        jammed();
      }
      if (last) break;
      growth = steps < options_.easy_steps   ? std::min(options_.max_growth, growth * 1.3)
               : steps > options_.hard_steps ? std::max(1e-6, growth * 0.5)
                                             : growth;
      set_scale(std::min(1.0, scale_ * (1.0 + growth)));
      if (options_.swap_every_expansion && phi_at_scale() >= options_.swap_from * options_.phi_target)
        for (int sweep = 0; sweep < options_.swap_sweeps && swap_sizes() > 0; ++sweep) {
        }
      ++expansions_;
    }
    if (overlap_route())
      shrink_wall_overlaps();
    else
      shrink_overlapping();
    wrap_all();
    Packing<D> result;
    result.position = x_;
    result.radius = radius_;
    result.phi_target = options_.phi_target;
    measure_packing<D>(domain_, result);
    result.iterations = iterations_;
    result.expansions = expansions_;
    result.neighbour_builds = builds_;
    // The remedies, cheapest first: accept the fraction reached, another realisation, a lower phi0.
    require(
        result.phi_achieved >= options_.phi_target - options_.phi_tolerance - options_.wall_allowance,
        "packing: phi0 = {} reached only {:.5f} in {} (shortfall {:.4f} > tolerance {} + mirror wall "
        "allowance "
        "{:.4f}); remedies: a phi "
        "tolerance of at least {:.3f} (--phi-tolerance), another seed (--seed), or a phi0 of at most {:.3f} "
        "in the label",
        options_.phi_target, result.phi_achieved, domain_.describe(),
        options_.phi_target - result.phi_achieved, options_.phi_tolerance, options_.wall_allowance,
        std::ceil(1000.0 * (options_.phi_target - result.phi_achieved - options_.wall_allowance)) / 1000.0,
        std::floor(1000.0 * result.phi_achieved) / 1000.0);
    if (overlap_route())
      require(result.max_overlap_m <= options_.max_residual_overlap * d_mean_,
              "packing (route overlap): largest overlap {:.4f} d_mean left at phi0 = {} exceeds the bound {} "
              "d_mean; remedies: a larger bound (--packing-max-overlap) or a lower phi0",
              result.max_overlap_m / d_mean_, options_.phi_target, options_.max_residual_overlap);
    else if (result.max_overlap_m > options_.overlap_tolerance * d_mean_)
      fail<NumericalError>("packing: overlap {:.3e} m left after packing exceeds {} d_mean (internal error)",
                           result.max_overlap_m, options_.overlap_tolerance);
    result.wall_s = timer.seconds();
    return result;
  }

 private:
  struct Pair {
    std::uint32_t i, j, transform;  // transform 0: real pair i < j; else grain i with image of j
  };

  // ---- stage 1 and 2 ----------------------------------------------------------------------
  void draw_sizes(const SizeDistribution& sizes) {
    require(options_.phi_target > 0.0 && options_.phi_target < (D == 2 ? 0.9069 : 0.7405),
            "packing fraction phi0 = {} must lie in (0, {}) (the densest {} packing)", options_.phi_target,
            D == 2 ? 0.9069 : 0.7405, D == 2 ? "disc" : "sphere");
    require(options_.max_residual_overlap > 0.0 && options_.max_residual_overlap <= largest_residual_overlap,
            "packing: the overlap bound {} d_mean must lie in (0, {}]", options_.max_residual_overlap,
            largest_residual_overlap);
    require(options_.phi_start > 0.0 && options_.phi_start <= options_.phi_target,
            "packing: phi_start = {} must lie in (0, phi0 = {}]", options_.phi_start, options_.phi_target);
    const double target_volume = options_.phi_target * domain_.volume();
    const double expected = target_volume / sizes.mean_grain_volume<D>();
    require(options_.progress_check_steps >= 1, "packing: progress_check_steps must be >= 1");
    require(std::isfinite(expected) && expected <= double(options_.max_particles),
            "packing: about {:.0f} grains needed in {}, above the limit of {}", expected, domain_.describe(),
            options_.max_particles);
    target_radius_.reserve(std::size_t(expected * 1.01) + 8);
    double volume = 0.0;
    while (true) {
      const double d = sizes.sample(rng_);
      const double v = dem::grain_volume<D>(0.5 * d);
      if (volume + 0.5 * v > target_volume) break;
      volume += v;
      target_radius_.push_back(0.5 * d);
    }
    require(target_radius_.size() >= 2, "packing: {} holds fewer than two grains at phi0 = {}",
            domain_.describe(), options_.phi_target);
    double sum = 0.0;
    for (double r : target_radius_) {
      sum += 2.0 * r;
      r_max_target_ = std::max(r_max_target_, r);
    }
    d_mean_ = sum / double(target_radius_.size());
    nominal_phi_ = volume / domain_.volume();
  }

  void place() {
    const std::size_t n = target_radius_.size();
    x_.resize(n);
    for (auto& x : x_) x = domain_.sample_point(rng_);
    v_.assign(n, Vec<D>::Zero());
    force_.assign(n, Vec<D>::Zero());
    radius_.resize(n);
    set_scale(std::pow(options_.phi_start / nominal_phi_, 1.0 / D));
  }

  void set_scale(double s) {
    scale_ = std::min(1.0, s);
    for (std::size_t i = 0; i < radius_.size(); ++i) radius_[i] = scale_ * target_radius_[i];
  }
  double phi_at_scale() const { return nominal_phi_ * std::pow(scale_, D); }

  // ---- neighbour list with symmetry images ------------------------------------------------
  void wrap_all() {
    if (domain_.symmetry().kind() == dem::Symmetry<D>::Kind::none) return;
    for (std::size_t i = 0; i < x_.size(); ++i) domain_.symmetry().wrap(x_[i], v_[i]);
  }

  void rebuild() {
    wrap_all();
    const double skin = skin_fraction() * d_mean_;
    const double r_max = scale_ * r_max_target_;
    const double cutoff = 2.0 * r_max + skin;
    // Reorder the grains by cell so that neighbours sit close in memory.
    dem::CellGrid<D> real_grid;
    build_grid<D>(real_grid, x_, cutoff);
    std::vector<std::uint32_t> order(real_grid.order().begin(), real_grid.order().end());
    permute(order);

    images_ = symmetry_images(domain_.symmetry(), std::span<const Vec<D>>(x_), cutoff, list_threads());
    std::vector<Vec<D>> points(x_);
    for (const auto& image : images_) points.push_back(image.position);
    build_grid<D>(grid_, points, cutoff);
    // Real pairs (i, j > i) as rows of partners j per grain i: 4 bytes a pair in the
    // memory-bound force loop. Image pairs keep their transform, also in order of i.
    // Rows are searched in blocks on the threads and joined in block order: the lists of the
    // serial search, whatever the thread count.
    const std::size_t n = x_.size();
    struct Rows {
      std::vector<std::uint32_t> partner, count;  // partners of the block's rows; per row
      std::vector<Pair> image_pairs;
    };
    auto blocks = map_blocks<Rows>(n, list_threads(), [&](std::size_t begin, std::size_t end) {
      Rows rows;
      rows.count.reserve(end - begin);
      for (std::size_t i = begin; i < end; ++i) {
        const std::size_t before = rows.partner.size();
        grid_.for_each_near(x_[i], [&](std::uint32_t p) {
          if (p < n && p <= i) return;
          const std::uint32_t j = p < n ? p : images_[p - n].source;
          const double reach = radius_[i] + radius_[j] + skin;
          if ((points[p] - x_[i]).squaredNorm() >= reach * reach) return;
          if (p < n)
            rows.partner.push_back(j);
          else
            rows.image_pairs.push_back({std::uint32_t(i), j, images_[p - n].transform});
        });
        rows.count.push_back(std::uint32_t(rows.partner.size() - before));
      }
      return rows;
    });
    pair_start_.assign(n + 1, 0);
    partner_.clear();
    image_pairs_.clear();
    std::size_t row = 0;
    for (auto& rows : blocks) {
      if (blocks.size() == 1) {  // one block: its lists are the lists
        partner_.swap(rows.partner);
        image_pairs_.swap(rows.image_pairs);
      } else {
        partner_.insert(partner_.end(), rows.partner.begin(), rows.partner.end());
        image_pairs_.insert(image_pairs_.end(), rows.image_pairs.begin(), rows.image_pairs.end());
      }
      for (const std::uint32_t count : rows.count) {
        pair_start_[row + 1] = pair_start_[row] + count;
        ++row;
      }
    }
    // Grains that can touch a wall before the next rebuild.
    wall_grains_.clear();
    for (std::size_t i = 0; i < n; ++i)
      if (domain_.wall_depth(x_[i]) < radius_[i] + skin) wall_grains_.push_back(std::uint32_t(i));
    x_built_ = x_;
    scale_built_ = scale_;
    moved2_ = 0.0;
    stale_ = false;
    ++builds_;
  }

  double skin_fraction() const { return options_.skin > 0.0 ? options_.skin : (D == 2 ? 0.2 : 0.1); }

  template <class T>
  static void apply_order(std::vector<T>& values, std::span<const std::uint32_t> order) {
    std::vector<T> sorted(values.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = values[order[k]];
    values.swap(sorted);
  }
  void permute(std::span<const std::uint32_t> order) {
    apply_order(x_, order);
    apply_order(v_, order);
    apply_order(radius_, order);
    apply_order(target_radius_, order);
  }

  /// The list holds every pair that can touch while 2 (largest displacement) + 2 (largest
  /// growth) stays below the skin; moves outside relax() (shakes, swaps) force a rebuild.
  bool needs_rebuild() const {
    if (stale_ || x_built_.size() != x_.size()) return true;
    const double grown = (scale_ - scale_built_) * r_max_target_;
    return 2.0 * std::sqrt(moved2_) + 2.0 * grown >= skin_fraction() * d_mean_;
  }

  /// Every listed pair in the order of the force loop: real pairs (transform 0) by grain i,
  /// then the image pairs.
  std::vector<Pair> listed_pairs() const {
    std::vector<Pair> pairs;
    pairs.reserve(partner_.size() + image_pairs_.size());
    for (std::size_t i = 0; i + 1 < pair_start_.size(); ++i)
      for (std::uint32_t k = pair_start_[i]; k < pair_start_[i + 1]; ++k)
        pairs.push_back({std::uint32_t(i), partner_[k], 0u});
    pairs.insert(pairs.end(), image_pairs_.begin(), image_pairs_.end());
    return pairs;
  }

  // ---- forces of the overlap energy -------------------------------------------------------
  /// max(0, x) without a branch (maxsd): whether a listed pair touches is hard to predict.
  static double positive_part(double x) {
#if defined(__SSE2__)
    return _mm_cvtsd_f64(_mm_max_sd(_mm_set_sd(x), _mm_setzero_pd()));
#else
    return std::max(0.0, x);
#endif
  }

  /// The FIRE move of the last step: v <- keep v + (mix + dt) f, x <- x + dt v (unit mass).
  struct Move {
    double keep = 0.0, mix = 0.0, dt = 0.0;
  };
  struct Sweep {
    double worst;          // largest overlap [m]
    double power, f2, v2;  // sums of f.v, |f|^2, |v|^2 over the grains
  };
  /// What a block of rows adds up in a sweep (one block: the whole list, on one thread).
  struct RowSums {
    double worst = 0.0, energy2 = 0.0;  // largest overlap [m]; real pairs' sum of overlap^2 [m^2]
    double power = 0.0, f2 = 0.0, v2 = 0.0, moved2 = 0.0;
    std::vector<double> image_energy2, wall_energy2;  // the image and wall terms of E [m^2], in row order
  };
  /// Reactions of a block's rows on the grains [first, first + force.size()) past its last row.
  struct Overflow {
    std::size_t first = 0;
    std::vector<Vec<D>> force;
  };

  /// The move of one grain; returns its squared displacement since the list was built [m^2].
  static double move_grain(Vec<D>& x, Vec<D>& v, Vec<D>& force, const Vec<D>& built, const Move& move) {
    v = move.keep * v + move.mix * force + move.dt * force;
    x += move.dt * v;
    force.setZero();
    return (x - built).squaredNorm();
  }

  /// Threads of the list builds (the same lists on any count): the relaxation's, above the blocked size.
  int list_threads() const {
    return blocked() ? relax_threads() : 1;
  }
  /// Threads of the relaxation: the option's count (0: all cores); never more than the blocks.
  int relax_threads() const {
    return std::min(resolved_threads(options_.threads), packing_blocks);
  }
  bool blocked() const {
    return x_.size() >= options_.min_blocked_grains;
  }

  /// One pass over the grains that fills force_ = -grad E (unit stiffness), energy2_ and the FIRE
  /// sums: the serial rows below min_blocked_grains, blocked_sweep from there on.
  template <bool Moving>
  Sweep sweep(const Move& move) {
    if (blocked()) return blocked_sweep<Moving>(move);
    block_sums_.resize(1);
    rows<Moving, false>(0, x_.size(), move, block_sums_[0], nullptr);
    return joined_sums<Moving>();
  }

  /// The blocks' sums joined in block order: E's real-pair terms, then its image and its wall
  /// terms, as separate loops would add them (one block: its own sums, bit for bit, as 0 + x = x).
  template <bool Moving>
  Sweep joined_sums() {
    Sweep total{0.0, 0.0, 0.0, 0.0};
    double energy2 = 0.0, moved2 = 0.0;
    for (const auto& sums : block_sums_) {
      total.worst = std::max(total.worst, sums.worst);
      total.power += sums.power, total.f2 += sums.f2, total.v2 += sums.v2;
      energy2 += sums.energy2;
      moved2 = std::max(moved2, sums.moved2);
    }
    for (const auto& sums : block_sums_)
      for (const double e : sums.image_energy2) energy2 += e;
    for (const auto& sums : block_sums_)
      for (const double e : sums.wall_energy2) energy2 += e;
    energy2_ = energy2;
    if constexpr (Moving) moved2_ = moved2;
    return total;
  }

  /// The sweep in packing_blocks contiguous blocks of rows of about equal pairs, shared by the
  /// threads:
  ///  1. (Moving) every block makes the move;
  ///  2. each block sums its rows' pair forces, its reactions on later blocks' grains going to
  ///     its overflow (the half list names partners j > i only);
  ///  3. each block adds the earlier blocks' overflows in block order, then its FIRE sums.
  /// The blocks' sums join in block order. The blocks, not the threads, fix every sum's order,
  /// so the packing is the same on any thread count.
  template <bool Moving>
  Sweep blocked_sweep(const Move& move) {
    plan_blocks();
    constexpr std::size_t blocks = packing_blocks;
    block_sums_.resize(blocks);
    std::vector<std::exception_ptr> errors(blocks);  // an exception must not leave the region
    const auto guarded = [&errors](std::size_t t, auto&& work) {
      try {
        work();
      } catch (...) {
        errors[t] = std::current_exception();
      }
    };
    [[maybe_unused]] const int threads = relax_threads();
#pragma omp parallel num_threads(threads) if (threads > 1)
    {
      // A thread takes every team-th block; what a block computes does not depend on the thread.
      const std::size_t team = std::size_t(team_size()), me = std::size_t(team_rank());
      if constexpr (Moving) {
        for (std::size_t t = me; t < blocks; t += team) {
          double moved2 = 0.0;
          for (std::size_t u = block_[t]; u < block_[t + 1]; ++u)
            moved2 = std::max(moved2, move_grain(x_[u], v_[u], force_[u], x_built_[u], move));
          block_sums_[t].moved2 = moved2;
        }
#pragma omp barrier
      }
      for (std::size_t t = me; t < blocks; t += team)
        guarded(t, [&] {
          rows<false, true>(block_[t], block_[t + 1], move, block_sums_[t], overflow_[t].force.data());
        });
#pragma omp barrier
      for (std::size_t t = me; t < blocks; t += team) {
        const std::size_t begin = block_[t], end = block_[t + 1];
        for (std::size_t b = 0; b < t; ++b) {  // the earlier blocks' reactions on this block
          auto& from = overflow_[b];
          const std::size_t lo = std::max(begin, from.first),
                            hi = std::min(end, from.first + from.force.size());
          for (std::size_t i = lo; i < hi; ++i) {
            force_[i] += from.force[i - from.first];
            from.force[i - from.first].setZero();
          }
        }
        double power = 0.0, f2 = 0.0, v2 = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          power += force_[i].dot(v_[i]);
          f2 += force_[i].squaredNorm();
          v2 += v_[i].squaredNorm();
        }
        auto& sums = block_sums_[t];
        sums.power = power, sums.f2 = f2, sums.v2 = v2;
      }
    }
    for (const auto& error : errors)
      if (error) std::rethrow_exception(error);
    return joined_sums<Moving>();
  }

  /// Blocks of about equal pair counts for the list just built, and each block's overflow over
  /// the partners its rows reach past its end (zero: phase 3 clears what it adds).
  void plan_blocks() {
    if (planned_build_ == builds_) return;
    const std::size_t n = x_.size();
    std::vector<double> cost(n);
    for (std::size_t i = 0; i < n; ++i) cost[i] = 1.0 + double(pair_start_[i + 1] - pair_start_[i]);
    block_ = balanced_blocks(cost, packing_blocks);
    overflow_.resize(std::size_t(packing_blocks));
    for (std::size_t t = 0; t < std::size_t(packing_blocks); ++t) {
      const std::size_t end = block_[t + 1];
      std::size_t reach = end;
      for (std::size_t k = pair_start_[block_[t]]; k < pair_start_[end]; ++k)
        reach = std::max<std::size_t>(reach, partner_[k] + 1);
      overflow_[t].first = end;
      overflow_[t].force.assign(reach - end, Vec<D>::Zero());
    }
    planned_build_ = builds_;
  }

  /// The rows [begin, end) in index order: their forces -grad E (unit stiffness) and their terms
  /// of E into `sums`. With `Moving` (the whole list on one thread) it first applies `move`
  /// with the forces left by the last pass, each grain just before a pair needs it (the partners
  /// j > i of grain i lie within about a row of grid cells): a relaxation step then streams the
  /// arrays once instead of six times, which is what a memory-bound 531 thousand grains need.
  /// Every force, sum and move is computed with the same operations in the same order as
  /// separate loops would, so the packing is bit for bit that of the unfused loops. force_ must
  /// be zero before a pass without `Moving`; a moving pass clears each force after using it.
  /// `Blocked` (a block of blocked_sweep): reactions on grains from `end` on go to `overflow`
  /// (indexed from `end`), and the FIRE sums are left to the caller, which completes the forces.
  template <bool Moving, bool Blocked>
  void rows(std::size_t begin, std::size_t end, const Move& move, RowSums& sums, Vec<D>* overflow) {
    static_assert(!(Moving && Blocked), "a block cannot move grains that later blocks read");
    const std::size_t n = x_.size();
    // Local pointers: the compiler cannot tell the force stores from the member vectors.
    Vec<D>* x = x_.data();
    Vec<D>* v = v_.data();
    Vec<D>* force = force_.data();
    const Vec<D>* built = x_built_.data();
    const double* radius = radius_.data();
    const std::uint32_t* start = pair_start_.data();
    const std::uint32_t* partner = partner_.data();
    const Pair* image_pairs = image_pairs_.data();
    const std::size_t images = image_pairs_.size(), walls = wall_grains_.size();
    const auto& table = domain_.symmetry().transforms();
    std::size_t moved = 0;  // grains [0, moved) have made the move
    double moved2 = 0.0;
    [[maybe_unused]] const auto move_through = [&](std::size_t last) {
      for (; moved <= last; ++moved)
        moved2 = std::max(moved2, move_grain(x[moved], v[moved], force[moved], built[moved], move));
    };
    // Where a pair's reaction on its partner j > i goes.
    [[maybe_unused]] const auto reaction = [&](std::uint32_t j) -> Vec<D>& {
      if constexpr (Blocked)
        return j < end ? force[j] : overflow[j - end];
      else
        return force[j];
    };
    // Sums in locals (not the struct, which the compiler keeps in memory).
    double worst = 0.0, power = 0.0, f2 = 0.0, v2 = 0.0, energy2 = 0.0;
    // Image and wall terms of E, added after the real pairs' sum as separate loops would.
    auto& image_energy2 = sums.image_energy2;
    auto& wall_energy2 = sums.wall_energy2;
    image_energy2.clear();
    wall_energy2.clear();
    std::size_t image = std::size_t(std::lower_bound(image_pairs, image_pairs + images, begin,
                                                     [](const Pair& p, std::size_t i) { return p.i < i; }) -
                                    image_pairs);
    std::size_t wall =
        std::size_t(std::lower_bound(wall_grains_.begin(), wall_grains_.end(), begin) - wall_grains_.begin());
    for (std::size_t i = begin; i < end; ++i) {
      const std::uint32_t first = start[i], last = start[i + 1];
      std::size_t image_end = image;
      while (image_end < images && image_pairs[image_end].i == i) ++image_end;
      if constexpr (Moving) {
        std::size_t reach = i;
        for (std::uint32_t k = first; k < last; ++k) reach = std::max<std::size_t>(reach, partner[k]);
        for (std::size_t k = image; k < image_end; ++k)
          reach = std::max<std::size_t>(reach, image_pairs[k].j);
        if (reach >= moved) move_through(reach);
      }
      const Vec<D> xi = x[i];
      const double ri = radius[i];
      Vec<D> fi = force[i];  // the pairs (i', i < i') before have all been added
      // Real pairs without branches: most listed pairs touch near jamming, so a test per pair
      // mispredicts often; a pair apart gets overlap 0 and adds an exact zero.
      std::uint32_t k = first;
#if defined(__SSE2__)
      if constexpr (D == 2) {
        // Two pairs at a time: sqrtpd and divpd round each lane as sqrtsd and divsd do, and the
        // sums and force updates follow list order, so the bits are those of the scalar loop
        // below at half its square-root and division cost.
        const __m128d tiny = _mm_set1_pd(1e-300), zero = _mm_setzero_pd(), ri2 = _mm_set1_pd(ri);
        const __m128d xi2 = _mm_loadu_pd(xi.data());
        __m128d fi2 = _mm_loadu_pd(fi.data());
        for (; k + 1 < last; k += 2) {
          const std::uint32_t ja = partner[k], jb = partner[k + 1];
          const __m128d da = _mm_sub_pd(_mm_loadu_pd(x[ja].data()), xi2);
          const __m128d db = _mm_sub_pd(_mm_loadu_pd(x[jb].data()), xi2);
          const __m128d dx = _mm_unpacklo_pd(da, db), dy = _mm_unpackhi_pd(da, db);
          const __m128d dist =
              _mm_sqrt_pd(_mm_max_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), tiny));
          const __m128d overlap =
              _mm_max_pd(_mm_sub_pd(_mm_add_pd(ri2, _mm_set_pd(radius[jb], radius[ja])), dist), zero);
          const __m128d scale = _mm_div_pd(overlap, dist);
          alignas(16) double o[2];
          _mm_store_pd(o, overlap);
          worst = std::max(worst, o[0]);
          energy2 += o[0] * o[0];
          worst = std::max(worst, o[1]);
          energy2 += o[1] * o[1];
          const __m128d fa = _mm_mul_pd(_mm_unpacklo_pd(scale, scale), da);
          const __m128d fb = _mm_mul_pd(_mm_unpackhi_pd(scale, scale), db);
          fi2 = _mm_sub_pd(fi2, fa);
          Vec<D>& f_ja = reaction(ja);
          _mm_storeu_pd(f_ja.data(), _mm_add_pd(_mm_loadu_pd(f_ja.data()), fa));
          fi2 = _mm_sub_pd(fi2, fb);
          Vec<D>& f_jb = reaction(jb);
          _mm_storeu_pd(f_jb.data(), _mm_add_pd(_mm_loadu_pd(f_jb.data()), fb));
        }
        _mm_storeu_pd(fi.data(), fi2);
      }
#endif
      for (; k < last; ++k) {
        const std::uint32_t j = partner[k];
        const Vec<D> d = x[j] - xi;
        const double dist = std::sqrt(std::max(d.squaredNorm(), 1e-300));
        const double overlap = positive_part(ri + radius[j] - dist);
        worst = std::max(worst, overlap);
        energy2 += overlap * overlap;
        const Vec<D> f = (overlap / dist) * d;
        fi -= f;
        reaction(j) += f;
      }
      // An image pair is listed from both sides, so it pushes grain i only.
      for (; image < image_end; ++image) {
        const Pair& pair = image_pairs[image];
        const Vec<D> d = table[pair.transform].apply(x[pair.j]) - xi;
        const double dist2 = d.squaredNorm();
        const double contact = ri + radius[pair.j];
        if (dist2 >= contact * contact || dist2 == 0.0) continue;
        const double dist = std::sqrt(dist2);
        worst = std::max(worst, contact - dist);
        image_energy2.push_back((contact - dist) * (contact - dist));
        fi -= ((contact - dist) / dist) * d;
      }
      if (wall < walls && wall_grains_[wall] == i) {
        ++wall;
        // Copies for the lambda, so that fi and worst can stay in registers.
        Vec<D> fw = fi;
        double worst_wall = worst;
        domain_.for_each_wall(xi, [&](double distance, const Vec<D>& inward) {
          const double overlap = ri - distance;
          if (overlap <= 0.0) return;
          worst_wall = std::max(worst_wall, overlap);
          wall_energy2.push_back(overlap * overlap);
          fw += (wall_stiffness_ * overlap) * inward;  // x 1.0 (default route): the same bits
        });
        fi = fw;
        worst = worst_wall;
      }
      force[i] = fi;
      if constexpr (!Blocked) {
        power += fi.dot(v[i]);
        f2 += fi.squaredNorm();
        v2 += v[i].squaredNorm();
      }
    }
    if constexpr (Moving) {
      if (n > 0) move_through(n - 1);
      sums.moved2 = moved2;
    }
    sums.worst = worst, sums.energy2 = energy2;
    sums.power = power, sums.f2 = f2, sums.v2 = v2;
  }

  // ---- FIRE relaxation --------------------------------------------------------------------
  struct RelaxResult {
    bool converged;
    std::size_t steps;
  };

  /// Minimises the overlap energy until the largest overlap is below tolerance x d_mean.
  /// With `rms` the criterion is the root mean square overlap per grain instead of the largest
  /// one: an intermediate expansion only needs the packing to be nearly relaxed on the whole,
  /// and the largest of many overlaps converges slowest.
  RelaxResult relax(double tolerance, bool rms, std::size_t stall_steps,
                    std::size_t max_steps = std::numeric_limits<std::size_t>::max()) {
    // FIRE parameters of Bitzek et al. (2006); unit masses and stiffness, so times are in
    // units of sqrt(m/k); dt_max = 0.3 sits inside the stability limit ~2 / sqrt(2 z) of a grain
    // with z contacts (FIRE resets the step whenever the power turns negative).
    const double dt_max = options_.fire_dt_max, f_inc = 1.1, f_dec = 0.5, alpha_start = 0.1, f_alpha = 0.99;
    const std::size_t n_min = 5;
    double dt = 0.05, alpha = alpha_start;
    std::size_t since_negative = 0;
    for (auto& v : v_) v.setZero();
    for (auto& f : force_) f.setZero();
    const double goal = tolerance * d_mean_;
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_step = 0;
    Move move;
    for (std::size_t step = 0;; ++step) {
      // The last step's move, fused with the forces at the new positions; if the grains
      // moved too far for the list, those forces are void: rebuild and compute them again.
      Sweep sums = step == 0 ? Sweep{} : sweep<true>(move);
      if (step == 0 || needs_rebuild()) {
        if (needs_rebuild()) {
          for (auto& f : force_) f.setZero();
          rebuild();
        }
        sums = sweep<false>(move);
      }
      const double worst = rms ? std::sqrt(energy2_ / double(x_.size())) : sums.worst;
      if (worst <= goal) return {true, step};
      if (worst < 0.98 * best) {
        best = worst;
        best_step = step;
      }
      // Jammed: no real progress for a long stretch, or the run's budget is spent.
      if (step - best_step > stall_steps || step >= max_steps || iterations_ >= options_.max_iterations)
        return {false, step};
      ++iterations_;
      if (options_.progress && iterations_ % options_.progress_check_steps == 0) report_progress();
      const double power = sums.power, f2 = sums.f2, v2 = sums.v2;
      double keep = 1.0 - alpha, mix = f2 > 0.0 ? alpha * std::sqrt(v2 / f2) : 0.0;
      if (power > 0.0) {
        if (++since_negative > n_min) {
          dt = std::min(dt * f_inc, dt_max);
          alpha *= f_alpha;
        }
      } else {  // uphill: stop, and restart cautiously
        keep = mix = 0.0;
        dt *= f_dec;
        alpha = alpha_start;
        since_negative = 0;
      }
      // FIRE velocity mixing, then a semi-implicit Euler step (unit mass), made by the next
      // sweep, which also tracks how far the grains moved since the list was built.
      move = {keep, mix, dt};
    }
  }

  // ---- progress -------------------------------------------------------------------------
  /// Calls options_.progress if progress_interval_s passed since the last call (or the start).
  void report_progress() {
    const double now_s = clock_.seconds();
    if (now_s < next_report_s_) return;
    next_report_s_ = now_s + options_.progress_interval_s;
    options_.progress(
        PackProgress{iterations_, expansions_, phi_at_scale(), options_.phi_target, x_.size(), now_s});
  }

  // ---- finishing --------------------------------------------------------------------------
  /// At s = 1 the relaxation stalled: accept if shrinking the overlapping grains still keeps
  /// phi within tolerance of the target.
  bool finish_acceptable(double allowance = 0.0) {
    const double phi = phi_after_shrink();
    return phi >= options_.phi_target - options_.phi_tolerance - allowance;
  }

  double phi_after_shrink() {
    rebuild();  // reorders the grains: save the radii after it
    const std::vector<double> saved = radius_;
    shrink_overlapping(false);
    const double phi = packing_fraction<D>(domain_, radius_);
    radius_ = saved;
    return phi;
  }

  /// Shrinks each grain by the largest overlap it has (half of a pair overlap, all of a wall
  /// overlap), which leaves every pair, image pair and wall contact just apart.
  void shrink_overlapping(bool fresh_list = true) {
    if (fresh_list) rebuild();
    std::vector<double> cut(x_.size(), 0.0);
    const auto& table = domain_.symmetry().transforms();
    for (const auto& pair : listed_pairs()) {
      const Vec<D> xj = pair.transform == 0 ? x_[pair.j] : table[pair.transform].apply(x_[pair.j]);
      const double overlap = radius_[pair.i] + radius_[pair.j] - (xj - x_[pair.i]).norm();
      if (overlap <= 0.0) continue;
      cut[pair.i] = std::max(cut[pair.i], 0.5 * overlap);
      cut[pair.j] = std::max(cut[pair.j], 0.5 * overlap);
    }
    for (std::size_t i = 0; i < x_.size(); ++i)
      domain_.for_each_wall(
          x_[i], [&](double distance, const Vec<D>&) { cut[i] = std::max(cut[i], radius_[i] - distance); });
    // A margin of 1e-12 d_mean absorbs the round-off of recomputing distances.
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (cut[i] > 0.0) radius_[i] -= cut[i] + 1e-12 * d_mean_;
  }

  /// Route overlap: shrinks each grain by its overlap with a wall only (pairs keep theirs).
  void shrink_wall_overlaps() {
    for (std::size_t i = 0; i < x_.size(); ++i) {
      double cut = 0.0;
      domain_.for_each_wall(
          x_[i], [&](double distance, const Vec<D>&) { cut = std::max(cut, radius_[i] - distance); });
      if (cut > 0.0) radius_[i] -= cut + 1e-12 * d_mean_;
    }
  }

  bool overlap_route() const {
    return options_.route == PackingRoute::overlap;
  }

  /// Exchanges the sizes of touching grains where that lowers the overlap energy: a large
  /// grain in a tight spot trades places with a smaller neighbour in a looser one. The size
  /// distribution is untouched (the paper shrinks grains instead, which biases it). Returns
  /// the number of swaps made.
  std::size_t swap_sizes() {
    if (needs_rebuild()) rebuild();
    const std::vector<Pair> pairs = listed_pairs();
    // Adjacency: each physical contact of grain i (image pairs are listed from both sides).
    std::vector<std::uint32_t> start(x_.size() + 1, 0), items;
    for (const auto& pair : pairs) {
      ++start[pair.i + 1];
      if (pair.transform == 0) ++start[pair.j + 1];
    }
    for (std::size_t i = 0; i < x_.size(); ++i) start[i + 1] += start[i];
    items.resize(start.back());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::uint32_t p = 0; p < pairs.size(); ++p) {
      items[fill[pairs[p].i]++] = p;
      if (pairs[p].transform == 0) items[fill[pairs[p].j]++] = p;
    }
    // Swaps change radii only: each pair's distance, once (|x_i - x_j| = |x_j - x_i| exactly).
    const auto& table = domain_.symmetry().transforms();
    std::vector<double> distance(pairs.size());
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      const Pair& pair = pairs[p];
      const Vec<D> xj = pair.transform == 0 ? x_[pair.j] : table[pair.transform].apply(x_[pair.j]);
      distance[p] = (xj - x_[pair.i]).norm();
    }
    // Overlap energy of grain i with radius ri, its partner `other` taking radius r_other.
    const auto energy = [&](std::uint32_t i, double ri, std::uint32_t other, double r_other) {
      double e = 0.0;
      for (std::uint32_t k = start[i]; k < start[i + 1]; ++k) {
        const Pair& pair = pairs[items[k]];
        const std::uint32_t m = pair.i == i ? pair.j : pair.i;
        if (pair.transform == 0 && m == other) continue;  // the swapped pair's own contact is unchanged
        const double rm = m == i ? ri : m == other ? r_other : radius_[m];
        const double overlap = ri + rm - distance[items[k]];
        if (overlap > 0.0) e += 0.5 * overlap * overlap;
      }
      domain_.for_each_wall(x_[i], [&](double distance, const Vec<D>&) {
        const double overlap = ri - distance;
        if (overlap > 0.0) e += 0.5 * overlap * overlap;
      });
      return e;
    };
    std::size_t swaps = 0;
    for (const auto& pair : pairs) {
      if (pair.transform != 0) continue;
      const std::uint32_t i = pair.i, j = pair.j;
      const double ri = radius_[i], rj = radius_[j];
      if (ri == rj) continue;
      const double before = energy(i, ri, j, rj) + energy(j, rj, i, ri);
      const double after = energy(i, rj, j, ri) + energy(j, ri, i, rj);
      if (after < before * (1.0 - 1e-9)) {
        std::swap(radius_[i], radius_[j]);
        std::swap(target_radius_[i], target_radius_[j]);
        ++swaps;
        stale_ = true;  // a grown grain may reach beyond its listed neighbours
      }
    }
    return swaps;
  }

  /// Random displacements of up to shake_amplitude d_mean along each axis.
  void shake() {
    const double amplitude = options_.shake_amplitude * d_mean_;
    stale_ = true;
    for (auto& x : x_)
      for (int d = 0; d < D; ++d) x[d] += rng_.uniform(-amplitude, amplitude);
  }

  [[noreturn]] void jammed() {
    const double reached = phi_after_shrink();
    fail(
        "packing: phi0 = {} is not reachable in {} by radius expansion: the grains jammed; highest fraction "
        "reached {:.4f} (shortfall {:.4f} > tolerance {} + mirror wall allowance {:.4f}); remedies: a phi "
        "tolerance of at least {:.3f} (--phi-tolerance), another seed (--seed), or a phi0 of at most {:.3f} "
        "in "
        "the label",
        options_.phi_target, domain_.describe(), reached, options_.phi_target - reached,
        options_.phi_tolerance, options_.wall_allowance,
        std::ceil(1000.0 * (options_.phi_target - reached - options_.wall_allowance)) / 1000.0,
        std::floor(1000.0 * reached) / 1000.0);
  }

  const Domain<D>& domain_;
  PackingOptions options_;
  Rng rng_;
  std::vector<double> target_radius_, radius_;
  std::vector<Vec<D>> x_, v_, force_, x_built_;
  std::vector<ImagePoint<D>> images_;
  std::vector<std::uint32_t> pair_start_, partner_;  // real pairs (i, partner_[k]), k in row i
  std::vector<Pair> image_pairs_;                    // by grain i
  std::vector<RowSums> block_sums_;                  // of the last sweep, per block of rows
  std::vector<std::size_t> block_;                   // blocked_sweep's row blocks [block_[t], block_[t + 1])
  std::vector<Overflow> overflow_;                   // and their reactions past their ends
  std::size_t planned_build_ = ~std::size_t(0);      // the list build the blocks were planned for
  std::vector<std::uint32_t> wall_grains_;
  dem::CellGrid<D> grid_;
  double scale_ = 1.0, scale_built_ = 0.0, moved2_ = 0.0;
  double energy2_ = 0.0;  // sum of squared overlaps of the last force evaluation [m^2]
  // Wall spring over pair spring: 1, or overlap_wall_stiffness once the overlap route goes past
  // jamming (the walls, charge and free surface, then take a small part of the excess volume).
  double wall_stiffness_ = 1.0;
  bool stale_ = true;  // the neighbour list must be rebuilt before use
  double d_mean_ = 0.0, r_max_target_ = 0.0, nominal_phi_ = 0.0;
  std::size_t iterations_ = 0, expansions_ = 0, builds_ = 0, shakes_ = 0;
  WallTimer clock_;             // since construction, for the progress reports
  double next_report_s_ = 0.0;  // first report at the first look at the clock
};

}  // namespace detail

/// Fills `domain` with grains drawn from `sizes` at packing fraction options.phi_target.
template <int D>
Packing<D> pack_radius_expansion(const Domain<D>& domain, const SizeDistribution& sizes,
                                 const PackingOptions& options) {
  WallTimer timer;
  detail::RadiusExpansion<D> packer(domain, sizes, options);
  auto packing = packer.run();
  packing.wall_s = timer.seconds();
  return packing;
}

}  // namespace blastgran::pack
