# Report generation checks (label: unit); the report scripts live beside this file.
# 1. the report's computations on synthetic inputs (fast, no run needed);
# 2. a reduced case A/B run (+ two ensemble seeds) as a fixture, the whole report generated
#    from it into the build tree, and the output checked (a broken script fails here).
add_test(NAME report_analysis
         COMMAND ${Python3_EXECUTABLE} -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/tests -p "test_*.py")
set_tests_properties(report_analysis PROPERTIES LABELS unit TIMEOUT 60)

set(REPORT_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR}/report_test)
add_test(NAME report_reduced_runs
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/make_reduced_runs.py
                 --rockdem $<TARGET_FILE:rockdem_cli> --out ${REPORT_TEST_DIR}/runs)
set_tests_properties(report_reduced_runs PROPERTIES LABELS unit TIMEOUT 120 FIXTURES_SETUP report_runs)

add_test(NAME report_generate
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/make_report.py
                 --runs ${REPORT_TEST_DIR}/runs --out ${REPORT_TEST_DIR}/out --readings ${REPORT_TEST_DIR}/readings --update-readings
                 --sweep-data ${REPORT_TEST_DIR}/sweep --update-sweep
                 --verification ${CMAKE_BINARY_DIR}/verification)
set_tests_properties(report_generate PROPERTIES LABELS unit TIMEOUT 120
                     FIXTURES_REQUIRED report_runs FIXTURES_SETUP report_out)

add_test(NAME report_check
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_report.py ${REPORT_TEST_DIR}/out
                 ${REPORT_TEST_DIR}/runs)
set_tests_properties(report_check PROPERTIES LABELS unit TIMEOUT 30 FIXTURES_REQUIRED report_out)
