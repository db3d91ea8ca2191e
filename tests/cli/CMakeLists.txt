dingdent_test(NAME cli SOURCES run_command_test.cpp bad_input_test.cpp default_chain_detection_test.cpp ferrari_scans_test.cpp LIBS dingdent::io nlohmann_json::nlohmann_json dingdent_pcl)
add_dependencies(test_cli dingdent_app)
