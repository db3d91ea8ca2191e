#pragma once
// Every stage type dingdent knows. Registration is explicit (registerBuiltinStages), not by
// static initialisers, which static libraries would silently drop.
#include <map>
#include <string>
#include <vector>

#include "dingdent/pipeline/stage.h"

namespace dingdent::pipeline {

class StageRegistry {
public:
  // The registry with every built-in stage.
  static const StageRegistry& builtin();

  void add(StageInfo info);  // throws std::logic_error on a duplicate type
  const StageInfo* find(const std::string& type) const;
  std::vector<std::string> types() const;  // sorted
  const std::map<std::string, StageInfo>& all() const { return stages_; }

private:
  std::map<std::string, StageInfo> stages_;
};

// Each family registers its stages in one function (pipelines/stages/<family>_*.cpp);
// registerBuiltinStages calls them all.
void registerBuiltinStages(StageRegistry& registry);

// docs/stages.md's content: every stage, its needs/produces and its parameters.
std::string stageReferenceMarkdown(const StageRegistry& registry);

}  // namespace dingdent::pipeline
