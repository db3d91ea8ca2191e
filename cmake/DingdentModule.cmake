# dingdent_module(NAME <name> SOURCES ... DEPENDS ... [PCL])
# One static library per module: modules/<name>/include is its public interface,
# modules/<name>/src holds the implementation.
function(dingdent_module)
  cmake_parse_arguments(M "PCL" "NAME" "SOURCES;DEPENDS" ${ARGN})
  add_library(dingdent_${M_NAME} STATIC ${M_SOURCES})
  add_library(dingdent::${M_NAME} ALIAS dingdent_${M_NAME})
  target_include_directories(dingdent_${M_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(dingdent_${M_NAME} PUBLIC ${M_DEPENDS} PRIVATE dingdent_warnings)
  if(M_PCL)
    target_link_libraries(dingdent_${M_NAME} PUBLIC dingdent_pcl)
  endif()
  if(OpenMP_CXX_FOUND)
    target_link_libraries(dingdent_${M_NAME} PUBLIC OpenMP::OpenMP_CXX)
  endif()
endfunction()
