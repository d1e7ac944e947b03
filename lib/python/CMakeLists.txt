# The Python module `rockdem`, importable from this folder of the build tree
# (PYTHONPATH=build/lib/python /usr/bin/python3).
# NO_EXTRAS: no link-time optimisation (a faster link; the library is not built for it)
pybind11_add_module(rockdem_python MODULE NO_EXTRAS rockdem_module.cpp)
set_target_properties(rockdem_python PROPERTIES OUTPUT_NAME rockdem
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(rockdem_python PRIVATE rockdem)
