dingdent_module(NAME surface SOURCES src/ball_pivoting.cpp src/spatial_grid.cpp src/laplacian_smoothing.cpp
                src/greedy_projection.cpp src/smoothing_passband.cpp DEPENDS dingdent::geometry dingdent::common PCL)
# oneTBB for the parallel loops when available (OpenMP otherwise; see src/parallel.h).
if(TARGET TBB::tbb)
  target_link_libraries(dingdent_surface PRIVATE TBB::tbb)
  target_compile_definitions(dingdent_surface PRIVATE DINGDENT_HAVE_TBB)
endif()
