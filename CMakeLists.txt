cmake_minimum_required(VERSION 3.18)
project(rockdem VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROCKDEM_WERROR "Treat warnings as errors (CI)" OFF)
# The library as a shared object (librockdem.so): a program built on it then needs none of the
# library's private dependencies (GSL, toml11, nlohmann-json, xxhash), only Eigen's headers and
# OpenMP. Off: a static library, as the command line and the module are built by default.
option(BUILD_SHARED_LIBS "Build librockdem as a shared library" OFF)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
if(ROCKDEM_WERROR)
  add_compile_options(-Werror)
endif()

# The library's own dependencies (Debian: libeigen3-dev libgsl-dev libtoml11-dev libcli11-dev
# libxxhash-dev nlohmann-json3-dev pkg-config); the tests' come below, only when tests are built.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(OpenMP REQUIRED)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# Debian's interpreter, for the tests and the Python module: the python3 first on PATH may
# lack numpy.
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Debian python3 with numpy")
# The Python module (lib/python; Debian: pybind11-dev python3-dev), on when both are found
# (pybind11 is not looked for without Python's headers, e.g. in a cross build).
find_package(Python3 COMPONENTS Interpreter OPTIONAL_COMPONENTS Development.Module)
if(Python3_Development.Module_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
option(ROCKDEM_PYTHON "Build the Python module rockdem (lib/python)" ${pybind11_FOUND})

# MPI (Debian: libopenmpi-dev openmpi-bin), where found: runs over processes, the library
# rockdem_mpi (the distributed run that `rockdem run` and `rockdem bench` use under mpirun, with
# its halo exchange), its tests (label mpi) and the halo benchmark. Its C interface only:
# MPI_CXX_SKIP_MPICXX puts the definitions that leave out the C++ bindings, whose headers warn,
# on MPI::MPI_CXX.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(ROCKDEM_MPI "Build runs over processes (MPI: rockdem run and bench under mpirun), their tests and the halo benchmark" ${MPI_CXX_FOUND})

include(CTest)  # BUILD_TESTING, on by default
if(BUILD_TESTING)
  find_package(Catch2 2 REQUIRED)
  find_package(rapidcheck REQUIRED)
  if(NOT Python3_Interpreter_FOUND)
    message(FATAL_ERROR "the tests need ${Python3_EXECUTABLE}")
  endif()
  include(Catch)
endif()

add_subdirectory(lib)
if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(verification)
  add_subdirectory(cases)
  add_subdirectory(reports)
endif()
add_subdirectory(docs)
