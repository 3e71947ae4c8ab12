# A program using the volren C++ library (main.cpp), built either way a project can take it:
#
#   installed volren, through its CMake package (the default):
#     cmake -S examples/cpp_consumer -B build-consumer -DCMAKE_PREFIX_PATH=/opt/volren
#   volren's source tree as a sub-project (add_subdirectory; only the library is built):
#     cmake -S examples/cpp_consumer -B build-consumer -DVOLREN_SUBDIRECTORY=$PWD
#
# Either way the program links volren::volren and nothing else: the C++20 requirement, the
# include directory and every library volren links come with the target.
cmake_minimum_required(VERSION 3.25)
project(volren_consumer LANGUAGES CXX)

set(VOLREN_SUBDIRECTORY "" CACHE PATH
    "volren's source tree, added with add_subdirectory; empty: find_package(volren)")
set(VOLREN_CONSUMER_FIND_VERSION "0.1" CACHE STRING
    "The version find_package(volren) asks for")

if(VOLREN_SUBDIRECTORY)
  add_subdirectory(${VOLREN_SUBDIRECTORY} volren)
else()
  find_package(volren ${VOLREN_CONSUMER_FIND_VERSION} REQUIRED)
endif()

add_executable(volren_consumer main.cpp)
target_link_libraries(volren_consumer PRIVATE volren::volren)
