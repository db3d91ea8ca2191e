#pragma once
// `--shard K/N`: this process does the K-th of N parts of a run list. K is 0-based, the way
// Slurm's SLURM_ARRAY_TASK_ID (--array=0-3) and Kubernetes' JOB_COMPLETION_INDEX count, so a
// job script passes them on unchanged. Items are dealt round-robin in their listed order
// (item i to shard i mod N): the split depends only on the list, and every shard gets about
// the same number of items. (An experiment deals a base run together with the offset-sweep
// runs that need its report: experiment/run_shards.h.)
#include <cstddef>
#include <string>

namespace dingdent::cluster {

struct Shard {
  std::size_t index = 0;  // K, 0-based
  std::size_t count = 1;  // N
  bool owns(std::size_t item) const { return item % count == index; }
  std::string text() const;  // "K/N"
};

// Parses "K/N" (decimal, 0 <= K < N <= 100000). Throws InputError(option, problem).
Shard parseShard(const std::string& text, const std::string& option = "--shard");

}  // namespace dingdent::cluster
