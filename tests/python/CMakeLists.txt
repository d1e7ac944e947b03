# The Python module (label: python), imported from the build tree.
add_test(NAME python_module
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_module.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(python_module PROPERTIES LABELS python TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:rockdem_python>;OMP_WAIT_POLICY=PASSIVE")

# The element-size driver on a small family (label: python: it builds the cases with the module).
add_test(NAME convergence_family
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_convergence_family.py
                 ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/convergence)
set_tests_properties(convergence_family PROPERTIES LABELS python TIMEOUT 300
                     ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# The module as a toolkit: refusals, get(), advance(until=), save/load, run folders of any
# sample and read_run() (label: python).
add_test(NAME python_toolkit
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_toolkit.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work_toolkit)
set_tests_properties(python_toolkit PROPERTIES LABELS python TIMEOUT 300
                      ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:rockdem_python>;OMP_WAIT_POLICY=PASSIVE")
# The laboratory's tests from Python and the command line (label: python).
add_test(NAME python_laboratory
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_laboratory.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/laboratory)
set_tests_properties(python_laboratory PROPERTIES LABELS python TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:rockdem_python>;OMP_WAIT_POLICY=PASSIVE")
