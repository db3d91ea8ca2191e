#pragma once
// SHARD_DIR/shard.json: what a `--shard K/N` run did, written (atomically) when it finished, so
// that `dingdent merge` can tell a complete set of shards from a missing, repeated or foreign
// one before it combines anything:
//
//   {"kind": "experiment", "source": "/abs/exp.yaml", "fingerprint": "<what every shard must share>",
//    "shard": 1, "shards": 4, "total": 10,
//    "items": [{"index": 1, "id": "runs/default/base/small/a", "status": "ok", "error": "", "ran": true}, ...]}
//
// `index` is the item's place in the whole list; together the shards hold each index once.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/cluster/shard.h"

namespace dingdent::cluster {

inline constexpr const char* kShardManifestName = "shard.json";

struct ShardItem {
  std::size_t index = 0;
  std::string id;      // the run's folder (experiment) or the scan's file name (batch)
  std::string status;  // "ok", "failed" or "skipped"
  std::string error;   // when failed: why
  bool ran = false;    // run by this shard's call (not resumed from an earlier one)
};

struct ShardManifest {
  std::string kind;         // "experiment" or "batch"
  std::string source;       // the experiment file or the batch's input folder
  std::string fingerprint;  // what every shard of one run must share (the experiment's text, batch's options)
  Shard shard;
  std::size_t total = 0;         // items in the whole list, over all shards
  std::vector<ShardItem> items;  // this shard's, in list order
  std::filesystem::path dir;     // the folder it was read from (not stored)
};

// Writes DIR/shard.json through a temporary file renamed over it.
void writeShardManifest(const std::filesystem::path& dir, const ShardManifest& manifest);
// Throws InputError(DIR/shard.json, problem) when it is missing or malformed.
ShardManifest readShardManifest(const std::filesystem::path& dir);

// Checks that `manifests` are the N shards of one run, each exactly once, and that together
// they hold every item once; returns them ordered by K. Throws InputError naming the folder of
// a repeated or foreign shard, or the K/N of a missing one.
std::vector<ShardManifest> checkShardSet(std::vector<ShardManifest> manifests);

// The items of a checked set, ordered by index (the unsharded run's order).
std::vector<ShardItem> mergedItems(const std::vector<ShardManifest>& shards);

}  // namespace dingdent::cluster
