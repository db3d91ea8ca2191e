dingdent_test(NAME pipeline SOURCES test_chain.cpp test_runner.cpp test_registry.cpp test_adjacency_cache.cpp test_spacing_cache.cpp test_certainty_model_file.cpp
              LIBS dingdent::pipeline dingdent::filters dingdent_pcl)
