#pragma once
// Runs one registered stage on a context, as a chain would: its declared defaults, with the
// given parameters converted the way the chain loader converts YAML values. For tests of the
// stage adapters (they link dingdent::pipeline).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/run_context.h"
#include "dingdent/pipeline/stage_registry.h"

namespace dingdent::test {

inline void runStage(const std::string& type, pipeline::RunContext& context,
                     const std::map<std::string, std::string>& set = {}) {
  const pipeline::StageInfo* info = pipeline::StageRegistry::builtin().find(type);
  ASSERT_NE(info, nullptr) << type << " is not registered";
  pipeline::Parameters params;
  for (const auto& spec : info->params) params.set(spec.name, spec.default_value);
  for (const auto& [key, value] : set) {
    const pipeline::ParamSpec* spec = info->findParam(key);
    ASSERT_NE(spec, nullptr) << type << " has no parameter " << key;
    params.set(key, pipeline::convertParam(*spec, value, "test"));
  }
  info->create(params)->run(context);
}

}  // namespace dingdent::test
