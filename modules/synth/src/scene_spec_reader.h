#pragma once
// The scan spec loader's reader: a YAML node and the key path that names it in messages
// ("f.yaml: scans[0].scanner.noise"), with typed, checked reads. Internal to modules/synth.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>

#include <array>
#include <set>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "dingdent/common/error.h"

namespace dingdent::synth::detail {

// Every read goes through a Reader that knows where it is, for messages.
class Reader {
public:
  Reader(YAML::Node node, std::string where) : node_(std::move(node)), where_(std::move(where)) {}

  const std::string& where() const { return where_; }
  bool has(const char* key) const { return node_.IsMap() && node_[key] && !node_[key].IsNull(); }
  Reader child(const char* key) const { return Reader(node_[key], where_ + "." + key); }
  YAML::Node node() const { return node_; }

  void allow(std::initializer_list<const char*> keys) const {
    if (!node_.IsMap()) throw InputError(where_, "expected a map of keys");
    std::set<std::string> allowed(keys.begin(), keys.end());
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& k : allowed) list += (list.empty() ? "" : ", ") + k;
        throw InputError(where_ + "." + key, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  double number(const char* key, double fallback) const {
    if (!has(key)) return fallback;
    try {
      return node_[key].as<double>();
    } catch (const YAML::Exception&) {
      throw InputError(where_ + "." + key, "expected a number");
    }
  }
  int integer(const char* key, int fallback) const {
    if (!has(key)) return fallback;
    try {
      return node_[key].as<int>();
    } catch (const YAML::Exception&) {
      throw InputError(where_ + "." + key, "expected an integer");
    }
  }
  bool boolean(const char* key, bool fallback) const {
    if (!has(key)) return fallback;
    try {
      return node_[key].as<bool>();
    } catch (const YAML::Exception&) {
      throw InputError(where_ + "." + key, "expected true or false");
    }
  }
  std::string text(const char* key, const std::string& fallback) const {
    if (!has(key)) return fallback;
    try {
      return node_[key].as<std::string>();
    } catch (const YAML::Exception&) {
      throw InputError(where_ + "." + key, "expected a string");
    }
  }
  std::vector<double> numbers(const char* key, std::size_t count) const {
    const YAML::Node v = node_[key];
    if (!v.IsSequence() || v.size() != count)
      throw InputError(where_ + "." + key, "expected a list of " + std::to_string(count) + " numbers");
    std::vector<double> out;
    try {
      for (const auto& x : v) out.push_back(x.as<double>());
    } catch (const YAML::Exception&) {
      throw InputError(where_ + "." + key, "expected a list of " + std::to_string(count) + " numbers");
    }
    return out;
  }
  Eigen::Vector2d vec2(const char* key, const Eigen::Vector2d& fallback) const {
    if (!has(key)) return fallback;
    const auto v = numbers(key, 2);
    return {v[0], v[1]};
  }
  Eigen::Vector3d vec3(const char* key, const Eigen::Vector3d& fallback) const {
    if (!has(key)) return fallback;
    const auto v = numbers(key, 3);
    return {v[0], v[1], v[2]};
  }
  // [lo, hi] range, or a single number for both.
  void range(const char* key, double& lo, double& hi) const {
    if (!has(key)) return;
    if (node_[key].IsScalar()) {
      lo = hi = number(key, lo);
      return;
    }
    const auto v = numbers(key, 2);
    lo = v[0];
    hi = v[1];
    if (lo > hi) throw InputError(where_ + "." + key, "range [lo, hi] with lo > hi");
  }

private:
  YAML::Node node_;
  std::string where_;
};

}  // namespace dingdent::synth::detail
