#pragma once
// Which of an experiment's runs `--shard K/N` does. Units are dealt round-robin in plan order
// (cluster::Shard): a run is a unit of its own, except that an offset sweep's runs go with
// their base run, whose report gives the values their offsets apply to.
#include <string>
#include <vector>

#include "dingdent/cluster/shard.h"
#include "dingdent/experiment/run_plan.h"

namespace dingdent::experiment {

// Per run of plan.runs: whether `shard` does it.
std::vector<bool> shardRuns(const RunPlan& plan, const cluster::Shard& shard);

// A run's id in shard manifests: its folder relative to the experiment's output folder
// ("runs/CHAIN/POINT/SET/SCAN").
std::string runId(const PlannedRun& run, const std::filesystem::path& output_dir);

}  // namespace dingdent::experiment
