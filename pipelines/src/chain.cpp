#include "dingdent/pipeline/chain.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/io/yaml_source.h"

namespace dingdent::pipeline {

std::string SourceMark::str() const {
  if (line <= 0) return file;
  return file + ":" + std::to_string(line) + ":" + std::to_string(column);
}

namespace {

// The node's place, kept with the stage for messages after loading (SourceMark::str() gives
// io::yamlPlace's text).
SourceMark markOf(const std::string& file, const YAML::Node& node) {
  SourceMark m;
  m.file = file;
  if (node.IsDefined() && node.Mark().line >= 0) {
    m.line = node.Mark().line + 1;
    m.column = node.Mark().column + 1;
  }
  return m;
}

[[noreturn]] void fail(const SourceMark& mark, const std::string& problem) { throw InputError(mark.str(), problem); }

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
  return s;
}

double toNumber(const YAML::Node& node, const std::string& where, const std::string& what) {
  if (!node.IsScalar()) throw InputError(where, what + " must be a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(node, v) || !std::isfinite(v))
    throw InputError(where, what + " must be a finite number, not '" + node.Scalar() + "'");
  return v;
}

void checkRange(const ParamSpec& spec, double v, const std::string& where) {
  if ((spec.min && v < *spec.min) || (spec.max && v > *spec.max)) {
    std::string range = spec.min && spec.max ? "in [" + formatParamValue(*spec.min) + ", " + formatParamValue(*spec.max) + "]"
                        : spec.min           ? ">= " + formatParamValue(*spec.min)
                                             : "<= " + formatParamValue(*spec.max);
    throw InputError(where, "parameter '" + spec.name + "' = " + formatParamValue(v) + " is out of range: must be " + range);
  }
}

ParamValue convertNode(const ParamSpec& spec, const YAML::Node& node, const std::string& where) {
  const std::string what = "parameter '" + spec.name + "'";
  if (node.IsNull()) throw InputError(where, what + " has no value");
  if (node.IsScalar() && node.Scalar() == "auto") {
    if (spec.allow_auto) return std::monostate{};
    // "auto" may be an ordinary word of a choice or a string parameter.
    if (spec.type != ParamType::Choice && spec.type != ParamType::String) throw InputError(where, what + " cannot be auto");
  }
  switch (spec.type) {
    case ParamType::Bool: {
      bool b = false;
      if (!node.IsScalar() || !YAML::convert<bool>::decode(node, b))
        throw InputError(where, what + " must be true or false");
      return b;
    }
    case ParamType::Int: {
      const double v = toNumber(node, where, what);
      if (v != std::floor(v) || std::abs(v) > 9.0e15) throw InputError(where, what + " must be a whole number");
      checkRange(spec, v, where);
      return static_cast<long long>(v);
    }
    case ParamType::Double: {
      const double v = toNumber(node, where, what);
      checkRange(spec, v, where);
      return v;
    }
    case ParamType::String:
      if (!node.IsScalar()) throw InputError(where, what + " must be a string");
      return node.Scalar();
    case ParamType::Choice: {
      if (!node.IsScalar()) throw InputError(where, what + " must be one of: " + joined(spec.choices));
      const std::string v = node.Scalar();
      if (std::find(spec.choices.begin(), spec.choices.end(), v) == spec.choices.end())
        throw InputError(where, what + " = '" + v + "' is not one of: " + joined(spec.choices));
      return v;
    }
    case ParamType::Vector3:
    case ParamType::DoubleList: {
      std::vector<double> values;
      if (node.IsSequence()) {
        for (const auto& item : node) values.push_back(toNumber(item, where, what + "'s items"));
      } else if (node.IsScalar()) {
        // "1,2,3" as one scalar, as typed on the command line
        std::stringstream ss(node.Scalar());
        std::string part;
        while (std::getline(ss, part, ',')) {
          YAML::Node item;
          try {  // a part like "]0" is not YAML: found by fuzzing (tests/fuzz/regressions/chain/)
            item = YAML::Load(part);
          } catch (const YAML::Exception&) {
            throw InputError(where, what + "'s item '" + part + "' is not a number");
          }
          values.push_back(toNumber(item, where, what + "'s items"));
        }
      } else {
        throw InputError(where, what + " must be a list of numbers");
      }
      if (spec.type == ParamType::Vector3 && values.size() != 3)
        throw InputError(where, what + " must have three numbers x, y, z");
      if (spec.type == ParamType::DoubleList && values.empty()) throw InputError(where, what + " must not be empty");
      for (double v : values) checkRange(spec, v, where);
      return values;
    }
  }
  throw InputError(where, what + ": unsupported type");
}

std::vector<std::string> paramNames(const StageInfo& info) {
  std::vector<std::string> names;
  for (const auto& p : info.params) names.push_back(p.name);
  return names;
}

StageConfig parseStage(const YAML::Node& node, const std::string& file, const StageRegistry& registry) {
  const SourceMark mark = markOf(file, node);
  if (!node.IsMap()) fail(mark, "a stage must be a mapping with a 'type' key");
  const YAML::Node type_node = node["type"];
  if (!type_node) fail(mark, "stage has no 'type'");
  if (!type_node.IsScalar()) fail(markOf(file, type_node), "'type' must be a stage type name");
  StageConfig stage;
  stage.type = type_node.Scalar();
  stage.mark = mark;
  stage.info = registry.find(stage.type);
  if (!stage.info) fail(markOf(file, type_node), "unknown stage type '" + stage.type + "'; valid types: " + joined(registry.types()));

  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const SourceMark key_mark = markOf(file, kv.first);
    if (!seen.insert(key).second) fail(key_mark, "'" + key + "' given twice");
    if (key == "type") continue;
    if (key == "tag") {
      if (!kv.second.IsScalar() || kv.second.Scalar().empty()) fail(key_mark, "'tag' must be a name");
      stage.tag = kv.second.Scalar();
      continue;
    }
    if (key == "inputs") {
      if (kv.second.IsScalar()) stage.inputs.push_back(kv.second.Scalar());
      else if (kv.second.IsSequence())
        for (const auto& item : kv.second) stage.inputs.push_back(item.as<std::string>());
      else fail(key_mark, "'inputs' must be a tag or a list of tags");
      continue;
    }
    const ParamSpec* spec = stage.info->findParam(key);
    if (!spec) {
      const auto names = paramNames(*stage.info);
      fail(key_mark, "stage " + stage.type + " has no parameter '" + key + "'; valid parameters: " +
                         (names.empty() ? std::string("none") : joined(names)) + ", tag, inputs");
    }
    stage.params.set(key, convertNode(*spec, kv.second, markOf(file, kv.second).str()));
  }
  for (const auto& spec : stage.info->params)
    if (!stage.params.has(spec.name)) stage.params.set(spec.name, spec.default_value);
  return stage;
}

Chain parseChain(const YAML::Node& root, const std::string& file, const StageRegistry& registry) {
  Chain chain;
  chain.source = file;
  // yaml-cpp's Node::operator= writes through to the node referred to; reset() rebinds.
  YAML::Node list;
  list.reset(root);
  if (root.IsMap()) {
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key == "pipeline") list.reset(kv.second);
      else if (key == "name") chain.name = kv.second.as<std::string>();
      else if (key == "description") chain.description = kv.second.as<std::string>();
      else fail(markOf(file, kv.first), "unknown key '" + key + "'; a chain file has: pipeline, name, description");
    }
    if (!list.IsDefined() || list.is(root)) fail(markOf(file, root), "no 'pipeline' list of stages");
  }
  if (!list.IsSequence()) fail(markOf(file, list), "a chain must be a list of stages (or a mapping with a 'pipeline' list)");
  if (list.size() == 0) fail(markOf(file, list), "the chain has no stages");
  for (const auto& item : list) chain.stages.push_back(parseStage(item, file, registry));
  // Before any input is known, a chain must work for a raw cloud. A chain made only of
  // stages that work on meshes may instead need a mesh input; it is checked again against
  // the real input when it runs.
  const bool mesh_only = std::none_of(chain.stages.begin(), chain.stages.end(),
                                      [](const StageConfig& s) { return s.info->skip_for_mesh_input; });
  try {
    validateChain(chain, bits(DataKind::Points));
  } catch (const InputError&) {
    if (!mesh_only) throw;
    validateChain(chain, DataKind::Points | DataKind::Normals | DataKind::Mesh);
  }
  return chain;
}

Chain parseGuarded(const std::string& file, const std::function<YAML::Node()>& load, const StageRegistry& registry) {
  try {
    return parseChain(load(), file, registry);
  } catch (const YAML::Exception& e) {  // a value yaml-cpp could not convert (syntax errors are InputErrors)
    throw InputError(io::yamlPlace(file, e.mark), "bad chain: " + e.msg);
  }
}

}  // namespace

Chain loadChainFile(const std::string& path, const StageRegistry& registry) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, "no such file");
  if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a chain file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be read");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadChainText(ss.str(), path, registry);
}

Chain loadChainText(const std::string& text, const std::string& source_name, const StageRegistry& registry) {
  if (text.find('\0') != std::string::npos) throw InputError(source_name, "is not a text file");
  return parseGuarded(source_name, [&] { return io::parseYamlText(text, source_name, "YAML syntax error: "); }, registry);
}

ParamValue convertParam(const ParamSpec& spec, const std::string& text, const std::string& where) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(where, "cannot parse value '" + text + "': " + e.msg);
  }
  return convertNode(spec, node, where);
}

void applyOverride(Chain& chain, const std::string& assignment) {
  const std::string where = "--set " + assignment;
  const auto eq = assignment.find('=');
  const auto dot = assignment.rfind('.', eq);
  if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq)
    throw InputError(where, "expected stage.key=value (stage is a tag or a stage type)");
  const std::string stage_name = assignment.substr(0, dot);
  const std::string key = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);

  std::vector<StageConfig*> targets;
  for (auto& s : chain.stages)
    if (s.tag == stage_name) targets.push_back(&s);
  if (targets.empty())
    for (auto& s : chain.stages)
      if (s.type == stage_name) targets.push_back(&s);
  if (targets.empty()) {
    std::vector<std::string> names;
    for (const auto& s : chain.stages) names.push_back(s.name());
    throw InputError(where, "the chain has no stage '" + stage_name + "'; its stages: " + joined(names));
  }
  for (StageConfig* s : targets) {
    const ParamSpec* spec = s->info->findParam(key);
    if (!spec)
      throw InputError(where, "stage " + s->type + " has no parameter '" + key + "'; valid parameters: " +
                                  joined(paramNames(*s->info)));
    s->params.set(key, convertParam(*spec, value, where));
  }
}

void validateChain(const Chain& chain, DataSet initial) {
  const bool input_is_mesh = contains(initial, bits(DataKind::Mesh));
  std::map<std::string, DataSet> after_tag;
  DataSet available = initial;
  for (const auto& stage : chain.stages) {
    if (!stage.tag.empty()) {
      if (after_tag.count(stage.tag)) fail(stage.mark, "tag '" + stage.tag + "' is used twice");
      if (stage.tag.find('.') != std::string::npos) fail(stage.mark, "tag '" + stage.tag + "' must not contain '.'");
    }
    DataSet in = available;
    if (!stage.inputs.empty()) {
      if (stage.inputs.size() > 1) fail(stage.mark, "a stage takes one input; merging several is not supported");
      const auto it = after_tag.find(stage.inputs.front());
      if (it == after_tag.end()) fail(stage.mark, "input '" + stage.inputs.front() + "' is not the tag of an earlier stage");
      in = it->second;
    }
    if (input_is_mesh && stage.info->skip_for_mesh_input) {
      if (!stage.tag.empty()) after_tag[stage.tag] = in;
      available = in;
      continue;
    }
    if (!contains(in, stage.info->needs)) {
      fail(stage.mark, "stage " + stage.type + " needs " + describeDataSet(stage.info->needs & ~in) +
                           ", which nothing before it produces (available: " + describeDataSet(in) + ")");
    }
    available = in | stage.info->produces;
    if (!stage.tag.empty()) after_tag[stage.tag] = available;
  }
}

}  // namespace dingdent::pipeline
