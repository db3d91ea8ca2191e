# Robustness: fuzz regressions read back, the bad-input matrix and batch through the binary,
# the memory estimate. The fuzzers themselves are in tests/fuzz (scripts/fuzz), not here.
dingdent_test(NAME robustness
  SOURCES test_fuzz_regressions.cpp test_bad_input_matrix.cpp test_batch.cpp test_memory_estimate.cpp test_error_lines.cpp
  LIBS dingdent::io dingdent::pipeline nlohmann_json::nlohmann_json dingdent_pcl)
add_dependencies(test_robustness dingdent_app)
