#pragma once
// Renders an example's figure with scripts/<script> on OUT, by /usr/bin/python3 with an argument
// vector (no shell). The script is looked up next to the sources (__FILE__) and, since a build
// with CCACHE_BASEDIR compiles in relative paths that only resolve from the build folder, two
// levels above the executable (build/examples/<name>). A missing script or matplotlib gives a
// one-line warning on stderr, not a failure: the tables are the result.
#include <blastgran/core/process.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <string>

namespace blastgran::examples {

inline bool render_plot(const std::string& script_name, const std::filesystem::path& out,
                        const std::string& who) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  fs::path script;
  for (const fs::path& root :
       {fs::weakly_canonical(fs::path(__FILE__)).parent_path().parent_path().parent_path(),
        error ? fs::path() : exe.parent_path().parent_path().parent_path()})
    if (!root.empty() && fs::exists(root / "scripts" / script_name)) {
      script = root / "scripts" / script_name;
      break;
    }
  if (!script.empty() && run_program({"/usr/bin/python3", script.string(), out.string()}).ok()) return true;
  fmt::print(stderr, "{}: warning: no plot (scripts/{} not found, failed, or matplotlib missing)\n", who,
             script_name);
  return false;
}

}  // namespace blastgran::examples
