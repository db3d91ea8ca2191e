dingdent_test(NAME segmentation SOURCES blob_segmentation_test.cpp LIBS dingdent::segmentation)
