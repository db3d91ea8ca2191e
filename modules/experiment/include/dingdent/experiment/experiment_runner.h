#pragma once
// Runs an experiment's plan: each run is a `dingdent run` worker process (so a crash or an
// abort in one scan is one failed run, not a lost experiment), at most `jobs` at a time,
// without DISPLAY in its environment (a worker renders nothing).
// Resumable: a run whose folder holds report.json, evaluation.json and experiment_run.json
// with the same command and chain is not run again. Failed runs are retried on the next call.
// Sharded (`setShard`): only the shard's runs (run_shards.h). Merging (`setMergedRuns`): no
// run at all; the shards' run folders, copied into the output folder beforehand, are scored
// as an unsharded call would have scored them, and their failures keep the shards' errors.
//
// Output folder:
//   chains/CHAIN.yaml                               the chain each run used
//   runs/CHAIN/POINT/SET/SCAN/                      the run's output (report.json, ...),
//                             evaluation.json       the score against SCAN.truth.json,
//                             experiment_run.json   the command, the chain text, the time
//   runs/CHAIN/POINT/SET/SCAN.log                   the worker's stdout and stderr
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/cluster/shard.h"
#include "dingdent/cluster/shard_manifest.h"
#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/experiment/experiment_spec.h"
#include "dingdent/experiment/run_plan.h"

namespace dingdent::experiment {

enum class RunStatus { Done, Resumed, Failed };

struct RunOutcome {
  RunStatus status = RunStatus::Failed;
  std::string error;                     // when failed
  evaluation::EvaluationMetrics metrics;  // a failed run: only its truths (all missed)
  evaluation::TargetScopeMetrics target;  // the same over the target scope
  std::size_t rejected = 0;              // the report's rejected segments
  double seconds = 0.0;                  // the sum of the report's stage times
  std::vector<double> certainties;       // per truth: the matched detection's certainty, NaN if missed
  std::string resolved;                  // offset sweeps: the values used, e.g. "threshold_bin=143"
  bool ran = false;                      // a worker ran it in this call (a merge: in its shard's call)
};

struct ExperimentResult {
  ExperimentSpec spec;
  RunPlan plan;
  std::vector<RunOutcome> outcomes;  // parallel to plan.runs
  std::vector<bool> selected;        // parallel to plan.runs: the runs this call did (a shard's; all otherwise)
  std::filesystem::path output_dir;
  std::size_t executed = 0, resumed = 0, failed = 0;
};

class ExperimentRunner {
public:
  // The dingdent executable the workers run (`dingdent -q run ...`).
  void setExecutable(const std::filesystem::path& exe) { exe_ = exe; }
  void setJobs(int jobs) { jobs_ = jobs < 1 ? 1 : jobs; }
  // The chain used when a chain names no config (the built-in default chain's text).
  void setDefaultChain(const std::string& yaml) { default_chain_ = yaml; }
  // Only the runs of this shard.
  void setShard(const cluster::Shard& shard) { shard_ = shard; }
  // Merge mode: one item per run of the plan, in plan order (cluster::mergedItems); nothing
  // is run. Throws InputError when an item's id is not its run's (another plan).
  void setMergedRuns(const std::vector<cluster::ShardItem>& items) {
    merged_ = items;
    merging_ = true;
  }

  ExperimentResult run(const ExperimentSpec& spec, const std::filesystem::path& output_dir) const;

private:
  std::filesystem::path exe_;
  int jobs_ = 1;
  std::string default_chain_;
  cluster::Shard shard_;
  std::vector<cluster::ShardItem> merged_;
  bool merging_ = false;
};

}  // namespace dingdent::experiment
