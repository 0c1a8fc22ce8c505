#pragma once
// Wall-clock timing and peak memory, for benchmarks and summaries.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

namespace blastgran {

class WallTimer {
 public:
  WallTimer() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Peak resident set size of this process in MiB (Linux /proc; 0 where unavailable).
inline double peak_rss_mib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) == 0) {
      long kib = 0;
      std::sscanf(line.c_str(), "VmHWM: %ld", &kib);
      return static_cast<double>(kib) / 1024.0;
    }
  }
  return 0.0;
}

}  // namespace blastgran
