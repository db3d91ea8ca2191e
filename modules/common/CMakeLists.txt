dingdent_module(NAME common SOURCES src/log.cpp src/format.cpp src/printable.cpp DEPENDS Eigen3::Eigen)
