# Imported targets for the volume format libraries that have no usable CMake package:
#   volren::hdf5   libhdf5 (serial)    FindHDF5 needs the C language enabled, which a C++-only
#                                      consumer has not
#   volren::teem   libteem (NRRD)      teem's CMake package points at its own build tree
#   volren::nifti  libnifti2 + libznz  Debian's NIfTI CMake package names files it does not ship
# Both the build (src/CMakeLists.txt) and the installed volrenConfig.cmake include this file, so
# a program linking the static library finds these the way the library's build found them.
# A target is created only when its header and libraries are found; callers check TARGET.
# volren::nifti needs ZLIB::ZLIB (find_package(ZLIB) first).

if(NOT TARGET volren::hdf5)
  find_path(VOLREN_HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial)
  find_library(VOLREN_HDF5_LIBRARY NAMES hdf5_serial hdf5 PATH_SUFFIXES hdf5/serial)
  if(VOLREN_HDF5_INCLUDE_DIR AND VOLREN_HDF5_LIBRARY)
    add_library(volren::hdf5 UNKNOWN IMPORTED)
    set_target_properties(volren::hdf5 PROPERTIES
      IMPORTED_LOCATION "${VOLREN_HDF5_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${VOLREN_HDF5_INCLUDE_DIR}")
  endif()
endif()

if(NOT TARGET volren::teem)
  find_path(VOLREN_TEEM_INCLUDE_DIR teem/nrrd.h)
  find_library(VOLREN_TEEM_LIBRARY teem)
  if(VOLREN_TEEM_INCLUDE_DIR AND VOLREN_TEEM_LIBRARY)
    add_library(volren::teem UNKNOWN IMPORTED)
    set_target_properties(volren::teem PROPERTIES
      IMPORTED_LOCATION "${VOLREN_TEEM_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${VOLREN_TEEM_INCLUDE_DIR}")
  endif()
endif()

if(NOT TARGET volren::nifti AND TARGET ZLIB::ZLIB)
  find_path(VOLREN_NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti)
  find_library(VOLREN_NIFTI_LIBRARY nifti2)
  find_library(VOLREN_ZNZ_LIBRARY znz)
  if(VOLREN_NIFTI_INCLUDE_DIR AND VOLREN_NIFTI_LIBRARY AND VOLREN_ZNZ_LIBRARY)
    add_library(volren::nifti UNKNOWN IMPORTED)
    set_target_properties(volren::nifti PROPERTIES
      IMPORTED_LOCATION "${VOLREN_NIFTI_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${VOLREN_NIFTI_INCLUDE_DIR}"
      INTERFACE_LINK_LIBRARIES "${VOLREN_ZNZ_LIBRARY};ZLIB::ZLIB")
  endif()
endif()
