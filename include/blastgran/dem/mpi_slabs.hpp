#pragma once
// SlabChain<D>: one part of a DEM scene per MPI rank, the parts being slabs along x in rank order
// (docs/design_mpi_scene.md, step 4 for the grains). Between an engine's step phases the chain
// moves, to and from the neighbouring ranks only:
//  - at a list rebuild, which every rank takes when any rank's grains ask for it (one
//    MPI_Allreduce a step), the grains that crossed into a neighbour's slab with their contact
//    histories (Engine::emigrate / immigrate), then each neighbour's new halo (select_halo);
//  - on the other steps, the same halo grains' positions and half-step velocities.
// The messages are the buffers the in-process parts hand each other, so a rank's part steps to
// the very bits of the same part in one process (tests/mpi/test_dem_mpi_slabs.cpp).
//
// For code that links an MPI itself (like study/mpi_pool.hpp): the library does not.
#include <blastgran/core/error.hpp>
#include <blastgran/core/mpi.hpp>
#include <blastgran/dem/engine.hpp>
#include <blastgran/dem/remote_ghosts.hpp>

#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace blastgran::dem {

namespace wire {

/// Values sent as their bytes: plain data without pointers (scalars, Eigen's fixed-size vectors,
/// which hold their scalars inline, and records of them). The trivially-copyable trait is too
/// strict for Eigen, whose types declare their copies.
template <class T>
inline constexpr bool plain_data = std::is_standard_layout_v<T> && std::is_trivially_destructible_v<T>;

/// Appends a vector of a trivially copyable type: its length (u64), then its bytes.
template <class T>
void put(std::vector<char>& out, const std::vector<T>& values) {
  static_assert(plain_data<T>);
  const std::uint64_t n = values.size();
  const auto* head = reinterpret_cast<const char*>(&n);
  out.insert(out.end(), head, head + sizeof n);
  const auto* body = static_cast<const char*>(static_cast<const void*>(values.data()));
  out.insert(out.end(), body, body + n * sizeof(T));
}

/// Reads what put() wrote from the front of `in`, never past its end (a short or damaged message
/// is refused with one line).
template <class T>
void take(std::span<const char>& in, std::vector<T>& values) {
  static_assert(plain_data<T>);
  std::uint64_t n = 0;
  require(in.size() >= sizeof n, "mpi slabs: a message ends inside an array's length");
  std::memcpy(&n, in.data(), sizeof n);
  in = in.subspan(sizeof n);
  require(n <= in.size() / sizeof(T), "mpi slabs: a message announces {} values in {} bytes", n, in.size());
  values.resize(n);
  std::memcpy(static_cast<void*>(values.data()), in.data(), n * sizeof(T));
  in = in.subspan(n * sizeof(T));
}

}  // namespace wire

template <int D>
std::vector<char> to_bytes(const RemoteGhosts<D>& g) {
  std::vector<char> out;
  wire::put(out, g.position), wire::put(out, g.velocity), wire::put(out, g.radius);
  wire::put(out, g.inv_mass), wire::put(out, g.id);
  return out;
}
template <int D>
RemoteGhosts<D> ghosts_from_bytes(std::span<const char> in) {
  RemoteGhosts<D> g;
  wire::take(in, g.position), wire::take(in, g.velocity), wire::take(in, g.radius);
  wire::take(in, g.inv_mass), wire::take(in, g.id);
  require(in.empty(), "mpi slabs: {} bytes after the halo's arrays", in.size());
  return g;  // its content is checked by Engine::set_remote_ghosts
}

template <int D>
std::vector<char> to_bytes(const Migrants<D>& m) {
  std::vector<char> out;
  const auto& p = m.grains;
  wire::put(out, p.position), wire::put(out, p.velocity), wire::put(out, p.force), wire::put(out, p.radius);
  wire::put(out, p.inv_mass), wire::put(out, p.id), wire::put(out, m.history_start),
      wire::put(out, m.histories);
  return out;
}
template <int D>
Migrants<D> migrants_from_bytes(std::span<const char> in) {
  Migrants<D> m;
  auto& p = m.grains;
  wire::take(in, p.position), wire::take(in, p.velocity), wire::take(in, p.force), wire::take(in, p.radius);
  wire::take(in, p.inv_mass), wire::take(in, p.id), wire::take(in, m.history_start),
      wire::take(in, m.histories);
  require(in.empty(), "mpi slabs: {} bytes after the migrants' arrays", in.size());
  return m;  // its content is checked by Engine::immigrate
}

template <int D>
class SlabChain {
 public:
  using VecD = Vec<D>;

  /// Rank r of `comm` owns the grains with edges_m[r] <= x < edges_m[r + 1] (edges rising, one
  /// more than the ranks; the outer ones may be infinite).
  SlabChain(std::vector<double> edges_m, MPI_Comm comm = MPI_COMM_WORLD) : comm_(comm) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
    require(edges_m.size() == std::size_t(ranks_) + 1,
            "mpi slabs: {} slab edges for {} ranks (one more needed)", edges_m.size(), ranks_);
    for (std::size_t k = 0; k + 1 < edges_m.size(); ++k)
      require(edges_m[k] < edges_m[k + 1], "mpi slabs: slab edges {} and {} m do not rise", edges_m[k],
              edges_m[k + 1]);
    lo_m_ = edges_m[std::size_t(rank_)];
    hi_m_ = edges_m[std::size_t(rank_) + 1];
    left_ = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
    right_ = rank_ + 1 < ranks_ ? rank_ + 1 : MPI_PROC_NULL;
  }

  /// The first exchange, after the engine's construction (its own first lists): migrants, halos,
  /// lists and forces with the ghosts.
  void start(Engine<D>& part) {
    part.prepare_rebuild();
    migrate_and_exchange_halos(part);
    part.complete_rebuild();
    part.refresh_forces();
  }

  /// One step of this rank's part, in step with the other ranks.
  void step(Engine<D>& part) {
    int rebuild = part.begin_step() ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &rebuild, 1, MPI_INT, MPI_LOR, comm_);
    if (rebuild) {
      part.prepare_rebuild();
      migrate_and_exchange_halos(part);
    } else {
      exchange_halo_state(part);
    }
    part.end_step(rebuild != 0);
  }

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  /// Bytes this rank has sent to its neighbours so far, and how many grains left it.
  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::uint64_t grains_sent() const { return grains_sent_; }

 private:
  /// Sends `to_left` and `to_right` to the neighbours and returns what they sent back (empty at
  /// the chain's ends): lengths first, then the bytes, each with MPI_Sendrecv.
  std::pair<std::vector<char>, std::vector<char>> exchange(const std::vector<char>& to_left,
                                                           const std::vector<char>& to_right) {
    std::vector<char> from_left, from_right;
    shift(to_right, right_, from_left, left_);  // rightwards: what the left neighbour sent
    shift(to_left, left_, from_right, right_);  // leftwards
    return {std::move(from_left), std::move(from_right)};
  }

  void shift(const std::vector<char>& out, int to, std::vector<char>& in, int from) {
    std::uint64_t out_n = to == MPI_PROC_NULL ? 0 : out.size(), in_n = 0;
    MPI_Sendrecv(&out_n, 1, MPI_UINT64_T, to, 0, &in_n, 1, MPI_UINT64_T, from, 0, comm_, MPI_STATUS_IGNORE);
    require(in_n <= max_message_bytes,
            "mpi slabs: rank {} announces a message of {} bytes, above the {} read", from, in_n,
            max_message_bytes);
    in.resize(in_n);
    MPI_Sendrecv(out.data(), int(out_n), MPI_CHAR, to, 1, in.data(), int(in_n), MPI_CHAR, from, 1, comm_,
                 MPI_STATUS_IGNORE);
    bytes_sent_ += out_n + (to == MPI_PROC_NULL ? 0 : sizeof out_n);
  }

  void migrate_and_exchange_halos(Engine<D>& part) {
    // Grains move less than half the skin between rebuilds, so a grain that left its slab is in a
    // neighbour's (a slab is far wider than the skin).
    const auto to_left = left_ == MPI_PROC_NULL
                             ? Migrants<D>{}
                             : part.emigrate([this](const VecD& x) { return x[0] < lo_m_; });
    const auto to_right = right_ == MPI_PROC_NULL
                              ? Migrants<D>{}
                              : part.emigrate([this](const VecD& x) { return x[0] >= hi_m_; });
    grains_sent_ += to_left.size() + to_right.size();
    {
      const auto [from_left, from_right] = exchange(to_bytes(to_left), to_bytes(to_right));
      if (left_ != MPI_PROC_NULL) part.immigrate(migrants_from_bytes<D>(from_left));
      if (right_ != MPI_PROC_NULL) part.immigrate(migrants_from_bytes<D>(from_right));
    }
    // The halo's depth: the largest pair's contact distance over the scene, plus the skin.
    double r_max = part.particles().max_radius();
    MPI_Allreduce(MPI_IN_PLACE, &r_max, 1, MPI_DOUBLE, MPI_MAX, comm_);
    const double reach = 2.0 * r_max + part.skin_m();
    halo_left_.clear(), halo_right_.clear();
    if (left_ != MPI_PROC_NULL)
      halo_left_ = select_halo<D>(part.particles(), reach, [this](const VecD& x) { return x[0] - lo_m_; });
    if (right_ != MPI_PROC_NULL)
      halo_right_ = select_halo<D>(part.particles(), reach, [this](const VecD& x) { return hi_m_ - x[0]; });
    const auto [from_left, from_right] = exchange(to_bytes(pack_halo(part.particles(), halo_left_)),
                                                  to_bytes(pack_halo(part.particles(), halo_right_)));
    RemoteGhosts<D> ghosts;
    if (left_ != MPI_PROC_NULL) ghosts.append(ghosts_from_bytes<D>(from_left));
    if (right_ != MPI_PROC_NULL) ghosts.append(ghosts_from_bytes<D>(from_right));
    part.set_remote_ghosts(std::move(ghosts));
  }

  void exchange_halo_state(Engine<D>& part) {
    std::vector<VecD> x, v;
    const auto state = [&](const std::vector<std::uint32_t>& halo) {
      pack_halo_state(part.particles(), halo, x, v);
      std::vector<char> out;
      wire::put(out, x), wire::put(out, v);
      return out;
    };
    const auto [from_left, from_right] = exchange(state(halo_left_), state(halo_right_));
    std::vector<VecD> all_x, all_v;
    for (const auto* bytes : {&from_left, &from_right}) {  // in the order set_remote_ghosts had them
      std::span<const char> in(*bytes);
      if (in.empty()) continue;
      wire::take(in, x), wire::take(in, v);
      require(in.empty(), "mpi slabs: {} bytes after a halo state", in.size());
      all_x.insert(all_x.end(), x.begin(), x.end());
      all_v.insert(all_v.end(), v.begin(), v.end());
    }
    part.update_remote_ghosts(all_x, all_v);
  }

  /// Largest message read [bytes]: 1 GiB, far above a halo of a million grains (some 100 MB).
  static constexpr std::uint64_t max_message_bytes = std::uint64_t(1) << 30;

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1, left_ = MPI_PROC_NULL, right_ = MPI_PROC_NULL;
  double lo_m_ = 0.0, hi_m_ = 0.0;                     // this rank's slab [lo, hi) along x
  std::vector<std::uint32_t> halo_left_, halo_right_;  // grains each neighbour holds as ghosts
  std::uint64_t bytes_sent_ = 0, grains_sent_ = 0;
};

}  // namespace blastgran::dem
