dingdent_module(NAME io SOURCES
  src/blob_fields.cpp
  src/cloud_writer.cpp
  src/file_checks.cpp
  src/stated_units.cpp
  src/mesh_writer.cpp
  src/pcd_header.cpp
  src/pcd_reader.cpp
  src/ply_header.cpp
  src/ply_mesh_writer.cpp
  src/ply_reader.cpp
  src/polygon_faces.cpp
  src/polygon_file_reader.cpp
  src/quiet_libraries.cpp
  src/scan_reader.cpp
  src/scan_validation.cpp
  src/text_tokens.cpp
  src/write_support.cpp
  src/xyz_reader.cpp
  src/yaml_source.cpp
  DEPENDS dingdent::geometry dingdent::common yaml-cpp PCL)
