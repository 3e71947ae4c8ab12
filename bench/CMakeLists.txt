# Benchmarks: volren_cpu_bench times the CPU backend (results in bench/RESULTS.md);
# volren_scene_bench times scene-file parsing against the number of objects
# (docs/reliability.md); the CUDA benchmark lives in bench/gpu/.
add_executable(volren_cpu_bench cpu_bench.cpp)
# The bench counts ray-box samples with the same ray and box code the renderer uses.
target_include_directories(volren_cpu_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(volren_cpu_bench PRIVATE ${VOLREN_WARNINGS})
target_compile_definitions(volren_cpu_bench PRIVATE VOLREN_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(volren_cpu_bench PRIVATE volren::volren)

add_executable(volren_scene_bench scene_bench.cpp)
target_compile_options(volren_scene_bench PRIVATE ${VOLREN_WARNINGS})
target_link_libraries(volren_scene_bench PRIVATE volren::volren)

if(VOLREN_BUILD_TESTS)
  # Keeps the benchmark from rotting: small scenes, and it fails on an empty or non-finite image.
  add_test(NAME cpu_bench_quick COMMAND volren_cpu_bench --quick --frames 1)
  set_tests_properties(cpu_bench_quick PROPERTIES LABELS "cpu;bench" TIMEOUT 120)
  add_test(NAME scene_bench_quick COMMAND volren_scene_bench --quick)
  set_tests_properties(scene_bench_quick PROPERTIES LABELS "cpu;bench" TIMEOUT 120)
endif()

if(VOLREN_CUDA AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gpu/CMakeLists.txt)
  add_subdirectory(gpu)
endif()
