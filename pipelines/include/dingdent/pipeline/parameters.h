#pragma once
// Stage parameters: declared once per stage type (ParamSpec, with type, default, range and
// help), checked when a chain is loaded, read by the stage through typed getters.
#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace dingdent::pipeline {

enum class ParamType { Bool, Int, Double, String, Choice, Vector3, DoubleList };

const char* paramTypeName(ParamType type);

// std::monostate is "auto": the stage derives the value from the data or the operator's
// size range. Only parameters declared with allow_auto may hold it.
using ParamValue = std::variant<std::monostate, bool, long long, double, std::string, std::vector<double>>;

std::string formatParamValue(const ParamValue& value);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  ParamValue default_value;          // monostate = auto (requires allow_auto)
  std::string help;
  std::optional<double> min;         // inclusive bounds for Int, Double and each DoubleList item
  std::optional<double> max;
  std::vector<std::string> choices;  // for Choice
  bool allow_auto = false;           // the YAML value `auto` is accepted

  // Builders, so stage declarations read as one line each.
  static ParamSpec boolean(std::string name, bool def, std::string help);
  static ParamSpec integer(std::string name, long long def, std::string help,
                           std::optional<double> min = {}, std::optional<double> max = {});
  static ParamSpec real(std::string name, double def, std::string help,
                        std::optional<double> min = {}, std::optional<double> max = {});
  static ParamSpec realAuto(std::string name, std::string help,
                            std::optional<double> min = {}, std::optional<double> max = {});
  static ParamSpec integerAuto(std::string name, std::string help,
                               std::optional<double> min = {}, std::optional<double> max = {});
  static ParamSpec text(std::string name, std::string def, std::string help);
  static ParamSpec choice(std::string name, std::string def, std::vector<std::string> choices, std::string help);
  static ParamSpec vector3(std::string name, std::vector<double> def, std::string help);
  static ParamSpec realList(std::string name, std::vector<double> def, std::string help,
                            std::optional<double> min = {}, std::optional<double> max = {});
  // This spec with `auto` as its default (its help says what auto means).
  ParamSpec orAuto() && {
    default_value = std::monostate{};
    allow_auto = true;
    return std::move(*this);
  }
};

// The values of one stage, after defaults were filled in and every value was checked
// against its spec. Getters throw std::logic_error for names the stage never declared
// (a bug, not bad input).
class Parameters {
public:
  void set(const std::string& name, ParamValue value) { values_[name] = std::move(value); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  bool isAuto(const std::string& name) const;

  bool getBool(const std::string& name) const;
  long long getInt(const std::string& name) const;
  double getDouble(const std::string& name) const;
  // The value, or `fallback` when it is auto.
  double getDoubleOr(const std::string& name, double fallback) const;
  const std::string& getString(const std::string& name) const;
  Eigen::Vector3d getVector3(const std::string& name) const;
  const std::vector<double>& getDoubleList(const std::string& name) const;

  const std::map<std::string, ParamValue>& values() const { return values_; }

private:
  const ParamValue& at(const std::string& name) const;
  std::map<std::string, ParamValue> values_;
};

}  // namespace dingdent::pipeline
