#pragma once
// MPI in the driver (built with -DBLASTGRAN_MPI=ON). It is initialised only when an MPI launcher
// started this process (mpirun sets OMPI_COMM_WORLD_SIZE, MPICH's PMI_SIZE, PMIx's PMIX_RANK), so
// the same executable started by hand, or built without MPI, is one process of one rank.
#include <cstdlib>

#if defined(BLASTGRAN_HAVE_MPI)
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1  // the C interface only, not the removed C++ bindings
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>
#endif

namespace blastgran::driver {

struct MpiWorld {
  int rank = 0, size = 1;
};

/// Whether an MPI launcher started this process (mpirun's, MPICH's or PMIx's environment).
inline bool started_by_mpi_launcher() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
}

inline MpiWorld& mpi_world() {
  static MpiWorld world;
  return world;
}

/// MPI_Init / MPI_Finalize around main() when started by an MPI launcher.
class MpiSession {
 public:
  MpiSession([[maybe_unused]] int& argc, [[maybe_unused]] char**& argv) {
#if defined(BLASTGRAN_HAVE_MPI)
    if (!started_by_mpi_launcher()) return;
    MPI_Init(&argc, &argv);
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_world().rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_world().size);
    active_ = true;
#endif
  }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  ~MpiSession() {
#if defined(BLASTGRAN_HAVE_MPI)
    if (active_) MPI_Finalize();
#endif
  }

 private:
  bool active_ = false;
};

}  // namespace blastgran::driver
