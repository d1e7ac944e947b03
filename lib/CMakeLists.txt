add_custom_target(rockdem_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/version.cpp.in
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "rockdem version from git describe")

include(GNUInstallDirs)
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
  src/run_writer.cpp
  src/sample.cpp
  src/simulation.cpp
  src/stability.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(rockdem::rockdem ALIAS rockdem)
add_dependencies(rockdem rockdem_version)
target_include_directories(rockdem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rockdem PUBLIC Eigen3::Eigen GSL::gsl OpenMP::OpenMP_CXX
                              PRIVATE toml11::toml11 PkgConfig::XXHASH nlohmann_json::nlohmann_json)
# No FMA contraction, whatever CXXFLAGS say (-march=native, say), in the library and in every
# file that includes its headers: the one-pair laws are inline functions that each such file
# compiles, the linker keeps one copy, and the step loop's lanes must round as that copy does
# (tests/unit/test_pair_lanes.cpp), so the pair law on lanes is bitwise the one-pair law.
target_compile_options(rockdem PUBLIC -ffp-contract=off
                               PRIVATE -fno-math-errno $<$<CONFIG:Release>:-O3>)
# The step loop (simulation.cpp) for this machine's CPU, so the pair lanes run as AVX-512/AVX2.
# Only that file: the rest need no wide SIMD (and Eigen's AVX-512 paths warn under GCC 12).
# -Wno-psabi: GCC notes that 64-byte lane vectors pass differently between CPUs; the lane
# code is inlined into the step loop and never called across files.
option(ROCKDEM_NATIVE "Build the step loop for this machine's CPU (-march=native)" ON)
set(ROCKDEM_LANE_FLAGS -fno-math-errno -Wno-psabi
    $<$<BOOL:${ROCKDEM_NATIVE}>:-march=native> CACHE INTERNAL "")
set_source_files_properties(src/simulation.cpp PROPERTIES COMPILE_OPTIONS "${ROCKDEM_LANE_FLAGS}")

if(ROCKDEM_PYTHON)
  # linked into the module, a shared object
  set_target_properties(rockdem PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

add_executable(rockdem_cli cli/rockdem.cpp cli/bench.cpp)
set_target_properties(rockdem_cli PROPERTIES OUTPUT_NAME rockdem)
target_link_libraries(rockdem_cli PRIVATE rockdem CLI11::CLI11)

# The package: `find_package(rockdem)` then `target_link_libraries(app PRIVATE rockdem::rockdem)`
# (tests/package builds such a project against an install).
include(CMakePackageConfigHelpers)
install(TARGETS rockdem EXPORT rockdemTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rockdem_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY rockdem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(EXPORT rockdemTargets NAMESPACE rockdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rockdem)
configure_package_config_file(rockdemConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rockdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rockdemConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rockdem)
