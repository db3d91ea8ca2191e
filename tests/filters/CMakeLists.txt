dingdent_test(NAME filters SOURCES test_filters.cpp test_scan_noise.cpp test_normals.cpp test_pcl_equivalence.cpp test_neighbour_grid.cpp
              test_panel_selection.cpp test_panel_crown.cpp test_sensor_frame.cpp test_range_tails.cpp
              LIBS dingdent::filters dingdent::pipeline dingdent_pcl)
# test_neighbour_grid.cpp tests the module's internal grid (modules/filters/src/neighbour_grid.h).
target_include_directories(test_filters PRIVATE ${PROJECT_SOURCE_DIR}/modules/filters/src)
