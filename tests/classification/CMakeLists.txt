dingdent_test(NAME classification SOURCES classifier_test.cpp regions_test.cpp LIBS dingdent::classification)
