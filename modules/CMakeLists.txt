# Every folder here with a CMakeLists.txt is a module. Order matters only for
# dependencies; the foundational ones come first.
set(_ordered common geometry io filters report)
# Modules to leave out of this build (a ;-list): handy while someone else's is half-written.
set(DINGDENT_SKIP_MODULES "" CACHE STRING "modules to leave out")
foreach(m ${_ordered})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
file(GLOB _children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _children)
foreach(m ${_children})
  if(NOT m IN_LIST _ordered AND NOT m IN_LIST DINGDENT_SKIP_MODULES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
