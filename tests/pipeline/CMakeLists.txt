dingdent_test(NAME pipeline SOURCES chain_test.cpp runner_test.cpp registry_test.cpp adjacency_cache_test.cpp
              LIBS dingdent::pipeline dingdent::filters dingdent_pcl)
