#pragma once
// HistoryCarry<D>: the tangential spring history of the open contacts, saved before a
// neighbour-list rebuild and looked up while the new lists are built. Grains are reordered
// and wrapped at a rebuild, so the carry is indexed by grain identity (ids below the scene's
// grain count), not by position in the arrays, and names a contact by (partner id, image
// transform).
//
// A pair of grain i with the image T(o) of grain o is listed on one side only, and the side
// may change between builds (after a wrap or a reorder). Seen from o the same contact is the
// pair (o, T^-1(i)), whose history is -A_T^-1 of the one seen from i: so find() looks on both
// sides and maps the partner's history back by -A_T.
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/contact_list.hpp>
#include <blastgran/dem/ghosts.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blastgran::dem {

template <int D>
class HistoryCarry {
 public:
  struct Entry {
    std::int64_t partner_id;   // grain id, or -1 - wall index
    int transform;             // of the partner image (0 = the grain itself, or a wall)
    StoredHistory<D> history;  // tangential displacement [m] as seen from the row's grain
  };

  /// Nothing carried (the first build): every contact starts with zero history.
  HistoryCarry() = default;

  /// The non-zero histories of the lists of the last build. Row i of each list is grain i,
  /// of identity id[i]; grain partners are indices, image partners indices into `ghosts`, wall
  /// partners wall indices. Lists of another grain count (none built yet) carry nothing. Each row
  /// writes only its own grain's entries, so `threads` share the rows with the result of one.
  HistoryCarry(std::span<const std::int64_t> id, const ContactList<D>& grains, const ContactList<D>& images,
               const GhostImages<D>& ghosts, const ContactList<D>& walls, int threads = 1)
      : HistoryCarry(id, id.size(), grains, images, ghosts, walls, ContactList<D>{}, {}, threads) {}

  /// The same for a part of a decomposed scene: ids below `id_count` (the scene's grain count),
  /// and the pairs with remote ghosts (`remote` lists partners into `remote_id`, their ids), whose
  /// histories each part keeps on its own side.
  HistoryCarry(std::span<const std::int64_t> id, std::size_t id_count, const ContactList<D>& grains,
               const ContactList<D>& images, const GhostImages<D>& ghosts, const ContactList<D>& walls,
               const ContactList<D>& remote, std::span<const std::int64_t> remote_id,
               [[maybe_unused]] int threads = 1) {
    const std::size_t n = id.size();
    if (grains.start.size() != n + 1) return;
    const bool with_remote = remote.start.size() == n + 1;
    std::vector<std::uint32_t> per_id(id_count, 0);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
    for (std::uint32_t i = 0; i < n; ++i) {
      auto& c = per_id[std::size_t(id[i])];
      for (auto e = grains.begin(i); e < grains.end(i); ++e) c += nonzero<D>(grains.history[e]);
      for (auto e = images.begin(i); e < images.end(i); ++e) c += nonzero<D>(images.history[e]);
      for (auto e = walls.begin(i); e < walls.end(i); ++e) c += nonzero<D>(walls.history[e]);
      if (with_remote)
        for (auto e = remote.begin(i); e < remote.end(i); ++e) c += nonzero<D>(remote.history[e]);
    }
    start_.assign(id_count + 1, 0);
    for (std::size_t k = 0; k < id_count; ++k) start_[k + 1] = start_[k] + per_id[k];
    entries_.resize(start_.back());
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
    for (std::uint32_t i = 0; i < n; ++i) {
      auto f = start_[std::size_t(id[i])];
      for (auto e = grains.begin(i); e < grains.end(i); ++e)
        if (nonzero<D>(grains.history[e])) entries_[f++] = {id[grains.partner[e]], 0, grains.history[e]};
      for (auto e = images.begin(i); e < images.end(i); ++e)
        if (nonzero<D>(images.history[e])) {
          const auto g = images.partner[e];
          entries_[f++] = {id[ghosts.owner[g]], ghosts.transform[g], images.history[e]};
        }
      for (auto e = walls.begin(i); e < walls.end(i); ++e)
        if (nonzero<D>(walls.history[e]))
          entries_[f++] = {-1 - std::int64_t(walls.partner[e]), 0, walls.history[e]};
      if (with_remote)
        for (auto e = remote.begin(i); e < remote.end(i); ++e)
          if (nonzero<D>(remote.history[e]))
            entries_[f++] = {remote_id[remote.partner[e]], 0, remote.history[e]};
    }
  }

  /// Number of carried (non-zero) histories.
  std::size_t size() const {
    return entries_.size();
  }
  bool empty() const {
    return entries_.empty();
  }

  /// History of the contact of grain id_i with partner T(id_o) (partner = id_o, or -1 - wall
  /// index with transform 0), as seen from id_i: stored on id_i's side, or on the partner's
  /// side as (id_o, T^-1(id_i)) and then seen from id_i as -A_T xi_o. Zero when not carried.
  StoredHistory<D> find(std::int64_t id_i, std::int64_t partner, int transform,
                        const Symmetry<D>& symmetry) const {
    if (entries_.empty()) return StoredHistory<D>::Zero();
    for (auto k = start_[std::size_t(id_i)]; k < start_[std::size_t(id_i) + 1]; ++k)
      if (entries_[k].partner_id == partner && entries_[k].transform == transform) return entries_[k].history;
    if (partner < 0) return StoredHistory<D>::Zero();  // a wall keeps no history of its own
    const auto& table = symmetry.transforms();
    const int t_inv = table[std::size_t(transform)].inverse;
    for (auto k = start_[std::size_t(partner)]; k < start_[std::size_t(partner) + 1]; ++k)
      if (entries_[k].partner_id == id_i && entries_[k].transform == t_inv)
        return to_stored<D>(-(table[std::size_t(transform)].linear * to_double(entries_[k].history)));
    return StoredHistory<D>::Zero();
  }

  /// What grains leaving for another part take along, for the grains of `ids` in turn (grain k's
  /// entries in [start[k], start[k + 1])): its own row's entries with grains, remote ghosts and
  /// walls, then those of the rows here that name it, seen from it (the history negated). The part
  /// they leave keeps its carry whole: its grains still find their side of a pair that is now
  /// shared. Returns how many image entries were left behind (a cut may not meet a symmetry
  /// boundary, docs/design_mpi_scene.md: the caller refuses any).
  std::size_t taken_by(std::span<const std::int64_t> ids, std::vector<std::uint32_t>& start,
                       std::vector<Entry>& taken) const {
    std::vector<std::vector<Entry>> per_grain(ids.size());
    std::size_t left_behind = 0;
    const std::size_t rows = start_.empty() ? 0 : start_.size() - 1;
    std::vector<std::int64_t> index_of(rows, -1);
    for (std::size_t k = 0; k < ids.size(); ++k)
      if (std::size_t(ids[k]) < rows) index_of[std::size_t(ids[k])] = std::int64_t(k);
    for (std::size_t row = 0; row < rows; ++row)
      for (auto e = start_[row]; e < start_[row + 1]; ++e) {
        const auto& c = entries_[e];
        if (c.transform != 0) {
          left_behind += index_of[row] >= 0 ||
                         (std::size_t(c.partner_id) < rows && index_of[std::size_t(c.partner_id)] >= 0);
          continue;
        }
        if (index_of[row] >= 0) per_grain[std::size_t(index_of[row])].push_back(c);
        if (c.partner_id >= 0 && std::size_t(c.partner_id) < rows && index_of[std::size_t(c.partner_id)] >= 0)
          per_grain[std::size_t(index_of[std::size_t(c.partner_id)])].push_back(
              {std::int64_t(row), 0, to_stored<D>(-to_double(c.history))});
      }
    start.assign(1, 0);
    taken.clear();
    for (const auto& entries : per_grain) {
      taken.insert(taken.end(), entries.begin(), entries.end());
      start.push_back(std::uint32_t(taken.size()));
    }
    return left_behind;
  }

  /// Adds what grains arriving from another part brought (taken_by's layout) to the rows of their
  /// ids; `id_count` rows when nothing was carried yet.
  void merge(std::span<const std::int64_t> ids, std::span<const std::uint32_t> start,
             std::span<const Entry> brought, std::size_t id_count) {
    if (start_.empty()) start_.assign(id_count + 1, 0);
    const std::size_t rows = start_.size() - 1;
    std::vector<std::uint32_t> extra(rows, 0);
    for (std::size_t k = 0; k < ids.size(); ++k) extra[std::size_t(ids[k])] += start[k + 1] - start[k];
    std::vector<std::uint32_t> grown(rows + 1, 0);
    for (std::size_t row = 0; row < rows; ++row)
      grown[row + 1] = grown[row] + (start_[row + 1] - start_[row]) + extra[row];
    std::vector<Entry> entries(grown.back());
    std::vector<std::uint32_t> fill(grown.begin(), grown.end() - 1);
    for (std::size_t row = 0; row < rows; ++row)
      for (auto e = start_[row]; e < start_[row + 1]; ++e) entries[fill[row]++] = entries_[e];
    for (std::size_t k = 0; k < ids.size(); ++k)
      for (auto e = start[k]; e < start[k + 1]; ++e) entries[fill[std::size_t(ids[k])]++] = brought[e];
    start_.swap(grown);
    entries_.swap(entries);
  }

  /// Follows the wrap of grains back into a periodic domain: wrap_of_id[id] is the transform
  /// W applied to grain id (0 = none). A pair (i, T(o)) becomes (i, W_i T W_o^-1), and i's
  /// history turns with i: xi -> A_Wi xi.
  void rewrap(std::span<const int> wrap_of_id, const Symmetry<D>& symmetry) {
    const std::size_t rows = start_.empty() ? 0 : start_.size() - 1;
    for (std::size_t id = 0; id < rows; ++id)
      for (std::uint32_t k = start_[id]; k < start_[id + 1]; ++k) {
        auto& c = entries_[k];
        const int wrap_i = wrap_of_id[id];
        const int wrap_o = c.partner_id >= 0 ? wrap_of_id[std::size_t(c.partner_id)] : 0;
        if (c.partner_id >= 0) c.transform = symmetry.rewrap(c.transform, wrap_i, wrap_o);
        if (wrap_i != 0)
          c.history = to_stored<D>(symmetry.transforms()[std::size_t(wrap_i)].linear * to_double(c.history));
      }
  }

 private:
  std::vector<std::uint32_t> start_;  // entries of grain id: [start_[id], start_[id + 1])
  std::vector<Entry> entries_;
};

}  // namespace blastgran::dem
