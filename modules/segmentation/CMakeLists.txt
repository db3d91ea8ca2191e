dingdent_module(NAME segmentation SOURCES src/blob_segmentation.cpp DEPENDS dingdent::analysis dingdent::geometry dingdent::common)
