dingdent_test(NAME common SOURCES test_printable.cpp test_progress_lines.cpp test_parallel.cpp test_format.cpp LIBS dingdent::common nlohmann_json::nlohmann_json)
# Stop signals reaching a process pool's workers (the pool is modules/experiment's).
dingdent_test(NAME common_stop_pool SOURCES test_stop_pool.cpp LIBS dingdent::common dingdent::experiment)
