# Unit tests of each law on hand-built inputs (label: unit).
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

add_executable(unit_tests
  unit/test_pair_kinematics.cpp
  unit/test_shear_history.cpp
  unit/test_bond_and_friction.cpp
  unit/test_viscous_and_wall.cpp
  unit/test_pair_law.cpp
  unit/test_pair_lanes.cpp
  unit/test_sample_and_search.cpp
  unit/test_case_file.cpp
  unit/test_rotation_constraint.cpp
  unit/test_curve_and_stability.cpp
  unit/test_part.cpp
  unit/test_state_fields.cpp
  unit/test_tiles.cpp
  unit/test_counted_lanes.cpp)
target_link_libraries(unit_tests PRIVATE rockdem catch_main)
# the lane test runs the portable lanes (two pairs per operation) against one pair at a time;
# every step kernel against every other is tests/cli/test_kernels.py
set_source_files_properties(unit/test_pair_lanes.cpp unit/test_counted_lanes.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-Wno-psabi")
target_compile_definitions(unit_tests PRIVATE ROCKDEM_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
catch_discover_tests(unit_tests PROPERTIES LABELS unit)

# Property-based tests with rapidcheck (label: property); RC_PARAMS="seed=..." reproduces a
# failure, see property/generators.hpp.
add_executable(property_tests
  property/test_pair_properties.cpp
  property/test_cluster_properties.cpp
  property/test_search_and_case_properties.cpp
  property/test_decomposition_properties.cpp
  property/test_exact_sum_properties.cpp)
target_link_libraries(property_tests PRIVATE rockdem catch_main rapidcheck)
target_compile_options(property_tests PRIVATE -Werror)  # clean whatever ROCKDEM_WERROR says
# passive OpenMP waits: the 2-thread determinism runs stay fast on a busy machine
catch_discover_tests(property_tests PROPERTIES LABELS property ENVIRONMENT OMP_WAIT_POLICY=PASSIVE)
add_subdirectory(cli)
if(ROCKDEM_MPI)
  add_subdirectory(mpi)
endif()
add_subdirectory(fuzz)
if(ROCKDEM_PYTHON)
  add_subdirectory(python)
endif()

# rockdem as a CMake package, used by a project outside the tree (label: unit).
add_test(NAME cmake_package_find_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package)
set_tests_properties(cmake_package_find_package PROPERTIES LABELS unit TIMEOUT 300)
# the same with the library built shared (BUILD_SHARED_LIBS) here: its consumer needs no
# private dependency of the library
add_test(NAME cmake_package_shared_library
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_package.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/package_shared shared)
set_tests_properties(cmake_package_shared_library PROPERTIES LABELS unit TIMEOUT 1500)
