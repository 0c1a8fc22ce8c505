#pragma once
// The test process's own scratch folder: ctest runs the test cases as parallel processes, so each
// process writes under temp/blastgran-test-<tag>-<pid>, which is removed with everything in it
// when the process ends (BLASTGRAN_KEEP=1 keeps it for inspection).
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

namespace blastgran::testing {

/// An owned folder, removed when the object is destroyed.
class ScratchFolder {
 public:
  explicit ScratchFolder(const std::string& tag)
      : dir_(std::filesystem::temp_directory_path() /
             ("blastgran-test-" + tag + "-" + std::to_string(getpid()))) {}
  ScratchFolder(const ScratchFolder&) = delete;
  ScratchFolder& operator=(const ScratchFolder&) = delete;
  ~ScratchFolder() {
    std::error_code ignored;
    if (!std::getenv("BLASTGRAN_KEEP")) std::filesystem::remove_all(dir_, ignored);
  }
  /// dir/name, with dir created.
  std::filesystem::path operator()(const std::string& name) const {
    std::filesystem::create_directories(dir_);
    return dir_ / name;
  }

 private:
  std::filesystem::path dir_;
};

}  // namespace blastgran::testing
