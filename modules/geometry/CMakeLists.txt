dingdent_module(NAME geometry SOURCES src/mesh_topology.cpp src/mesh_pieces.cpp src/mesh_stray_vertices.cpp src/pcl_conversion.cpp src/vertex_adjacency.cpp DEPENDS dingdent::common PCL)
