#pragma once
// ContactList<D, Partner>: a list of candidate contacts in compressed rows (CSR). Row i holds
// the partners of grain i (a grain index, a ghost index or a wall index, depending on the
// list) and, per entry, the tangential spring history xi [m] of that contact. The engine keeps
// three of them (grain pairs, grain-image pairs, walls); one type keeps their build, trim,
// checkpoint and range checks in one place.
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/contact/stored_history.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace blastgran::dem {

template <int D, class Partner = std::uint32_t>
struct ContactList {
  std::vector<std::uint32_t> start;  // row i spans entries [start[i], start[i + 1])
  std::vector<Partner> partner;
  std::vector<StoredHistory<D>> history;  // tangential displacement [m] (float), zero while open

  std::size_t rows() const { return start.empty() ? 0 : start.size() - 1; }
  std::size_t size() const { return partner.size(); }
  std::uint32_t begin(std::uint32_t row) const { return start[row]; }
  std::uint32_t end(std::uint32_t row) const { return start[row + 1]; }

  /// Starts a build of `rows` empty rows; the entry arrays keep their capacity (no
  /// reallocation while a list of similar length is rebuilt).
  void reset(std::size_t rows) {
    start.assign(rows + 1, 0);
    partner.clear();
    history.clear();
  }
  /// Ends row `row` after its entries were appended (rows are filled in order).
  void close_row(std::uint32_t row) { start[row + 1] = std::uint32_t(partner.size()); }

  /// Appends the rows of `piece` (a list built separately for the rows that follow).
  void append(const ContactList& piece) {
    const auto offset = std::uint32_t(partner.size());
    for (std::size_t r = 0; r < piece.rows(); ++r) start.push_back(offset + piece.start[r + 1]);
    partner.insert(partner.end(), piece.partner.begin(), piece.partner.end());
    history.insert(history.end(), piece.history.begin(), piece.history.end());
  }

  /// Lists grow by doubling while they are built; give back slack above 3 % (memory per grain
  /// is a budget: 200 bytes in 3D; the next build of a list of similar length reuses the rest).
  void trim() {
    trim(partner);
    trim(history);
  }

  /// Whether the list has `rows` well-formed rows and every partner is below `partners`
  /// (a damaged checkpoint must not index out of range).
  bool valid(std::size_t rows, std::size_t partners) const {
    bool ok = start.size() == rows + 1 && start.back() == partner.size() &&
              std::is_sorted(start.begin(), start.end()) && history.size() == partner.size();
    for (auto j : partner) ok = ok && std::size_t(j) < partners;
    return ok;
  }

  template <class Writer>
  void save(Writer& out) const {
    out.vector(start);
    out.vector(partner);
    out.vector(history);
  }
  template <class Reader>
  void load(Reader& in) {
    in.vector(start);
    in.vector(partner);
    in.vector(history);
  }

 private:
  template <class V>
  static void trim(V& v) {
    if (v.capacity() > v.size() + v.size() / 32 + 64) v.shrink_to_fit();
  }
};

}  // namespace blastgran::dem
