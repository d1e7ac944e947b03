# Verification cases (label: verification): one folder per case, each with README.md,
# expected.json (parameters and expected values with rel_tol / abs_tol) and check.cpp.
# Every check writes ${CMAKE_BINARY_DIR}/verification/<case>.csv.
add_library(verification_common STATIC common/verify.cpp)
target_include_directories(verification_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(verification_common PUBLIC rockdem)

add_executable(verification_selftest common/selftest.cpp)
target_link_libraries(verification_selftest PRIVATE verification_common catch_main)
add_test(NAME verification.selftest COMMAND verification_selftest
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(verification.selftest PROPERTIES LABELS "verification;unit")

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/verification)

function(rockdem_verification_case name)
  add_executable(verify_${name} ${name}/check.cpp)
  target_link_libraries(verify_${name} PRIVATE verification_common ${ARGN})
  add_test(NAME verification.${name}
           COMMAND verify_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}/expected.json
                   ${CMAKE_BINARY_DIR}/verification/${name}.csv)
  # one thread: the machine is shared and the cases are small
  set_tests_properties(verification.${name} PROPERTIES LABELS verification
                       ENVIRONMENT OMP_NUM_THREADS=1 TIMEOUT 120)
endfunction()

rockdem_verification_case(01_pair_normal_oscillation)
rockdem_verification_case(02_pair_normal_damped)
rockdem_verification_case(08_impact_restitution)
rockdem_verification_case(11_time_step_stability)
rockdem_verification_case(12_convergence_order)
rockdem_verification_case(04_chain_modes)
rockdem_verification_case(06_bond_failure_envelope)
rockdem_verification_case(07_friction)
rockdem_verification_case(05_moment_rotation)
rockdem_verification_case(15_objectivity)
rockdem_verification_case(16_held_rotation)
rockdem_verification_case(09_energy_conservation)
rockdem_verification_case(10_energy_ledger)
rockdem_verification_case(03_pair_shear_rotation)
rockdem_verification_case(14_loading_rate)
rockdem_verification_case(13_static_agreement)
# the full 4163-element block to its first break (60,433 steps): ~45 s on an idle core; more
# headroom than the default 120 s for a loaded shared machine
set_tests_properties(verification.13_static_agreement PROPERTIES TIMEOUT 300)
