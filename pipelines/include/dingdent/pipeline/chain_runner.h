#pragma once
// Runs a checked chain over a RunContext, one stage after another, logging a line per
// stage (name, counts in and out, milliseconds) and recording it for report.json.
#include <nlohmann/json.hpp>

#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/run_context.h"

namespace dingdent::pipeline {

struct StageRecord {
  std::string name;    // tag or type
  std::string type;
  bool skipped = false;
  std::string skip_reason;
  double ms = 0.0;
  std::string in;      // "14626 points, normals"
  std::string out;
  nlohmann::json extra = nlohmann::json::object();  // what the stage put in stageReport()
};

// Throws what the stages throw (InputError for bad data), with the stage's name prefixed.
std::vector<StageRecord> runChain(const Chain& chain, RunContext& context, bool input_is_mesh);

// "14626 points, normals, 28000 triangles"
std::string describeData(const ChainData& data);

}  // namespace dingdent::pipeline
