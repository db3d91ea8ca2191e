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

# pcl::PointCloud (and every PCL class with PCL_MAKE_ALIGNED_OPERATOR_NEW) must allocate the
# same way in our objects as in the system's PCL, or a cloud allocated on one side and freed
# on the other goes through the wrong operator delete (pcl::io::vtk2mesh on every OBJ/STL read
# does that; tests/io/test_pcl_allocator.cpp checks it). Debian 12's PCL 1.13 is compiled as
# C++14, where Eigen's macro defines a class operator new/delete on malloc/free; in C++17 Eigen
# leaves it empty and the global ones are used: two definitions of one class. Set project-wide
# (not only on PCL targets) so that all our objects see one definition. PCL 1.14 and later put
# this definition in PCL_DEFINITIONS themselves when they were built before C++17.
if(PCL_VERSION VERSION_LESS 1.14 OR "${PCL_DEFINITIONS}" MATCHES "EIGEN_HAS_CXX17_OVERALIGN=0")
  add_compile_definitions(EIGEN_HAS_CXX17_OVERALIGN=0)
endif()

add_library(dingdent_warnings INTERFACE)
target_compile_options(dingdent_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)

# Under AddressSanitizer Eigen no longer trusts malloc's 16-byte alignment (Eigen/src/Core/util/
# Memory.h: "! defined(__SANITIZE_ADDRESS__)") and switches to its handmade aligned allocator
# (malloc + an offset, the original pointer kept in front). The system's PCL is not instrumented
# and keeps plain malloc/free, so every Eigen-aligned block crossing the boundary (a cloud, its
# points vector) would be freed wrongly: ASan's bad-free or heap-buffer-overflow in
# handmade_aligned_free. ASan's malloc aligns to 16 bytes on x86-64 as glibc's does, so say so
# (scripts/sanitize and scripts/fuzz build this way).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  if(CMAKE_SIZEOF_VOID_P EQUAL 8)
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  # Shared objects stay loaded until exit, so that LeakSanitizer can see what they hold (the
  # file says why). Every target made after this line links it; only executables use it.
  add_library(dingdent_keep_libraries_loaded OBJECT tests/robustness/sanitizer/keep_libraries_loaded.c)
  link_libraries(dingdent_keep_libraries_loaded)
endif()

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
