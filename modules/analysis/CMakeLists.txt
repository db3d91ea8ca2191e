dingdent_module(NAME analysis SOURCES src/octree_analysis.cpp src/threshold_selection.cpp src/radix_sort.cpp DEPENDS dingdent::geometry dingdent::common)
