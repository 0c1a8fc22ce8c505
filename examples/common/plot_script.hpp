#pragma once
// Renders an example's figure with scripts/<script> (found next to the sources, as built from this
// tree) on OUT, by /usr/bin/python3 with an argument vector (no shell); a missing script or
// matplotlib gives a one-line warning on stderr, not a failure: the tables are the result.
#include <blastgran/core/process.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <string>

namespace blastgran::examples {

inline bool render_plot(const std::string& script_name, const std::filesystem::path& out,
                        const std::string& who) {
  namespace fs = std::filesystem;
  const fs::path script = fs::weakly_canonical(fs::path(__FILE__)).parent_path().parent_path().parent_path() /
                          "scripts" / script_name;
  if (fs::exists(script) && run_program({"/usr/bin/python3", script.string(), out.string()}).ok())
    return true;
  fmt::print(stderr, "{}: warning: no plot ({} failed or matplotlib missing)\n", who, script.string());
  return false;
}

}  // namespace blastgran::examples
