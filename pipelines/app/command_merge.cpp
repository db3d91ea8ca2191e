// dingdent merge SHARD_DIR... --output DIR: the shard folders of one `experiment --shard K/N`
// or `batch --shard K/N` run combined into DIR as the unsharded run would have written it:
// the run folders and logs copied, then an experiment's tables (results.csv,
// results_scans.csv, results.md, the plot) made by the experiment command itself from them,
// or a batch's summary.csv from the shards' rows in the unsharded order. Every shard must be
// there exactly once, from the same run (each folder's shard.json, cluster/shard_manifest.h);
// otherwise exit 2 naming the missing or repeated shard. Exit 1: some runs failed.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "batch_support.h"
#include "commands.h"
#include "experiment_command.h"
#include "text_file.h"
#include "dingdent/cluster/shard_manifest.h"
#include "dingdent/common/error.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

struct MergeArgs {
  std::vector<std::string> shards;
  std::string output;
  bool no_plot = false;
};

// A folder or file of a shard into the merged folder, replacing what was there.
void copyIntoMerge(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (!fs::exists(from, ec)) return;  // a run that failed before it wrote anything
  fs::create_directories(to.parent_path(), ec);
  if (fs::is_directory(from, ec)) fs::remove_all(to, ec);
  fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing, ec);
  if (ec) throw InputError(to.string(), "cannot copy " + from.string() + " here: " + ec.message());
}

void copyItems(const std::vector<cluster::ShardManifest>& shards, const fs::path& out) {
  for (const cluster::ShardManifest& m : shards)
    for (const cluster::ShardItem& item : m.items) {
      copyIntoMerge(m.dir / item.id, out / item.id);
      copyIntoMerge(m.dir / (item.id + ".log"), out / (item.id + ".log"));
    }
}

int mergeExperiment(const std::vector<cluster::ShardManifest>& shards, const MergeArgs& args) {
  const std::string& file = shards.front().source;
  if (experimentFingerprint(file) != shards.front().fingerprint)
    throw InputError(file, "has changed since the shards ran, or this dingdent's built-in default chain differs from theirs");
  ExperimentArgs experiment;
  experiment.file = file;
  experiment.output = args.output;
  experiment.no_plot = args.no_plot;
  experiment.merged = cluster::mergedItems(shards);
  experiment.merging = true;
  copyItems(shards, args.output);
  return runExperiment(experiment);
}

// A shard's summary.csv rows, one per item of its manifest, in its order.
std::vector<std::string> summaryRows(const cluster::ShardManifest& m) {
  const fs::path path = m.dir / "summary.csv";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "missing");
  std::string line;
  std::getline(in, line);
  if (line + "\n" != kSummaryHeader) throw InputError(path.string(), "is not a batch summary (header: " + line + ")");
  std::vector<std::string> rows;
  while (std::getline(in, line))
    if (!line.empty()) rows.push_back(line + "\n");
  if (rows.size() != m.items.size())
    throw InputError(path.string(), std::to_string(rows.size()) + " rows for the " + std::to_string(m.items.size()) +
                                        " scans of its shard.json");
  return rows;
}

int mergeBatch(const std::vector<cluster::ShardManifest>& shards, const MergeArgs& args) {
  const std::vector<cluster::ShardItem> items = cluster::mergedItems(shards);
  std::vector<std::string> rows(items.size());
  for (const cluster::ShardManifest& m : shards) {
    const std::vector<std::string> own = summaryRows(m);
    for (std::size_t j = 0; j < own.size(); ++j) rows[m.items[j].index] = own[j];
  }
  copyItems(shards, args.output);
  std::string text = kSummaryHeader;
  std::size_t failed = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    text += rows[i];
    failed += items[i].status == "failed";
  }
  writeTextAtomically(fs::path(args.output) / "summary.csv", text);
  std::printf("%zu scans from %zu shards: %zu failed; summary: %s\n", items.size(), shards.size(), failed,
              (fs::path(args.output) / "summary.csv").string().c_str());
  return failed ? 1 : 0;
}

int runMerge(const MergeArgs& args) {
  std::vector<cluster::ShardManifest> manifests;
  std::error_code ec;
  for (const std::string& dir : args.shards) {
    if (fs::equivalent(dir, args.output, ec)) throw InputError(args.output, "is one of the shard folders");
    manifests.push_back(cluster::readShardManifest(dir));
  }
  const std::vector<cluster::ShardManifest> shards = cluster::checkShardSet(std::move(manifests));
  fs::create_directories(args.output, ec);
  if (!fs::is_directory(args.output, ec)) throw InputError(args.output, "cannot create the folder: " + ec.message());
  if (shards.front().kind == "experiment") return mergeExperiment(shards, args);
  if (shards.front().kind == "batch") return mergeBatch(shards, args);
  throw InputError((shards.front().dir / cluster::kShardManifestName).string(), "unknown kind '" + shards.front().kind + "'");
}

}  // namespace

void addMergeCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "combine the shard folders of one `experiment --shard` or `batch --shard` run into one output (exit 2: a shard missing or twice)");
  cmd->add_option("shard_dirs", args->shards, "the shard folders (each with its shard.json), in any order")->required();
  cmd->add_option("-o,--output", args->output, "the merged folder: what the unsharded run would have written")->required();
  cmd->add_flag("--no-plot", args->no_plot, "experiment: do not render the recall/precision plot");
  cmd->callback([args, &action] { action = [args] { return runMerge(*args); }; });
}

}  // namespace dingdent::app
