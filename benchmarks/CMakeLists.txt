# Google Benchmark micro-benchmarks (bench_*.cpp, one executable each).
find_package(benchmark REQUIRED)
file(GLOB BLASTGRAN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS BLASTGRAN_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE blastgran::blastgran blastgran_warnings benchmark::benchmark benchmark::benchmark_main)
endforeach()

# The grains over MPI ranks, timed on 1 and 2 ranks (benchmarks/mpi_slabs/run.sh).
if(BLASTGRAN_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  add_executable(mpi_slabs mpi_slabs/main.cpp)
  target_link_libraries(mpi_slabs PRIVATE blastgran::blastgran blastgran_warnings MPI::MPI_C)
  # Its smoke test: 512 spheres, 50 steps, on 2 ranks.
  add_test(NAME mpi:slabs_bench_smoke COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:mpi_slabs> 8 50)
  set_tests_properties(mpi:slabs_bench_smoke PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "ranks=2 grains=512"
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()
