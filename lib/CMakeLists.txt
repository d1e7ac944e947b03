add_custom_target(rockdem_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DPROJECT_VERSION=${PROJECT_VERSION}
          -DIN=${CMAKE_CURRENT_SOURCE_DIR}/src/io/version.cpp.in
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/version.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/version.cpp
  COMMENT "rockdem version from git describe")

include(GNUInstallDirs)
# The library by group, each group's headers in rockdem/<group>/ and its sources in
# src/<group>/: laws/ (header-only, one law per header), model/ (the state, the sample, the
# simulation around the step, the contact search, the stability bound, exact sums), kernel/
# (the step loop, compiled per CPU target below), parallel/ (the decomposition into processes
# and a process's part of the state; parallel/mpi/ is the library rockdem_mpi below), io/ (case
# files, checkpoints, run folders and their writers), driver/ (the run from a case to its
# folder), analysis/ (curve features, clusters); facade.cpp implements rockdem/rockdem.hpp.
add_library(rockdem
  src/facade.cpp
  src/model/contact_search.cpp
  src/model/exact_sum.cpp
  src/model/sample.cpp
  src/model/simulation.cpp
  src/model/stability.cpp
  src/kernel/kernel_registry.cpp
  src/parallel/decomposition.cpp
  src/parallel/part.cpp
  src/io/case_file.cpp
  src/io/checkpoint.cpp
  src/io/digest.cpp
  src/io/output.cpp
  src/io/resources.cpp
  src/io/run_folder.cpp
  src/io/run_writer.cpp
  src/driver/driver.cpp
  src/driver/run.cpp
  src/analysis/clusters.cpp
  src/analysis/curve_analysis.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_library(rockdem::rockdem ALIAS rockdem)
add_dependencies(rockdem rockdem_version)
target_include_directories(rockdem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(rockdem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
                              PRIVATE GSL::gsl toml11::toml11 PkgConfig::XXHASH nlohmann_json::nlohmann_json)
set_target_properties(rockdem PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
get_target_property(ROCKDEM_LIBRARY_TYPE rockdem TYPE)
# installed programs find an installed shared library beside them
file(RELATIVE_PATH ROCKDEM_BIN_TO_LIB /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
# No FMA contraction, whatever CXXFLAGS say (-march=native, say), in the library and in every
# file that includes its headers: the one-pair laws are inline functions that each such file
# compiles, the linker keeps one copy, and the step loop's lanes must round as that copy does
# (tests/unit/test_pair_lanes.cpp), so the pair law on lanes is bitwise the one-pair law.
target_compile_options(rockdem PUBLIC -ffp-contract=off
                               PRIVATE -fno-math-errno $<$<CONFIG:Release>:-O3>)
# The step kernel (src/kernel/step_kernel.cpp, with the rates of its arithmetic for the bench in
# src/kernel/lane_rates.cpp), compiled once per CPU target into the library; the
# widest the CPU runs is chosen at run time (step_kernel.hpp). Each is built with its target's
# -march and its own namespace (lanes.hpp). -Wno-psabi: GCC notes that wide vectors pass
# differently between CPUs; the lanes never cross a kernel's boundary. -mmove-max/-mstore-max:
# copies of lane records in whole AVX2 registers (GCC's generic tuning copies them in 16-byte
# pieces, and a register read back from two such stores stalls).
option(ROCKDEM_NATIVE "One step kernel only, for this machine's CPU (-march=native); the binary may not run elsewhere" OFF)
if(ROCKDEM_NATIVE)
  set(ROCKDEM_KERNELS "native|-march=native|true")
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set(ROCKDEM_KERNELS
      "x86-64-v4|-march=x86-64-v4|__builtin_cpu_supports(\"x86-64-v4\")"
      "x86-64-v3|-march=x86-64-v3 -mmove-max=256 -mstore-max=256|__builtin_cpu_supports(\"x86-64-v3\")"
      "x86-64|-march=x86-64|true")
else()
  set(ROCKDEM_KERNELS "portable||true")
endif()
set(ROCKDEM_KERNEL_LIST "")
set(ROCKDEM_KERNEL_TARGETS "" CACHE INTERNAL "")
foreach(kernel IN LISTS ROCKDEM_KERNELS)
  string(REPLACE "|" ";" parts "${kernel}")
  list(GET parts 0 target)
  list(GET parts 1 flags)
  list(GET parts 2 runs_here)
  separate_arguments(flags UNIX_COMMAND "${flags}")
  string(MAKE_C_IDENTIFIER "${target}" ns)
  add_library(rockdem_kernel_${ns} OBJECT src/kernel/step_kernel.cpp src/kernel/lane_rates.cpp)
  target_link_libraries(rockdem_kernel_${ns} PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
  target_include_directories(rockdem_kernel_${ns} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(rockdem_kernel_${ns} PRIVATE -ffp-contract=off -fno-math-errno -Wno-psabi ${flags}
                         $<$<CONFIG:Release>:-O3>)
  target_compile_definitions(rockdem_kernel_${ns} PRIVATE ROCKDEM_KERNEL_NS=kernel_${ns}
      ROCKDEM_KERNEL_TARGET="${target}" ROCKDEM_KERNEL_SYMBOL=step_kernel_${ns}
      "ROCKDEM_KERNEL_RUNS_HERE=${runs_here}")
  set_target_properties(rockdem_kernel_${ns} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_sources(rockdem PRIVATE $<TARGET_OBJECTS:rockdem_kernel_${ns}>)
  string(APPEND ROCKDEM_KERNEL_LIST "ROCKDEM_KERNEL(step_kernel_${ns})\n")
  set(ROCKDEM_KERNEL_TARGETS ${ROCKDEM_KERNEL_TARGETS} "${target}|${flags}|${ns}" CACHE INTERNAL "")
  # A kernel compiled for another target than the library's defines no symbol another file
  # could share (a template or inline function of the standard library or Eigen): the linker
  # would keep one copy, maybe this target's, for all. (The portable kernel is compiled as the
  # rest of the library is: nothing to check. GCC for aarch64 leaves it an empty start-up
  # function, for Eigen's header constants.)
  if(flags)
    add_custom_command(TARGET rockdem PRE_LINK
      COMMAND ${CMAKE_COMMAND} -DNM=${CMAKE_NM} "-DOBJECTS=$<TARGET_OBJECTS:rockdem_kernel_${ns}>"
              -DKERNEL=${target} -P ${CMAKE_CURRENT_SOURCE_DIR}/kernel_symbols.cmake
      VERBATIM COMMAND_EXPAND_LISTS)
  endif()
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/kernels/rockdem_step_kernels.inc.new
     "// the step kernels of this build, widest first (lib/CMakeLists.txt)\n${ROCKDEM_KERNEL_LIST}")
file(COPY_FILE ${CMAKE_CURRENT_BINARY_DIR}/kernels/rockdem_step_kernels.inc.new
     ${CMAKE_CURRENT_BINARY_DIR}/kernels/rockdem_step_kernels.inc ONLY_IF_DIFFERENT)
set_source_files_properties(src/kernel/kernel_registry.cpp PROPERTIES INCLUDE_DIRECTORIES ${CMAKE_CURRENT_BINARY_DIR}/kernels)

if(ROCKDEM_PYTHON)
  # linked into the module, a shared object
  set_target_properties(rockdem PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

# Runs over processes in separate memories, with MPI (parallel/mpi/): the halo exchange and the
# distributed run, which `rockdem run` uses when mpirun starts it.
if(ROCKDEM_MPI)
  add_library(rockdem_mpi STATIC src/parallel/mpi/halo_exchange.cpp src/parallel/mpi/distributed_run.cpp)
  target_link_libraries(rockdem_mpi PUBLIC rockdem MPI::MPI_CXX)
endif()

add_executable(rockdem_cli cli/rockdem.cpp cli/bench.cpp cli/decompose.cpp)
set_target_properties(rockdem_cli PROPERTIES OUTPUT_NAME rockdem INSTALL_RPATH "$ORIGIN/${ROCKDEM_BIN_TO_LIB}")
target_link_libraries(rockdem_cli PRIVATE rockdem CLI11::CLI11 nlohmann_json::nlohmann_json)
if(ROCKDEM_MPI)
  target_link_libraries(rockdem_cli PRIVATE rockdem_mpi)
  target_compile_definitions(rockdem_cli PRIVATE ROCKDEM_WITH_MPI)
endif()

# The package: `find_package(rockdem)` then `target_link_libraries(app PRIVATE rockdem::rockdem)`
# (tests/package builds such a project against an install).
include(CMakePackageConfigHelpers)
install(TARGETS rockdem EXPORT rockdemTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
                                              LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS rockdem_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY rockdem DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(EXPORT rockdemTargets NAMESPACE rockdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rockdem)
configure_package_config_file(rockdemConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rockdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rockdemConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/rockdemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rockdem)
