# Writes version.cpp with the project version and `git describe --always --dirty` of the
# source tree. Run at every build (lib/CMakeLists.txt), so a run's provenance names the code
# that was built, not the code at configure time; configure_file rewrites the file (and so
# recompiles it) only when the text changes.
execute_process(COMMAND git describe --always --dirty
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE ROCKDEM_GIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT ROCKDEM_GIT)
  set(ROCKDEM_GIT "unknown")
endif()
configure_file(${IN} ${OUT} @ONLY)
