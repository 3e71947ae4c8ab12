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
  model/echo.cpp
  model/error.cpp
  model/illumination.cpp
  model/image_ops.cpp
  model/limits.cpp
  model/mask.cpp
  model/math.cpp
  model/phantom.cpp
  model/volume.cpp
  model/volume_ops.cpp
  render/occupancy_grid.cpp
  render/prepare.cpp
  render/renderer.cpp
  cpu/cpu_backend.cpp
  cpu/thread_pool.cpp
  io/atomic_file.cpp
  io/npy.cpp
  io/png.cpp
  io/raw.cpp
  io/scene.cpp
  io/scene_file.cpp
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
target_include_directories(volren
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(volren PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${VOLREN_WARNINGS}>)
target_link_libraries(volren PUBLIC Threads::Threads PRIVATE nlohmann_json::nlohmann_json PNG::PNG)

# Volume file formats (docs/formats.md). Each is built when its Debian -dev package is found;
# scripts/install-deps installs all four. Without one, its readers and writers throw
# Error(unsupported) and its tests skip. PUBLIC so the tests can write files through the
# formats' own C APIs. -DVOLREN_REQUIRE_FORMATS=ON makes a missing library a configure error.
option(VOLREN_REQUIRE_FORMATS "Fail configuration when a volume format library is missing" OFF)
set(_volren_formats_missing "")
# FindHDF5 needs the C language enabled and Debian's NIfTI CMake package names files it does not
# ship, so these two are found by header and library as well.
find_path(VOLREN_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial)
find_library(VOLREN_HDF5_LIBRARY NAMES hdf5_serial hdf5 PATH_SUFFIXES hdf5/serial)
if(VOLREN_HDF5_INCLUDE_DIR AND VOLREN_HDF5_LIBRARY)
  target_include_directories(volren SYSTEM PUBLIC ${VOLREN_HDF5_INCLUDE_DIR})
  target_link_libraries(volren PUBLIC ${VOLREN_HDF5_LIBRARY})
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_HDF5=1)
else()
  list(APPEND _volren_formats_missing "HDF5 (libhdf5-dev)")
endif()
find_package(TIFF QUIET)
if(TIFF_FOUND)
  target_link_libraries(volren PUBLIC TIFF::TIFF)
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_TIFF=1)
else()
  list(APPEND _volren_formats_missing "TIFF (libtiff-dev)")
endif()
# teem's own CMake package points at its build tree, so find the header and library directly.
find_path(VOLREN_TEEM_INCLUDE_DIR teem/nrrd.h)
find_library(VOLREN_TEEM_LIBRARY teem)
if(VOLREN_TEEM_INCLUDE_DIR AND VOLREN_TEEM_LIBRARY)
  target_include_directories(volren SYSTEM PUBLIC ${VOLREN_TEEM_INCLUDE_DIR})
  target_link_libraries(volren PUBLIC ${VOLREN_TEEM_LIBRARY})
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_NRRD=1)
  # bzip2-encoded NRRD data has no useful bound on its expansion; with libbz2 the reader counts
  # the decompressed bytes before teem allocates them (docs/reliability.md).
  find_package(BZip2 QUIET)
  if(BZIP2_FOUND)
    target_link_libraries(volren PRIVATE BZip2::BZip2)
    target_compile_definitions(volren PRIVATE VOLREN_HAVE_BZIP2=1)
  endif()
else()
  list(APPEND _volren_formats_missing "NRRD (libteem-dev)")
endif()
find_path(VOLREN_NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
find_library(VOLREN_NIFTI_LIBRARY nifti2)
find_library(VOLREN_ZNZ_LIBRARY znz)
find_package(ZLIB QUIET)
if(VOLREN_NIFTI_INCLUDE_DIR AND VOLREN_NIFTI_LIBRARY AND VOLREN_ZNZ_LIBRARY AND ZLIB_FOUND)
  target_include_directories(volren SYSTEM PUBLIC ${VOLREN_NIFTI_INCLUDE_DIR})
  target_link_libraries(volren PUBLIC ${VOLREN_NIFTI_LIBRARY} ${VOLREN_ZNZ_LIBRARY} ZLIB::ZLIB)
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_NIFTI=1)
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
  # PUBLIC so the tests can decode movies through libavformat themselves.
  target_link_libraries(volren PUBLIC PkgConfig::VOLREN_LIBAV)
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_LIBAV=1)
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
  target_sources(volren PRIVATE cuda/cuda_backend.cu cuda/device_cache.cu cuda/occupancy.cu)
  target_compile_definitions(volren PUBLIC VOLREN_HAVE_CUDA=1)
  target_compile_options(volren PRIVATE
    $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall,-Wextra -lineinfo>)
  set_target_properties(volren PROPERTIES CUDA_SEPARABLE_COMPILATION OFF)
  target_link_libraries(volren PUBLIC CUDA::cudart_static)
endif()
