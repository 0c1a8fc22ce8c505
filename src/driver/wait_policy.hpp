#pragma once
// How the driver's OpenMP threads wait at a barrier. Left unset, libgomp spins before it sleeps, so
// a thread that waits holds its core. On a machine that other work shares, that core is the one the
// thread it waits for needs. Measured on the project's 2-core VM beside two other runs:
// C-12-220-0.84 on 2 threads ran at 0.32x its 1-thread rate when spinning and 0.84x with passive
// waits (0.43x and 0.86x before its coupling ran on the threads). On the idle VM passive waits cost
// nothing measurable on C-12-220 (30.3 against 30.4 M particle-steps/s, medians of three) and 3-6 %
// on the peers' DEM problems on 2 threads (P2D_50k, P3D_100k): a DEM step is 0.3-5 ms long, and a
// futex wake per barrier is small beside it. OMP_WAIT_POLICY=active gets that back on a machine of
// one's own.
//
// The runtime reads OMP_WAIT_POLICY once, when it is loaded, which is before main(). So the driver
// starts itself again with OMP_WAIT_POLICY=passive, unless:
//   - the user set a policy (theirs is kept);
//   - an MPI launcher started it (a rank must not replace itself under the launcher);
//   - the executable cannot be named.
// The new image gets the same argument vector. No shell is involved.
#include <cstdlib>
#include <string>

#include <unistd.h>

#include "mpi_session.hpp"

namespace blastgran::driver {

/// The wait policy the OpenMP runtime of this process was started with: "active", "passive",
/// "default" where none was set, or "other" for a value the runtime does not know (it ignores it).
inline std::string omp_wait_policy() {
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  if (!policy) return "default";
  std::string value(policy);
  for (char& c : value) c = char(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
  return value == "active" || value == "passive" ? value : "other";
}

/// Replaces this process by itself with OMP_WAIT_POLICY=passive where no policy is set (see above).
/// It returns only where it does not re-execute, or where the exec failed (the run then goes on
/// with the runtime's default).
inline void prefer_passive_waits(char** argv) {
#if defined(BLASTGRAN_HAVE_OPENMP)
  if (std::getenv("OMP_WAIT_POLICY")) return;
  if (started_by_mpi_launcher()) return;
  if (::setenv("OMP_WAIT_POLICY", "passive", 0) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure
  ::unsetenv("OMP_WAIT_POLICY");    // the runtime was started without it: say so in omp_wait_policy()
#else
  (void)argv;
#endif
}

}  // namespace blastgran::driver
