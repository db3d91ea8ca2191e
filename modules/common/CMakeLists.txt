dingdent_module(NAME common SOURCES src/log.cpp src/format.cpp src/printable.cpp src/temporary_output.cpp src/stop_signals.cpp src/progress.cpp DEPENDS Eigen3::Eigen nlohmann_json::nlohmann_json)
