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
