#pragma once
// Penalty contact between the charge's outer boundary (edges in 2D, quadrilateral faces in 3D)
// and the grains (paper section 2: a normal linear spring k_n,p-e; the force of every grain on a
// facet is interpolated to the facet's nodes, several grains per facet summed).
//
// Each grain touches the charge at most once: at the closest point of the nearest facet (or
// facet image, in a reduced domain). The law of that contact is couple/facet_penalty.hpp; this
// class keeps the candidate (grain, facet, image) list and applies the law to every candidate.
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/couple/facet_penalty.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace blastgran::couple {

struct PenaltyResult {
  double power_into_grains_W = 0.0;  // sum F_grain . v_grain
  double stored_energy_J = 0.0;      // sum k delta^2 / 2
  std::size_t contacts = 0;
  double max_overlap_m = 0.0;
};

/// What the caller of PenaltyContact::apply knows of the grains' motion between two calls.
struct GrainMotion {
  std::int64_t epoch = 0;  // changes whenever the grains were reordered (the DEM's list-build count)
  // > 0: no grain is further than half of this [m] from where it was when the epoch began: the DEM
  // engine's rule with its skin (dem::Engine::skin_m()). 0: every grain is checked at every call.
  double epoch_skin_m = 0.0;
  int threads = 1;  // for the passes over all grains
};

template <int D>
class PenaltyContact {
 public:
  using VecD = Vec<D>;

  /// stiffness: k_n,p-e [N/m; N/m per metre of depth in 2D]; skin: search margin [m].
  PenaltyContact(double stiffness_N_m, double skin_m) : k_(stiffness_N_m), skin_(skin_m) {
    require(stiffness_N_m > 0.0 && std::isfinite(stiffness_N_m), "penalty stiffness {} N/m must be positive",
            stiffness_N_m);
    require(skin_m > 0.0, "penalty contact skin {} m must be positive", skin_m);
  }

  double stiffness() const { return k_; }

  /// Adds the contact forces to `grain_force` and `node_force` and reports the power and
  /// energy. The candidate (grain, facet) list is rebuilt when `motion.epoch` changed (the grains
  /// were reordered: pass the DEM engine's list-build count), when a node has moved more than
  /// skin/2 since the list was built, or when a grain has: which `motion.epoch_skin_m` lets this
  /// class take on trust instead of checking every grain at every call (see GrainMotion). The
  /// passes over all grains (the test and the rebuild) run on `motion.threads`; the candidate
  /// list they give is that of one thread, and so are the forces.
  PenaltyResult apply(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
                      const dem::ParticleSet<D>& grains, std::span<VecD> grain_force,
                      std::span<VecD> node_force, std::span<const dem::Transform<D>> images = {},
                      const GrainMotion& motion = {}) {
    const dem::Transform<D> identity;
    if (images.empty()) images = std::span<const dem::Transform<D>>(&identity, 1);
    require(motion.epoch_skin_m >= 0.0 && std::isfinite(motion.epoch_skin_m),
            "penalty contact: the grains' epoch skin {} m must be finite and non-negative",
            motion.epoch_skin_m);
    if (motion.epoch != epoch_ || needs_rebuild(facets, nodes, grains, motion))
      rebuild(facets, nodes, grains, images, motion);
    epoch_ = motion.epoch;
    PenaltyResult result;
    for (std::size_t c = 0; c + 1 < start_.size(); ++c) {
      const std::uint32_t g = grain_of_row_[c];
      const VecD x = grains.position[g];
      const double r = grains.radius[g];
      // The nearest facet (or facet image) among the candidates.
      ClosestPoint<D> best;
      std::uint32_t best_facet = 0, best_image = 0;
      VecD best_y = x;
      for (std::uint32_t k = start_[c]; k < start_[c + 1]; ++k) {
        const auto& t = images[image_[k]];
        const VecD y = t.linear.transpose() * (x - t.shift);  // T^-1(x)
        const auto cp = closest_point<D>(y, facets[facet_[k]], nodes);
        if (cp.distance2 < best.distance2)
          best = cp, best_facet = facet_[k], best_image = image_[k], best_y = y;
      }
      if (best.distance2 >= r * r) continue;
      const auto& f = facets[best_facet];
      const auto contact = facet_penalty<D>(best_y, r, best, facet_normal<D>(f, nodes), k_);
      // A centre behind a facet's plane, with its closest point inside the facet, has gone
      // through the charge surface.
      if (contact.region == FacetRegion::on_surface || contact.region == FacetRegion::behind)
        fail<NumericalError>(
            "grain {} at ({:.6g}, {:.6g}) m has crossed the charge boundary (facet {}): the penalty "
            "stiffness "
            "{:.4g} N/m is too soft for the blast or the time step too large",
            grains.id[g], x[0], x[1], best_facet, k_);
      const double overlap = contact.overlap_m;
      const VecD grain_side = images[best_image].linear * contact.force;
      grain_force[g] += grain_side;
      add_reaction<D>(f, best, contact.force, node_force);
      result.power_into_grains_W += grain_side.dot(grains.velocity[g]);
      result.stored_energy_J += 0.5 * k_ * overlap * overlap;
      result.max_overlap_m = std::max(result.max_overlap_m, overlap);
      ++result.contacts;
    }
    return result;
  }

  std::size_t candidate_grains() const { return grain_of_row_.size(); }
  std::int64_t rebuilds() const { return rebuilds_; }

 private:
  bool needs_rebuild(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
                     const dem::ParticleSet<D>& grains, const GrainMotion& motion) const {
    if (built_nodes_.size() != nodes.size() || built_grain_count_ != grains.size() ||
        built_facets_ != facets.size() || motion.epoch_skin_m != built_epoch_skin_m_)
      return true;
    const double limit2 = 0.25 * skin_ * skin_;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if ((nodes[i] - built_nodes_[i]).squaredNorm() > limit2) return true;
    if (motion.epoch_skin_m > 0.0) return false;  // the grains are the caller's word
    const auto moved =
        map_blocks<char>(grains.size(), motion.threads, [&](std::size_t begin, std::size_t end) {
          for (std::size_t i = begin; i < end; ++i)
            if ((grains.position[i] - built_grains_[i]).squaredNorm() > limit2) return char(1);
          return char(0);
        });
    return std::find(moved.begin(), moved.end(), char(1)) != moved.end();
  }

  /// The candidates of one block of grains: rows of (facet, image) pairs.
  struct Candidates {
    std::vector<std::uint32_t> end, grain, facet, image;  // row r: entries [end[r-1], end[r])
  };

  void rebuild(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
               const dem::ParticleSet<D>& grains, std::span<const dem::Transform<D>> images,
               const GrainMotion& motion) {
    ++rebuilds_;
    built_nodes_.assign(nodes.begin(), nodes.end());
    built_facets_ = facets.size();
    built_epoch_skin_m_ = motion.epoch_skin_m;
    // Until the next rebuild the nodes move less than skin/2, and the grains less than skin/2 if
    // checked here, or, on the caller's word, less than epoch_skin_m: half of it since the epoch
    // began, and this rebuild may come half of it after that (a node moved).
    built_grain_count_ = grains.size();
    if (motion.epoch_skin_m > 0.0)
      built_grains_.clear();  // not compared: the grains are the caller's word
    else
      built_grains_ = grains.position;
    const double margin = 0.5 * skin_ + (motion.epoch_skin_m > 0.0 ? motion.epoch_skin_m : 0.5 * skin_);
    // Box around the boundary nodes, grown by the largest reach of a grain.
    const double reach = 2.0 * grains.max_radius() + margin;
    VecD lo = VecD::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& f : facets)
      for (int n : f.nodes) {
        lo = lo.cwiseMin(nodes[std::size_t(n)]);
        hi = hi.cwiseMax(nodes[std::size_t(n)]);
      }
    lo.array() -= reach;
    hi.array() += reach;
    // Blocks of grains in order, joined in order: the list of one thread.
    const auto parts =
        map_blocks<Candidates>(grains.size(), motion.threads, [&](std::size_t begin, std::size_t end) {
          Candidates c;
          for (auto g = std::uint32_t(begin); g < end; ++g) {
            const double cut = grains.radius[g] + margin;
            const auto first = c.facet.size();
            for (std::uint32_t t = 0; t < images.size(); ++t) {
              const VecD y = images[t].linear.transpose() * (grains.position[g] - images[t].shift);
              if ((y.array() < lo.array()).any() || (y.array() > hi.array()).any()) continue;
              for (std::uint32_t k = 0; k < facets.size(); ++k)
                if (closest_point<D>(y, facets[k], nodes).distance2 < cut * cut) {
                  c.facet.push_back(k);
                  c.image.push_back(t);
                }
            }
            if (c.facet.size() == first) continue;
            c.grain.push_back(g);
            c.end.push_back(std::uint32_t(c.facet.size()));
          }
          return c;
        });
    start_.assign(1, 0);
    grain_of_row_.clear();
    facet_.clear();
    image_.clear();
    for (const auto& c : parts) {
      const auto offset = std::uint32_t(facet_.size());
      for (const auto e : c.end) start_.push_back(offset + e);
      grain_of_row_.insert(grain_of_row_.end(), c.grain.begin(), c.grain.end());
      facet_.insert(facet_.end(), c.facet.begin(), c.facet.end());
      image_.insert(image_.end(), c.image.begin(), c.image.end());
    }
  }

  double k_, skin_;
  std::vector<VecD> built_nodes_, built_grains_;
  std::size_t built_facets_ = 0, built_grain_count_ = 0;
  std::vector<std::uint32_t> start_{0}, grain_of_row_, facet_, image_;
  double built_epoch_skin_m_ = 0.0;
  std::int64_t rebuilds_ = 0, epoch_ = -1;
};

}  // namespace blastgran::couple
