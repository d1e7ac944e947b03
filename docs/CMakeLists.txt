# The API references, made by `cmake --build build --target docs`: the C++ one by Doxygen
# (Debian: doxygen) from the facade header, into build/docs/cpp/html; the Python module's by
# pydoc from its docstrings, into build/docs/python/rockdem.html.
find_program(DOXYGEN_EXECUTABLE doxygen)
set(DOCS_OUT ${CMAKE_BINARY_DIR}/docs)
set(DOCS_INPUT ${CMAKE_SOURCE_DIR}/lib/rockdem/rockdem.hpp)
set(DOCS_STRIP ${CMAKE_SOURCE_DIR}/lib)
configure_file(Doxyfile.in ${DOCS_OUT}/Doxyfile @ONLY)
set(docs_commands "")
if(DOXYGEN_EXECUTABLE)
  list(APPEND docs_commands COMMAND ${CMAKE_COMMAND} -E make_directory ${DOCS_OUT}/cpp
                            COMMAND ${DOXYGEN_EXECUTABLE} ${DOCS_OUT}/Doxyfile)
endif()
if(ROCKDEM_PYTHON)
  list(APPEND docs_commands COMMAND ${CMAKE_COMMAND} -E make_directory ${DOCS_OUT}/python
       COMMAND ${CMAKE_COMMAND} -E chdir ${DOCS_OUT}/python ${CMAKE_COMMAND} -E env
               PYTHONPATH=$<TARGET_FILE_DIR:rockdem_python> ${Python3_EXECUTABLE} -m pydoc -w rockdem)
endif()
if(docs_commands)
  add_custom_target(docs ${docs_commands} COMMENT "API references into ${DOCS_OUT}" VERBATIM)
  if(ROCKDEM_PYTHON)
    add_dependencies(docs rockdem_python)
  endif()
endif()
if(BUILD_TESTING AND DOXYGEN_EXECUTABLE)
  # the references build without a warning: every entry of the facade documented, every
  # public name of the module with a docstring
  set(module_dir "")
  if(ROCKDEM_PYTHON)
    set(module_dir $<TARGET_FILE_DIR:rockdem_python>)
  endif()
  add_test(NAME api_reference_without_warnings
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_docs.py ${DOXYGEN_EXECUTABLE}
                   ${DOCS_OUT}/Doxyfile ${DOCS_OUT} ${module_dir})
  set_tests_properties(api_reference_without_warnings PROPERTIES LABELS unit TIMEOUT 120)
endif()
