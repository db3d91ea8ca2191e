dingdent_module(NAME report SOURCES src/report_json.cpp DEPENDS dingdent::common nlohmann_json::nlohmann_json)
