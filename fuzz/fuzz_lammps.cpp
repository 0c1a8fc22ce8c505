// libFuzzer target: the LAMMPS data reader (io/lammps_data.hpp). Accepted data must be
// consistent (ids a permutation of 1..N, positive sizes, normal finite masses, finite state,
// lo < hi); bad input must be an InputError. An input with the gzip magic goes through the zlib
// reader first (io/gzip.hpp), with a 1 MiB bound on what it inflates to.
#include <blastgran/io/gzip.hpp>
#include <blastgran/io/lammps_data.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  try {
    if (blastgran::io::detail::has_gzip_magic(text)) {
      constexpr std::uint64_t limit = blastgran::io::mib;
      text = blastgran::io::gunzip(text, limit, "fuzz.data.gz");
      if (text.size() > limit) std::abort();
    }
    const auto d = blastgran::io::parse_lammps_sphere_data(text, "fuzz.data");
    const std::size_t n = d.id.size();
    if (n == 0 || d.diameter.size() != n || d.density.size() != n || d.position.size() != n ||
        d.velocity.size() != n)
      std::abort();
    std::vector<char> seen(n + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      if (d.id[k] < 1 || std::size_t(d.id[k]) > n || seen[std::size_t(d.id[k])]++) std::abort();
      if (!(d.diameter[k] > 0.0 && d.density[k] > 0.0)) std::abort();
      if (!std::isnormal(blastgran::io::detail::sphere_mass_kg(d.diameter[k], d.density[k]))) std::abort();
      for (std::size_t a = 0; a < 3; ++a)
        if (!std::isfinite(d.position[k][a]) || !std::isfinite(d.velocity[k][a])) std::abort();
    }
    for (std::size_t a = 0; a < 3; ++a)
      if (!(d.lo[a] < d.hi[a])) std::abort();
  } catch (const blastgran::InputError&) {
  }
  return 0;
}
