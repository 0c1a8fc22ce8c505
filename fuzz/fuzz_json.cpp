// libFuzzer target: the JSON reader that reads back summary.json, status.json and sweep.json
// (io/json_read.hpp). Any input must parse or throw InputError; what parses holds only the
// scalar kinds, and what io::Json writes of it parses back to the same members. The document
// reader (analyze --update-summary) on the same input: what it parses dumps to a text that
// parses back to the same text, and the scalar reader accepts it too.
#include <blastgran/io/json.hpp>
#include <blastgran/io/json_read.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <variant>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace blastgran;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto parsed = io::parse_json_scalars(text, "fuzz");
    auto again = io::Json::object();
    for (const auto& [key, value] : parsed.members) {
      if (const double* d = std::get_if<double>(&value)) {
        if (!std::isfinite(*d)) std::abort();  // from_chars refuses what overflows
        again[key] = *d;
      } else if (const bool* b = std::get_if<bool>(&value)) {
        again[key] = *b;
      } else if (const std::string* s = std::get_if<std::string>(&value)) {
        again[key] = *s;
      } else {
        again[key] = io::Json();
      }
    }
    const auto round = io::parse_json_scalars(again.dump(), "fuzz round trip");
    if (round.members.size() != parsed.members.size()) std::abort();
    for (const auto& [key, value] : parsed.members)
      if (round.members.at(key) != value) std::abort();
  } catch (const InputError&) {
  }
  bool document = false;
  try {
    const std::string dumped = io::parse_json_document(text, "fuzz").dump();
    document = true;
    if (io::parse_json_document(dumped, "fuzz document round trip").dump() != dumped) std::abort();
  } catch (const InputError&) {
    if (document) std::abort();  // what the document reader wrote, it must read
  }
  // The document reader is the stricter one (duplicate keys): what it reads, the scalar reader
  // reads too (same nesting limit, same strings and numbers).
  if (document) {
    try {
      (void)io::parse_json_scalars(text, "fuzz");
    } catch (const InputError&) {
      std::abort();
    }
  }
  return 0;
}
