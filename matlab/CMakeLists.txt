# The MATLAB / GNU Octave toolbox: the MEX file volren_mex, built with Octave's mkoctfile
# (target volren_octave), and its Octave tests and examples (ctest label "octave").
#
# The MEX links what any target using volren links. To learn that list without repeating
# volren's dependencies here, a helper module target links volren through a launcher that
# records the link command (cmake/record_link.cmake); cmake/build_mex.cmake turns it into
# ${CMAKE_CURRENT_BINARY_DIR}/volren_mex_flags.txt and runs mkoctfile --mex with it. The
# in-Octave build (matlab/volren_build.m) reads the same file, so both link the same way.

find_program(VOLREN_OCTAVE_CLI octave-cli)

# The MEX sources, by command group (src/mex_commands.hpp), and the headers they share.
set(VOLREN_MEX_SOURCES
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_main.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_args.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_render.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_scenes.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_volumes.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_files.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_names.cpp)
set(VOLREN_MEX_HEADERS
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_args.hpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_commands.hpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_names.hpp
    ${CMAKE_CURRENT_SOURCE_DIR}/src/mex_state.hpp)
# Passed to build_mex.cmake as one argument: a ;-list would split into several.
string(REPLACE ";" "|" _mex_sources_arg "${VOLREN_MEX_SOURCES}")
set(VOLREN_MEX_OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/volren_mex.mex)
set(VOLREN_MEX_CXXFLAGS "-std=c++20 -O2 -Wall -Wextra")
set(VOLREN_MEX_LINK_RECORD ${CMAKE_CURRENT_BINARY_DIR}/volren_mex_link.txt)

file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/linkinfo.cpp
     "// Empty: volren_mex_linkinfo exists for its link command (see matlab/CMakeLists.txt).\n")
add_library(volren_mex_linkinfo MODULE ${CMAKE_CURRENT_BINARY_DIR}/linkinfo.cpp)
target_link_libraries(volren_mex_linkinfo PRIVATE volren)
set_property(TARGET volren_mex_linkinfo PROPERTY RULE_LAUNCH_LINK
  "${CMAKE_COMMAND} -DOUT=${VOLREN_MEX_LINK_RECORD} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/record_link.cmake --")

set(VOLREN_MEX_FLAGS ${CMAKE_CURRENT_BINARY_DIR}/volren_mex_flags.txt)
add_custom_command(TARGET volren_mex_linkinfo POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DMODE=flags -DLINK_RECORD=${VOLREN_MEX_LINK_RECORD}
          "-DSOURCES=${_mex_sources_arg}" -DINCLUDE=${PROJECT_SOURCE_DIR}/include
          "-DCXXFLAGS=${VOLREN_MEX_CXXFLAGS}" -DFLAGS_FILE=${VOLREN_MEX_FLAGS}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_mex.cmake
  VERBATIM)

# Without mkoctfile (a MATLAB-only machine) only the flags file is made, for volren_build.m.
if(VOLREN_MKOCTFILE)
  add_custom_command(
    OUTPUT ${VOLREN_MEX_OUTPUT}
    COMMAND ${CMAKE_COMMAND} -DMODE=build -DFLAGS_FILE=${VOLREN_MEX_FLAGS}
            -DMKOCTFILE=${VOLREN_MKOCTFILE} -DOUTPUT=${VOLREN_MEX_OUTPUT}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_mex.cmake
    DEPENDS ${VOLREN_MEX_SOURCES} ${VOLREN_MEX_HEADERS} volren volren_mex_linkinfo
            ${CMAKE_CURRENT_SOURCE_DIR}/cmake/build_mex.cmake
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    COMMENT "Building the Octave MEX file volren_mex.mex (mkoctfile --mex)"
    VERBATIM)
  add_custom_target(volren_octave ALL DEPENDS ${VOLREN_MEX_OUTPUT})
endif()

if(VOLREN_BUILD_TESTS AND VOLREN_OCTAVE_CLI AND VOLREN_MKOCTFILE)
  # Octave statements are separated by commas here: a semicolon would split the CMake list.
  # addpath prepends, so the build's MEX file comes first (before one volren_build put in
  # the source folder).
  set(_paths "addpath('${CMAKE_CURRENT_SOURCE_DIR}/tests'), addpath('${CMAKE_CURRENT_SOURCE_DIR}'), addpath('${CMAKE_CURRENT_BINARY_DIR}'),")
  # VOLREN_BUILD_DIR: the toolbox's own MEX lookup (volren_setup) finds this build's MEX file.
  set(_env "VOLREN_TEST_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}" "VOLREN_BUILD_DIR=${PROJECT_BINARY_DIR}")
  if(TARGET volren_cli)
    list(APPEND _env "VOLREN_CLI=$<TARGET_FILE:volren_cli>")
  endif()
  if(TARGET volren_render_frames)
    list(APPEND _env "VOLREN_RENDER_FRAMES=$<TARGET_FILE:volren_render_frames>")
  endif()

  # One ctest per test file: test() runs its %! blocks; the exit code says whether all passed.
  file(GLOB _octave_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.m)
  foreach(file IN LISTS _octave_tests)
    get_filename_component(name ${file} NAME_WE)
    add_test(NAME octave_${name}
             COMMAND ${VOLREN_OCTAVE_CLI} -H --no-gui --norc --eval
                     "${_paths} [n, nmax] = test('${name}', 'quiet', stdout), exit(nmax == 0 || n ~= nmax)"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(octave_${name} PROPERTIES LABELS octave ENVIRONMENT "${_env}"
                         TIMEOUT 600)
  endforeach()

  # The examples, end to end on a small phantom written once (fixture) by the CLI when it is
  # built (VOLREN_CLI), else through the MEX file.
  set(_data ${CMAKE_CURRENT_BINARY_DIR}/example-data/phantom.h5)
  add_test(NAME octave_example_data
           COMMAND ${VOLREN_OCTAVE_CLI} -H --no-gui --norc --eval
                   "${_paths} write_phantom_h5('${_data}', [80 50 50])"
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(octave_example_data PROPERTIES LABELS octave ENVIRONMENT "${_env}"
                       FIXTURES_SETUP volren_octave_example_data)
  file(GLOB _examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/examples/*.m)
  foreach(file IN LISTS _examples)
    get_filename_component(name ${file} NAME_WE)
    set(_out ${CMAKE_CURRENT_BINARY_DIR}/example-output/${name})
    add_test(NAME octave_example_${name}
             COMMAND ${VOLREN_OCTAVE_CLI} -H --no-gui --norc --eval
                     "${_paths} run_example('${file}', '${_data}', '${_out}')"
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(octave_example_${name} PROPERTIES LABELS octave
                         ENVIRONMENT "${_env}" FIXTURES_REQUIRED volren_octave_example_data
                         TIMEOUT 600)
  endforeach()
endif()
