# The command line and its files: errors, restart, signals, watchdog, data safety, ParaView
# output (label: unit).
add_test(NAME cli_errors_restart_watchdog
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(cli_errors_restart_watchdog PROPERTIES LABELS unit TIMEOUT 600
                     ENVIRONMENT ROCKDEM_WITH_MPI=$<BOOL:${ROCKDEM_MPI}>)
add_test(NAME paraview_output_read_by_vtk
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_vtk_output.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(paraview_output_read_by_vtk PROPERTIES LABELS unit TIMEOUT 300)
add_test(NAME cli_data_safety
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_data_safety.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work_safety)
set_tests_properties(cli_data_safety PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME step_kernels_same_bits
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_kernels.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work_kernels)
set_tests_properties(step_kernels_same_bits PROPERTIES LABELS unit TIMEOUT 600)
add_test(NAME cli_toolkit
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_toolkit_cli.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work_toolkit)
set_tests_properties(cli_toolkit PROPERTIES LABELS unit TIMEOUT 300)
