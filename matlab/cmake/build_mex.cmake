# The two steps of building volren_mex.mex with mkoctfile --mex:
#
#   cmake -DMODE=flags -DLINK_RECORD=<volren_mex_link.txt> -DSOURCES=<a.cpp|b.cpp|...>
#         -DINCLUDE=<include dir> -DCXXFLAGS=<flags> -DFLAGS_FILE=<volren_mex_flags.txt>
#         -P build_mex.cmake
#     (after the helper target volren_mex_linkinfo linked) writes FLAGS_FILE: "key=value"
#     lines cxxflags, include, one source= per MEX source file (SOURCES is |-separated) and
#     one link= per library -- every argument after the last object file of the recorded link
#     (libvolren.a, then what volren links, in CMake's order). matlab/volren_build.m reads the
#     same file.
#
#   cmake -DMODE=build -DFLAGS_FILE=<...> -DMKOCTFILE=<mkoctfile> -DOUTPUT=<volren_mex.mex>
#         -P build_mex.cmake
#     runs mkoctfile --mex with those flags (target volren_octave).
if(MODE STREQUAL "flags")
  file(STRINGS "${LINK_RECORD}" command)
  set(last_object -1)
  set(i 0)
  foreach(a IN LISTS command)
    if(a MATCHES "\\.o(bj)?$")
      set(last_object ${i})
    endif()
    math(EXPR i "${i} + 1")
  endforeach()
  if(last_object LESS 0)
    message(FATAL_ERROR "build_mex.cmake: no object file in the recorded link ${LINK_RECORD}")
  endif()
  list(LENGTH command n)
  set(libraries)
  math(EXPR first "${last_object} + 1")
  if(first LESS n)
    math(EXPR last "${n} - 1")
    foreach(k RANGE ${first} ${last})
      list(GET command ${k} a)
      # mkoctfile takes objects and .a archives as they are but no shared-library paths:
      # /dir/libfoo.so.1 becomes -L/dir -l:libfoo.so.1 (GNU ld's "this file name" form).
      if(IS_ABSOLUTE "${a}" AND a MATCHES "\\.so(\\.[0-9]+)*$")
        get_filename_component(libdir "${a}" DIRECTORY)
        get_filename_component(libfile "${a}" NAME)
        list(APPEND libraries "-L${libdir}" "-l:${libfile}")
      else()
        list(APPEND libraries "${a}")
      endif()
    endforeach()
  endif()
  set(text "cxxflags=${CXXFLAGS}\ninclude=${INCLUDE}\n")
  string(REPLACE "|" ";" sources "${SOURCES}")
  foreach(s IN LISTS sources)
    string(APPEND text "source=${s}\n")
  endforeach()
  foreach(a IN LISTS libraries)
    string(APPEND text "link=${a}\n")
  endforeach()
  file(WRITE "${FLAGS_FILE}" "${text}")
elseif(MODE STREQUAL "build")
  file(STRINGS "${FLAGS_FILE}" lines)
  set(libraries)
  set(sources)
  foreach(line IN LISTS lines)
    if(line MATCHES "^cxxflags=(.*)$")
      set(cxxflags "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^include=(.*)$")
      set(include "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^source=(.*)$")
      list(APPEND sources "${CMAKE_MATCH_1}")
    elseif(line MATCHES "^link=(.*)$")
      list(APPEND libraries "${CMAKE_MATCH_1}")
    endif()
  endforeach()
  get_filename_component(dir "${OUTPUT}" DIRECTORY)
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env "CXXFLAGS=${cxxflags}"
            ${MKOCTFILE} --mex -o ${OUTPUT} -I${include} ${sources} ${libraries}
    WORKING_DIRECTORY "${dir}"
    RESULT_VARIABLE rc)
  # mkoctfile leaves one object per source in the working directory.
  foreach(s IN LISTS sources)
    get_filename_component(name "${s}" NAME_WE)
    file(REMOVE "${dir}/${name}.o")
  endforeach()
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "build_mex.cmake: mkoctfile failed (${rc})")
  endif()
else()
  message(FATAL_ERROR "build_mex.cmake: MODE must be flags or build, got '${MODE}'")
endif()
