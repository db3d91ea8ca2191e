dingdent_module(NAME analysis SOURCES src/octree_analysis.cpp src/octree_result.cpp src/threshold_selection.cpp src/radix_sort.cpp DEPENDS dingdent::geometry dingdent::common)
# oneTBB for the parallel loops when available (OpenMP otherwise; see src/parallel.h).
if(TARGET TBB::tbb)
  target_link_libraries(dingdent_analysis PRIVATE TBB::tbb)
  target_compile_definitions(dingdent_analysis PRIVATE DINGDENT_HAVE_TBB)
endif()
