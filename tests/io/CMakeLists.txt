dingdent_test(NAME io SOURCES
  test_io_helpers.cpp
  test_read_formats.cpp
  test_read_validation.cpp
  test_broken_files.cpp
  test_writers.cpp
  test_shared_data.cpp
  test_ply_point_records.cpp
  LIBS dingdent::io)
# Its own executable: it replaces the global operator new/delete (see the file).
dingdent_test(NAME io_pcl_allocator SOURCES test_pcl_allocator.cpp LIBS dingdent::io dingdent_pcl)
add_dependencies(test_io test_io_pcl_allocator)  # built with test_io (DINGDENT_TEST_DIRS=io)
