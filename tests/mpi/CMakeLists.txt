# Parts of a fracturing block on 2, 3 and 4 processes against the one-process run (label: mpi).
# More processes than cores is allowed (oversubscribe; processes yield while they wait), and
# Open MPI is allowed to run as root (CI runs as root), with shared memory copied through a
# buffer (no cross-process memory access, which containers often forbid).
add_executable(parts_over_processes parts_over_processes.cpp)
target_link_libraries(parts_over_processes PRIVATE rockdem_mpi)
target_compile_definitions(parts_over_processes PRIVATE ROCKDEM_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
foreach(grid 1x1x2 1x1x3 2x2x1)
  string(REPLACE "x" "*" product ${grid})
  math(EXPR n "${product}")
  add_test(NAME mpi_parts_${grid}
           COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} ${MPIEXEC_PREFLAGS}
                   $<TARGET_FILE:parts_over_processes> ${grid} ${MPIEXEC_POSTFLAGS})
  set_tests_properties(mpi_parts_${grid} PROPERTIES LABELS mpi TIMEOUT 300 ENVIRONMENT
      "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;OMPI_MCA_mpi_yield_when_idle=1;OMPI_MCA_btl_vader_single_copy_mechanism=none;OMP_NUM_THREADS=1")
endforeach()
