# Runs over processes (mpirun -np N rockdem run) against the one-process run: the same bytes for
# any process and thread count, restarts on another count, refusals and failures on every
# process alike (label: mpi). The test allows more processes than cores, Open MPI as root (CI
# runs as root) and shared memory copied through a buffer (containers often forbid cross-process
# memory access).
add_test(NAME mpi_runs_over_processes
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_runs_over_processes.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi_runs_over_processes PROPERTIES LABELS mpi TIMEOUT 900)
# more processes times threads than cores, with nothing set about waiting (label: mpi)
add_test(NAME mpi_oversubscribed_waits_passively
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_oversubscribed.py
                 $<TARGET_FILE:rockdem_cli> ${CMAKE_SOURCE_DIR}/cases/case_a.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/work_oversubscribed ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi_oversubscribed_waits_passively PROPERTIES LABELS mpi TIMEOUT 300)
