dingdent_module(NAME common SOURCES src/log.cpp DEPENDS Eigen3::Eigen)
