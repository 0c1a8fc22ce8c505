// libFuzzer target: the system label parser (model/label.hpp). Any input must either parse to a
// valid label that round-trips through format_label, or throw InputError; nothing else.
#include <blastgran/model/label.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const auto label = blastgran::model::parse_label(text);
    // The invariants the parser promises.
    if (!(label.dimension == 2 || label.dimension == 3)) std::abort();
    if (!(label.R_in_m > 0.0 && label.R_out_m > label.R_in_m && label.phi0 > 0.0 && label.phi0 < 1.0))
      std::abort();
    // The canonical form parses again (6 significant digits may merge R_in and R_out: then
    // the re-parse must refuse it cleanly, which the catch below accepts).
    const auto again = blastgran::model::parse_label(blastgran::model::format_label(label));
    if (again.dimension != label.dimension) std::abort();
  } catch (const blastgran::InputError&) {
  }
  return 0;
}
