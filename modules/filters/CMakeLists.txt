dingdent_module(NAME filters
  SOURCES src/cloud_filters.cpp src/normal_estimation.cpp src/panel_crown.cpp src/point_spacing.cpp src/neighbour_grid.cpp
          src/panel_selection.cpp src/panel_gaps.cpp
  DEPENDS dingdent::geometry dingdent::common PCL)
# oneTBB for the parallel sort of the neighbour grid (std::sort otherwise); the parallel loops are
# dingdent/common/parallel.h's.
if(TARGET TBB::tbb)
  target_link_libraries(dingdent_filters PRIVATE TBB::tbb)
  target_compile_definitions(dingdent_filters PRIVATE DINGDENT_HAVE_TBB)
endif()
