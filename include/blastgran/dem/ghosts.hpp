#pragma once
// GhostImages<D>: the images T(o) of the grains o that lie within reach of a symmetry
// boundary, under every transform T of the symmetry table that lands them near the reduced
// domain. The engine bins them with the grains, so that a grain near a mirror plane or a
// periodic face meets the images of its neighbours across it exactly as in the full body.
// An image is chosen at a list rebuild and moves with its owner between rebuilds: it is kept
// as (owner, transform) only, and its position and velocity are the owner's, transformed, where
// a contact needs them (the same arithmetic as a stored copy, 48 bytes an image saved in 3D).
#include <blastgran/core/blocks.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/dem/symmetry.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace blastgran::dem {

template <int D>
struct GhostImages {
  std::vector<std::uint32_t> owner;  // grain index of the image's owner
  std::vector<int> transform;        // index of T in the symmetry table (> 0)

  std::size_t size() const { return owner.size(); }

  /// Images of the grains at `x` within `reach_m` of a boundary: one per transform that puts
  /// the image within `reach_m` of the domain. A grain on a mirror plane is its own image there
  /// and gets none. The grains are shared by `threads` in blocks joined in order: the images of
  /// one thread, in the same order.
  void make(const Symmetry<D>& symmetry, std::span<const Vec<D>> x, double reach_m, int threads = 1) {
    owner.clear();
    transform.clear();
    if (symmetry.kind() == Symmetry<D>::Kind::none) return;
    if (threads <= 1) {
      add_images(symmetry, x, reach_m, 0, std::uint32_t(x.size()));
      return;
    }
    const auto pieces = map_blocks<GhostImages>(x.size(), threads, [&](std::size_t begin, std::size_t end) {
      GhostImages piece;
      piece.add_images(symmetry, x, reach_m, std::uint32_t(begin), std::uint32_t(end));
      return piece;
    });
    for (const auto& piece : pieces) {
      owner.insert(owner.end(), piece.owner.begin(), piece.owner.end());
      transform.insert(transform.end(), piece.transform.begin(), piece.transform.end());
    }
  }

  /// Position T(x_owner) [m] of image g, from the grains' positions `x`.
  Vec<D> position_of(std::size_t g, const Symmetry<D>& symmetry, std::span<const Vec<D>> x) const {
    return symmetry.transforms()[std::size_t(transform[g])].apply(x[owner[g]]);
  }
  /// Velocity A_T v_owner [m/s] of image g, from the grains' velocities `v`.
  Vec<D> velocity_of(std::size_t g, const Symmetry<D>& symmetry, std::span<const Vec<D>> v) const {
    return symmetry.transforms()[std::size_t(transform[g])].linear * v[owner[g]];
  }

  /// Whether image g is grain i's own image under a reflection: a contact the symmetry maps
  /// onto itself, whose force acts on i only and whose energy counts half.
  bool self_mirror(std::uint32_t g, std::uint32_t i, const Symmetry<D>& symmetry) const {
    return owner[g] == i && symmetry.is_involution(transform[g]);
  }
  /// Share of a contact of grain i with image g that belongs to the reduced domain.
  double weight(std::uint32_t g, std::uint32_t i, const Symmetry<D>& symmetry) const {
    return self_mirror(g, i, symmetry) ? 0.5 : 1.0;
  }

  /// Whether every image has an owner below `grains` and a transform of the table (a damaged
  /// checkpoint must not index out of range).
  bool valid(std::size_t grains, const Symmetry<D>& symmetry) const {
    bool ok = transform.size() == owner.size();
    for (auto o : owner) ok = ok && o < grains;
    for (auto t : transform) ok = ok && t > 0 && std::size_t(t) < symmetry.size();
    return ok;
  }

  /// Bytes held by the image arrays (capacity).
  std::size_t bytes() const {
    return owner.capacity() * sizeof(std::uint32_t) + transform.capacity() * sizeof(int);
  }

  template <class Writer>
  void save(Writer& out) const {
    out.vector(owner);
    out.vector(transform);
  }
  template <class Reader>
  void load(Reader& in) {
    in.vector(owner);
    in.vector(transform);
  }

 private:
  /// Appends the images of grains [begin, end).
  void add_images(const Symmetry<D>& symmetry, std::span<const Vec<D>> x, double reach_m, std::uint32_t begin,
                  std::uint32_t end) {
    const auto& table = symmetry.transforms();
    for (std::uint32_t i = begin; i < end; ++i) {
      if (symmetry.depth_inside(x[i]) > reach_m) continue;  // far from every boundary
      for (std::size_t t = 1; t < table.size(); ++t) {
        const Vec<D> image = table[t].apply(x[i]);
        if (!symmetry.near_domain(image, reach_m)) continue;
        if ((image - x[i]).squaredNorm() < 1e-24) continue;  // on a mirror plane: itself
        owner.push_back(i);
        transform.push_back(int(t));
      }
    }
  }
};

}  // namespace blastgran::dem
