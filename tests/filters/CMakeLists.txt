dingdent_test(NAME filters SOURCES filters_test.cpp normals_test.cpp pcl_equivalence_test.cpp neighbour_grid_test.cpp
              LIBS dingdent::filters dingdent_pcl)
# neighbour_grid_test.cpp tests the module's internal grid (modules/filters/src/neighbour_grid.h).
target_include_directories(test_filters PRIVATE ${PROJECT_SOURCE_DIR}/modules/filters/src)
if(TARGET TBB::tbb)
  target_link_libraries(test_filters PRIVATE TBB::tbb)
  target_compile_definitions(test_filters PRIVATE DINGDENT_HAVE_TBB)
endif()
