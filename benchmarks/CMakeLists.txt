# Google Benchmark micro-benchmarks (bench_*.cpp, one executable each).
find_package(benchmark REQUIRED)
file(GLOB BLASTGRAN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source IN LISTS BLASTGRAN_BENCH_SOURCES)
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE blastgran::blastgran blastgran_warnings benchmark::benchmark benchmark::benchmark_main)
endforeach()
