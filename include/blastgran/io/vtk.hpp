#pragma once
// VTK XML files for ParaView (ASCII, so they diff and grep): grains as PolyData (.vtp, one
// point per grain with a "radius" array: use ParaView's Point Gaussian or Glyph filter), meshes
// as UnstructuredGrid (.vtu; triangles, quads, tetrahedra, hexahedra) and .pvd collections that
// tie a time series of either together. Every write is atomic (io/atomic_file.hpp).
//
//   io::write_grains_vtp(out / "grains.vtp", set.position, set.radius,
//                        {io::VtkField::scalar("phi_local", phi)});
//   io::PvdCollection series(out / "grains.pvd");
//   series.add(t_s, "grains_0001.vtp");   // rewrites grains.pvd each time
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/io/atomic_file.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace blastgran::io {

/// A named data array attached to points or cells: `components` values per entry.
struct VtkField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // entry-major: entry e, component c at e * components + c

  std::size_t entries() const { return values.size() / std::size_t(components); }

  static VtkField scalar(std::string name, std::span<const double> values) {
    return {std::move(name), 1, std::vector<double>(values.begin(), values.end())};
  }
  /// A vector field; 2D vectors get z = 0 (VTK vectors have three components).
  template <int D>
  static VtkField vector(std::string name, std::span<const Vec<D>> values) {
    VtkField field{std::move(name), 3, {}};
    field.values.reserve(values.size() * 3);
    for (const auto& v : values)
      for (int c = 0; c < 3; ++c) field.values.push_back(c < D ? v[c] : 0.0);
    return field;
  }
};

/// VTK cell type codes (vtkCellType.h) for the cells blastgran meshes use.
enum class VtkCell : int { triangle = 5, quad = 9, tetra = 10, hexahedron = 12 };

inline int vtk_cell_nodes(VtkCell cell) {
  switch (cell) {
    case VtkCell::triangle:
      return 3;
    case VtkCell::quad:
      return 4;
    case VtkCell::tetra:
      return 4;
    case VtkCell::hexahedron:
      return 8;
  }
  return 0;
}

namespace detail {

inline std::string xml_escape(std::string_view text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// One <DataArray> of doubles, values in shortest round-trip form, 9 per line.
inline void append_array(std::string& out, std::string_view name, int components,
                         std::span<const double> values) {
  fmt::format_to(std::back_inserter(out), "<DataArray type=\"Float64\"");
  if (!name.empty()) fmt::format_to(std::back_inserter(out), " Name=\"{}\"", xml_escape(name));
  fmt::format_to(std::back_inserter(out), " NumberOfComponents=\"{}\" format=\"ascii\">\n", components);
  for (std::size_t k = 0; k < values.size(); ++k) {
    const double v = values[k];
    // ParaView's ASCII reader does not accept "nan"/"inf"; write a large sentinel instead.
    fmt::format_to(std::back_inserter(out), "{}{}", std::isfinite(v) ? v : (v > 0 ? 1e300 : -1e300),
                   (k + 1) % 9 == 0 || k + 1 == values.size() ? '\n' : ' ');
  }
  out += "</DataArray>\n";
}

inline void append_int_array(std::string& out, std::string_view name, std::span<const std::int64_t> values) {
  fmt::format_to(std::back_inserter(out), "<DataArray type=\"Int64\" Name=\"{}\" format=\"ascii\">\n", name);
  for (std::size_t k = 0; k < values.size(); ++k)
    fmt::format_to(std::back_inserter(out), "{}{}", values[k],
                   (k + 1) % 12 == 0 || k + 1 == values.size() ? '\n' : ' ');
  out += "</DataArray>\n";
}

inline void append_fields(std::string& out, std::string_view tag, std::span<const VtkField> fields,
                          std::size_t entries, std::string_view what, std::string_view attributes = "") {
  fmt::format_to(std::back_inserter(out), "<{}{}>\n", tag, attributes);
  for (const auto& f : fields) {
    require(f.components >= 1 && f.values.size() == entries * std::size_t(f.components),
            "vtk: {} array '{}' has {} values, expected {} x {} components", what, f.name, f.values.size(),
            entries, f.components);
    append_array(out, f.name, f.components, f.values);
  }
  fmt::format_to(std::back_inserter(out), "</{}>\n", tag);
}

template <int D>
std::vector<double> padded_points(std::span<const Vec<D>> points) {
  std::vector<double> xyz;
  xyz.reserve(points.size() * 3);
  for (const auto& p : points)
    for (int c = 0; c < 3; ++c) xyz.push_back(c < D ? p[c] : 0.0);
  return xyz;
}

}  // namespace detail

/// Grains (or any points) as a .vtp: positions [m], "radius" [m] and any further point arrays.
template <int D>
void write_grains_vtp(const std::filesystem::path& path, std::span<const Vec<D>> positions,
                      std::span<const double> radius, std::span<const VtkField> point_fields = {}) {
  const std::size_t n = positions.size();
  require(radius.size() == n, "vtk: {} radii for {} grains in '{}'", radius.size(), n, path.string());
  std::string out;
  out.reserve(n * 80);
  out += "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
  fmt::format_to(std::back_inserter(out),
                 "<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
                 "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                 n, n);
  std::vector<VtkField> fields{VtkField::scalar("radius", radius)};
  fields.insert(fields.end(), point_fields.begin(), point_fields.end());
  detail::append_fields(out, "PointData", fields, n, "point", " Scalars=\"radius\"");
  out += "<Points>\n";
  detail::append_array(out, "", 3, detail::padded_points<D>(positions));
  out += "</Points>\n<Verts>\n";
  std::vector<std::int64_t> ids(n), offsets(n);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = std::int64_t(k);
    offsets[k] = std::int64_t(k + 1);
  }
  detail::append_int_array(out, "connectivity", ids);
  detail::append_int_array(out, "offsets", offsets);
  out += "</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

template <int D>
void write_grains_vtp(const std::filesystem::path& path, const std::vector<Vec<D>>& positions,
                      const std::vector<double>& radius, const std::vector<VtkField>& point_fields = {}) {
  write_grains_vtp<D>(path, std::span<const Vec<D>>(positions), std::span<const double>(radius),
                      std::span<const VtkField>(point_fields));
}

/// An unstructured mesh of one cell type as a .vtu: nodes [m], `connectivity` lists
/// vtk_cell_nodes(cell) node indices per cell (VTK's node order), then point and cell arrays.
template <int D>
void write_mesh_vtu(const std::filesystem::path& path, std::span<const Vec<D>> nodes,
                    std::span<const std::int64_t> connectivity, VtkCell cell,
                    std::span<const VtkField> point_fields = {}, std::span<const VtkField> cell_fields = {}) {
  const std::size_t per_cell = std::size_t(vtk_cell_nodes(cell));
  require(connectivity.size() % per_cell == 0,
          "vtk: connectivity of '{}' has {} entries, not a multiple of {}", path.string(),
          connectivity.size(), per_cell);
  const std::size_t cells = connectivity.size() / per_cell;
  for (const auto node : connectivity)
    require(node >= 0 && std::size_t(node) < nodes.size(), "vtk: node index {} in '{}' outside [0, {})", node,
            path.string(), nodes.size());
  std::string out;
  out +=
      "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n";
  fmt::format_to(std::back_inserter(out),
                 "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", nodes.size(),
                 cells);
  detail::append_fields(out, "PointData", point_fields, nodes.size(), "point");
  detail::append_fields(out, "CellData", cell_fields, cells, "cell");
  out += "<Points>\n";
  detail::append_array(out, "", 3, detail::padded_points<D>(nodes));
  out += "</Points>\n<Cells>\n";
  detail::append_int_array(out, "connectivity", connectivity);
  std::vector<std::int64_t> offsets(cells), types(cells, std::int64_t(cell));
  for (std::size_t c = 0; c < cells; ++c) offsets[c] = std::int64_t((c + 1) * per_cell);
  detail::append_int_array(out, "offsets", offsets);
  // VTK wants UInt8 cell types; Int64 is accepted by the reader too, but keep to the spec.
  out += "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c)
    fmt::format_to(std::back_inserter(out), "{}{}", int(cell),
                   (c + 1) % 20 == 0 || c + 1 == cells ? '\n' : ' ');
  out += "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  write_file_atomic(path, out);
}

/// A .pvd collection: a list of (time, dataset file) that ParaView opens as one time series.
/// Each add() rewrites the .pvd atomically, so a crashed run still leaves a readable series.
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}

  /// `dataset` is stored relative to the .pvd's folder when it lies inside it.
  void add(double time_s, const std::filesystem::path& dataset, int part = 0) {
    std::filesystem::path file = dataset;
    if (file.is_absolute() && path_.has_parent_path()) {
      const auto relative = file.lexically_relative(path_.parent_path());
      if (!relative.empty() && *relative.begin() != "..") file = relative;
    }
    entries_.push_back({time_s, part, file.generic_string()});
    write();
  }

  std::size_t size() const { return entries_.size(); }
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Entry {
    double time_s;
    int part;
    std::string file;
  };

  void write() const {
    std::string out =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    for (const auto& e : entries_)
      fmt::format_to(std::back_inserter(out),
                     "<DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n", e.time_s, e.part,
                     detail::xml_escape(e.file));
    out += "</Collection>\n</VTKFile>\n";
    write_file_atomic(path_, out);
  }

  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace blastgran::io
