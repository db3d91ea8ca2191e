#pragma once
// Reading a JSON file with every failure as an InputError naming it (private helper).
#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <string>

namespace dingdent::evaluation::detail {

nlohmann::json readJsonFile(const std::string& path, const char* what);
Eigen::Vector3d readVector3(const nlohmann::json& value, const std::string& where);
double readNumber(const nlohmann::json& object, const char* key, const std::string& where);

}  // namespace dingdent::evaluation::detail
