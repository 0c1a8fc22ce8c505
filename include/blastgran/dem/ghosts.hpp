#pragma once
// GhostImages<D>: the images T(o) of the grains o that lie within reach of a symmetry
// boundary, under every transform T of the symmetry table that lands them near the reduced
// domain. The engine bins them with the grains, so that a grain near a mirror plane or a
// periodic face meets the images of its neighbours across it exactly as in the full body.
// An image is made at a list rebuild and moved with its owner between rebuilds.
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
  std::vector<Vec<D>> position;      // T(x_owner) [m]
  std::vector<Vec<D>> velocity;      // A_T v_owner [m/s]

  std::size_t size() const { return owner.size(); }

  /// Images of the grains at `x` (velocities `v`) within `reach_m` of a boundary: one per
  /// transform that puts the image within `reach_m` of the domain. A grain on a mirror plane
  /// is its own image there and gets none.
  void make(const Symmetry<D>& symmetry, std::span<const Vec<D>> x, std::span<const Vec<D>> v,
            double reach_m) {
    owner.clear();
    transform.clear();
    position.clear();
    velocity.clear();
    if (symmetry.kind() == Symmetry<D>::Kind::none) return;
    const auto& table = symmetry.transforms();
    for (std::uint32_t i = 0; i < x.size(); ++i) {
      if (symmetry.depth_inside(x[i]) > reach_m) continue;  // far from every boundary
      for (std::size_t t = 1; t < table.size(); ++t) {
        const Vec<D> image = table[t].apply(x[i]);
        if (!symmetry.near_domain(image, reach_m)) continue;
        if ((image - x[i]).squaredNorm() < 1e-24) continue;  // on a mirror plane: itself
        owner.push_back(i);
        transform.push_back(int(t));
        position.push_back(image);
        velocity.push_back(table[t].linear * v[i]);
      }
    }
  }

  /// Moves the images with their owners (between rebuilds: same owners, same transforms).
  void update(const Symmetry<D>& symmetry, std::span<const Vec<D>> x, std::span<const Vec<D>> v) {
    const auto& table = symmetry.transforms();
    for (std::size_t g = 0; g < owner.size(); ++g) {
      const auto& t = table[std::size_t(transform[g])];
      position[g] = t.apply(x[owner[g]]);
      velocity[g] = t.linear * v[owner[g]];
    }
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
    bool ok = transform.size() == owner.size() && position.size() == owner.size() &&
              velocity.size() == owner.size();
    for (auto o : owner) ok = ok && o < grains;
    for (auto t : transform) ok = ok && t > 0 && std::size_t(t) < symmetry.size();
    return ok;
  }

  /// Bytes held by the image arrays (capacity).
  std::size_t bytes() const {
    return owner.capacity() * (2 * sizeof(Vec<D>) + sizeof(std::uint32_t) + sizeof(int));
  }

  template <class Writer>
  void save(Writer& out) const {
    out.vector(owner);
    out.vector(transform);
    out.vector(position);
    out.vector(velocity);
  }
  template <class Reader>
  void load(Reader& in) {
    in.vector(owner);
    in.vector(transform);
    in.vector(position);
    in.vector(velocity);
  }
};

}  // namespace blastgran::dem
