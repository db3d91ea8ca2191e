dingdent_test(NAME io SOURCES
  test_io_helpers.cpp
  test_read_formats.cpp
  test_read_validation.cpp
  test_broken_files.cpp
  test_writers.cpp
  test_shared_data.cpp
  LIBS dingdent::io)
