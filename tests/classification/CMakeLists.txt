dingdent_test(NAME classification SOURCES test_classifier.cpp test_regions.cpp LIBS dingdent::classification)
