#pragma once
// `dingdent experiment`'s action, shared with `dingdent merge`, which runs it over the shards'
// run folders instead of running them (so the merged tables are the unsharded run's).
#include <string>
#include <vector>

#include "dingdent/cluster/shard_manifest.h"

namespace dingdent::app {

struct ExperimentArgs {
  std::string file, output;
  int jobs = 1;
  bool no_plot = false;
  std::string shard;  // "K/N": only that shard's runs, then OUTPUT/shard.json instead of the tables
  std::vector<cluster::ShardItem> merged;  // a merge: every run, from the shards (already copied into OUTPUT)
  bool merging = false;
};

int runExperiment(const ExperimentArgs& args);

// What every shard of one experiment must share: the experiment file's text and the built-in
// default chain (the binary's).
std::string experimentFingerprint(const std::string& experiment_file);

}  // namespace dingdent::app
