# volren_cuda_bench: the CUDA backend on the SPEC §13 case study (bench/RESULTS.md).
# Compiled by the host compiler; it uses the CUDA runtime only for device
# properties and the raw-upload comparison, and the backend's internal timing hook.
add_executable(volren_cuda_bench cuda_bench.cpp)
target_include_directories(volren_cuda_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_options(volren_cuda_bench PRIVATE ${VOLREN_WARNINGS})
# volren_internal: VOLREN_HAVE_CUDA, under which render/backend.hpp declares the CUDA backend.
target_link_libraries(volren_cuda_bench PRIVATE volren::volren volren_internal CUDA::cudart_static)

if(VOLREN_BUILD_TESTS)
  # Smoke test on a GPU machine; exit code 77 (skipped) without a device.
  add_test(NAME cuda_bench_quick COMMAND volren_cuda_bench --quick)
  set_tests_properties(cuda_bench_quick PROPERTIES LABELS "gpu;bench" TIMEOUT 300
                                                   SKIP_RETURN_CODE 77)
endif()
