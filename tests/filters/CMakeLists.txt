dingdent_test(NAME filters SOURCES filters_test.cpp normals_test.cpp pcl_equivalence_test.cpp LIBS dingdent::filters dingdent_pcl)
