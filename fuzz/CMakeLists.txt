# libFuzzer targets, one per parser (BLASTGRAN_BUILD_FUZZERS=ON; needs clang). Built and run by
# scripts/fuzz.sh in its own build folder; seed corpora in fuzz/corpus/<target>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "BLASTGRAN_BUILD_FUZZERS needs clang (-fsanitize=fuzzer); configure with CMAKE_CXX_COMPILER=clang++")
endif()
find_package(Boost 1.71 REQUIRED COMPONENTS program_options)
set(BLASTGRAN_FUZZ_FLAGS -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
foreach(target label config csv lammps checkpoint scene_checkpoint json)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE blastgran::blastgran blastgran_warnings)
  target_compile_options(fuzz_${target} PRIVATE ${BLASTGRAN_FUZZ_FLAGS})
  # Debian's libfmt is built by GCC; clang 14 mangles one of its templates differently, so the
  # fuzzers use fmt header-only.
  target_compile_definitions(fuzz_${target} PRIVATE FMT_HEADER_ONLY=1)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()
target_link_libraries(fuzz_config PRIVATE Boost::program_options)
target_include_directories(fuzz_config PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src/driver)
