# Unit tests of each law on hand-built inputs (label: unit).
add_library(catch_main OBJECT catch_main.cpp)
target_link_libraries(catch_main PUBLIC Catch2::Catch2)

add_executable(unit_tests
  unit/test_pair_kinematics.cpp
  unit/test_shear_history.cpp
  unit/test_bond_and_friction.cpp
  unit/test_viscous_and_wall.cpp
  unit/test_pair_law.cpp
  unit/test_sample_and_search.cpp
  unit/test_case_file.cpp
  unit/test_curve_and_stability.cpp)
target_link_libraries(unit_tests PRIVATE rockdem catch_main)
target_compile_definitions(unit_tests PRIVATE ROCKDEM_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
catch_discover_tests(unit_tests PROPERTIES LABELS unit)
