// io/: atomic writes, JSON, CSV, bounded reads of regular files, gzip, LAMMPS data files.
#include <blastgran/io/atomic_file.hpp>
#include <blastgran/io/checkpoint.hpp>
#include <blastgran/io/csv.hpp>
#include <blastgran/io/gzip.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/lammps_data.hpp>
#include <blastgran/io/read_file.hpp>

#include <sys/resource.h>
#include <sys/stat.h>
#include <zlib.h>

#include <catch2/catch.hpp>

#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <limits>
#include <string>

namespace fs = std::filesystem;
using namespace blastgran;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("blastgran_test_io_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t files_in(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir)) ++n;
  return n;
}

/// The message of the InputError that `read` throws; FAIL if it throws none.
template <class Read>
std::string input_error(Read&& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("expected an InputError");
  return {};
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// `text` compressed into one gzip member (zlib, level 9).
std::string gzip_bytes(const std::string& text) {
  z_stream stream{};
  REQUIRE(deflateInit2(&stream, 9, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) == Z_OK);
  std::string out(deflateBound(&stream, uLong(text.size())), '\0');
  stream.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  stream.avail_in = uInt(text.size());
  stream.next_out = reinterpret_cast<Bytef*>(out.data());
  stream.avail_out = uInt(out.size());
  REQUIRE(deflate(&stream, Z_FINISH) == Z_STREAM_END);
  out.resize(stream.total_out);
  deflateEnd(&stream);
  return out;
}

/// tests/bad_input/data/good.data: 4 spheres in a 10 mm box, with velocities.
const std::string good_data =
    "LAMMPS data file: 4 glass spheres\n\n4 atoms\n1 atom types\n\n0.0 0.01 xlo xhi\n0.0 0.01 ylo yhi\n"
    "0.0 0.01 zlo zhi\n\nAtoms # sphere\n\n1 1 0.001 2500 0.002 0.002 0.002\n"
    "2 1 0.001 2500 0.00299 0.002 0.002\n3 1 0.001 2500 0.006 0.006 0.006\n"
    "4 1 0.001 2500 0.008 0.003 0.007\n\nVelocities\n\n1 0.1 0 0\n2 -0.1 0 0\n3 0 0 0\n4 0 0.2 0\n";

/// good_data with every occurrence of `from` replaced by `to`.
std::string edited(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

double parse_double(const std::string& text) {
  double value = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), value);
  return value;
}

}  // namespace

TEST_CASE("atomic write replaces the file and leaves no temporary behind") {
  const auto dir = scratch("atomic");
  const auto path = dir / "a.txt";
  io::write_file_atomic(path, "first");
  io::write_file_atomic(path, std::string(100000, 'x'));
  CHECK(io::read_file(path) == std::string(100000, 'x'));
  CHECK(files_in(dir) == 1);  // only a.txt: the temporary was renamed over it
}

TEST_CASE("atomic write that fails midway keeps the old content and no partial file") {
  const auto dir = scratch("partial");
  const auto path = dir / "summary.json";
  io::write_file_atomic(path, "old content");
  // Cap the size of any file this process writes at 4 KiB, then try to write 1 MiB: write()
  // fails with EFBIG after a partial write (SIGXFSZ ignored so the process survives).
  auto previous_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit old_limit{};
  getrlimit(RLIMIT_FSIZE, &old_limit);
  rlimit small = old_limit;
  small.rlim_cur = 4096;
  setrlimit(RLIMIT_FSIZE, &small);
  bool threw = false;
  std::string message;
  try {
    io::write_file_atomic(path, std::string(1 << 20, 'y'));
  } catch (const InputError& e) {
    threw = true;
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, previous_handler);
  CHECK(threw);
  CHECK(message.find(path.string()) != std::string::npos);
  CHECK(io::read_file(path) == "old content");
  CHECK(files_in(dir) == 1);
}

TEST_CASE("atomic write into a folder that does not exist names the path") {
  const auto dir = scratch("missing");
  const auto path = dir / "no" / "such" / "out.csv";
  try {
    io::write_file_atomic(path, "x");
    FAIL("expected InputError");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find(path.string()) != std::string::npos);
  }
  CHECK_THROWS_AS(io::read_file(dir / "absent.csv"), InputError);
}

TEST_CASE("JSON escapes strings per RFC 8259") {
  io::Json j = io::Json::object();
  j["text"] = "quote\" backslash\\ newline\n tab\t bell\x07 unicode \xc3\xa9";
  CHECK(j.dump(0) == "{\"text\":\"quote\\\" backslash\\\\ newline\\n tab\\t bell\\u0007 unicode \xc3\xa9\"}");
}

TEST_CASE("JSON numbers round-trip at full precision; NaN and Inf become null") {
  const double values[] = {0.1, 1.0 / 3.0, 6.02214076e23, 1e-300, -2.5e-7, 5e-324, 0.84};
  for (const double v : values) {
    const std::string text = io::Json(v).dump(0);
    CHECK(parse_double(text) == v);  // bit for bit: the shortest round-trip form
  }
  CHECK(io::Json(0.1).dump(0) == "0.1");
  CHECK(io::Json(std::int64_t(9007199254740993)).dump(0) == "9007199254740993");  // > 2^53, exact
  CHECK(io::Json(std::numeric_limits<double>::quiet_NaN()).dump(0) == "null");
  CHECK(io::Json(std::numeric_limits<double>::infinity()).dump(0) == "null");
  CHECK(io::Json(-std::numeric_limits<double>::infinity()).dump(0) == "null");
}

TEST_CASE("JSON objects keep their order and nest arrays") {
  io::Json j = io::Json::object();
  j["b"] = true;
  j["a"] = nullptr;
  j["list"] = io::Json::array({1, 2.5, "x"});
  j["nested"]["k"] = false;
  j["b"] = false;  // overwrite keeps the position
  CHECK(j.dump(0) == "{\"b\":false,\"a\":null,\"list\":[1,2.5,\"x\"],\"nested\":{\"k\":false}}");
  const auto dir = scratch("json");
  io::write_json_file(dir / "s.json", j);
  CHECK(io::read_file(dir / "s.json") == j.dump(2) + "\n");
}

TEST_CASE("CSV round trip is bit-exact") {
  io::CsvTable table;
  std::vector<double> x, r;
  for (int i = 0; i < 1000; ++i) {
    x.push_back(std::sin(i) * 1e-2 / 3.0);
    r.push_back(2e-4 + i * 1e-9 / 7.0);
  }
  table.add_column("x_m", x);
  table.add_column("r_m", r);
  const auto dir = scratch("csv");
  const std::string comment = "generated by test";
  io::write_csv(dir / "t.csv", table, std::span<const std::string>(&comment, 1));
  const auto back = io::read_csv(dir / "t.csv");
  REQUIRE(back.rows() == 1000);
  REQUIRE(back.cols() == 2);
  for (int i = 0; i < 1000; ++i) {
    CHECK(back.column("x_m")[i] == x[i]);
    CHECK(back.column("r_m")[i] == r[i]);
  }
  CHECK_THROWS_AS(back.column("z_m"), InputError);
}

TEST_CASE("CSV reader names file, line and column of a bad field") {
  const auto expect_error = [](const std::string& text, const std::string& fragment) {
    try {
      io::parse_csv(text, "p.csv");
      FAIL("expected InputError for: " << text);
    } catch (const InputError& e) {
      INFO(e.what());
      CHECK(std::string(e.what()).find(fragment) != std::string::npos);
      CHECK(std::string(e.what()).find("p.csv") != std::string::npos);
    }
  };
  expect_error("a,b\n1,2\n3,x\n", "line 3, column 2 (b): 'x' is not a number");
  expect_error("a,b\n1,2\n3\n", "line 3: 1 fields where the header has 2");                   // truncated row
  expect_error("# c\na,b\n1,2\n1.5,2.5e\n", "line 4, column 2 (b): '2.5e' is not a number");  // cut number
  expect_error("", "no header row");
  expect_error("a,a\n", "duplicate column name 'a'");
  // Comments, blank lines, spaces, CRLF and a missing final newline are fine.
  const auto ok = io::parse_csv("# units: m\r\n a , b \r\n\r\n1, +2\r\n-3e-3,4", "p.csv");
  CHECK(ok.rows() == 2);
  CHECK(ok.column("b")[0] == 2.0);
  CHECK(ok.column("a")[1] == -3e-3);
}

TEST_CASE("CSV header of 100,000 names is checked for duplicates in linear time") {
  std::string text;
  for (int k = 0; k < 100000; ++k) text += (k ? ",c" : "c") + std::to_string(k);
  text += "\n";
  const auto start = std::chrono::steady_clock::now();
  const auto table = io::parse_csv(text, "wide.csv");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  CHECK(table.cols() == 100000);
  CHECK(table.has_column("c99999"));
  CHECK(seconds < 3.0);  // a pairwise check takes 5e9 comparisons (minutes under sanitizers)
  CHECK(contains(input_error([&] { io::parse_csv(text.substr(0, text.size() - 1) + ",c7\n", "wide.csv"); }),
                 "duplicate column name 'c7'"));
}

// ---- bounded reads of regular files ------------------------------------------------------------

TEST_CASE("readers refuse /dev/zero, /dev/urandom and symlinks to them before reading") {
  const auto dir = scratch("streams");
  fs::create_symlink("/dev/zero", dir / "zero.ckpt");
  const auto error = input_error([] { io::read_regular_file("/dev/zero", io::mib, "config file"); });
  CHECK(error == "config file '/dev/zero' is not a regular file (a character device)");
  CHECK(contains(input_error([] { io::read_file("/dev/urandom"); }), "'/dev/urandom' is not a regular file"));
  CHECK(
      contains(input_error([] { io::read_csv("/dev/zero"); }), "csv file '/dev/zero' is not a regular file"));
  CHECK(contains(input_error([] { io::read_lammps_sphere_data("/dev/zero"); }),
                 "LAMMPS data file '/dev/zero' is not a regular file"));
  CHECK(contains(
      input_error([&] { io::read_checkpoint(dir / "zero.ckpt"); }),
      "checkpoint '" + (dir / "zero.ckpt").string() + "' is not a regular file (a character device)"));
  CHECK(contains(input_error([&] { io::read_file(dir); }), "is not a regular file (a folder)"));
}

TEST_CASE("readers refuse a FIFO without blocking on it") {
  const auto dir = scratch("fifo");
  const auto fifo = dir / "config.ini";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);  // no writer: open() without O_NONBLOCK would hang
  CHECK(contains(input_error([&] { io::read_regular_file(fifo, io::mib, "config file"); }),
                 "is not a regular file (a FIFO)"));
}

TEST_CASE("readers refuse a file above their limit, naming its size and the limit") {
  const auto dir = scratch("limit");
  io::write_file_atomic(dir / "ten.txt", std::string(10, 'x'));
  io::write_file_atomic(dir / "eleven.txt", std::string(11, 'x'));
  CHECK(io::read_regular_file(dir / "ten.txt", 10, "") == std::string(10, 'x'));
  CHECK(input_error([&] { io::read_regular_file(dir / "eleven.txt", 10, "csv file"); }) ==
        "csv file '" + (dir / "eleven.txt").string() + "' holds 11 bytes, more than the limit of 10 bytes");
  // A sparse file above the checkpoint limit is refused from its size, without reading it.
  const auto huge = dir / "huge.ckpt";
  io::write_file_atomic(huge, "");
  fs::resize_file(huge, io::max_checkpoint_bytes + 1);
  CHECK(contains(input_error([&] { io::read_checkpoint(huge); }),
                 fmt::format("holds {} bytes, more than the limit of {} bytes", io::max_checkpoint_bytes + 1,
                             io::max_checkpoint_bytes)));
  CHECK(contains(input_error([&] { io::read_file(dir / "absent"); }), "No such file or directory"));
}

// ---- gzip ----------------------------------------------------------------------------------------

TEST_CASE("gzip files are read with zlib, concatenated members included") {
  const auto dir = scratch("gzip");
  io::write_file_atomic(dir / "good.data.gz", gzip_bytes(good_data));
  const auto from_gz = io::read_lammps_sphere_data((dir / "good.data.gz").string());
  const auto from_text = io::parse_lammps_sphere_data(good_data, "good.data");
  CHECK(from_gz.id == from_text.id);
  CHECK(from_gz.position == from_text.position);
  CHECK(from_gz.velocity == from_text.velocity);
  CHECK(io::gunzip(gzip_bytes("abc") + gzip_bytes("def"), 100, "two.gz") == "abcdef");
}

TEST_CASE("a gzip bomb is refused once its output passes the limit") {
  const std::string bomb = gzip_bytes(std::string(4 * io::mib, '\0'));  // 4 kB that inflate to 4 MiB
  REQUIRE(bomb.size() < 10 * io::kib);
  CHECK(input_error([&] { io::gunzip(bomb, io::mib, "'bomb.data.gz'"); }) ==
        "'bomb.data.gz' decompresses to more than the limit of 1048576 bytes (a gzip bomb?)");
  const auto dir = scratch("bomb");
  io::write_file_atomic(dir / "bomb.data.gz", bomb);
  const auto error =
      input_error([&] { io::read_lammps_sphere_data((dir / "bomb.data.gz").string(), io::mib); });
  CHECK(contains(error, "LAMMPS data file '" + (dir / "bomb.data.gz").string() + "'"));
  CHECK(contains(error, "decompresses to more than the limit of 1048576 bytes"));
  CHECK(io::gunzip(bomb, 4 * io::mib, "x").size() == 4 * io::mib);  // at the limit: read whole
}

TEST_CASE("truncated, corrupt and non-gzip data are refused") {
  const std::string packed = gzip_bytes(good_data);
  CHECK(contains(input_error([&] { io::gunzip(packed.substr(0, packed.size() / 2), io::mib, "'t.gz'"); }),
                 "'t.gz' is not a valid gzip file (truncated"));
  CHECK(contains(input_error([&] { io::gunzip(packed.substr(0, packed.size() - 4), io::mib, "'t.gz'"); }),
                 "is not a valid gzip file"));  // the trailer's length field cut off
  std::string flipped = packed;
  flipped[flipped.size() / 2] = char(flipped[flipped.size() / 2] ^ 0x55);
  CHECK(contains(input_error([&] { io::gunzip(flipped, io::mib, "'f.gz'"); }),
                 "'f.gz' is not a valid gzip file"));
  CHECK(input_error([&] { io::gunzip(good_data, io::mib, "'plain.gz'"); }) ==
        "'plain.gz' is not a valid gzip file (no gzip header)");
  CHECK(contains(input_error([&] { io::gunzip(packed + "junk", io::mib, "'j.gz'"); }),
                 "4 bytes of trailing garbage"));
}

// ---- LAMMPS data files ---------------------------------------------------------------------------

TEST_CASE("LAMMPS data: a repeated velocity row names the atom and both lines") {
  const auto text = edited(good_data, "4 0 0.2 0\n", "3 0 0.2 0\n");  // atom 4 would stay at rest
  CHECK(input_error([&] { io::parse_lammps_sphere_data(text, "v.data"); }) ==
        "v.data:22: velocity of atom 3 given twice (first on line 21); each of the 4 atoms needs one row");
}

TEST_CASE("LAMMPS data: more Atoms rows than the header's count are refused, not dropped") {
  const auto text = edited(good_data, "4 atoms", "3 atoms");
  const auto error = input_error([&] { io::parse_lammps_sphere_data(text, "n.data"); });
  CHECK(contains(error, "n.data:15: more rows in 'Atoms' than the 3 atoms of the header"));
  // The same for Velocities: a fifth row after the four.
  const auto extra_velocity = good_data + "5 0 0 0\n";
  CHECK(contains(input_error([&] { io::parse_lammps_sphere_data(extra_velocity, "e.data"); }),
                 "e.data:23: more rows in 'Velocities' than the 4 atoms of the header"));
  // A section after Atoms (not a row) is fine, as is a file ending right after the rows.
  CHECK(io::parse_lammps_sphere_data(good_data, "g.data").id.size() == 4);
}

TEST_CASE("LAMMPS data: tabs separate words as spaces do") {
  const auto tabs = edited(edited(good_data, " ", "\t"), "LAMMPS\tdata\tfile:\t4\tglass\tspheres", "title");
  const auto data = io::parse_lammps_sphere_data(tabs, "tabs.data");
  const auto reference = io::parse_lammps_sphere_data(good_data, "good.data");
  CHECK(data.lo == reference.lo);
  CHECK(data.hi == reference.hi);
  CHECK(data.diameter == reference.diameter);
  CHECK(data.velocity == reference.velocity);
  const auto mixed = edited(good_data, "0.0 0.01 ylo yhi", " \t0.0  \t 0.01\tylo \t yhi \t");
  CHECK(io::parse_lammps_sphere_data(mixed, "mixed.data").hi == reference.hi);
}

TEST_CASE("LAMMPS data: diameters and densities whose mass is not a normal number are refused") {
  const auto tiny = edited(good_data, "2 1 0.001 2500", "2 1 1e-300 2500");  // mass underflows to 0
  CHECK(input_error([&] { io::parse_lammps_sphere_data(tiny, "t.data"); }) ==
        "t.data:13: atom 2 of diameter 1e-300 m and density 2500 kg/m^3 has a mass of 0 kg, not a normal "
        "positive number (limits 2.22507e-308 to 1.79769e+308 kg)");
  const auto subnormal = edited(good_data, "3 1 0.001 2500", "3 1 0.001 1e-300");  // mass ~5e-310 kg
  CHECK(contains(input_error([&] { io::parse_lammps_sphere_data(subnormal, "s.data"); }),
                 "s.data:14: atom 3 of diameter 0.001 m and density 1e-300 kg/m^3 has a mass of"));
  const auto huge = edited(edited(good_data, "0.01 xlo", "1e300 xlo"), "1 1 0.001 2500", "1 1 1e200 2500");
  CHECK(contains(input_error([&] { io::parse_lammps_sphere_data(huge, "h.data"); }),
                 "h.data:12: atom 1 of diameter 1e+200 m and density 2500 kg/m^3 has a mass of inf kg"));
  const auto negative = edited(good_data, "4 1 0.001 2500", "4 1 0.001 -2500");
  CHECK(input_error([&] { io::parse_lammps_sphere_data(negative, "d.data"); }) ==
        "d.data:15: diameter 0.001 m and density -2500 kg/m^3 of atom 4 must be positive and finite");
}
