dingdent_module(NAME common SOURCES src/log.cpp)
