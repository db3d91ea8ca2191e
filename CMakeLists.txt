cmake_minimum_required(VERSION 3.20)
# C is enabled because Debian 12's VTK (pulled in by PCL) declares an MPI target that needs it.
project(dingdent VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Never -march=native: Debian's PCL is built for the generic target and Eigen's alignment
# must agree between our objects and the library's.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(DINGDENT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DINGDENT_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(DINGDENT_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; see scripts/fuzz)" OFF)

find_package(PCL 1.12 REQUIRED COMPONENTS common io filters features kdtree search octree surface visualization)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
find_package(Threads REQUIRED)
find_package(OpenMP)
find_package(TBB QUIET)

# PCL's exported definitions and include dirs, applied per target through this interface.
add_library(dingdent_pcl INTERFACE)
target_include_directories(dingdent_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(dingdent_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(dingdent_pcl INTERFACE ${PCL_DEFINITIONS})
# Debian's PCL adds -march flags through PCL_DEFINITIONS on some builds; strip nothing, but warn.
if(PCL_DEFINITIONS MATCHES "march")
  message(STATUS "PCL_DEFINITIONS carry -march: ${PCL_DEFINITIONS}")
endif()

add_library(dingdent_warnings INTERFACE)
target_compile_options(dingdent_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

include(cmake/DingdentModule.cmake)

add_subdirectory(modules)
add_subdirectory(pipelines)

if(DINGDENT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DINGDENT_FUZZ AND NOT DINGDENT_BUILD_TESTS)
  add_subdirectory(tests/fuzz)  # with the tests on, tests/CMakeLists.txt adds it
endif()
if(DINGDENT_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
