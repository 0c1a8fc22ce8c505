// io/vtk.hpp: the files are well-formed XML with the counts and values ParaView expects.
#include <blastgran/io/vtk.hpp>

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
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
