dingdent_test(NAME segmentation SOURCES test_blob_segmentation.cpp LIBS dingdent::segmentation)
