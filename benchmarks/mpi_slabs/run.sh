#!/usr/bin/env bash
# The grains on 1 and 2 MPI ranks, interleaved three times on an otherwise idle machine (a speed
# claim is a ratio measured in one run). Args: the mpi_slabs binary (a build with
# -DBLASTGRAN_MPI=ON -DBLASTGRAN_BUILD_BENCHMARKS=ON), grains per side (40), steps (2000).
set -euo pipefail
exe="$1"; n="${2:-40}"; steps="${3:-2000}"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
for _ in 1 2 3; do
  for np in 1 2; do mpirun --bind-to core -np "$np" "$exe" "$n" "$steps"; done
done
