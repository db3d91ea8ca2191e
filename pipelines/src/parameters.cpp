#include "dingdent/pipeline/parameters.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dingdent::pipeline {

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::Bool: return "bool";
    case ParamType::Int: return "int";
    case ParamType::Double: return "number";
    case ParamType::String: return "string";
    case ParamType::Choice: return "choice";
    case ParamType::Vector3: return "x,y,z";
    case ParamType::DoubleList: return "list of numbers";
  }
  return "?";
}

namespace {
std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
}  // namespace

std::string formatParamValue(const ParamValue& value) {
  struct Visitor {
    std::string operator()(std::monostate) const { return "auto"; }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(double d) const { return formatNumber(d); }
    std::string operator()(const std::string& s) const { return s.empty() ? "\"\"" : s; }
    std::string operator()(const std::vector<double>& v) const {
      std::string s = "[";
      for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatNumber(v[i]);
      return s + "]";
    }
  };
  return std::visit(Visitor{}, value);
}

ParamSpec ParamSpec::boolean(std::string name, bool def, std::string help) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::Bool; s.default_value = def; s.help = std::move(help);
  return s;
}
ParamSpec ParamSpec::integer(std::string name, long long def, std::string help, std::optional<double> min,
                             std::optional<double> max) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::Int; s.default_value = def; s.help = std::move(help);
  s.min = min; s.max = max;
  return s;
}
ParamSpec ParamSpec::real(std::string name, double def, std::string help, std::optional<double> min,
                          std::optional<double> max) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::Double; s.default_value = def; s.help = std::move(help);
  s.min = min; s.max = max;
  return s;
}
ParamSpec ParamSpec::realAuto(std::string name, std::string help, std::optional<double> min, std::optional<double> max) {
  ParamSpec s = real(std::move(name), 0.0, std::move(help), min, max);
  s.default_value = std::monostate{};
  s.allow_auto = true;
  return s;
}
ParamSpec ParamSpec::integerAuto(std::string name, std::string help, std::optional<double> min, std::optional<double> max) {
  ParamSpec s = integer(std::move(name), 0, std::move(help), min, max);
  s.default_value = std::monostate{};
  s.allow_auto = true;
  return s;
}
ParamSpec ParamSpec::text(std::string name, std::string def, std::string help) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::String; s.default_value = std::move(def); s.help = std::move(help);
  return s;
}
ParamSpec ParamSpec::choice(std::string name, std::string def, std::vector<std::string> choices, std::string help) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::Choice; s.default_value = std::move(def);
  s.choices = std::move(choices); s.help = std::move(help);
  return s;
}
ParamSpec ParamSpec::vector3(std::string name, std::vector<double> def, std::string help) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::Vector3; s.default_value = std::move(def); s.help = std::move(help);
  return s;
}
ParamSpec ParamSpec::realList(std::string name, std::vector<double> def, std::string help, std::optional<double> min,
                              std::optional<double> max) {
  ParamSpec s;
  s.name = std::move(name); s.type = ParamType::DoubleList; s.default_value = std::move(def); s.help = std::move(help);
  s.min = min; s.max = max;
  return s;
}

const ParamValue& Parameters::at(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("stage asked for undeclared parameter '" + name + "'");
  return it->second;
}

bool Parameters::isAuto(const std::string& name) const { return std::holds_alternative<std::monostate>(at(name)); }

bool Parameters::getBool(const std::string& name) const { return std::get<bool>(at(name)); }

long long Parameters::getInt(const std::string& name) const {
  const ParamValue& v = at(name);
  if (const auto* d = std::get_if<double>(&v)) return static_cast<long long>(std::llround(*d));
  return std::get<long long>(v);
}

double Parameters::getDouble(const std::string& name) const {
  const ParamValue& v = at(name);
  if (const auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  if (std::holds_alternative<std::monostate>(v))
    throw std::logic_error("parameter '" + name + "' is auto; use getDoubleOr");
  return std::get<double>(v);
}

double Parameters::getDoubleOr(const std::string& name, double fallback) const {
  return isAuto(name) ? fallback : getDouble(name);
}

const std::string& Parameters::getString(const std::string& name) const { return std::get<std::string>(at(name)); }

Eigen::Vector3d Parameters::getVector3(const std::string& name) const {
  const auto& v = std::get<std::vector<double>>(at(name));
  if (v.size() != 3) throw std::logic_error("parameter '" + name + "' is not a 3-vector");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

const std::vector<double>& Parameters::getDoubleList(const std::string& name) const {
  return std::get<std::vector<double>>(at(name));
}

}  // namespace dingdent::pipeline
