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
#include <cstdio>
#include <cstring>
#include <exception>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

namespace blastgran::dem {

namespace wire {

/// The types sent as their bytes (opt-in: no pointers or views): scalars, Eigen's fixed-size
/// vectors (their scalars inline) and the carried contact histories. 2D entries carry 4 bytes of
/// padding, sent as they are (harmless, though a memory checker will name them).
template <class T>
struct plain : std::is_arithmetic<T> {};
template <class S, int R>
struct plain<Eigen::Matrix<S, R, 1>> : std::true_type {};
template <>
struct plain<HistoryCarry<2>::Entry> : std::true_type {};
template <>
struct plain<HistoryCarry<3>::Entry> : std::true_type {};
template <class T>
inline constexpr bool plain_data = plain<T>::value;

/// Appends a vector of a trivially copyable type: its length (u64), then its bytes.
template <class T>
void put(std::vector<char>& out, const std::vector<T>& values) {
  static_assert(plain_data<T>);
  const std::uint64_t n = values.size();
  const auto* head = reinterpret_cast<const char*>(&n);
  out.insert(out.end(), head, head + sizeof n);
  if (n == 0) return;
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
  if (n > 0) std::memcpy(static_cast<void*>(values.data()), in.data(), n * sizeof(T));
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
  SlabChain(std::vector<double> edges_m, MPI_Comm comm = MPI_COMM_WORLD) {
    MPI_Comm_rank(comm, &rank_);
    MPI_Comm_size(comm, &ranks_);
    require(edges_m.size() == std::size_t(ranks_) + 1,
            "mpi slabs: {} slab edges for {} ranks (one more needed)", edges_m.size(), ranks_);
    for (std::size_t k = 0; k + 1 < edges_m.size(); ++k)
      require(edges_m[k] < edges_m[k + 1], "mpi slabs: slab edges {} and {} m do not rise", edges_m[k],
              edges_m[k + 1]);
    lo_m_ = edges_m[std::size_t(rank_)];
    hi_m_ = edges_m[std::size_t(rank_) + 1];
    MPI_Comm_dup(comm, &comm_);  // its own messages: no other listener on `comm` sees them
    left_ = rank_ > 0 ? rank_ - 1 : MPI_PROC_NULL;
    right_ = rank_ + 1 < ranks_ ? rank_ + 1 : MPI_PROC_NULL;
  }

  ~SlabChain() { MPI_Comm_free(&comm_); }
  SlabChain(const SlabChain&) = delete;
  SlabChain& operator=(const SlabChain&) = delete;

  /// The first exchange, after the engine's construction (its own first lists): migrants, halos,
  /// lists and forces with the ghosts.
  void start(Engine<D>& part) {
    together([&] {
      part.prepare_rebuild();
      migrate_and_exchange_halos(part);
      part.complete_rebuild();
      part.refresh_forces();
    });
  }

  /// One step of this rank's part, in step with the other ranks.
  void step(Engine<D>& part) {
    together([&] {
      int rebuild = part.begin_step() ? 1 : 0;
      MPI_Allreduce(MPI_IN_PLACE, &rebuild, 1, MPI_INT, MPI_LOR, comm_);
      if (rebuild) {
        part.prepare_rebuild();
        migrate_and_exchange_halos(part);
      } else {
        exchange_halo_state(part);
      }
      part.end_step(rebuild != 0);
    });
  }

  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  /// Bytes this rank has sent to its neighbours so far, and how many grains left it.
  std::uint64_t bytes_sent() const { return bytes_sent_; }
  std::uint64_t grains_sent() const { return grains_sent_; }

 private:
  /// Runs a phase; an error on one rank would leave its neighbours waiting for it forever, so
  /// it ends every rank (MPI_Abort) after its one line.
  template <class Phase>
  void together(Phase&& phase) {
    try {
      phase();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "blastgran: rank %d of %d: %s\n", rank_, ranks_, e.what());
      std::fflush(stderr);
      MPI_Abort(comm_, 2);
    }
  }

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
    require(out_n <= max_message_bytes,
            "mpi slabs: a message of {} bytes for rank {}, above the {} a rank reads", out_n, to,
            max_message_bytes);
    MPI_Sendrecv(&out_n, 1, MPI_UINT64_T, to, 0, &in_n, 1, MPI_UINT64_T, from, 0, comm_, MPI_STATUS_IGNORE);
    require(in_n <= max_message_bytes,
            "mpi slabs: rank {} announces a message of {} bytes, above the {} read", from, in_n,
            max_message_bytes);
    in.resize(in_n);
    MPI_Sendrecv(out.data(), int(out_n), MPI_BYTE, to, 1, in.data(), int(in_n), MPI_BYTE, from, 1, comm_,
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
    for (std::size_t i = 0; i < part.particles().size(); ++i) {  // a grain that skipped a slab
      const double x = part.particles().position[i][0];
      require(x >= lo_m_ && x < hi_m_,
              "mpi slabs: grain {} at x = {:.6g} m lies outside rank {}'s slab [{:.6g}, {:.6g}) m "
              "after migration: it crossed more than a neighbour's slab",
              part.particles().id[i], x, rank_, lo_m_, hi_m_);
    }
    // The halo's depth: the largest pair's contact distance over the scene, plus the skin.
    double r_max = part.particles().max_radius();
    MPI_Allreduce(MPI_IN_PLACE, &r_max, 1, MPI_DOUBLE, MPI_MAX, comm_);
    const double reach = 2.0 * r_max + part.skin_m();
    // A halo reaches one neighbour: a slab between two must be at least that deep, or a grain of
    // the one before would meet a grain of the one after.
    require(left_ == MPI_PROC_NULL || right_ == MPI_PROC_NULL || hi_m_ - lo_m_ >= reach,
            "mpi slabs: rank {}'s slab is {:.4g} m deep, below the halo's {:.4g} m (2 r_max + skin): use "
            "fewer ranks",
            rank_, hi_m_ - lo_m_, reach);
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
    for (const int side : {0, 1}) {  // in the order set_remote_ghosts had them
      if ((side == 0 ? left_ : right_) == MPI_PROC_NULL) continue;
      std::span<const char> in(side == 0 ? from_left : from_right);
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
