# Octree analysis benchmark (versus building a PCL octree over the same centroids) and the
# automatic-threshold evaluation on synthetic panels. Not tests: run them by hand.
add_executable(bench_octree_analysis bench_octree_analysis.cpp)
target_link_libraries(bench_octree_analysis PRIVATE dingdent::analysis dingdent_pcl dingdent_warnings)

add_executable(auto_threshold_eval auto_threshold_eval.cpp)
target_include_directories(auto_threshold_eval PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/support)
target_link_libraries(auto_threshold_eval PRIVATE dingdent::analysis dingdent_warnings)

add_executable(chapter_experiments chapter_experiments.cpp)
target_include_directories(chapter_experiments PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/support)
target_link_libraries(chapter_experiments PRIVATE dingdent::analysis dingdent::io nlohmann_json::nlohmann_json dingdent_warnings)
