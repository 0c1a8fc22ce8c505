#pragma once
// VTK XML files for ParaView: grains as PolyData (.vtp, one point per grain with a "radius"
// array: use ParaView's Point Gaussian or Glyph filter), meshes as UnstructuredGrid (.vtu;
// triangles, quads, tetrahedra, hexahedra) and .pvd collections that tie a time series of either
// together. Every write is atomic (io/atomic_file.hpp).
//
// Three encodings (VtkEncoding): ascii (every value in full, Float64 for floating arrays: diffs
// and greps, for debugging), raw (binary appended data, each array's declared type, a UInt64
// byte count before each array) and compressed (the same, zlib-compressed in blocks with VTK's
// header: UInt64 [blocks, block size, last block size (0: full), compressed size of each block]).
// A field's VtkType says what the binary encodings store: float32 keeps a relative rounding error
// of at most 2^-24 = 6.0e-8 (round to nearest), far below what a picture or a probe can show.
//
//   io::write_grains_vtp(out / "grains.vtp", set.position, set.radius,
//                        {io::VtkField::scalar("phi_local", phi)}, io::VtkEncoding::compressed);
//   io::PvdCollection series(out / "grains.pvd");
//   series.add(t_s, "grains_0001.vtp");   // rewrites grains.pvd each time
#include <blastgran/core/error.hpp>
#include <blastgran/core/vec.hpp>
#include <blastgran/io/atomic_file.hpp>

#include <fmt/core.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace blastgran::io {

/// How a file's arrays are stored (see the header comment).
enum class VtkEncoding { ascii, raw, compressed };

/// The type a binary encoding stores an array as (ASCII writes floating types as Float64).
enum class VtkType { float32, float64, int32, uint32, int64, uint8 };

inline const char* vtk_type_name(VtkType type, VtkEncoding encoding) {
  switch (type) {
    case VtkType::float32:
      return encoding == VtkEncoding::ascii ? "Float64" : "Float32";
    case VtkType::float64:
      return "Float64";
    case VtkType::int32:
      return "Int32";
    case VtkType::uint32:
      return "UInt32";
    case VtkType::int64:
      return "Int64";
    case VtkType::uint8:
      return "UInt8";
  }
  return "Float64";
}

inline std::size_t vtk_type_bytes(VtkType type) {
  switch (type) {
    case VtkType::float32:
    case VtkType::int32:
    case VtkType::uint32:
      return 4;
    case VtkType::uint8:
      return 1;
    case VtkType::float64:
    case VtkType::int64:
      return 8;
  }
  return 8;
}

/// A named data array attached to points or cells: `components` values per entry. Integer
/// types hold integers (exact in a double up to 2^53).
struct VtkField {
  std::string name;
  int components = 1;
  std::vector<double> values;  // entry-major: entry e, component c at e * components + c
  VtkType type = VtkType::float64;

  std::size_t entries() const { return values.size() / std::size_t(components); }

  static VtkField scalar(std::string name, std::span<const double> values, VtkType type = VtkType::float64) {
    return {std::move(name), 1, std::vector<double>(values.begin(), values.end()), type};
  }
  /// A vector field; 2D vectors get z = 0 (VTK vectors have three components).
  template <int D>
  static VtkField vector(std::string name, std::span<const Vec<D>> values, VtkType type = VtkType::float64) {
    VtkField field{std::move(name), 3, {}, type};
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

/// One ASCII <DataArray>: values in shortest round-trip form, `per_line` per line.
template <class T>
void append_ascii_values(std::string& out, std::span<const T> values, std::size_t per_line) {
  for (std::size_t k = 0; k < values.size(); ++k) {
    const T v = values[k];
    const char sep = (k + 1) % per_line == 0 || k + 1 == values.size() ? '\n' : ' ';
    if constexpr (std::is_floating_point_v<T>) {
      // ParaView's ASCII reader does not accept "nan"/"inf"; write a large sentinel instead.
      fmt::format_to(std::back_inserter(out), "{}{}", std::isfinite(v) ? v : (v > 0 ? 1e300 : -1e300), sep);
    } else {
      fmt::format_to(std::back_inserter(out), "{}{}", v, sep);
    }
  }
}

/// The bytes of `values` as `type` (little endian, as on every machine the project runs on).
inline void append_binary_values(std::string& out, std::span<const double> values, VtkType type) {
  const std::size_t at = out.size(), width = vtk_type_bytes(type);
  out.resize(at + values.size() * width);
  char* p = out.data() + at;
  auto put = [&](auto v) {
    std::memcpy(p, &v, sizeof v);
    p += sizeof v;
  };
  for (const double v : values) {
    switch (type) {
      case VtkType::float32:
        put(float(v));
        break;
      case VtkType::float64:
        put(v);
        break;
      case VtkType::int32:
        put(std::int32_t(v));
        break;
      case VtkType::uint32:
        put(std::uint32_t(v));
        break;
      case VtkType::int64:
        put(std::int64_t(v));
        break;
      case VtkType::uint8:
        put(std::uint8_t(v));
        break;
    }
  }
}

// zlib blocks of this many uncompressed bytes (VTK's reader takes any size; its writer's
// default is 32 KiB); level 1 (Z_BEST_SPEED): see the measurement in docs/manual/outputs.md.
constexpr std::size_t vtk_block_bytes = std::size_t(1) << 16;
constexpr int vtk_zlib_level = 1;

inline void append_u64(std::string& out, std::uint64_t v) {
  char bytes[8];
  std::memcpy(bytes, &v, 8);
  out.append(bytes, 8);
}

/// `data` as one appended-data block: raw (UInt64 size + bytes) or VTK's zlib layout.
inline void append_block(std::string& out, std::string_view data, VtkEncoding encoding) {
  if (encoding == VtkEncoding::raw) {
    append_u64(out, data.size());
    out.append(data);
    return;
  }
  const std::size_t blocks = (data.size() + vtk_block_bytes - 1) / vtk_block_bytes;
  const std::size_t header_at = out.size();
  append_u64(out, blocks);
  append_u64(out, vtk_block_bytes);
  append_u64(out, data.size() % vtk_block_bytes);
  for (std::size_t b = 0; b < blocks; ++b) append_u64(out, 0);  // compressed sizes, filled below
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::string_view chunk = data.substr(b * vtk_block_bytes, vtk_block_bytes);
    uLongf size = compressBound(uLong(chunk.size()));
    const std::size_t at = out.size();
    out.resize(at + size);
    const int status =
        compress2(reinterpret_cast<Bytef*>(out.data() + at), &size,
                  reinterpret_cast<const Bytef*>(chunk.data()), uLong(chunk.size()), vtk_zlib_level);
    require(status == Z_OK, "vtk: zlib compression failed (status {})", status);
    out.resize(at + size);
    const std::uint64_t compressed = size;
    std::memcpy(out.data() + header_at + 8 * (3 + b), &compressed, 8);
  }
}

/// Builds one VTK XML file: the arrays go inline (ascii) or into the appended section.
class VtkXmlBuilder {
 public:
  VtkXmlBuilder(std::string type, VtkEncoding encoding) : encoding_(encoding), type_(std::move(type)) {
    xml_.reserve(1 << 12);
  }

  VtkEncoding encoding() const { return encoding_; }
  std::string& xml() { return xml_; }

  /// A <DataArray> of `values` stored as `type`.
  void array(std::string_view name, int components, std::span<const double> values, VtkType type) {
    fmt::format_to(std::back_inserter(xml_), "<DataArray type=\"{}\"", vtk_type_name(type, encoding_));
    if (!name.empty()) fmt::format_to(std::back_inserter(xml_), " Name=\"{}\"", xml_escape(name));
    fmt::format_to(std::back_inserter(xml_), " NumberOfComponents=\"{}\"", components);
    if (encoding_ == VtkEncoding::ascii) {
      xml_ += " format=\"ascii\">\n";
      const bool floating = type == VtkType::float32 || type == VtkType::float64;
      if (floating) {
        append_ascii_values(xml_, values, 9);
      } else {
        std::vector<std::int64_t> ints(values.begin(), values.end());
        append_ascii_values(xml_, std::span<const std::int64_t>(ints), 12);
      }
      xml_ += "</DataArray>\n";
      return;
    }
    fmt::format_to(std::back_inserter(xml_), " format=\"appended\" offset=\"{}\"/>\n", appended_.size());
    scratch_.clear();
    append_binary_values(scratch_, values, type);
    append_block(appended_, scratch_, encoding_);
  }

  /// The whole file: the XML written so far, then the appended data.
  std::string finish() {
    std::string out = "<?xml version=\"1.0\"?>\n<VTKFile type=\"" + type_ +
                      "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\"";
    if (encoding_ == VtkEncoding::compressed) out += " compressor=\"vtkZLibDataCompressor\"";
    out += ">\n";
    out.reserve(out.size() + xml_.size() + appended_.size() + 64);
    out += xml_;
    if (encoding_ != VtkEncoding::ascii) {
      out += "<AppendedData encoding=\"raw\">\n_";
      out += appended_;
      out += "\n</AppendedData>\n";
    }
    out += "</VTKFile>\n";
    return out;
  }

 private:
  VtkEncoding encoding_;
  std::string type_;
  std::string xml_, appended_, scratch_;
};

inline void append_fields(VtkXmlBuilder& out, std::string_view tag, std::span<const VtkField> fields,
                          std::size_t entries, std::string_view what, std::string_view attributes = "") {
  fmt::format_to(std::back_inserter(out.xml()), "<{}{}>\n", tag, attributes);
  for (const auto& f : fields) {
    require(f.components >= 1 && f.values.size() == entries * std::size_t(f.components),
            "vtk: {} array '{}' has {} values, expected {} x {} components", what, f.name, f.values.size(),
            entries, f.components);
    out.array(f.name, f.components, f.values, f.type);
  }
  fmt::format_to(std::back_inserter(out.xml()), "</{}>\n", tag);
}

/// The narrowest of Int32 / Int64 that holds indices below `bound`.
inline VtkType index_type(std::size_t bound) {
  return bound <= std::size_t(INT32_MAX) ? VtkType::int32 : VtkType::int64;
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
/// The binary encodings store positions and radii as `point_type`.
template <int D>
void write_grains_vtp(const std::filesystem::path& path, std::span<const Vec<D>> positions,
                      std::span<const double> radius, std::span<const VtkField> point_fields = {},
                      VtkEncoding encoding = VtkEncoding::ascii, VtkType point_type = VtkType::float64) {
  const std::size_t n = positions.size();
  require(radius.size() == n, "vtk: {} radii for {} grains in '{}'", radius.size(), n, path.string());
  detail::VtkXmlBuilder out("PolyData", encoding);
  fmt::format_to(std::back_inserter(out.xml()),
                 "<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"0\" "
                 "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n",
                 n, n);
  std::vector<VtkField> fields{VtkField::scalar("radius", radius, point_type)};
  fields.insert(fields.end(), point_fields.begin(), point_fields.end());
  detail::append_fields(out, "PointData", fields, n, "point", " Scalars=\"radius\"");
  out.xml() += "<Points>\n";
  out.array("", 3, detail::padded_points<D>(positions), point_type);
  out.xml() += "</Points>\n<Verts>\n";
  std::vector<double> ids(n), offsets(n);
  for (std::size_t k = 0; k < n; ++k) {
    ids[k] = double(k);
    offsets[k] = double(k + 1);
  }
  const VtkType index = detail::index_type(n + 1);
  out.array("connectivity", 1, ids, index);
  out.array("offsets", 1, offsets, index);
  out.xml() += "</Verts>\n</Piece>\n</PolyData>\n";
  write_file_atomic(path, out.finish());
}

template <int D>
void write_grains_vtp(const std::filesystem::path& path, const std::vector<Vec<D>>& positions,
                      const std::vector<double>& radius, const std::vector<VtkField>& point_fields = {},
                      VtkEncoding encoding = VtkEncoding::ascii, VtkType point_type = VtkType::float64) {
  write_grains_vtp<D>(path, std::span<const Vec<D>>(positions), std::span<const double>(radius),
                      std::span<const VtkField>(point_fields), encoding, point_type);
}

/// An unstructured mesh of one cell type as a .vtu: nodes [m], `connectivity` lists
/// vtk_cell_nodes(cell) node indices per cell (VTK's node order), then point and cell arrays.
/// The binary encodings store the nodes as `point_type`.
template <int D>
void write_mesh_vtu(const std::filesystem::path& path, std::span<const Vec<D>> nodes,
                    std::span<const std::int64_t> connectivity, VtkCell cell,
                    std::span<const VtkField> point_fields = {}, std::span<const VtkField> cell_fields = {},
                    VtkEncoding encoding = VtkEncoding::ascii, VtkType point_type = VtkType::float64) {
  const std::size_t per_cell = std::size_t(vtk_cell_nodes(cell));
  require(connectivity.size() % per_cell == 0,
          "vtk: connectivity of '{}' has {} entries, not a multiple of {}", path.string(),
          connectivity.size(), per_cell);
  const std::size_t cells = connectivity.size() / per_cell;
  for (const auto node : connectivity)
    require(node >= 0 && std::size_t(node) < nodes.size(), "vtk: node index {} in '{}' outside [0, {})", node,
            path.string(), nodes.size());
  detail::VtkXmlBuilder out("UnstructuredGrid", encoding);
  fmt::format_to(std::back_inserter(out.xml()),
                 "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", nodes.size(),
                 cells);
  detail::append_fields(out, "PointData", point_fields, nodes.size(), "point");
  detail::append_fields(out, "CellData", cell_fields, cells, "cell");
  out.xml() += "<Points>\n";
  out.array("", 3, detail::padded_points<D>(nodes), point_type);
  out.xml() += "</Points>\n<Cells>\n";
  const VtkType index = detail::index_type(std::max(nodes.size(), connectivity.size()) + 1);
  out.array("connectivity", 1, std::vector<double>(connectivity.begin(), connectivity.end()), index);
  std::vector<double> offsets(cells), types(cells, double(cell));
  for (std::size_t c = 0; c < cells; ++c) offsets[c] = double((c + 1) * per_cell);
  out.array("offsets", 1, offsets, index);
  out.array("types", 1, types, VtkType::uint8);  // VTK's cell types are UInt8
  out.xml() += "</Cells>\n</Piece>\n</UnstructuredGrid>\n";
  write_file_atomic(path, out.finish());
}

/// A .pvd collection: a list of (time, dataset file) that ParaView opens as one time series.
/// Each add() rewrites the .pvd atomically, so a crashed run still leaves a readable series.
class PvdCollection {
 public:
  explicit PvdCollection(std::filesystem::path path) : path_(std::move(path)) {}

  /// `dataset` is stored relative to the .pvd's folder when it lies inside it. `write_now`
  /// false defers the rewrite (many entries restored at once, then one rewrite()).
  void add(double time_s, const std::filesystem::path& dataset, int part = 0, bool write_now = true) {
    std::filesystem::path file = dataset;
    if (file.is_absolute() && path_.has_parent_path()) {
      const auto relative = file.lexically_relative(path_.parent_path());
      if (!relative.empty() && *relative.begin() != "..") file = relative;
    }
    entries_.push_back({time_s, part, file.generic_string()});
    if (write_now) write();
  }

  void rewrite() const { write(); }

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
