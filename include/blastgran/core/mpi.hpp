#pragma once
// <mpi.h> with the MPI C interface only (OpenMPI and MPICH otherwise pull in their removed C++
// bindings). For the headers that need an MPI (study/mpi_pool.hpp, dem/mpi_slabs.hpp); the
// library itself links none: the code that includes them does (-DBLASTGRAN_MPI=ON).
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>
