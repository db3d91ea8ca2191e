#include "dingdent/io/yaml_source.h"

#include "dingdent/common/error.h"

namespace dingdent::io {

std::string yamlPlace(const std::string& file, const YAML::Mark& mark) {
  if (mark.line < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

std::string yamlPlace(const std::string& file, const YAML::Node& node) {
  if (!node.IsDefined()) return file;
  return yamlPlace(file, node.Mark());
}

YAML::Node parseYamlText(const std::string& text, const std::string& file, const std::string& syntax_prefix) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(yamlPlace(file, e.mark), syntax_prefix + e.msg);
  }
}

YAML::Node parseYamlTextForKeyPaths(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(file, std::string("not valid YAML (") + e.what() + ")");
  }
}

}  // namespace dingdent::io
