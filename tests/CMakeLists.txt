find_package(GTest REQUIRED)
include(GoogleTest)

# The real data next to the project (../shared/data), when a checkout has it. Tests that use
# it skip with a message when the folder is absent.
get_filename_component(DINGDENT_SHARED_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)

add_library(dingdent_test_support STATIC support/test_support.cpp)
target_include_directories(dingdent_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(dingdent_test_support PUBLIC GTest::gtest dingdent::geometry)
target_compile_definitions(dingdent_test_support PUBLIC
  DINGDENT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DINGDENT_SHARED_DATA="${DINGDENT_SHARED_DATA}"
  DINGDENT_BINARY="$<TARGET_FILE_DIR:dingdent_app>/dingdent")

# For tests that render (tests/viz, the experiment's plots): a display and PNG pixels.
if(TARGET dingdent::viz)
  add_library(dingdent_test_display STATIC support/display_support.cpp)
  target_include_directories(dingdent_test_display PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(dingdent_test_display PUBLIC GTest::gtest PRIVATE dingdent::viz dingdent_pcl)
endif()

# dingdent_test(NAME <name> SOURCES ... LIBS ...): one gtest executable, its tests
# discovered when ctest runs (not at build time, which would slow the build).
function(dingdent_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS" ${ARGN})
  add_executable(test_${T_NAME} ${T_SOURCES})
  target_link_libraries(test_${T_NAME} PRIVATE ${T_LIBS} dingdent_test_support GTest::gtest_main dingdent_warnings)
  set_target_properties(test_${T_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  gtest_discover_tests(test_${T_NAME} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${CMAKE_BINARY_DIR}/tests PROPERTIES TIMEOUT 600)
endfunction()

# DINGDENT_TEST_DIRS (a ;-list) builds only those test folders: handy while working on one.
set(DINGDENT_TEST_DIRS "" CACHE STRING "test folders to build (empty: all)")
file(GLOB _children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _children)
if(DINGDENT_TEST_DIRS)
  set(_children ${DINGDENT_TEST_DIRS})
endif()
list(REMOVE_ITEM _children ${DINGDENT_SKIP_MODULES})
foreach(d ${_children})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
