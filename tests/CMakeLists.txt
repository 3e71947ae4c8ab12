# Unit and cross-cutting tests. Every tests/test_*.cpp (plus tests/support/*.cpp)
# goes into volren_tests, labelled `cpu`; every tests/gpu/test_*.cpp into
# volren_gpu_tests, labelled `gpu` (those skip when no CUDA device is present).
find_package(GTest REQUIRED)
include(GoogleTest)
string(TOUPPER "${CMAKE_BUILD_TYPE}" _volren_tests_build_type)

file(GLOB VOLREN_CPU_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(volren_tests ${VOLREN_CPU_TEST_SOURCES})
target_include_directories(volren_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_options(volren_tests PRIVATE ${VOLREN_WARNINGS})
# volren_internal: the format libraries' own APIs and VOLREN_HAVE_* (src/CMakeLists.txt).
target_link_libraries(volren_tests PRIVATE volren::volren volren_internal GTest::gtest_main)
target_compile_definitions(volren_tests PRIVATE
  VOLREN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  $<$<TARGET_EXISTS:volren_cli>:VOLREN_CLI_PATH="$<TARGET_FILE:volren_cli>">)
if(TARGET volren_cli)
  add_dependencies(volren_tests volren_cli)  # the CLI tests run the built tool
endif()
gtest_discover_tests(volren_tests PROPERTIES LABELS cpu DISCOVERY_TIMEOUT 60)
# SceneScale.*: files of 400,000 objects, which a linear scene parser reads in seconds and a
# quadratic one in a minute. The timeout is set on the discovered test by a file ctest reads
# after the discovery's own (the sanitizers slow everything down about tenfold).
if("${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_volren_tests_build_type}}" MATCHES "sanitize")
  set(_volren_scale_timeout 300)
else()
  set(_volren_scale_timeout 30)
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/volren_tests_timeouts.cmake
  "set_tests_properties(SceneScale.FourHundredThousandLightsParse PROPERTIES TIMEOUT ${_volren_scale_timeout})\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/volren_tests_timeouts.cmake)

# Frames of a scene file through the C++ API, as .npy files: what the MATLAB toolbox's tests
# compare the MEX file's frames with (matlab/tests/test_render_scene_file.m).
add_executable(volren_render_frames tools/render_frames.cpp)
target_compile_options(volren_render_frames PRIVATE ${VOLREN_WARNINGS})
target_link_libraries(volren_render_frames PRIVATE volren::volren)

file(GLOB VOLREN_GPU_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/gpu/test_*.cu)
if(VOLREN_GPU_TEST_SOURCES)
  file(GLOB VOLREN_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
  add_executable(volren_gpu_tests ${VOLREN_GPU_TEST_SOURCES} ${VOLREN_TEST_SUPPORT})
  target_include_directories(volren_gpu_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(volren_gpu_tests PRIVATE volren::volren volren_internal GTest::gtest_main)
  target_compile_definitions(volren_gpu_tests PRIVATE VOLREN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(VOLREN_CUDA)
    target_link_libraries(volren_gpu_tests PRIVATE CUDA::cudart_static)
  endif()
  gtest_discover_tests(volren_gpu_tests PROPERTIES LABELS gpu DISCOVERY_TIMEOUT 60)
endif()

# The installed library as another project uses it: find_package(volren) and pkg-config
# (scripts/test-consumer install). The add_subdirectory check compiles the library again, so
# scripts/test runs it after ctest instead.
if(VOLREN_INSTALL)
  add_test(NAME consumer_install
           COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-consumer install ${PROJECT_BINARY_DIR})
  set_tests_properties(consumer_install PROPERTIES LABELS consumer TIMEOUT 600)
endif()
