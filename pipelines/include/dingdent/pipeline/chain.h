#pragma once
// A chain: the stages of a YAML file, checked against the registry when loaded.
//
//   pipeline:                       # or the list itself at the top level
//     - type: filters.statistical_outlier
//       mean_k: 16
//     - type: filters.normals
//       tag: normals
//
// Every error names the file, line and column, and for unknown names the valid ones.
#include <string>
#include <vector>

#include "dingdent/pipeline/parameters.h"
#include "dingdent/pipeline/stage_registry.h"

namespace dingdent::pipeline {

struct SourceMark {
  std::string file;
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based
  std::string str() const;  // "file:line:column"
};

struct StageConfig {
  const StageInfo* info = nullptr;
  std::string type;
  std::string tag;                  // empty: addressed by its type
  std::vector<std::string> inputs;  // tags of earlier stages; empty: the previous stage
  Parameters params;                // every declared parameter, defaults filled in
  SourceMark mark;
  std::string name() const { return tag.empty() ? type : tag; }
};

struct Chain {
  std::string source;  // the file name, or "<built-in default>"
  std::string name;
  std::string description;
  std::vector<StageConfig> stages;
};

Chain loadChainFile(const std::string& path, const StageRegistry& registry = StageRegistry::builtin());
Chain loadChainText(const std::string& text, const std::string& source_name,
                    const StageRegistry& registry = StageRegistry::builtin());

// Applies "--set stage.key=value": stage is a tag, or a type when no stage has that tag
// (then every stage of that type). The value is YAML, so lists ("[1,2,3]") work.
void applyOverride(Chain& chain, const std::string& assignment);

// Checks that every stage's needs are met by the input (`initial`) or an earlier stage,
// that `inputs` name earlier tags, and that tags are unique. Throws InputError.
void validateChain(const Chain& chain, DataSet initial);

// Converts and checks one value against its spec (used by loading and overrides).
// `where` prefixes error messages.
ParamValue convertParam(const ParamSpec& spec, const std::string& text_or_yaml_scalar, const std::string& where);

}  // namespace dingdent::pipeline
