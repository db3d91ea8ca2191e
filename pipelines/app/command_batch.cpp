// dingdent batch INPUT_DIR --output OUT_DIR [--jobs N] [run's options]: every scan of a folder,
// N at a time, each in its own process (`/proc/self/exe run ...`), so a crash or an
// out-of-memory kill is one failed scan and the rest continue. Resumable: a scan whose
// OUT_DIR/<stem>/report.json exists is skipped. OUT_DIR/summary.csv lists every scan,
// OUT_DIR/index.html links each scan's report.html with a thumbnail; each scan's log is
// OUT_DIR/<stem>.log. Exit 0: all ok, 1: some failed, 2: bad arguments.
// --shard K/N: every N-th scan from the K-th, and OUT_DIR/shard.json for `dingdent merge`;
// --watch IN_DIR: the scans a scanner drops into a folder, as they come (batch_watch.h).
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "batch_support.h"
#include "batch_watch.h"
#include "commands.h"
#include "dingdent/cluster/shard.h"
#include "dingdent/cluster/shard_manifest.h"
#include "dingdent/common/error.h"
#include "dingdent/common/stop_signals.h"
#include "dingdent/viz/run_index.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

// What every shard of one batch must share: the options each scan runs with, except the
// memory budget and the thread count, which follow each node's RAM and cores (neither changes
// a result).
std::string batchFingerprint(const BatchSetup& setup) {
  std::string text;
  const auto& args = setup.run_args;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--max-memory" || args[i] == "--threads") ++i;
    else text += args[i] + "\n";
  }
  return text;
}

// A shard's scans (every N-th of the sorted list, from the K-th), and the manifest that says so.
std::vector<ScanJob> keepShard(std::vector<ScanJob> all, const BatchArgs& a, const BatchSetup& setup,
                               cluster::ShardManifest& manifest) {
  manifest.kind = "batch";
  manifest.source = fs::absolute(setup.input_dir).lexically_normal().string();
  manifest.fingerprint = batchFingerprint(setup);
  manifest.shard = cluster::parseShard(a.shard);
  manifest.total = all.size();
  std::vector<ScanJob> mine;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (!manifest.shard.owns(i)) continue;
    manifest.items.push_back({i, all[i].name, "", ""});  // the output folder's name, which merge copies
    mine.push_back(all[i]);
  }
  return mine;
}

// OUT_DIR/index.html: a row per scan linking its report.html. A problem is a warning: the
// scans' results stand without it.
void writeIndex(const fs::path& out_dir, const std::vector<ScanJob>& jobs) {
  std::vector<viz::IndexEntry> entries;
  for (const auto& j : jobs) entries.push_back({j.input.filename().string(), out_dir / j.name, j.status, j.error});
  try {
    viz::writeRunIndex(out_dir, "batch " + fs::absolute(out_dir).lexically_normal().filename().string(), entries);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dingdent: warning: index.html not written: %s\n", e.what());
  }
}

int runBatch(const BatchArgs& a) {
  if (!a.watch_dir.empty()) {
    if (!a.input_dir.empty()) throw InputError("--watch", "give the folder to watch or INPUT_DIR, not both");
    if (!a.shard.empty()) throw InputError("--watch", "a watched folder cannot be sharded (--shard)");
    return watchFolder(a, setupBatch(a, a.watch_dir));
  }
  if (a.input_dir.empty()) throw InputError("batch", "INPUT_DIR or --watch DIR is required");
  if (!a.shard.empty()) cluster::parseShard(a.shard);  // before the output folder is made
  const BatchSetup setup = setupBatch(a, a.input_dir);
  const fs::path& out_dir = setup.output_dir;
  std::error_code ec;
  cluster::ShardManifest manifest;
  std::vector<ScanJob> jobs = listScans(a.input_dir);
  if (!a.shard.empty()) jobs = keepShard(std::move(jobs), a, setup, manifest);
  std::size_t next = 0, running = 0;
  std::map<pid_t, std::size_t> by_pid;
  while (next < jobs.size() || running > 0) {
    while (next < jobs.size() && running < static_cast<std::size_t>(a.jobs) && !stop::requested()) {  // a stop signal: no new scans
      ScanJob& job = jobs[next++];
      if (fs::exists(out_dir / job.name / "report.json", ec)) {
        job.status = "skipped";
        job.deformations = countDeformations(out_dir / job.name / "report.json");
        continue;
      }
      job.start = std::chrono::steady_clock::now();
      job.pid = startScan(job, setup);
      if (job.pid < 0) {
        job.status = "failed";
        job.error = std::string("cannot start a process: ") + std::strerror(errno);
        continue;
      }
      by_pid[job.pid] = next - 1;
      ++running;
    }
    if (running == 0) continue;
    int status = 0;
    const pid_t done = ::waitpid(-1, &status, 0);
    if (done < 0) {
      if (errno == EINTR) continue;
      break;
    }
    const auto it = by_pid.find(done);
    if (it == by_pid.end()) continue;
    finishScan(jobs[it->second], status, setup);
    by_pid.erase(it);
    --running;
    writeSummary(out_dir, jobs);  // after every scan, so an interrupted batch still has one
  }
  writeSummary(out_dir, jobs);
  writeIndex(out_dir, jobs);
  std::size_t ok = 0, skipped = 0, failed = 0;
  for (const auto& j : jobs) (j.status == "ok" ? ok : j.status == "skipped" ? skipped : failed) += 1;
  std::printf("%zu scan%s: %zu ok, %zu skipped, %zu failed; summary: %s\n", jobs.size(), jobs.size() == 1 ? "" : "s", ok,
              skipped, failed, (out_dir / "summary.csv").string().c_str());
  if (!a.shard.empty()) {
    // The shard ran all its scans: exit 0, so that a scheduler's "after ok" starts the merge,
    // which reports the failures (exit 1).
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      manifest.items[i].status = jobs[i].status;
      manifest.items[i].error = jobs[i].error;
      manifest.items[i].ran = jobs[i].status != "skipped";
    }
    cluster::writeShardManifest(out_dir, manifest);
    return 0;
  }
  return failed ? 1 : 0;
}

}  // namespace

void addBatchCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand("batch", "run the chain on every scan of a folder, N at a time, one process each");
  cmd->add_option("input_dir", args->input_dir, "folder of scans (.pcd .ply .obj .stl .xyz .txt; not recursive)");
  cmd->add_option("--output", args->output_dir, "output folder: <stem>/report.json, <stem>.log, summary.csv")->required();
  cmd->add_option("--jobs,-j", args->jobs, "scans run at the same time")->capture_default_str();
  cmd->add_option("--config", args->config, "chain YAML (default: the built-in default chain)");
  cmd->add_option("--viewpoint", args->viewpoint, "where the scanner stood, X,Y,Z in mm (every scan)");
  cmd->add_option("--min-size", args->min_size, "smallest deformation diameter of interest, mm")->capture_default_str();
  cmd->add_option("--max-size", args->max_size, "largest deformation diameter of interest, mm")->capture_default_str();
  cmd->add_option("--set", args->overrides, "override a parameter: stage.key=value; repeatable");
  cmd->add_option("--units", args->units, "units of the input coordinates")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  cmd->add_option("--progress", args->progress,
                  "json: one JSON line per progress update on stderr (scan_index, scan, stage, fraction, seconds), "
                  "and one as each scan ends (status)")
      ->check(CLI::IsMember({"json"}));
  cmd->add_option("--max-memory", args->max_memory, "memory of the whole batch, shared by the jobs (default: 75% of RAM)");
  cmd->add_option("--shard", args->shard,
                  "K/N: every N-th scan of the sorted list from the K-th (K 0-based, as SLURM_ARRAY_TASK_ID); "
                  "writes OUT_DIR/shard.json for `dingdent merge`");
  cmd->add_option("--watch", args->watch_dir,
                  "process the scans dropped into this folder as they become complete, once each "
                  "(state in OUT_DIR/watch-state.json; ends on SIGTERM/SIGINT or --watch-exit-when-idle)");
  cmd->add_option("--watch-exit-when-idle", args->watch_idle_exit,
                  "--watch: end after this many seconds with nothing to do (0: never)")->capture_default_str();
  cmd->add_option("--watch-ready", args->watch_ready,
                  "--watch: a file is complete when 'stable' (size and time unchanged for --watch-settle) "
                  "or at its 'marker' FILE.done")->check(CLI::IsMember({"stable", "marker"}))->capture_default_str();
  cmd->add_option("--watch-settle", args->watch_settle, "--watch: seconds a file must stay unchanged")->capture_default_str();
  cmd->add_option("--watch-poll", args->watch_poll, "--watch: seconds between looks at the folder")->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runBatch(*args); }; });
}

}  // namespace dingdent::app
