# Link launcher of the helper target volren_mex_linkinfo (RULE_LAUNCH_LINK):
#
#   cmake -DOUT=<file> -P record_link.cmake -- <the link command ...>
#
# Writes the link command, one argument per line with relative paths made absolute, to OUT,
# then runs it. build_mex.cmake takes the libraries from it, so the MEX links exactly what
# CMake links for a target that uses volren -- whatever packages volren's CMakeLists pull in.
set(command)
set(after_separator FALSE)
math(EXPR last "${CMAKE_ARGC} - 1")
foreach(i RANGE 0 ${last})
  set(a "${CMAKE_ARGV${i}}")
  if(after_separator)
    list(APPEND command "${a}")
  elseif(a STREQUAL "--")
    set(after_separator TRUE)
  endif()
endforeach()
if(NOT command)
  message(FATAL_ERROR "record_link.cmake: no link command after --")
endif()

# In -P mode CMAKE_CURRENT_BINARY_DIR is the working directory of the link.
set(text "")
foreach(a IN LISTS command)
  if(NOT a MATCHES "^-" AND NOT IS_ABSOLUTE "${a}" AND EXISTS "${CMAKE_CURRENT_BINARY_DIR}/${a}")
    get_filename_component(a "${CMAKE_CURRENT_BINARY_DIR}/${a}" ABSOLUTE)
  endif()
  string(APPEND text "${a}\n")
endforeach()
file(WRITE "${OUT}" "${text}")

execute_process(COMMAND ${command} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "record_link.cmake: link command failed (${rc})")
endif()
