#include "dingdent/pipeline/certainty_model_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/io/yaml_source.h"

namespace dingdent::pipeline {
namespace {
std::string at(const std::string& origin, const YAML::Node& node) { return io::yamlPlace(origin, node); }

double finiteNumber(const YAML::Node& node, const char* key, const std::string& origin) {
  const YAML::Node value = node[key];
  if (!value || !value.IsScalar()) throw InputError(at(origin, node), std::string("needs a number '") + key + "'");
  double x = 0.0;
  if (!YAML::convert<double>::decode(value, x) || !std::isfinite(x))
    throw InputError(at(origin, value), std::string("'") + key + "' is not a finite number");
  return x;
}

void readFeatures(const YAML::Node& list, const std::string& origin, classification::CertaintyModel& model) {
  const auto& expected = classification::evidenceNames();
  if (!list || !list.IsSequence() || list.size() != expected.size())
    throw InputError(at(origin, list ? list : YAML::Node()),
                     "needs 'features': a list of the " + std::to_string(expected.size()) + " evidence quantities");
  const auto n = static_cast<Eigen::Index>(expected.size());
  model.weights.resize(n), model.mean.resize(n), model.scale.resize(n);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const YAML::Node f = list[i];
    const std::string name = f["name"] ? f["name"].as<std::string>() : "";
    if (name != expected[i])
      throw InputError(at(origin, f), "feature " + std::to_string(i + 1) + " is '" + name + "', this build measures '" +
                                          expected[i] + "' there (refit with dingdent fit-certainty)");
    const auto k = static_cast<Eigen::Index>(i);
    model.weights(k) = finiteNumber(f, "weight", origin);
    model.mean(k) = finiteNumber(f, "mean", origin);
    model.scale(k) = finiteNumber(f, "scale", origin);
    if (model.scale(k) <= 0.0) throw InputError(at(origin, f), "'scale' must be positive");
  }
  model.features = expected;
}
}  // namespace

classification::CertaintyModel parseCertaintyModel(const std::string& text, const std::string& origin) {
  const YAML::Node root = io::parseYamlText(text, origin);
  if (!root.IsMap()) throw InputError(origin, "is not a certainty model (expected a map with intercept and features)");
  classification::CertaintyModel model;
  try {
    model.intercept = finiteNumber(root, "intercept", origin);
    readFeatures(root["features"], origin, model);
    model.fitted_on = root["fitted_on"] ? root["fitted_on"].as<std::string>() : "";
  } catch (const YAML::Exception& e) {
    throw InputError(origin + ":" + std::to_string(e.mark.line + 1), e.msg);
  }
  return model;
}

classification::CertaintyModel readCertaintyModel(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseCertaintyModel(ss.str(), path);
}

std::string certaintyModelYaml(const classification::CertaintyModel& model) {
  YAML::Emitter out;
  out.SetDoublePrecision(6);
  out << YAML::BeginMap << YAML::Key << "fitted_on" << YAML::Value << model.fitted_on;
  out << YAML::Key << "intercept" << YAML::Value << model.intercept;
  out << YAML::Key << "features" << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < model.features.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << model.features[i] << YAML::Key << "weight"
        << YAML::Value << model.weights(k) << YAML::Key << "mean" << YAML::Value << model.mean(k) << YAML::Key << "scale"
        << YAML::Value << model.scale(k) << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace dingdent::pipeline
