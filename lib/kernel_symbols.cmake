# Fails when a step kernel's object defines a weak symbol (an instantiation the linker would
# merge with other files' copies, compiled for another CPU) or any global symbol but the
# kernel itself, or has a static initialiser (code that runs at start-up on every CPU, with
# this kernel's instructions). Run before the library is linked (lib/CMakeLists.txt).
execute_process(COMMAND ${NM} --defined-only --extern-only ${OBJECTS} OUTPUT_VARIABLE symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed on the ${KERNEL} kernel")
endif()
string(REPLACE "\n" ";" lines "${symbols}")
set(shared "")
foreach(line IN LISTS lines)
  if(line MATCHES "^[0-9a-f]+ [A-Za-z] (.*)$")
    set(name "${CMAKE_MATCH_1}")
    # the kernel, what lives in its own namespace, and the C++ runtime's personality reference
    # (mangled names: _ZN7rockdem<length>kernel_... is the namespace rockdem::kernel_...)
    if(NOT name MATCHES "^_ZNK?7rockdem[0-9]+(step_)?kernel_" AND NOT name MATCHES "^DW\\.ref\\.")
      string(APPEND shared "  ${line}\n")
    endif()
  endif()
endforeach()
if(shared)
  message(FATAL_ERROR "the ${KERNEL} step kernel defines symbols that other files may share:\n${shared}"
                      "Keep such code out of lib/src/kernel/step_kernel.cpp (or inline it).")
endif()
execute_process(COMMAND ${NM} --defined-only ${OBJECTS} OUTPUT_VARIABLE all_symbols RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR all_symbols MATCHES "_GLOBAL__sub_I")
  message(FATAL_ERROR "the ${KERNEL} step kernel has a static initialiser (a global whose value is "
                      "computed at start-up): make it constexpr or a local of the function that uses it.")
endif()
