# The volren library: core math, CPU backend, optional CUDA backend, file I/O.
add_library(volren STATIC
  core/camera.cpp
  core/error.cpp
  core/illumination.cpp
  core/image_ops.cpp
  core/mask.cpp
  core/math.cpp
  core/occupancy.cpp
  core/phantom.cpp
  core/volume.cpp
  cpu/cpu_backend.cpp
  cpu/thread_pool.cpp
  renderer.cpp
  prepare.cpp
  io/atomic_file.cpp
  io/npy.cpp
  io/png.cpp
  io/raw.cpp
  io/scene.cpp
)
add_library(volren::volren ALIAS volren)
target_include_directories(volren
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(volren PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${VOLREN_WARNINGS}>)
target_link_libraries(volren PUBLIC Threads::Threads PRIVATE nlohmann_json::nlohmann_json PNG::PNG)

if(VOLREN_CUDA)
  # CMake < 3.26 does not know nvcc's C++20 flag ("CUDA20 ... not supported");
  # nvcc >= 12 accepts -std=c++20. Directory-scoped: applies to targets here.
  if(NOT DEFINED CMAKE_CUDA20_STANDARD_COMPILE_OPTION OR CMAKE_CUDA20_STANDARD_COMPILE_OPTION STREQUAL "")
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  target_sources(volren PRIVATE cuda/cuda_backend.cu cuda/device_cache.cu cuda/occupancy.cu)
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_CUDA=1)
  target_compile_options(volren PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra -lineinfo>)
  set_target_properties(volren PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  target_link_libraries(volren PUBLIC CUDA::cudart_static)
endif()
