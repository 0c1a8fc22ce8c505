// libFuzzer target: the CSV reader (io/csv.hpp) and the packing reader on top of it
// (pack/packing_io.hpp). A table that parses must be rectangular and write back to text that
// parses to the same numbers (NaN aside); bad input must be an InputError.
#include <blastgran/io/csv.hpp>
#include <blastgran/pack/packing_io.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  using namespace blastgran;
  io::CsvTable table;
  try {
    table = io::parse_csv(text, "fuzz.csv");
  } catch (const InputError&) {
    return 0;
  }
  for (std::size_t k = 0; k < table.cols(); ++k)
    if (table.column(k).size() != table.rows()) std::abort();
  // Round trip through the writer.
  try {
    const auto back = io::parse_csv(table.to_string(), "back.csv");
    if (back.rows() != table.rows() || back.cols() != table.cols()) std::abort();
    for (std::size_t k = 0; k < table.cols(); ++k)
      for (std::size_t i = 0; i < table.rows(); ++i) {
        const double a = table.column(k)[i], b = back.column(k)[i];
        if (!(a == b || (std::isnan(a) && std::isnan(b)))) std::abort();
      }
  } catch (const InputError&) {
    std::abort();  // what the writer writes, the reader reads
  }
  try {
    const auto set2 = pack::packing_from_table<2>(table, 2500.0, false);
    for (std::size_t i = 0; i < set2.size(); ++i)
      if (!(set2.radius[i] > 0.0 && set2.mass(i) > 0.0)) std::abort();
  } catch (const InputError&) {
  }
  try {
    (void)pack::packing_from_table<3>(table, 2500.0, false);
  } catch (const InputError&) {
  }
  return 0;
}
