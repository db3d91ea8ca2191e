# modules/geometry: mesh topology counts and vertex adjacency.
dingdent_test(NAME geometry SOURCES test_mesh_topology.cpp test_mesh_pieces.cpp test_mesh_stray_vertices.cpp test_vertex_adjacency.cpp LIBS dingdent::geometry)
