# The paper's cases, run in full, and checks of their results against the paper (label: cases).
# One thread each: ctest -j runs A and B side by side with the other tests, and OpenMP threads
# that spin-wait on a core another run shares are many times slower. The bits do not depend on it.
set(ROCKDEM_CASE_THREADS 1 CACHE STRING "Threads for the case runs under ctest")
foreach(c a b)
  add_test(NAME case_${c}_run
           COMMAND rockdem_cli run ${CMAKE_CURRENT_SOURCE_DIR}/case_${c}.toml
                   --out ${CMAKE_BINARY_DIR}/runs/case_${c} --force --quiet
                   --threads ${ROCKDEM_CASE_THREADS})
  set_tests_properties(case_${c}_run PROPERTIES LABELS cases FIXTURES_SETUP case_${c} TIMEOUT 1800)
endforeach()
add_test(NAME case_a_paper_bounds
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_bounds.py
                 ${CMAKE_BINARY_DIR}/runs/case_a)
set_tests_properties(case_a_paper_bounds PROPERTIES LABELS cases FIXTURES_REQUIRED case_a)
add_test(NAME case_b_paper_bounds
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_paper_bounds.py
                 ${CMAKE_BINARY_DIR}/runs/case_b --weaker-than ${CMAKE_BINARY_DIR}/runs/case_a)
set_tests_properties(case_b_paper_bounds PROPERTIES LABELS cases FIXTURES_REQUIRED "case_a;case_b")

# The Python examples on small samples, as a user runs them (label: python).
if(ROCKDEM_PYTHON)
  set(example_env "PYTHONPATH=$<TARGET_FILE_DIR:rockdem_python>;OMP_WAIT_POLICY=PASSIVE")
  add_test(NAME example_uniaxial_cylinder
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/uniaxial_cylinder.py
                   --diameter 0.5 --height 1.0 --final-strain 0.008 --threads 1
                   --out ${CMAKE_BINARY_DIR}/runs/example_cylinder)
  add_test(NAME example_parameter_study
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/examples/parameter_study.py
                   --grid 5 5 11 --values 0 0.6 --threads 1)
  set_tests_properties(example_uniaxial_cylinder example_parameter_study PROPERTIES
                       LABELS python TIMEOUT 120 ENVIRONMENT "${example_env}")
endif()

# The halo-exchange benchmark behind reports/scaling.md (a benchmark, not a test), with MPI.
if(ROCKDEM_MPI)
  add_executable(halo_exchange benchmarks/halo_exchange.cpp)
  target_link_libraries(halo_exchange PRIVATE MPI::MPI_CXX)
endif()
