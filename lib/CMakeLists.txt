add_custom_target(rockdem_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "rockdem version from git describe")

add_library(rockdem
  src/case_file.cpp
  src/checkpoint.cpp
  src/clusters.cpp
  src/contact_search.cpp
  src/curve_analysis.cpp
  src/digest.cpp
  src/output.cpp
  src/resources.cpp
  src/run.cpp
  src/run_folder.cpp
  src/sample.cpp
  src/simulation.cpp
  src/stability.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_dependencies(rockdem rockdem_version)
target_include_directories(rockdem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rockdem PUBLIC Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX
                              PRIVATE toml11::toml11 PkgConfig::XXHASH)
# (-ffp-contract=off for every file, top-level CMakeLists.txt: every rounding is the source's,
# so the pair law on lanes is bitwise the one-pair law, with or without ROCKDEM_NATIVE.)
target_compile_options(rockdem PRIVATE -fno-math-errno $<$<CONFIG:Release>:-O3>)
# The step loop (simulation.cpp) for this machine's CPU, so the pair lanes run as AVX-512/AVX2.
# Only that file: the rest need no wide SIMD (and Eigen's AVX-512 paths warn under GCC 12).
# -Wno-psabi: GCC notes that 64-byte lane vectors pass differently between CPUs; the lane
# code is inlined into the step loop and never called across files.
option(ROCKDEM_NATIVE "Build the step loop for this machine's CPU (-march=native)" ON)
set(ROCKDEM_LANE_FLAGS -fno-math-errno -Wno-psabi
    $<$<BOOL:${ROCKDEM_NATIVE}>:-march=native> CACHE INTERNAL "")
set_source_files_properties(src/simulation.cpp PROPERTIES COMPILE_OPTIONS "${ROCKDEM_LANE_FLAGS}")

add_executable(rockdem_cli cli/rockdem.cpp cli/bench.cpp)
set_target_properties(rockdem_cli PROPERTIES OUTPUT_NAME rockdem)
target_link_libraries(rockdem_cli PRIVATE rockdem CLI11::CLI11)
