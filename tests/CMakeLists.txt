# One Catch2 executable per test file (tests/test_*.cpp), sharing a prebuilt main.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(blastgran_catch_main OBJECT catch_main.cpp)
target_link_libraries(blastgran_catch_main PUBLIC Catch2::Catch2)

file(GLOB BLASTGRAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source IN LISTS BLASTGRAN_TEST_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE blastgran::blastgran blastgran_warnings blastgran_catch_main Catch2::Catch2)
  target_compile_definitions(${name} PRIVATE
    BLASTGRAN_SHARED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../../shared"
    BLASTGRAN_TEST_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${name}:" PROPERTIES TIMEOUT 600)
endforeach()

# The DEM over MPI ranks (-DBLASTGRAN_MPI=ON): two ranks' slabs against the same parts in one
# process (tests/mpi/; its own main, which starts MPI).
if(BLASTGRAN_MPI)
  find_package(MPI REQUIRED COMPONENTS C)
  add_executable(test_dem_mpi_slabs mpi/test_dem_mpi_slabs.cpp)
  target_link_libraries(test_dem_mpi_slabs PRIVATE blastgran::blastgran blastgran_warnings Catch2::Catch2 MPI::MPI_C)
  add_test(NAME mpi:dem_slabs COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:test_dem_mpi_slabs> [two])
  add_test(NAME mpi:dem_slabs_three COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe -np 3 $<TARGET_FILE:test_dem_mpi_slabs> [three])
  set_tests_properties(mpi:dem_slabs mpi:dem_slabs_three PROPERTIES TIMEOUT 600 ENVIRONMENT
    "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()

# Command-line tests of the driver (bad input corpus, end-to-end runs).
if(TARGET blastgran_cli)
  file(GLOB BLASTGRAN_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
  foreach(script IN LISTS BLASTGRAN_CLI_TESTS)
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli:${name} COMMAND bash ${script} $<TARGET_FILE:blastgran_cli> ${CMAKE_CURRENT_BINARY_DIR}/cli-${name})
    set_tests_properties(cli:${name} PROPERTIES TIMEOUT 600)
  endforeach()
  # The sweep over MPI ranks, where the driver has it (-DBLASTGRAN_MPI=ON; MPIEXEC from FindMPI).
  if(BLASTGRAN_MPI)
    add_test(NAME cli:sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_mpi/sweep_mpi.sh
      $<TARGET_FILE:blastgran_cli> ${CMAKE_CURRENT_BINARY_DIR}/cli-sweep_mpi ${MPIEXEC_EXECUTABLE})
    set_tests_properties(cli:sweep_mpi PROPERTIES TIMEOUT 600)
  endif()
endif()

# The installed package works for an outside project: install to a scratch prefix, build a
# consumer with find_package(blastgran CONFIG REQUIRED), run it.
add_test(NAME install:find_package
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/../ -DBINARY_DIR=${CMAKE_BINARY_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
set_tests_properties(install:find_package PROPERTIES TIMEOUT 600)
