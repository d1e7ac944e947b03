# Verification cases (label: verification): one folder per case, each with README.md,
# expected.json (parameters and expected values with rel_tol / abs_tol) and check.cpp.
# Every check writes ${CMAKE_BINARY_DIR}/verification/<case>.csv.
add_library(verification_common STATIC common/verify.cpp)
target_include_directories(verification_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(verification_common PUBLIC rockdem GSL::gsl nlohmann_json::nlohmann_json)

add_executable(verification_selftest common/selftest.cpp)
target_link_libraries(verification_selftest PRIVATE verification_common catch_main)
add_test(NAME verification.selftest COMMAND verification_selftest
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(verification.selftest PROPERTIES LABELS "verification;unit")

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/verification)

function(rockdem_verification_case name)
  add_executable(verify_${name} ${name}/check.cpp)
  target_link_libraries(verify_${name} PRIVATE verification_common)
  add_test(NAME verification.${name}
           COMMAND verify_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}/expected.json
                   ${CMAKE_BINARY_DIR}/verification/${name}.csv)
  # one thread: the machine is shared and the cases are small
  set_tests_properties(verification.${name} PROPERTIES LABELS verification
                       ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 120)
endfunction()

# every folder NN_name with a check.cpp is a case
file(GLOB case_dirs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/[0-9][0-9]_*)
foreach(name IN LISTS case_dirs)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/check.cpp)
    rockdem_verification_case(${name})
  endif()
endforeach()
# the full 4163-element block to its first break (60,433 steps): ~45 s on an idle core; more
# headroom than the default 120 s for a loaded shared machine
set_tests_properties(verification.13_static_agreement PROPERTIES TIMEOUT 300)
# three samples, the disc of 8554 elements to 5000 steps: ~60 s on an idle core
set_tests_properties(verification.18_laboratory PROPERTIES TIMEOUT 300)
