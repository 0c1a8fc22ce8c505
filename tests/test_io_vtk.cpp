// io/vtk.hpp: the files are well-formed XML with the counts and values ParaView expects.
#include <blastgran/io/vtk.hpp>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <zlib.h>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;
namespace pt = boost::property_tree;
using namespace blastgran;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("blastgran_test_vtk_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

pt::ptree parse_xml(const fs::path& path) {
  pt::ptree tree;
  pt::read_xml(path.string(), tree);  // throws on malformed XML (unbalanced tags, bad attributes)
  return tree;
}

std::vector<double> numbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> values;
  double v;
  while (in >> v) values.push_back(v);
  return values;
}

/// The <DataArray> child of `parent` whose Name attribute is `name` ("" for unnamed).
const pt::ptree& array_named(const pt::ptree& parent, const std::string& name) {
  for (const auto& [tag, child] : parent)
    if (tag == "DataArray" && child.get<std::string>("<xmlattr>.Name", "") == name) return child;
  throw std::runtime_error("no DataArray " + name);
}

}  // namespace

TEST_CASE("grains .vtp: points, radius and extra arrays with the right counts") {
  const auto dir = scratch("vtp");
  std::vector<Vec<2>> x{{0.0, 0.0}, {1e-3, 0.5e-3}, {-2e-3, 1.0 / 3.0}};
  std::vector<double> r{2e-4, 3e-4, 4e-4};
  std::vector<double> phi{0.8, 0.85, 0.9};
  io::write_grains_vtp<2>(dir / "g.vtp", x, r, {io::VtkField::scalar("phi & local", phi)});
  const auto tree = parse_xml(dir / "g.vtp");
  const auto& piece = tree.get_child("VTKFile.PolyData.Piece");
  CHECK(piece.get<int>("<xmlattr>.NumberOfPoints") == 3);
  CHECK(piece.get<int>("<xmlattr>.NumberOfVerts") == 3);
  const auto points = numbers(piece.get_child("Points.DataArray").data());
  REQUIRE(points.size() == 9);  // 3 components per point, z = 0 in 2D
  CHECK(points[4] == 0.5e-3);
  CHECK(points[5] == 0.0);
  CHECK(points[7] == 1.0 / 3.0);  // full precision
  CHECK(numbers(array_named(piece.get_child("PointData"), "radius").data()) == r);
  CHECK(numbers(array_named(piece.get_child("PointData"), "phi & local").data()) == phi);  // escaped name
  CHECK(numbers(array_named(piece.get_child("Verts"), "offsets").data()) == std::vector<double>{1, 2, 3});
  CHECK_THROWS_AS(io::write_grains_vtp<2>(dir / "bad.vtp", x, std::vector<double>{1.0}), InputError);
}

TEST_CASE("mesh .vtu: two hexahedra with point and cell arrays") {
  const auto dir = scratch("vtu");
  std::vector<Vec<3>> nodes;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) nodes.emplace_back(i * 1e-3, j * 1e-3, k * 1e-3);
  const auto id = [](int i, int j, int k) { return std::int64_t(i * 4 + j * 2 + k); };
  std::vector<std::int64_t> connectivity;
  for (int i = 0; i < 2; ++i)
    for (auto [a, b, c] :
         {std::array{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}})
      connectivity.push_back(id(i + a, b, c));
  std::vector<double> pressure{1e9, 2e9};
  std::vector<Vec<3>> velocity(nodes.size(), Vec<3>(1.0, 2.0, 3.0));
  io::write_mesh_vtu<3>(dir / "m.vtu", nodes, connectivity, io::VtkCell::hexahedron,
                        std::vector{io::VtkField::vector<3>("velocity", velocity)},
                        std::vector{io::VtkField::scalar("pressure", pressure)});
  const auto tree = parse_xml(dir / "m.vtu");
  const auto& piece = tree.get_child("VTKFile.UnstructuredGrid.Piece");
  CHECK(piece.get<int>("<xmlattr>.NumberOfPoints") == 12);
  CHECK(piece.get<int>("<xmlattr>.NumberOfCells") == 2);
  CHECK(numbers(piece.get_child("Points.DataArray").data()).size() == 36);
  const auto& cells = piece.get_child("Cells");
  CHECK(numbers(array_named(cells, "connectivity").data()).size() == 16);
  CHECK(numbers(array_named(cells, "offsets").data()) == std::vector<double>{8, 16});
  CHECK(numbers(array_named(cells, "types").data()) == std::vector<double>{12, 12});
  CHECK(numbers(array_named(piece.get_child("CellData"), "pressure").data()) == pressure);
  CHECK(numbers(array_named(piece.get_child("PointData"), "velocity").data()).size() == 36);
  // Bad node index and wrong array length are InputErrors.
  connectivity[3] = 99;
  CHECK_THROWS_AS(io::write_mesh_vtu<3>(dir / "bad.vtu", nodes, connectivity, io::VtkCell::hexahedron),
                  InputError);
}

TEST_CASE("2D quad mesh .vtu and a .pvd time series") {
  const auto dir = scratch("pvd");
  std::vector<Vec<2>> nodes{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  std::vector<std::int64_t> quad{0, 1, 2, 3};
  io::PvdCollection series(dir / "mesh.pvd");
  for (int step = 0; step < 3; ++step) {
    const auto file = dir / ("mesh_" + std::to_string(step) + ".vtu");
    io::write_mesh_vtu<2>(file, nodes, quad, io::VtkCell::quad);
    series.add(step * 1e-6, file);
  }
  const auto tree = parse_xml(dir / "mesh.pvd");
  std::vector<std::string> files;
  std::vector<double> times;
  for (const auto& [tag, child] : tree.get_child("VTKFile.Collection")) {
    if (tag != "DataSet") continue;
    files.push_back(child.get<std::string>("<xmlattr>.file"));
    times.push_back(child.get<double>("<xmlattr>.timestep"));
  }
  CHECK(files == std::vector<std::string>{"mesh_0.vtu", "mesh_1.vtu", "mesh_2.vtu"});  // relative
  CHECK(times == std::vector<double>{0.0, 1e-6, 2e-6});
  CHECK(parse_xml(dir / "mesh_2.vtu").get<int>("VTKFile.UnstructuredGrid.Piece.<xmlattr>.NumberOfCells") ==
        1);
}

namespace {

/// The decoded arrays of a binary (appended) VTK XML file, by name ("" for the points).
struct Decoded {
  std::map<std::string, std::vector<double>> arrays;
  std::map<std::string, std::string> types;
};

/// Reads back what write_grains_vtp / write_mesh_vtu wrote, independently of the writer: the
/// XML part by regular expressions, the appended section by VTK's documented layouts (raw:
/// UInt64 size + bytes; zlib: UInt64 blocks, block size, last size, compressed sizes, blocks).
Decoded decode_appended(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto marker = file.find("<AppendedData encoding=\"raw\">");
  REQUIRE(marker != std::string::npos);
  const std::size_t base = file.find('_', marker) + 1;
  const bool compressed = file.find("compressor=\"vtkZLibDataCompressor\"") < marker;
  CHECK(file.find("header_type=\"UInt64\"") < marker);
  CHECK(file.substr(file.size() - 30).find("</AppendedData>\n</VTKFile>") != std::string::npos);
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, file.data() + at, 8);
    return v;
  };
  Decoded out;
  const std::regex tag(
      R"re(<DataArray type="(\w+)"(?: Name="([^"]*)")? NumberOfComponents="\d+" format="appended" offset="(\d+)"/>)re");
  const std::string xml = file.substr(0, marker);
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), tag); it != std::sregex_iterator(); ++it) {
    const std::string type = (*it)[1], name = (*it)[2];
    std::size_t at = base + std::stoull((*it)[3]);
    std::string bytes;
    if (!compressed) {
      bytes = file.substr(at + 8, u64(at));
    } else {
      const auto blocks = u64(at), block = u64(at + 8), last = u64(at + 16);
      std::size_t data = at + 24 + 8 * blocks;
      for (std::uint64_t b = 0; b < blocks; ++b) {
        uLongf size = uLongf(b + 1 == blocks && last != 0 ? last : block);
        std::string chunk(size, '\0');
        REQUIRE(uncompress(reinterpret_cast<Bytef*>(chunk.data()), &size,
                           reinterpret_cast<const Bytef*>(file.data() + data),
                           uLong(u64(at + 24 + 8 * b))) == Z_OK);
        bytes += chunk.substr(0, size);
        data += u64(at + 24 + 8 * b);
      }
    }
    std::vector<double> values;
    const auto read = [&](auto sample) {
      using T = decltype(sample);
      REQUIRE(bytes.size() % sizeof(T) == 0);
      for (std::size_t k = 0; k < bytes.size(); k += sizeof(T)) {
        T v;
        std::memcpy(&v, bytes.data() + k, sizeof(T));
        values.push_back(double(v));
      }
    };
    if (type == "Float32")
      read(float{});
    else if (type == "Float64")
      read(double{});
    else if (type == "Int32")
      read(std::int32_t{});
    else if (type == "UInt32")
      read(std::uint32_t{});
    else if (type == "Int64")
      read(std::int64_t{});
    else if (type == "UInt8")
      read(std::uint8_t{});
    else
      FAIL("unknown type " << type);
    out.arrays[name] = values;
    out.types[name] = type;
  }
  return out;
}

std::vector<double> as_float32(const std::vector<double>& values) {
  std::vector<double> out;
  for (double v : values) out.push_back(double(float(v)));
  return out;
}

}  // namespace

TEST_CASE("binary and compressed .vtp / .vtu decode to the input arrays (float32 rounded, ints exact)") {
  const auto dir = scratch("binary");
  // Enough grains for several 64 KiB zlib blocks and a partial last one.
  const std::size_t n = 20000;
  std::vector<Vec<2>> x(n), v(n);
  std::vector<double> r(n), p(n), id(n), z(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = 0.001 * double(k);
    x[k] = Vec<2>(0.05 * std::cos(a) + 1e-9 * double(k % 7), 0.05 * std::sin(a));
    v[k] = Vec<2>(100.0 * std::sin(3 * a), -1.0 / 3.0);
    r[k] = 2e-4 + 1e-5 * std::sin(a);
    p[k] = 1e6 * std::cos(a);
    id[k] = double(4000000000u - k);  // beyond Int32, within UInt32
    z[k] = double(k % 9);
  }
  const std::vector<io::VtkField> fields{io::VtkField::vector<2>("velocity", v, io::VtkType::float32),
                                         io::VtkField::scalar("id", id, io::VtkType::uint32),
                                         io::VtkField::scalar("pressure_Pa", p, io::VtkType::float32),
                                         io::VtkField::scalar("coordination", z, io::VtkType::uint8)};
  std::vector<double> xyz, vxyz;
  for (std::size_t k = 0; k < n; ++k) {
    xyz.insert(xyz.end(), {x[k][0], x[k][1], 0.0});
    vxyz.insert(vxyz.end(), {v[k][0], v[k][1], 0.0});
  }
  for (const auto encoding : {io::VtkEncoding::raw, io::VtkEncoding::compressed}) {
    const auto file = dir / (encoding == io::VtkEncoding::raw ? "raw.vtp" : "zlib.vtp");
    io::write_grains_vtp<2>(file, x, r, fields, encoding, io::VtkType::float32);
    const auto d = decode_appended(file);
    CHECK(d.types.at("") == "Float32");
    CHECK(d.arrays.at("") == as_float32(xyz));
    CHECK(d.arrays.at("radius") == as_float32(r));
    CHECK(d.arrays.at("velocity") == as_float32(vxyz));
    CHECK(d.types.at("id") == "UInt32");
    CHECK(d.arrays.at("id") == id);  // exact
    CHECK(d.arrays.at("pressure_Pa") == as_float32(p));
    CHECK(d.types.at("coordination") == "UInt8");
    CHECK(d.arrays.at("coordination") == z);
    CHECK(d.types.at("connectivity") == "Int32");
    REQUIRE(d.arrays.at("offsets").size() == n);
    CHECK(d.arrays.at("offsets").back() == double(n));
    // The float32 bound the manual states: relative error at most 2^-24 on every position.
    double worst = 0.0;
    for (std::size_t k = 0; k < xyz.size(); ++k)
      if (xyz[k] != 0.0) worst = std::max(worst, std::abs(d.arrays.at("")[k] - xyz[k]) / std::abs(xyz[k]));
    CHECK(worst <= std::ldexp(1.0, -24));
    CHECK(worst > 0.0);  // the rounding is real: float64 values do not survive
  }
  // Compression pays: the zlib file is smaller than the raw one.
  CHECK(fs::file_size(dir / "zlib.vtp") < fs::file_size(dir / "raw.vtp"));
  // A mesh in both encodings: cells, offsets, UInt8 types and cell data.
  std::vector<Vec<2>> nodes{{0, 0}, {1e-3, 0}, {1e-3, 1e-3}, {0, 1e-3}, {2e-3, 0}, {2e-3, 1e-3}};
  std::vector<std::int64_t> quads{0, 1, 2, 3, 1, 4, 5, 2};
  const std::vector<double> cell_p{1.5e9, 1.0 / 3.0};
  for (const auto encoding : {io::VtkEncoding::raw, io::VtkEncoding::compressed}) {
    io::write_mesh_vtu<2>(dir / "m.vtu", nodes, quads, io::VtkCell::quad, {},
                          std::vector{io::VtkField::scalar("pressure_Pa", cell_p, io::VtkType::float32)},
                          encoding, io::VtkType::float32);
    const auto d = decode_appended(dir / "m.vtu");
    CHECK(d.arrays.at("connectivity") == std::vector<double>(quads.begin(), quads.end()));
    CHECK(d.arrays.at("offsets") == std::vector<double>{4, 8});
    CHECK(d.arrays.at("types") == std::vector<double>{9, 9});
    CHECK(d.arrays.at("pressure_Pa") == as_float32(cell_p));
    CHECK(d.arrays.at("").size() == 18);
  }
}
