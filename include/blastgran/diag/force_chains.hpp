#pragma once
// Force chains for snapshots (paper Fig. 15): the contacts that carry more than a threshold
// force, as segments between grain centres (or from a grain to its wall contact point).
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/diag/contact.hpp>

#include <span>
#include <vector>

namespace blastgran::diag {

template <int D>
struct ForceChainLink {
  std::int64_t i = -1;
  std::int64_t j = -1;           // -1 for a wall/boundary contact
  Vec<D> from = Vec<D>::Zero();  // centre of i [m]
  Vec<D> to = Vec<D>::Zero();    // centre of j (as touching i), or the contact point for a boundary [m]
  double force_N = 0.0;          // |force on i| [N; 2D N/m]
};

/// Mean magnitude of the contact forces [N]; a common threshold is a multiple of it.
template <int D>
double mean_contact_force(std::span<const Contact<D>> contacts) {
  if (contacts.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& c : contacts) sum += c.force_on_i.norm();
  return sum / double(contacts.size());
}

/// Contacts with |f| > threshold_N, in input order.
template <int D>
std::vector<ForceChainLink<D>> force_chains(std::span<const Contact<D>> contacts,
                                            std::span<const Vec<D>> positions_m, double threshold_N,
                                            bool include_boundary_contacts = false) {
  require(threshold_N >= 0.0, "force chains: threshold {} N must be >= 0", threshold_N);
  const auto n = static_cast<std::int64_t>(positions_m.size());
  std::vector<ForceChainLink<D>> links;
  for (const auto& c : contacts) {
    const double f = c.force_on_i.norm();
    if (!(f > threshold_N)) continue;
    if (!c.has_partner() && !include_boundary_contacts) continue;
    require(c.i >= 0 && c.i < n && c.j < n, "force chains: contact ({}, {}) outside 0..{}", c.i, c.j, n - 1);
    const Vec<D> from = positions_m[c.i];
    // The partner centre lies on the line of centres, |branch_j| beyond the contact point; this
    // also places a partner seen through a symmetry image next to grain i, where it touches.
    const Vec<D> contact_point = from + c.branch_i;
    const double reach = c.branch_i.norm();
    const Vec<D> to = c.has_partner() && reach > 0.0
                          ? Vec<D>(contact_point + c.branch_i * (c.branch_j.norm() / reach))
                          : contact_point;
    links.push_back({c.i, c.j, from, to, f});
  }
  return links;
}

}  // namespace blastgran::diag
