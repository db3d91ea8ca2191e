// dingdent experiment EXPERIMENT.yaml [--jobs N] [--output DIR]: every chain x scan set x sweep
// point of the experiment, each scan in its own `dingdent run` worker process (N at a time; a
// crash is one failed run), resumable, scored against the truths, tabulated into
// results.csv / results_scans.csv / results.md, and for one-parameter sweeps plotted to
// recall_precision.png. See modules/experiment. With --shard K/N only that shard's runs, and
// OUTPUT/shard.json instead of the tables; `dingdent merge` makes the tables (docs/deployment.md).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "commands.h"
#include "experiment_command.h"
#include "text_file.h"
#include "dingdent/cluster/shard.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/common/stop_signals.h"
#include "dingdent/common/temporary_output.h"
#include "dingdent/experiment/experiment_runner.h"
#include "dingdent/experiment/experiment_spec.h"
#include "dingdent/experiment/result_table.h"
#include "dingdent/experiment/run_shards.h"
#include "dingdent/experiment/sweep_plot.h"
#include "dingdent/pipeline/scan_run.h"
#include "dingdent/viz/run_index.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

// Atomically: a table is complete or absent, also when a stop signal arrives meanwhile.
void writeFile(const fs::path& path, const std::string& text) {
  TemporaryOutput temporary(temporaryPathFor(path, true));
  {
    std::ofstream out(temporary.path(), std::ios::binary);
    out << text;
    if (!out) throw InputError(path.string(), "cannot write");
  }
  temporary.commit([&] { fs::rename(temporary.path(), path); });
}

// OUT_DIR/index.html: a row per run (chain/point/set/scan) linking its report.html.
void writeIndex(const experiment::ExperimentResult& result) {
  std::vector<viz::IndexEntry> entries;
  for (std::size_t i = 0; i < result.plan.runs.size(); ++i) {
    const auto& run = result.plan.runs[i];
    const auto& outcome = result.outcomes[i];
    const std::string status = outcome.status == experiment::RunStatus::Failed ? "failed"
                               : outcome.status == experiment::RunStatus::Resumed ? "resumed" : "ok";
    entries.push_back({fs::relative(run.dir, result.output_dir / "runs").generic_string(), run.dir, status, outcome.error});
  }
  try {
    viz::writeRunIndex(result.output_dir, "experiment " + result.spec.name, entries);
  } catch (const std::exception& e) {
    log::warn(std::string("experiment: index.html not written: ") + e.what());
  }
}

// A shard's end: OUTPUT/shard.json lists its runs and how each ended. Exit 0 when the shard
// ran all of them, failed or not (the failures are the merge's to report, with exit 1), so a
// job scheduler's "after ok" dependency means "every shard finished".
int finishShard(const ExperimentArgs& args, const experiment::ExperimentResult& result, const fs::path& out) {
  cluster::ShardManifest manifest;
  manifest.kind = "experiment";
  manifest.source = fs::absolute(args.file).lexically_normal().string();
  manifest.fingerprint = experimentFingerprint(args.file);
  manifest.shard = cluster::parseShard(args.shard);
  manifest.total = result.plan.runs.size();
  for (std::size_t i = 0; i < result.plan.runs.size(); ++i) {
    if (!result.selected[i]) continue;
    const experiment::RunOutcome& o = result.outcomes[i];
    const bool failed = o.status == experiment::RunStatus::Failed;
    manifest.items.push_back({i, experiment::runId(result.plan.runs[i], out), failed ? "failed" : "ok", failed ? o.error : "", o.ran});
  }
  cluster::writeShardManifest(out, manifest);
  std::printf("shard %s: %zu of %zu runs: %zu run now, %zu resumed, %zu failed\nmanifest: %s\n", manifest.shard.text().c_str(),
              manifest.items.size(), manifest.total, result.executed, result.resumed, result.failed,
              (out / cluster::kShardManifestName).string().c_str());
  return 0;
}

}  // namespace

int runExperiment(const ExperimentArgs& args) {
  if (args.jobs < 1 || args.jobs > 256) throw InputError("--jobs", "must be 1..256");
  const experiment::ExperimentSpec spec = experiment::loadExperimentFile(args.file);
  const fs::path out = args.output.empty() ? fs::path("out") / ("experiment-" + spec.name) : fs::path(args.output);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("experiment", "cannot find the dingdent executable (" + ec.message() + ")");

  experiment::ExperimentRunner runner;
  runner.setExecutable(self);
  runner.setJobs(args.jobs);
  runner.setDefaultChain(pipeline::defaultChainYaml());
  if (!args.shard.empty()) runner.setShard(cluster::parseShard(args.shard));
  if (args.merging) runner.setMergedRuns(args.merged);
  const experiment::ExperimentResult result = runner.run(spec, out);
  // Stopped (SIGTERM, SIGINT, SIGHUP): the runs cut short would be tabled as failures. The stop
  // thread ends the process; the runs that finished are resumed by the next call.
  if (stop::requested()) stop::waitIfStopping();
  if (!args.shard.empty()) return finishShard(args, result, out);

  std::string plot_md;
  const std::vector<experiment::PlotSeries> series = experiment::plotSeries(result);
  if (series.empty()) {
    plot_md = "_No plot: not a one-parameter sweep._";
  } else if (args.no_plot) {
    plot_md = "_No plot: --no-plot was given._";
  } else {
    experiment::SweepPlot plot;
    plot.setTitle(spec.name + ": recall and precision");
    plot.setXLabel(experiment::plotXLabel(result));
    plot.setSeries(series);
    const experiment::PlotOutcome outcome = plot.render(out / "recall_precision.png");
    if (outcome.written) plot_md = "![recall and precision against " + experiment::plotXLabel(result) + "](recall_precision.png)";
    else {
      plot_md = "_No plot: " + outcome.problem + "._";
      log::warn("experiment: plot skipped: " + outcome.problem);
    }
  }
  const std::string md = experiment::resultsMarkdown(result, plot_md);
  writeFile(out / "results.md", md);
  writeFile(out / "results.csv", experiment::summaryCsv(result));
  writeFile(out / "results_scans.csv", experiment::scanCsv(result));
  writeIndex(result);
  std::printf("%s\n%zu runs: %zu run now, %zu resumed, %zu failed\nresults: %s\n", md.c_str(), result.plan.runs.size(),
              result.executed, result.resumed, result.failed, (out / "results.md").string().c_str());
  return result.failed > 0 ? 1 : 0;
}

std::string experimentFingerprint(const std::string& experiment_file) {
  return readWholeFile(experiment_file) + "\n--- built-in default chain ---\n" + pipeline::defaultChainYaml();
}

void addExperimentCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<ExperimentArgs>();
  CLI::App* cmd = app.add_subcommand("experiment", "run an experiment: chains x scan sets x parameter sweeps, scored and tabulated (exit 1: some runs failed)");
  cmd->add_option("file", args->file, "experiment YAML (see config/experiments/)")->required();
  cmd->add_option("-j,--jobs", args->jobs, "worker processes at a time")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "output folder (default: out/experiment-<name>); finished runs in it are reused");
  cmd->add_flag("--no-plot", args->no_plot, "do not render the recall/precision plot");
  cmd->add_option("--shard", args->shard,
                  "K/N: only the K-th of N parts of the runs (K 0-based, as SLURM_ARRAY_TASK_ID); "
                  "writes OUTPUT/shard.json, `dingdent merge` makes the tables");
  cmd->callback([args, &action] { action = [args] { return runExperiment(*args); }; });
}

}  // namespace dingdent::app
