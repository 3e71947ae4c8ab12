# What `cmake --install` puts where (docs/cpp.md), for the top-level project or a sub-project
# with VOLREN_INSTALL=ON:
#   lib/libvolren.a                           the library (volren::volren)
#   include/volren/*.hpp                      the public headers
#   lib/cmake/volren/                         volrenConfig.cmake, volrenConfigVersion.cmake,
#                                             volrenTargets*.cmake, volrenDependencies.cmake
#   lib/pkgconfig/volren.pc                   for pkg-config --static
#   bin/volren                                the CLI, when built
#   share/volren/matlab/                      the MATLAB/Octave toolbox with its MEX file, when built
# (lib, include, bin and share as GNUInstallDirs names them.)
include(CMakePackageConfigHelpers)

set(VOLREN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/volren CACHE STRING
    "Where the CMake package files are installed, relative to the prefix")

install(TARGETS volren EXPORT volrenTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/volren DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(EXPORT volrenTargets NAMESPACE volren:: DESTINATION ${VOLREN_INSTALL_CMAKEDIR})

# The package finds again what the static library links (VOLREN_LINKED, src/CMakeLists.txt).
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/volrenConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/volrenConfig.cmake
                              INSTALL_DESTINATION ${VOLREN_INSTALL_CMAKEDIR})
# While the major version is 0 a minor version may change the API: find_package(volren 0.1)
# accepts 0.1.z with z >= the patch asked for, nothing else.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/volrenConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/volrenConfig.cmake
              ${PROJECT_BINARY_DIR}/volrenConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/volrenDependencies.cmake
        DESTINATION ${VOLREN_INSTALL_CMAKEDIR})

# pkg-config: Libs names the library, Libs.private what it links (so `pkg-config --static`
# gives a complete link line), Requires.private the linked libraries that have .pc files.
# libav is named in Libs.private rather than Requires.private: its .pc files list, for --static,
# every codec library FFmpeg was built with, most of which Debian installs without -dev files;
# volren needs only the four shared libraries themselves.

# _volren_pc_library(FILE): -L<dir> (once per directory) and -l<name> for a library file.
set(_pc_dirs "")
set(_pc_libs "")
macro(_volren_pc_library file)
  get_filename_component(_pc_dir "${file}" DIRECTORY)
  get_filename_component(_pc_name "${file}" NAME_WE)
  string(REGEX REPLACE "^lib" "" _pc_name "${_pc_name}")
  list(APPEND _pc_dirs "${_pc_dir}")
  list(APPEND _pc_libs "-l${_pc_name}")
endmacro()
set(_pc_requires "libpng")
if("hdf5" IN_LIST VOLREN_LINKED)
  _volren_pc_library("${VOLREN_HDF5_LIBRARY}")
endif()
if("tiff" IN_LIST VOLREN_LINKED)
  list(APPEND _pc_requires "libtiff-4")
endif()
if("teem" IN_LIST VOLREN_LINKED)
  _volren_pc_library("${VOLREN_TEEM_LIBRARY}")
endif()
if("bzip2" IN_LIST VOLREN_LINKED)
  if(BZIP2_LIBRARY_RELEASE)
    _volren_pc_library("${BZIP2_LIBRARY_RELEASE}")
  else()
    _volren_pc_library("${BZIP2_LIBRARY}")
  endif()
endif()
if("nifti" IN_LIST VOLREN_LINKED)
  _volren_pc_library("${VOLREN_NIFTI_LIBRARY}")
  _volren_pc_library("${VOLREN_ZNZ_LIBRARY}")
  list(APPEND _pc_requires "zlib")
endif()
if("libav" IN_LIST VOLREN_LINKED)
  list(APPEND _pc_dirs ${VOLREN_LIBAV_LIBRARY_DIRS})
  list(TRANSFORM VOLREN_LIBAV_LIBRARIES PREPEND "-l" OUTPUT_VARIABLE _pc_av)
  list(APPEND _pc_libs ${_pc_av})
endif()
if("cuda" IN_LIST VOLREN_LINKED)
  # What CUDA::cudart_static links (FindCUDAToolkit): the runtime, librt and libdl.
  _volren_pc_library("${CUDA_cudart_static_LIBRARY}")
  list(APPEND _pc_libs -lrt -ldl)
endif()
list(APPEND _pc_libs -pthread)
list(REMOVE_DUPLICATES _pc_dirs)
list(TRANSFORM _pc_dirs PREPEND "-L")
string(REPLACE ";" " " VOLREN_PC_LIBS_PRIVATE "${_pc_dirs};${_pc_libs}")
string(REPLACE ";" " " VOLREN_PC_REQUIRES_PRIVATE "${_pc_requires}")
# The prefix relative to the .pc file, so that an install moved or made with --prefix still works.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(VOLREN_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH _pc_up "/p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/p")
  string(REGEX REPLACE "/$" "" _pc_up "${_pc_up}")
  set(VOLREN_PC_PREFIX "\${pcfiledir}/${_pc_up}")
endif()
foreach(_pc_dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${_pc_dir}}")
    set(VOLREN_PC_${_pc_dir} "${CMAKE_INSTALL_${_pc_dir}}")
  else()
    set(VOLREN_PC_${_pc_dir} "\${prefix}/${CMAKE_INSTALL_${_pc_dir}}")
  endif()
endforeach()
configure_file(${CMAKE_CURRENT_LIST_DIR}/volren.pc.in ${PROJECT_BINARY_DIR}/volren.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/volren.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(TARGET volren_cli)
  install(TARGETS volren_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The toolbox: its classes and functions, the compatibility functions and the MEX file, in one
# folder to add to the MATLAB/Octave path (docs/matlab.md). Its tests, examples, MEX sources and
# volren_build.m (which builds the MEX from a source tree) stay in the repository.
if(TARGET volren_octave)
  set(_volren_matlab_dir ${CMAKE_INSTALL_DATADIR}/volren/matlab)
  get_directory_property(_volren_mex DIRECTORY ${PROJECT_SOURCE_DIR}/matlab
                         DEFINITION VOLREN_MEX_OUTPUT)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/matlab/ DESTINATION ${_volren_matlab_dir}
          FILES_MATCHING PATTERN "*.m" PATTERN "PKG_ADD" PATTERN "PKG_DEL"
          PATTERN "volren_build.m" EXCLUDE PATTERN "tests" EXCLUDE PATTERN "examples" EXCLUDE
          PATTERN "src" EXCLUDE PATTERN "cmake" EXCLUDE)
  install(FILES ${_volren_mex} DESTINATION ${_volren_matlab_dir})
endif()
