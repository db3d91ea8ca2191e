# libFuzzer targets (clang only), built when DINGDENT_FUZZ is ON: see scripts/fuzz.
#   fuzz_pcd fuzz_ply fuzz_obj fuzz_stl fuzz_xyz: dingdent::io::readScan on a file of that format
#   fuzz_chain: dingdent::pipeline::loadChainText (+ overrides, validateChain)
# The whole build is compiled with -fsanitize=address,fuzzer-no-link by scripts/fuzz; only
# these targets link libFuzzer's main. Seeds: corpus/<format>/, found crashes: regressions/
# (read back by tests/robustness in the normal test run).
if(NOT DINGDENT_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "DINGDENT_FUZZ needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

foreach(format pcd ply obj stl xyz)
  add_executable(fuzz_${format} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_reader.cpp)
  target_compile_definitions(fuzz_${format} PRIVATE DINGDENT_FUZZ_EXT=".${format}")
  target_link_libraries(fuzz_${format} PRIVATE dingdent::io dingdent::common dingdent_pcl)
  target_link_options(fuzz_${format} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${format} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endforeach()

add_executable(fuzz_chain ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_chain.cpp)
target_link_libraries(fuzz_chain PRIVATE dingdent::pipeline dingdent::common)
target_link_options(fuzz_chain PRIVATE -fsanitize=fuzzer)
set_target_properties(fuzz_chain PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)

add_custom_target(dingdent_fuzz_all DEPENDS fuzz_pcd fuzz_ply fuzz_obj fuzz_stl fuzz_xyz fuzz_chain)
