#include "json_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "dingdent/common/error.h"

namespace dingdent::evaluation::detail {

nlohmann::json readJsonFile(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, std::string(what) + " file does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, std::string("is a folder, not a ") + what + " file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, std::string("cannot open the ") + what + " file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(path, std::string(what) + " file is empty");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path, std::string(what) + " file is not valid JSON (" + e.what() + ")");
  }
}

Eigen::Vector3d readVector3(const nlohmann::json& value, const std::string& where) {
  if (!value.is_array() || value.size() != 3) throw InputError(where, "expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k) {
    if (!value[k].is_number()) throw InputError(where, "expected an array of 3 numbers");
    v[k] = value[k].get<double>();
  }
  if (!v.allFinite()) throw InputError(where, "non-finite coordinate");
  return v;
}

double readNumber(const nlohmann::json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) throw InputError(where, std::string("missing \"") + key + "\"");
  const auto& v = object.at(key);
  if (!v.is_number()) throw InputError(where, std::string("\"") + key + "\" is not a number");
  return v.get<double>();
}

}  // namespace dingdent::evaluation::detail
