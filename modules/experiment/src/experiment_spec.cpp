#include "dingdent/experiment/experiment_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/io/yaml_source.h"

namespace dingdent::experiment {
namespace {
namespace fs = std::filesystem;

struct Reader {
  fs::path file;
  fs::path base;

  std::string where(const YAML::Node& node) const { return io::yamlPlace(file.string(), node); }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& problem) const { throw InputError(where(node), problem); }

  void onlyKeys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& what) const {
    if (!map.IsMap()) fail(map, what + " must be a map");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (!allowed.count(key)) {
        std::string valid;
        for (const auto& a : allowed) valid += (valid.empty() ? "" : ", ") + a;
        fail(kv.first, "unknown key '" + key + "' in " + what + " (valid: " + valid + ")");
      }
    }
  }
  std::string scalar(const YAML::Node& node, const std::string& what) const {
    if (!node.IsScalar()) fail(node, what + " must be a single value");
    return node.Scalar();
  }
  double number(const YAML::Node& node, const std::string& what) const {
    const std::string text = scalar(node, what);
    try {
      std::size_t used = 0;
      const double v = std::stod(text, &used);
      if (used == text.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    fail(node, what + " must be a number, not '" + text + "'");
  }
  std::vector<std::string> strings(const YAML::Node& node, const std::string& what) const {
    std::vector<std::string> out;
    if (node.IsScalar()) out.push_back(node.Scalar());
    else if (node.IsSequence())
      for (const auto& item : node) out.push_back(scalar(item, what + " entry"));
    else fail(node, what + " must be a value or a list");
    return out;
  }
  // A list of "stage.key=value" or a map {stage.key: value}.
  std::vector<std::string> overrides(const YAML::Node& node, const std::string& what) const {
    std::vector<std::string> out;
    if (node.IsMap()) {
      for (const auto& kv : node) {
        YAML::Emitter e;
        e << YAML::Flow << kv.second;
        out.push_back(kv.first.as<std::string>() + "=" + e.c_str());
      }
      return out;
    }
    for (const std::string& s : strings(node, what)) {
      const auto eq = s.find('=');
      if (eq == std::string::npos || eq == 0 || s.find('.') > eq) fail(node, what + ": '" + s + "' is not stage.key=value");
      out.push_back(s);
    }
    return out;
  }
  std::string name(const YAML::Node& node, const std::string& what) const {
    const std::string n = scalar(node, what);
    if (n.empty() || safeName(n) != n) fail(node, what + " '" + n + "' may hold only letters, digits, '.', '_' and '-'");
    return n;
  }
  fs::path path(const YAML::Node& node, const std::string& what) const {
    fs::path p = scalar(node, what);
    return p.is_absolute() ? p : (base / p).lexically_normal();
  }

  ChainSpec chain(const YAML::Node& node) const {
    onlyKeys(node, {"name", "config", "set", "replace", "remove", "keep_writers"}, "a chain");
    ChainSpec c;
    if (!node["name"]) fail(node, "a chain needs a name");
    c.name = name(node["name"], "chain name");
    if (node["config"]) c.config = path(node["config"], "config");
    if (node["set"]) c.set = overrides(node["set"], "set");
    if (node["replace"]) {
      if (!node["replace"].IsMap()) fail(node["replace"], "replace must be a map {old type or tag: new type}");
      for (const auto& kv : node["replace"]) c.replace.emplace_back(kv.first.as<std::string>(), scalar(kv.second, "replace"));
    }
    if (node["remove"]) c.remove = strings(node["remove"], "remove");
    if (node["keep_writers"]) c.keep_writers = node["keep_writers"].as<bool>();
    return c;
  }

  ScanSetSpec scanSet(const YAML::Node& node) const {
    onlyKeys(node, {"name", "path", "x"}, "a scan set");
    ScanSetSpec s;
    if (!node["name"]) fail(node, "a scan set needs a name");
    if (!node["path"]) fail(node, "a scan set needs a path (a folder, or folder/GLOB, or a list of them)");
    s.name = name(node["name"], "scan set name");
    for (const std::string& p : strings(node["path"], "path")) {
      fs::path q = p;
      s.paths.push_back(q.is_absolute() ? q : (base / q).lexically_normal());
    }
    if (node["x"]) s.x = number(node["x"], "x");
    return s;
  }

  SweepAxis axis(const YAML::Node& node, bool allow_sweep_keys) const {
    std::set<std::string> keys{"parameter", "values", "range", "offset_from", "clamp"};
    if (allow_sweep_keys) keys.insert({"name", "set"});
    onlyKeys(node, keys, "a sweep");
    SweepAxis a;
    if (!node["parameter"]) fail(node, "a sweep needs a parameter (stage.key)");
    a.parameter = scalar(node["parameter"], "parameter");
    if (a.parameter.find('.') == std::string::npos) fail(node["parameter"], "parameter must be stage.key");
    if (node["values"] && node["range"]) fail(node, "give values or range, not both");
    if (node["values"]) {
      if (!node["values"].IsSequence() || node["values"].size() == 0) fail(node["values"], "values must be a non-empty list");
      for (const auto& v : node["values"]) {
        if (v.IsScalar()) {
          a.values.push_back(v.Scalar());
        } else {
          YAML::Emitter e;
          e << YAML::Flow << v;
          a.values.push_back(e.c_str());
        }
      }
    } else if (node["range"]) {
      const YAML::Node r = node["range"];
      if (!r.IsSequence() || (r.size() != 3 && r.size() != 2)) fail(r, "range must be [from, to, step] (step default 1)");
      const double from = number(r[0], "range from"), to = number(r[1], "range to");
      const double step = r.size() == 3 ? number(r[2], "range step") : 1.0;
      if (!(step > 0) || to < from) fail(r, "range needs from <= to and a positive step");
      const long n = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
      if (n > 10000) fail(r, "range has more than 10000 values");
      for (long i = 0; i < n; ++i) {
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, "%.10g", from + static_cast<double>(i) * step);
        a.values.push_back(buffer);
      }
    } else {
      fail(node, "a sweep needs values or range");
    }
    if (node["offset_from"]) {
      a.offset_from = scalar(node["offset_from"], "offset_from");
      if (a.offset_from.find(':') == std::string::npos) fail(node["offset_from"], "offset_from must be stage-name:dotted.key");
      for (const std::string& v : a.values) {
        try {
          std::size_t used = 0;
          std::stod(v, &used);
          if (used != v.size()) throw std::invalid_argument(v);
        } catch (const std::exception&) {
          fail(node, "with offset_from every value must be a number (an offset), not '" + v + "'");
        }
      }
    }
    if (node["clamp"]) {
      const YAML::Node r = node["clamp"];
      if (a.offset_from.empty()) fail(r, "clamp applies to offset sweeps (offset_from)");
      if (!r.IsSequence() || r.size() != 2) fail(r, "clamp must be [min, max]");
      a.clamp_min = number(r[0], "clamp min");
      a.clamp_max = number(r[1], "clamp max");
      if (*a.clamp_max < *a.clamp_min) fail(r, "clamp needs min <= max");
    }
    return a;
  }

  SweepSpec sweep(const YAML::Node& node) const {
    SweepSpec s;
    if (node["grid"]) {
      onlyKeys(node, {"name", "set", "grid"}, "a grid sweep");
      if (!node["grid"].IsSequence() || node["grid"].size() == 0) fail(node["grid"], "grid must be a non-empty list of sweeps");
      for (const auto& a : node["grid"]) s.axes.push_back(axis(a, false));
    } else {
      s.axes.push_back(axis(node, true));
    }
    if (node["set"]) s.set = overrides(node["set"], "set");
    if (node["name"]) s.name = name(node["name"], "sweep name");
    else {
      for (const SweepAxis& a : s.axes) s.name += (s.name.empty() ? "" : "_x_") + safeName(a.parameter);
    }
    return s;
  }
};

}  // namespace

std::string safeName(const std::string& text) {
  std::string out;
  for (char c : text) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    out += ok ? c : '_';
  }
  return out;
}

ExperimentSpec parseExperiment(const std::string& yaml, const fs::path& file) {
  Reader r{file, file.has_parent_path() ? file.parent_path() : fs::path(".")};
  const YAML::Node root = io::parseYamlText(yaml, file.string());
  if (!root.IsMap()) throw InputError(file.string(), "an experiment file is a map with chains, scan_sets and sweeps");
  r.onlyKeys(root, {"name", "description", "notes", "chains", "scan_sets", "sweeps", "plot", "tolerance_mm"}, "the experiment");
  ExperimentSpec spec;
  spec.file = file;
  spec.name = root["name"] ? r.name(root["name"], "name") : safeName(file.stem().string());
  if (root["description"]) spec.description = r.scalar(root["description"], "description");
  if (root["notes"]) spec.notes = r.scalar(root["notes"], "notes");
  if (root["tolerance_mm"]) spec.tolerance_mm = r.number(root["tolerance_mm"], "tolerance_mm");
  if (!root["chains"] || !root["chains"].IsSequence() || root["chains"].size() == 0)
    throw InputError(r.where(root), "chains: a non-empty list is required");
  if (!root["scan_sets"] || !root["scan_sets"].IsSequence() || root["scan_sets"].size() == 0)
    throw InputError(r.where(root), "scan_sets: a non-empty list is required");
  std::set<std::string> names;
  for (const auto& c : root["chains"]) {
    spec.chains.push_back(r.chain(c));
    if (!names.insert(spec.chains.back().name).second) r.fail(c, "duplicate chain name '" + spec.chains.back().name + "'");
  }
  names.clear();
  for (const auto& s : root["scan_sets"]) {
    spec.scan_sets.push_back(r.scanSet(s));
    if (!names.insert(spec.scan_sets.back().name).second) r.fail(s, "duplicate scan set name '" + spec.scan_sets.back().name + "'");
  }
  if (root["sweeps"]) {
    if (!root["sweeps"].IsSequence()) r.fail(root["sweeps"], "sweeps must be a list");
    names.clear();
    for (const auto& s : root["sweeps"]) {
      spec.sweeps.push_back(r.sweep(s));
      if (!names.insert(spec.sweeps.back().name).second) r.fail(s, "duplicate sweep name '" + spec.sweeps.back().name + "'");
    }
  }
  if (root["plot"]) {
    r.onlyKeys(root["plot"], {"x_label"}, "plot");
    if (root["plot"]["x_label"]) spec.plot_x_label = r.scalar(root["plot"]["x_label"], "x_label");
  }
  return spec;
}

ExperimentSpec loadExperimentFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "cannot open the experiment file");
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find_first_not_of(" \t\r\n") == std::string::npos) throw InputError(file.string(), "is empty");
  return parseExperiment(text.str(), file);
}

}  // namespace dingdent::experiment
