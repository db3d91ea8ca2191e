dingdent_module(NAME segmentation SOURCES src/blob_segmentation.cpp src/segment_set.cpp DEPENDS dingdent::analysis dingdent::geometry dingdent::common)
