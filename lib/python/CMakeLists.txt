# The Python module `rockdem`, importable from this folder of the build tree
# (PYTHONPATH=build/lib/python /usr/bin/python3).
# NO_EXTRAS: no link-time optimisation (a faster link; the library is not built for it)
pybind11_add_module(rockdem_python MODULE NO_EXTRAS rockdem_module.cpp)
set_target_properties(rockdem_python PROPERTIES OUTPUT_NAME rockdem
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# toml11: the Python values of Case.set and Case.from_dict as TOML values, written by its writer
target_link_libraries(rockdem_python PRIVATE rockdem toml11::toml11)
# read_run.py, the module's run-folder reader in Python, compiled in as text and run at import
set(ROCKDEM_READ_RUN_PY ${CMAKE_CURRENT_SOURCE_DIR}/read_run.py)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${ROCKDEM_READ_RUN_PY})
file(READ ${ROCKDEM_READ_RUN_PY} ROCKDEM_READ_RUN_TEXT)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/read_run_py.inc
     CONTENT "R\"rockdem_py(@ROCKDEM_READ_RUN_TEXT@)rockdem_py\"\n" @ONLY)
target_include_directories(rockdem_python PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# `cmake --install` puts the module where the interpreter looks under the prefix: for Debian's
# /usr/bin/python3 with the default prefix /usr/local, /usr/local/lib/python3.X/dist-packages.
execute_process(
  COMMAND ${Python3_EXECUTABLE} -c
          "import sys, sysconfig; v = sys.version_info; d = 'dist-packages' if sysconfig.get_path('platlib').endswith('dist-packages') else 'site-packages'; print(f'lib/python{v[0]}.{v[1]}/{d}')"
  OUTPUT_VARIABLE ROCKDEM_PYTHON_DEFAULT_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
set(ROCKDEM_PYTHON_INSTALL_DIR "${ROCKDEM_PYTHON_DEFAULT_DIR}" CACHE STRING
    "where cmake --install puts the Python module, relative to the prefix")
file(RELATIVE_PATH ROCKDEM_PYTHON_TO_LIB /${ROCKDEM_PYTHON_INSTALL_DIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(rockdem_python PROPERTIES INSTALL_RPATH "$ORIGIN/${ROCKDEM_PYTHON_TO_LIB}")
install(TARGETS rockdem_python LIBRARY DESTINATION ${ROCKDEM_PYTHON_INSTALL_DIR})
