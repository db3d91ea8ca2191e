dingdent_test(NAME analysis SOURCES test_octree_analysis.cpp test_threshold_selection.cpp test_auto_threshold.cpp
              LIBS dingdent::analysis)
