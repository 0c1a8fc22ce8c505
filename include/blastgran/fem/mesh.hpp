#pragma once
// Unstructured Lagrangian mesh of the charge: 4-node quadrilaterals (D = 2, plane strain, nodes
// counter-clockwise) or 8-node hexahedra (D = 3, node order of fem/element_geometry.hpp: 0-3
// counter-clockwise seen from +z, 4-7 above them).
//
// Besides nodes and elements a mesh carries what a solver and a coupler need to know about its
// boundary:
//   * outer_boundary: the facets (edges in 2D, quadrilateral faces in 3D) on the outer surface,
//     with their node ids in the order that makes the normal point outward, and the element they
//     belong to. A grain-charge contact model walks this list.
//   * symmetry: nodes on symmetry planes (lines in 2D) and the plane normal; the solver removes
//     the normal velocity component of these nodes (a roller). A node on two planes gets two
//     entries and may move only along their intersection.
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/fem/element_geometry.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace blastgran::fem {

template <int D>
requires SpatialDimension<D>
struct Mesh {
  static constexpr int nodes_per_element = D == 2 ? 4 : 8;
  static constexpr int nodes_per_facet = D == 2 ? 2 : 4;

  struct Facet {
    std::array<int, nodes_per_facet> nodes;  ///< ordered so that the normal points outward
    int element;                             ///< the element the facet belongs to
  };
  struct SymmetryNode {
    int node;
    Vec<D> normal;  ///< unit normal of the symmetry plane through the node
  };

  std::vector<Vec<D>> nodes;
  std::vector<std::array<int, nodes_per_element>> elements;
  std::vector<Facet> outer_boundary;
  std::vector<SymmetryNode> symmetry;

  int node_count() const { return static_cast<int>(nodes.size()); }
  int element_count() const { return static_cast<int>(elements.size()); }
};

/// Signed area of a quadrilateral with corners x0..x3 counter-clockwise (shoelace / diagonal
/// cross product): A = ((x2 - x0) x (x3 - x1)) / 2.
inline double quad_area(const Vec<2>& x0, const Vec<2>& x1, const Vec<2>& x2, const Vec<2>& x3) {
  const Vec<2> d1 = x2 - x0, d2 = x3 - x1;
  return 0.5 * (d1.x() * d2.y() - d1.y() * d2.x());
}

/// Centroid (node average) of an element.
template <int D>
Vec<D> element_center(const Mesh<D>& mesh, int e) {
  Vec<D> c = Vec<D>::Zero();
  for (int n : mesh.elements[e]) c += mesh.nodes[n];
  return c / Mesh<D>::nodes_per_element;
}

/// Corner positions of element e.
template <int D>
std::array<Vec<D>, Mesh<D>::nodes_per_element> element_nodes(const Mesh<D>& mesh, int e) {
  std::array<Vec<D>, Mesh<D>::nodes_per_element> x;
  for (int a = 0; a < Mesh<D>::nodes_per_element; ++a) x[a] = mesh.nodes[mesh.elements[e][a]];
  return x;
}

/// Total area (2D, per unit depth) or volume (3D) of a mesh.
template <int D>
double mesh_volume(const Mesh<D>& mesh) {
  double v = 0;
  for (int e = 0; e < mesh.element_count(); ++e) v += element_geometry(element_nodes(mesh, e)).volume;
  return v;
}
inline double mesh_area(const Mesh<2>& mesh) {
  return mesh_volume(mesh);
}

/// Throws InputError naming the first element with non-positive volume or a node id out of range.
template <int D>
void validate(const Mesh<D>& mesh) {
  const int n = mesh.node_count();
  for (int e = 0; e < mesh.element_count(); ++e) {
    for (int id : mesh.elements[e])
      require(id >= 0 && id < n, "mesh element {} refers to node {} (have {} nodes)", e, id, n);
    const double v = element_geometry(element_nodes(mesh, e)).volume;
    const Vec<D> c = element_center(mesh, e);
    require(v > 0.0, "mesh element {} at ({:.6g}, {:.6g}{}) m has {} {:.6g} (limit > 0: wrong node order?)",
            e, c[0], c[1], D == 3 ? fmt::format(", {:.6g}", c[D - 1]) : std::string(),
            D == 2 ? "area" : "volume", v);
  }
  for (const auto& f : mesh.outer_boundary)
    require(f.element >= 0 && f.element < mesh.element_count(),
            "boundary facet refers to element {} (have {})", f.element, mesh.element_count());
  for (const auto& s : mesh.symmetry)
    require(s.node >= 0 && s.node < n && std::abs(s.normal.norm() - 1.0) < 1e-12,
            "symmetry entry for node {} needs a unit normal (norm {})", s.node, s.normal.norm());
}

}  // namespace blastgran::fem
