#include "dingdent/experiment/run_shards.h"

#include <map>

namespace dingdent::experiment {

std::vector<bool> shardRuns(const RunPlan& plan, const cluster::Shard& shard) {
  std::map<std::size_t, std::size_t> unit_of_base;  // a unit's first run -> the unit's ordinal
  std::vector<bool> mine(plan.runs.size(), false);
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    // The base run comes first in the plan (the base point is point 0), so its unit exists.
    const std::size_t head = plan.runs[i].base_run.value_or(i);
    const auto it = unit_of_base.emplace(head, unit_of_base.size()).first;
    mine[i] = shard.owns(it->second);
  }
  return mine;
}

std::string runId(const PlannedRun& run, const std::filesystem::path& output_dir) {
  return run.dir.lexically_relative(output_dir).generic_string();
}

}  // namespace dingdent::experiment
