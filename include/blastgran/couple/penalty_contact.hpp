#pragma once
// Penalty contact between the charge's outer boundary (edges in 2D, quadrilateral faces in 3D)
// and the grains (paper section 2: a normal linear spring k_n,p-e; the force of every grain on a
// facet is interpolated to the facet's nodes, several grains per facet summed).
//
// Each grain touches the charge at most once: at the closest point of the nearest facet (or
// facet image, in a reduced domain). The law of that contact is couple/facet_penalty.hpp; this
// class keeps the candidate (grain, facet, image) list and applies the law to every candidate.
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
  /// energy. The candidate (grain, facet) list is rebuilt when a grain or a node has moved more
  /// than skin/2 since it was built, or when `grain_epoch` changed (the grains were reordered:
  /// pass the DEM engine's list-build count).
  PenaltyResult apply(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
                      const dem::ParticleSet<D>& grains, std::span<VecD> grain_force,
                      std::span<VecD> node_force, std::int64_t grain_epoch = 0,
                      std::span<const dem::Transform<D>> images = {}) {
    const dem::Transform<D> identity;
    if (images.empty()) images = std::span<const dem::Transform<D>>(&identity, 1);
    if (grain_epoch != epoch_ || needs_rebuild(facets, nodes, grains)) rebuild(facets, nodes, grains, images);
    epoch_ = grain_epoch;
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
                     const dem::ParticleSet<D>& grains) const {
    if (built_nodes_.size() != nodes.size() || built_grains_.size() != grains.size() ||
        built_facets_ != facets.size())
      return true;
    const double limit2 = 0.25 * skin_ * skin_;
    for (std::size_t i = 0; i < nodes.size(); ++i)
      if ((nodes[i] - built_nodes_[i]).squaredNorm() > limit2) return true;
    for (std::size_t i = 0; i < grains.size(); ++i)
      if ((grains.position[i] - built_grains_[i]).squaredNorm() > limit2) return true;
    return false;
  }

  void rebuild(std::span<const BoundaryFacet<D>> facets, std::span<const VecD> nodes,
               const dem::ParticleSet<D>& grains, std::span<const dem::Transform<D>> images) {
    ++rebuilds_;
    built_nodes_.assign(nodes.begin(), nodes.end());
    built_grains_ = grains.position;
    built_facets_ = facets.size();
    // Box around the boundary nodes, grown by the largest reach of a grain.
    const double reach = 2.0 * grains.max_radius() + skin_;
    VecD lo = VecD::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& f : facets)
      for (int n : f.nodes) {
        lo = lo.cwiseMin(nodes[std::size_t(n)]);
        hi = hi.cwiseMax(nodes[std::size_t(n)]);
      }
    lo.array() -= reach;
    hi.array() += reach;
    start_.assign(1, 0);
    grain_of_row_.clear();
    facet_.clear();
    image_.clear();
    for (std::uint32_t g = 0; g < grains.size(); ++g) {
      const double cut = grains.radius[g] + skin_;
      const auto first = facet_.size();
      for (std::uint32_t t = 0; t < images.size(); ++t) {
        const VecD y = images[t].linear.transpose() * (grains.position[g] - images[t].shift);
        if ((y.array() < lo.array()).any() || (y.array() > hi.array()).any()) continue;
        for (std::uint32_t k = 0; k < facets.size(); ++k)
          if (closest_point<D>(y, facets[k], nodes).distance2 < cut * cut) {
            facet_.push_back(k);
            image_.push_back(t);
          }
      }
      if (facet_.size() == first) continue;
      grain_of_row_.push_back(g);
      start_.push_back(std::uint32_t(facet_.size()));
    }
  }

  double k_, skin_;
  std::vector<VecD> built_nodes_, built_grains_;
  std::size_t built_facets_ = 0;
  std::vector<std::uint32_t> start_{0}, grain_of_row_, facet_, image_;
  std::int64_t rebuilds_ = 0, epoch_ = -1;
};

}  // namespace blastgran::couple
