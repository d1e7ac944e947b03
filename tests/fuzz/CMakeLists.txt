# Fuzzing the case-file parser and validator (clang libFuzzer), bounded, label unit.
find_program(ROCKDEM_CLANGXX clang++)
if(NOT ROCKDEM_CLANGXX)
  message(STATUS "clang++ not found: no fuzz test (Debian: clang libclang-rt-14-dev)")
  return()
endif()
set(ROCKDEM_FUZZ_RUNS 15000 CACHE STRING "Inputs tried by the fuzz test (fixed seed: reproducible)")
add_test(NAME fuzz_case_file_bounded
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${CMAKE_CURRENT_BINARY_DIR}/run
                 0 20021213 ${ROCKDEM_FUZZ_RUNS})
set_tests_properties(fuzz_case_file_bounded PROPERTIES LABELS unit TIMEOUT 600)
