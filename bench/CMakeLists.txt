# Benchmarks: every bench/<name>/ folder with a CMakeLists.txt is added. Each one builds its
# programs and keeps a script that runs them side by side with a peer and prints ratios.
file(GLOB _bench_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _bench_children)
foreach(b ${_bench_children})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${b} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${b}/CMakeLists.txt)
    add_subdirectory(${b})
  endif()
endforeach()
