dingdent_test(NAME cli SOURCES test_run_command.cpp test_outside_evidence.cpp test_bad_input.cpp test_default_chain_detection.cpp test_ferrari_scans.cpp test_stop_signals.cpp test_units.cpp test_progress.cpp test_dense_scan.cpp test_mesh_input.cpp test_threads_option.cpp LIBS dingdent::io nlohmann_json::nlohmann_json dingdent_pcl)
add_dependencies(test_cli dingdent_app)
