#pragma once
// run.png: the plot script (Python + matplotlib) started without a shell, with an argument vector.
#include <blastgran/core/process.hpp>

#include <fmt/core.h>

#include <filesystem>
#include <string>

namespace blastgran::driver {

/// A plot script: installed next to the driver (PREFIX/bin/blastgran ->
/// PREFIX/share/blastgran/scripts), else in the source tree the driver was built from.
inline std::filesystem::path plot_script(const std::string& name) {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        exe.parent_path().parent_path() / "share" / "blastgran" / "scripts" / name;
    if (std::filesystem::is_regular_file(installed, error)) return installed;
  }
  return std::filesystem::path(BLASTGRAN_SCRIPTS_DIR) / name;
}

/// run.png from the time series, by the plot script run without a shell (argument vector).
inline void plot(const std::filesystem::path& out) {
  const std::filesystem::path script = plot_script("plot_run.py");
  const auto result = run_program({BLASTGRAN_PYTHON, script.string(), out.string()});
  if (result.ok())
    fmt::print("  plot: {}\n", (out / "run.png").string());
  else
    fmt::print(stderr, "blastgran: warning: no run.png: {} {} {} (exit {}); the results are complete\n",
               BLASTGRAN_PYTHON, script.string(), result.started ? "failed" : "could not be started",
               result.exit_code);
}

}  // namespace blastgran::driver
