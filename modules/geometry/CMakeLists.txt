dingdent_module(NAME geometry SOURCES src/mesh_topology.cpp src/pcl_conversion.cpp DEPENDS dingdent::common PCL)
