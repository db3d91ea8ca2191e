dingdent_test(NAME classification SOURCES test_classifier.cpp test_regions.cpp test_certainty.cpp LIBS dingdent::classification)
