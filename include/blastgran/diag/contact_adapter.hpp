#pragma once
// From a live DEM engine (and the charge's penalty contacts) to the plain contact records the
// diagnostics read (diag/contact.hpp), with every partner seen through a symmetry image carried
// back to the partner's own frame.
//
// Engine contacts (dem::Engine::for_each_contact) come in four kinds:
//  * grain i against grain o directly (transform 0): an action-reaction pair;
//  * grain i against the image T(o) of grain o != i: the reaction -F acts on the image; in o's own
//    frame it is -A^T F, applied at the branch A^T (x_c - T(x_o)) (A the linear part of T). This
//    is exactly the contact the full body has between T^-1(i) and o;
//  * grain i against its own mirror image (T = T^-1): in the full body the image is a different
//    grain whose stress is that of i mirrored, so i's tally takes F once and nothing else
//    (the engine's weight 1/2 is for the energy of the shared contact, not for i's stress);
//  * grain i against its own non-mirror image T(i) (a narrow sector or small periodic box): the
//    reaction is the full body's contact of i with T^-1(i), so i takes it too (j = i).
// Walls give boundary records (no partner).
//
// The charge's penalty contacts (couple/penalty_contact.hpp) act on the inner layer of grains
// but are not engine contacts. append_charge_contacts() re-evaluates them with the same kernel
// as couple::PenaltyContact::apply (couple/facet_penalty.hpp: each grain against its nearest
// facet, force k delta n at the closest point, no damping), so that the inner layer's stress
// includes the gas-side load.
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/couple/facet_penalty.hpp>
#include <blastgran/couple/radial_penalty.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/dem/particle_set.hpp>
#include <blastgran/diag/contact.hpp>

#include <cmath>
#include <limits>
#include <span>
#include <vector>

namespace blastgran::diag {

struct ContactSelection {
  bool walls = true;  // include grain-wall contacts as boundary records
};

/// Appends engine contact `c` as a diag::Contact record: a grain pair, a boundary record (a wall,
/// or a grain's own mirror image, whose force acts on it alone), or a pair with an image whose
/// branch and force are carried back to the image's owner. `x` are the grains' positions.
template <int D>
void append_engine_contact(std::vector<Contact<D>>& out, const dem::ContactView<D>& c,
                           std::span<const Vec<D>> x, std::span<const dem::Transform<D>> table,
                           ContactSelection selection) {
  const auto i = static_cast<std::int64_t>(c.i);
  const Vec<D>& x_i = x[c.i];
  if (c.partner < 0) {
    if (selection.walls) out.push_back(Contact<D>::boundary(i, x_i, c.contact_point, c.force_on_i));
    return;
  }
  const std::int64_t o = c.partner;
  const Vec<D>& x_o = x[std::size_t(o)];
  if (c.transform == 0) {
    out.push_back(Contact<D>::pair(i, o, x_i, x_o, c.contact_point, c.force_on_i));
    return;
  }
  require(c.transform > 0 && std::size_t(c.transform) < table.size(),
          "contact adapter: symmetry transform {} outside the table of {}", c.transform, table.size());
  const auto& T = table[std::size_t(c.transform)];
  if (o == i && T.inverse == c.transform) {  // own mirror image: the force acts on i only
    out.push_back(Contact<D>::boundary(i, x_i, c.contact_point, c.force_on_i));
    return;
  }
  const Mat<D> back = T.linear.transpose();  // A^T = A^-1 (orthogonal)
  Contact<D> rec;
  rec.i = i;
  rec.j = o;  // o == i: the reaction of i's own non-mirror image acts on i
  rec.branch_i = c.contact_point - x_i;
  rec.branch_j = back * (c.contact_point - T.apply(x_o));
  rec.force_on_i = c.force_on_i;
  rec.force_on_j = -(back * c.force_on_i);
  out.push_back(rec);
}

/// Every engine contact with positive overlap as a diag::Contact (forces elastic + damping +
/// friction, as the engine evaluates them at the current state), in the engine's order. The rows
/// are shared by the engine's threads in blocks joined in order: the records of one thread.
template <int D, class Law>
std::vector<Contact<D>> engine_contacts(const dem::Engine<D, Law>& engine, ContactSelection selection = {}) {
  const auto& p = engine.particles();
  const std::span<const dem::Transform<D>> table = engine.symmetry().transforms();
  auto blocks = map_blocks<std::vector<Contact<D>>>(
      p.size(), engine.threads(), [&](std::size_t begin, std::size_t end) {
        std::vector<Contact<D>> out;
        out.reserve(3 * (end - begin));
        engine.for_each_contact_of_rows(std::uint32_t(begin), std::uint32_t(end),
                                        [&](const dem::ContactView<D>& c, const Vec<D>&) {
                                          append_engine_contact<D>(out, c, p.position, table, selection);
                                        });
        return out;
      });
  if (blocks.size() == 1) return std::move(blocks.front());
  std::size_t count = 0;
  for (const auto& block : blocks) count += block.size();
  std::vector<Contact<D>> all;
  all.reserve(count);
  for (const auto& block : blocks) all.insert(all.end(), block.begin(), block.end());
  return all;
}

/// The penalty contacts of the grains with the 1D radial charge's smooth surface of radius
/// `surface_radius_m` about the origin (couple/radial_penalty.hpp, the law the scene applies),
/// as boundary records at the surface point R_s x / |x|. Appends to `out`; returns the count.
template <int D>
std::size_t append_radial_charge_contacts(std::vector<Contact<D>>& out, const dem::ParticleSet<D>& grains,
                                          double surface_radius_m, double stiffness_N_m) {
  require(stiffness_N_m > 0.0 && std::isfinite(stiffness_N_m),
          "charge contacts: penalty stiffness {} N/m must be positive", stiffness_N_m);
  std::size_t count = 0;
  for (std::size_t g = 0; g < grains.size(); ++g) {
    const Vec<D>& x = grains.position[g];
    const auto c = couple::radial_penalty<D>(x, grains.radius[g], surface_radius_m, stiffness_N_m);
    if (!c.touching()) continue;
    out.push_back(Contact<D>::boundary(std::int64_t(g), x, Vec<D>(surface_radius_m * c.normal), c.force));
    ++count;
  }
  return count;
}

/// The charge-grain penalty contacts as boundary records on the grains, by the rule of
/// couple::PenaltyContact::apply: each grain against the nearest of the facets of `facets` (any
/// type with a `nodes` array, e.g. fem::Mesh<D>::Facet) and of their images T(f) under
/// `images` (the engine's symmetry transforms in a reduced domain; empty: the facets only),
/// within its radius; force stiffness * overlap along the normal from the closest point. An
/// image contact is evaluated as that of the virtual grain T^-1(x) with f and mapped back.
/// Appends to `out`; returns the number of contacts.
template <int D, class Facet>
std::size_t append_charge_contacts(std::vector<Contact<D>>& out, const dem::ParticleSet<D>& grains,
                                   std::span<const Facet> facets, std::span<const Vec<D>> nodes,
                                   double stiffness_N_m, std::span<const dem::Transform<D>> images = {}) {
  require(stiffness_N_m > 0.0 && std::isfinite(stiffness_N_m),
          "charge contacts: penalty stiffness {} N/m must be positive", stiffness_N_m);
  if (facets.empty() || grains.empty()) return 0;
  const dem::Transform<D> identity;
  if (images.empty()) images = std::span<const dem::Transform<D>>(&identity, 1);
  std::vector<couple::BoundaryFacet<D>> boundary;
  boundary.reserve(facets.size());
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& f : facets) {
    couple::BoundaryFacet<D> b;
    for (std::size_t a = 0; a < b.nodes.size(); ++a) {
      b.nodes[a] = f.nodes[a];
      require(f.nodes[a] >= 0 && std::size_t(f.nodes[a]) < nodes.size(),
              "charge contacts: facet node {} outside 0..{}", f.nodes[a], nodes.size() - 1);
      lo = lo.cwiseMin(nodes[std::size_t(f.nodes[a])]);
      hi = hi.cwiseMax(nodes[std::size_t(f.nodes[a])]);
    }
    boundary.push_back(b);
  }
  std::size_t count = 0;
  for (std::size_t g = 0; g < grains.size(); ++g) {
    const Vec<D>& x = grains.position[g];
    const double r = grains.radius[g];
    couple::ClosestPoint<D> best;
    std::size_t best_image = 0, best_facet = 0;
    Vec<D> best_y = x;
    for (std::size_t t = 0; t < images.size(); ++t) {
      const Vec<D> y = images[t].linear.transpose() * (x - images[t].shift);  // T^-1(x)
      // Cheap reject: outside the facets' bounding box grown by the radius.
      if (((y - lo).array() < -r).any() || ((y - hi).array() > r).any()) continue;
      for (std::size_t k = 0; k < boundary.size(); ++k) {
        const auto cp = couple::closest_point<D>(y, boundary[k], nodes);
        if (cp.distance2 < best.distance2) best = cp, best_image = t, best_facet = k, best_y = y;
      }
    }
    if (!(best.distance2 < r * r)) continue;
    const auto contact = couple::facet_penalty<D>(
        best_y, r, best, couple::facet_normal<D>(boundary[best_facet], nodes), stiffness_N_m);
    // A centre on the boundary has no normal (the coupled run stops on it). A centre behind the
    // facet keeps its force here (the coupled run stops on it too; the diagnostics only report).
    if (!contact.has_force()) continue;
    const auto& T = images[best_image];
    const Vec<D> force = T.linear * contact.force;
    out.push_back(Contact<D>::boundary(std::int64_t(g), x, T.apply(best.point), force));
    ++count;
  }
  return count;
}

}  // namespace blastgran::diag
