# libFuzzer targets (docs/reliability.md). scripts/fuzz configures a clang build with
# -DVOLREN_FUZZ=ON and CMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined ..." so
# the whole library is instrumented; each target adds libFuzzer's main at link time.
#
# Adding a target is one line: volren_fuzz_target(NAME SOURCE) for a target with its own
# source, or volren_fuzz_reader(NAME FUNCTION EXTENSION) for a reader of the form
# LoadedVolume FUNCTION(const std::filesystem::path&) (formats.hpp); its seed files go in
# fuzz/corpus/NAME/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VOLREN_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
string(TOUPPER "${CMAKE_BUILD_TYPE}" _volren_build_type)
if(NOT "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_volren_build_type}}" MATCHES "fuzzer-no-link")
  message(WARNING "VOLREN_FUZZ: CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link; the library "
                  "is not instrumented and fuzzing sees only the targets' own code (use scripts/fuzz)")
endif()

set(VOLREN_FUZZ_TARGETS "" CACHE INTERNAL "")
function(volren_fuzz_target name source)
  add_executable(fuzz_${name} ${source})
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer ${VOLREN_WARNINGS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE volren::volren volren_internal)
  target_compile_definitions(fuzz_${name} PRIVATE ${ARGN})
  set(VOLREN_FUZZ_TARGETS ${VOLREN_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()
function(volren_fuzz_reader name function extension)
  volren_fuzz_target(${name} fuzz_reader.cpp VOLREN_FUZZ_READER=${function}
                     VOLREN_FUZZ_EXTENSION="${extension}")
endfunction()
# Readers whose library this build lacks only throw Error(unsupported): not worth fuzzing.
get_target_property(_volren_defs volren_internal INTERFACE_COMPILE_DEFINITIONS)
function(volren_have out define)
  if(_volren_defs MATCHES "${define}")
    set(${out} ON PARENT_SCOPE)
  else()
    set(${out} OFF PARENT_SCOPE)
  endif()
endfunction()

volren_fuzz_target(scene fuzz_scene.cpp)
volren_fuzz_target(scene_structure fuzz_scene_structure.cpp)
volren_fuzz_target(raw fuzz_raw.cpp)
volren_fuzz_target(npy fuzz_npy.cpp)
volren_have(_hdf5 VOLREN_HAVE_HDF5)
volren_have(_tiff VOLREN_HAVE_TIFF)
volren_have(_nrrd VOLREN_HAVE_NRRD)
volren_have(_nifti VOLREN_HAVE_NIFTI)
if(_hdf5)
  volren_fuzz_target(hdf5 fuzz_hdf5.cpp)
endif()
if(_tiff)
  volren_fuzz_reader(tiff read_tiff_stack .tif)
endif()
if(_nrrd)
  volren_fuzz_reader(nrrd read_nrrd .nrrd)
endif()
if(_nifti)
  volren_fuzz_reader(nifti read_nifti .nii)
endif()

# Regenerates the format seed corpora: build-fuzz/fuzz/make_seeds fuzz/corpus
add_executable(make_seeds make_seeds.cpp)
target_link_libraries(make_seeds PRIVATE volren::volren volren_internal)

# The list scripts/fuzz runs (one target per line).
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/fuzz_targets.txt CONTENT "$<JOIN:${VOLREN_FUZZ_TARGETS},\n>\n")
