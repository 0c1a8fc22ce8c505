// A build without HDF5 (BLASTGRAN_USE_HDF5=OFF, or no libhdf5-dev) behaves as before and
// refuses the HDF5 frames with a message that says why: this executable includes the headers
// as such a build does (BLASTGRAN_HAVE_HDF5 undefined), whatever this build found.
#undef BLASTGRAN_HAVE_HDF5
#include <blastgran/io/hdf5.hpp>
#include <blastgran/scene/snapshot.hpp>

#include <catch2/catch.hpp>

#include <filesystem>

using namespace blastgran;
using Catch::Matchers::Contains;

TEST_CASE("without HDF5: xdmf frames are refused, naming the missing library; the VTK formats remain") {
  STATIC_REQUIRE(!io::hdf5_available());
  CHECK_THROWS_WITH(scene::parse_snapshot_format("xdmf"),
                    Contains("built without it") && Contains("libhdf5-dev"));
  CHECK_THROWS_AS(scene::parse_snapshot_format("xdmf"), InputError);
  const auto file = std::filesystem::temp_directory_path() / "blastgran_test_no_hdf5.h5";
  CHECK_THROWS_WITH(io::Hdf5Writer(file), Contains("built without HDF5"));
  CHECK_FALSE(std::filesystem::exists(file));
  CHECK(scene::parse_snapshot_format("compressed") == scene::SnapshotFormat::compressed);
  CHECK(scene::parse_snapshot_format("binary") == scene::SnapshotFormat::binary);
  CHECK(scene::parse_snapshot_format("ascii") == scene::SnapshotFormat::ascii);
  CHECK_THROWS_WITH(scene::parse_snapshot_format("vtu"), Contains("'vtu' must be one of"));
}
