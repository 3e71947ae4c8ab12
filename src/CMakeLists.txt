# The volren library, in layers that include only downward (docs/style.md):
#   core/    the host/device kernel: integrator, samplers, rays, kernel parameters (headers only)
#   model/   the host object model: volumes, camera, passes and masks, keyframes, SPEC §9 image
#            operations, tables, the phantom, limits, errors
#   render/  Renderer: validation, kernel parameters, occupancy grids, the backend interface;
#            cpu/ and cuda/ are its backends
#   io/      files: images, volumes, movies, scene files
#   frames/  above one frame: animated and stereo frames, sequences into sinks
add_library(volren STATIC
  model/animation.cpp
  model/camera.cpp
  model/clipping.cpp
  model/colormap_data.cpp
  model/echo.cpp
  model/error.cpp
  model/illumination.cpp
  model/interpolation.cpp
  model/image_ops.cpp
  model/limits.cpp
  model/mask.cpp
  model/render_mode.cpp
  model/shading.cpp
  model/math.cpp
  model/phantom.cpp
  model/transfer.cpp
  model/volume.cpp
  model/volume_ops.cpp
  render/cubic_cache.cpp
  render/occupancy_grid.cpp
  render/prepare.cpp
  render/renderer.cpp
  cpu/cpu_backend.cpp
  cpu/thread_pool.cpp
  io/atomic_file.cpp
  io/build_info.cpp
  io/npy.cpp
  io/png.cpp
  io/raw.cpp
  io/scene.cpp
  io/scene_camera.cpp
  io/scene_clipping.cpp
  io/scene_file.cpp
  io/scene_transfer.cpp
  io/scene_writer.cpp
  io/json_text.cpp
  io/json_fields.cpp
  io/hdf5.cpp
  io/tiff.cpp
  io/nrrd.cpp
  io/nifti.cpp
  io/volume_sources.cpp
  io/file_info.cpp
  frames/render_file.cpp
  frames/sequence.cpp
  frames/stereo.cpp
)
add_library(volren::volren ALIAS volren)
target_compile_features(volren PUBLIC cxx_std_20)
set_source_files_properties(io/build_info.cpp PROPERTIES
  COMPILE_DEFINITIONS VOLREN_VERSION="${PROJECT_VERSION}")
target_include_directories(volren
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# The warnings (and -Werror) are volren's own: PRIVATE, so a consumer's build never sees them.
target_compile_options(volren PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${VOLREN_WARNINGS}>)
# nlohmann_json is header-only and used only inside the library: nothing of it is exported.
target_link_libraries(volren PUBLIC Threads::Threads
                      PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> PNG::PNG)

# volren_internal: what the in-tree tests, tools and fuzz targets see beyond the public API --
# the libraries volren links (the tests write files through the formats' own C APIs and decode
# movies through libavformat) and the VOLREN_HAVE_* macros saying which this build has. The
# public headers need neither, so for volren itself they are PRIVATE: an installed static
# library carries them as link-only dependencies (cmake/volrenConfig.cmake.in finds them).
add_library(volren_internal INTERFACE)
target_link_libraries(volren_internal INTERFACE volren)
# VOLREN_LINKED: what the build links, by name, for the package files (cmake/install.cmake).
set(VOLREN_LINKED "")
# volren_link_feature(NAME MACRO TARGET...): volren links TARGET... privately and compiles with
# MACRO=1 (none when MACRO is ""); volren_internal passes both on.
macro(volren_link_feature name define)
  target_link_libraries(volren PRIVATE ${ARGN})
  target_link_libraries(volren_internal INTERFACE ${ARGN})
  if(NOT "${define}" STREQUAL "")
    target_compile_definitions(volren PRIVATE ${define}=1)
    target_compile_definitions(volren_internal INTERFACE ${define}=1)
  endif()
  list(APPEND VOLREN_LINKED ${name})
endmacro()

# Volume file formats (docs/formats.md). Each is built when its Debian -dev package is found;
# scripts/install-deps installs all four. Without one, its readers and writers throw
# Error(unsupported) and its tests skip. -DVOLREN_REQUIRE_FORMATS=ON makes a missing library a
# configure error. HDF5, teem and NIfTI are found by header and library
# (cmake/volrenDependencies.cmake says why).
option(VOLREN_REQUIRE_FORMATS "Fail configuration when a volume format library is missing" OFF)
set(_volren_formats_missing "")
find_package(ZLIB QUIET)
include(${PROJECT_SOURCE_DIR}/cmake/volrenDependencies.cmake)
if(TARGET volren::hdf5)
  volren_link_feature(hdf5 VOLREN_HAVE_HDF5 volren::hdf5)
else()
  list(APPEND _volren_formats_missing "HDF5 (libhdf5-dev)")
endif()
find_package(TIFF QUIET)
if(TIFF_FOUND)
  volren_link_feature(tiff VOLREN_HAVE_TIFF TIFF::TIFF)
else()
  list(APPEND _volren_formats_missing "TIFF (libtiff-dev)")
endif()
if(TARGET volren::teem)
  volren_link_feature(teem VOLREN_HAVE_NRRD volren::teem)
  # bzip2-encoded NRRD data has no useful bound on its expansion; with libbz2 the reader counts
  # the decompressed bytes before teem allocates them (docs/reliability.md).
  find_package(BZip2 QUIET)
  if(BZIP2_FOUND)
    volren_link_feature(bzip2 VOLREN_HAVE_BZIP2 BZip2::BZip2)
  endif()
else()
  list(APPEND _volren_formats_missing "NRRD (libteem-dev)")
endif()
if(TARGET volren::nifti)
  volren_link_feature(nifti VOLREN_HAVE_NIFTI volren::nifti)
else()
  list(APPEND _volren_formats_missing "NIfTI (libnifti2-dev)")
endif()
if(_volren_formats_missing)
  string(REPLACE ";" ", " _volren_missing_text "${_volren_formats_missing}")
  if(VOLREN_REQUIRE_FORMATS)
    message(FATAL_ERROR "volren: volume format libraries not found: ${_volren_missing_text}")
  endif()
  message(STATUS "volren: building without ${_volren_missing_text} (see docs/formats.md)")
else()
  message(STATUS "volren: volume formats HDF5, TIFF, NRRD, NIfTI enabled")
endif()

# Movies (docs/animation.md). MP4 output needs libav
# (libavcodec-dev, libavformat-dev, libavutil-dev, libswscale-dev; scripts/install-deps); without
# it MovieWriter throws Error(unsupported) for .mp4, PNG sequences still work and the MP4 tests
# skip. -DVOLREN_REQUIRE_MOVIES=ON makes a missing libav a configure error.
target_sources(volren PRIVATE io/movie.cpp io/scene_animation.cpp)
option(VOLREN_REQUIRE_MOVIES "Fail configuration when libav (MP4 output) is missing" OFF)
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(VOLREN_LIBAV QUIET IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
endif()
if(VOLREN_LIBAV_FOUND)
  volren_link_feature(libav VOLREN_HAVE_LIBAV PkgConfig::VOLREN_LIBAV)
  message(STATUS "volren: MP4 output enabled (libavcodec ${VOLREN_LIBAV_libavcodec_VERSION})")
elseif(VOLREN_REQUIRE_MOVIES)
  message(FATAL_ERROR "volren: libav (libavcodec libavformat libavutil libswscale) not found")
else()
  message(STATUS "volren: building without MP4 output (libav not found; see docs/animation.md)")
endif()

if(VOLREN_CUDA)
  # CMake < 3.26 does not know nvcc's C++20 flag ("CUDA20 ... not supported");
  # nvcc >= 12 accepts -std=c++20. Directory-scoped: applies to targets here.
  if(NOT DEFINED CMAKE_CUDA20_STANDARD_COMPILE_OPTION OR CMAKE_CUDA20_STANDARD_COMPILE_OPTION STREQUAL "")
    set(CMAKE_CUDA20_STANDARD_COMPILE_OPTION "-std=c++20")
    set(CMAKE_CUDA20_EXTENSION_COMPILE_OPTION "-std=c++20")
  endif()
  target_sources(volren PRIVATE cuda/cuda_backend.cu cuda/device_cache.cu cuda/occupancy.cu
                                cuda/transfer_tables.cu)
  target_compile_options(volren PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra -lineinfo>)
  set_target_properties(volren PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  # The CUDA runtime is a usage requirement: a program linking the static library links it too.
  volren_link_feature(cuda VOLREN_HAVE_CUDA CUDA::cudart_static)
endif()
set(VOLREN_LINKED ${VOLREN_LINKED} PARENT_SCOPE)
