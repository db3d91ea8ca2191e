#include "dingdent/experiment/experiment_runner.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/evaluation/detection_report.h"
#include "dingdent/evaluation/evaluation_json.h"
#include "dingdent/evaluation/ground_truth.h"
#include "dingdent/experiment/chain_variant.h"
#include "dingdent/experiment/process_pool.h"
#include "dingdent/experiment/run_shards.h"

namespace dingdent::experiment {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "cannot open");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw InputError(path.string(), "cannot write");
}

std::string number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

std::string lastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  return last;
}

// The value at "stage-name:dotted.key" in a report's stages list.
double reportValue(const json& report, const std::string& address) {
  const auto colon = address.find(':');
  const std::string stage = address.substr(0, colon);
  std::string key = address.substr(colon + 1);
  for (const json& entry : report.value("stages", json::array())) {
    if (entry.value("name", std::string()) != stage) continue;
    const json* node = &entry;
    std::size_t start = 0;
    while (start <= key.size()) {
      const auto dot = key.find('.', start);
      const std::string part = key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (!node->is_object() || !node->contains(part)) throw InputError(address, "not in the base run's report");
      node = &(*node)[part];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    if (!node->is_number()) throw InputError(address, "is not a number in the base run's report");
    return node->get<double>();
  }
  throw InputError(address, "no stage '" + stage + "' in the base run's report");
}

struct Prepared {
  std::vector<std::string> args;  // after the executable
  std::string chain_text;
  evaluation::GroundTruth truth;
};

// The chains' files, one per chain, in OUTPUT/chains/ (a worker checks its chain as it
// loads it), and their texts (recorded with each run, so that a resumed run is the same).
struct ChainFiles {
  std::vector<fs::path> files;
  std::vector<std::string> texts;
};

ChainFiles writeChainFiles(const ExperimentSpec& spec, const fs::path& output_dir, const std::string& default_chain) {
  ChainFiles chains;
  for (const ChainSpec& c : spec.chains) {
    const std::string base = c.config.empty() ? default_chain : readText(c.config);
    const std::string source = c.config.empty() ? std::string("the built-in default chain") : c.config.filename().string();
    const std::string text = makeChainVariant(base, source, c);
    const fs::path file = fs::absolute(output_dir / "chains" / (c.name + ".yaml"));
    writeText(file, text);
    chains.files.push_back(file);
    chains.texts.push_back(text);
  }
  return chains;
}

// The truths a run is scored against, counted into its outcome before it runs: a run that
// fails later keeps them, all missed.
void countTruths(const evaluation::GroundTruth& truth, RunOutcome& outcome) {
  outcome.metrics.truths = truth.deformations.size();
  outcome.target.metrics.truths = 0;
  for (const auto& d : truth.deformations) {
    if (evaluation::inTargetScope(d, truth)) ++outcome.target.metrics.truths;
    else ++outcome.target.out_of_scope_truths;
  }
  outcome.certainties.assign(truth.deformations.size(), std::numeric_limits<double>::quiet_NaN());
}

// An offset sweep's value k of `point`: the base run's reported value plus the point's offset
// (`value`), clamped; noted in outcome.resolved. Throws when the base run failed.
std::string resolveOffset(const RunPlan& plan, const PlannedRun& run, const SweepPoint& point, std::size_t k,
                          const std::string& value, const std::vector<RunOutcome>& outcomes, RunOutcome& outcome) {
  const RunOutcome& base = outcomes[*run.base_run];
  if (base.status == RunStatus::Failed) throw InputError(run.scan.name, "its base run failed: " + base.error);
  const json report = json::parse(readText(plan.runs[*run.base_run].dir / "report.json"));
  const double v = std::clamp(reportValue(report, point.offset_from[k]) + std::strtod(value.c_str(), nullptr),
                              point.clamp[k].first, point.clamp[k].second);
  const std::string resolved = number(v);
  const auto dot = point.values[k].first.rfind('.');
  outcome.resolved += (outcome.resolved.empty() ? "" : ", ") + point.values[k].first.substr(dot + 1) + "=" + resolved;
  return resolved;
}

// The worker's command line after the executable: the scan, the operator's size range and
// viewpoint from its truth, the chain, and the chain's and the point's overrides.
std::vector<std::string> workerArgs(const ExperimentSpec& spec, const RunPlan& plan, const PlannedRun& run,
                                    const evaluation::GroundTruth& truth, const ChainFiles& chains,
                                    const std::vector<RunOutcome>& outcomes, RunOutcome& outcome) {
  const SweepPoint& point = plan.points[run.point];
  const double min_size = truth.min_size_mm > 0 ? truth.min_size_mm : 5.0;
  const double max_size = truth.max_size_mm > 0 ? truth.max_size_mm : 50.0;
  std::vector<std::string> args = {"-q", "run", fs::absolute(run.scan.scan).string(), "--output",
                                   fs::absolute(run.dir).string(), "--min-size", number(min_size), "--max-size",
                                   number(max_size), "--config", chains.files[run.chain].string()};
  if (truth.viewpoint) {
    const auto& v = *truth.viewpoint;
    args.push_back("--viewpoint");
    args.push_back(number(v.x()) + "," + number(v.y()) + "," + number(v.z()));
  }
  for (const std::string& s : spec.chains[run.chain].set) args.insert(args.end(), {"--set", s});
  for (const std::string& s : point.set) args.insert(args.end(), {"--set", s});
  for (std::size_t k = 0; k < point.values.size(); ++k) {
    std::string value = point.values[k].second;
    if (!point.offset_from[k].empty()) value = resolveOffset(plan, run, point, k, value, outcomes, outcome);
    args.insert(args.end(), {"--set", point.values[k].first + "=" + value});
  }
  return args;
}

// Reads run i's truth and makes its command line into p; false, with the outcome failed and
// why, when it cannot run.
bool prepareRun(const ExperimentSpec& spec, const RunPlan& plan, std::size_t i, const ChainFiles& chains,
                std::vector<RunOutcome>& outcomes, Prepared& p) {
  const PlannedRun& run = plan.runs[i];
  RunOutcome& outcome = outcomes[i];
  try {
    p.truth = evaluation::readGroundTruth(run.scan.truth.string());
    countTruths(p.truth, outcome);
    if (run.scan.scan.empty()) throw InputError(run.scan.truth.string(), "no scan file " + run.scan.name + ".<ply|pcd|obj|stl|xyz> beside it");
    p.args = workerArgs(spec, plan, run, p.truth, chains, outcomes, outcome);
    p.chain_text = chains.texts[run.chain];
    return true;
  } catch (const std::exception& e) {
    outcome.status = RunStatus::Failed;
    outcome.error = e.what();
    return false;
  }
}

// Scores a finished run; throws when its report cannot be read. `write`: also writes its
// evaluation.json and experiment_run.json (the record a later call resumes from).
void scoreRun(const PlannedRun& run, const Prepared& p, const evaluation::DetectionMatcher& matcher, RunOutcome& outcome,
              bool write) {
  const fs::path report_path = run.dir / "report.json";
  const evaluation::DetectionReport report = evaluation::readDetectionReport(report_path.string());
  const json raw = json::parse(readText(report_path));
  outcome.rejected = raw.value("rejected", json::array()).size();
  outcome.seconds = 0.0;
  for (const json& s : raw.value("stages", json::array())) outcome.seconds += s.value("ms", 0.0) / 1000.0;
  const evaluation::EvaluationResult eval = matcher.match(p.truth, report.detections);
  outcome.metrics = eval.metrics;
  outcome.target = eval.target;
  for (const evaluation::Match& m : eval.matches) outcome.certainties[m.truth] = report.detections[m.detection].certainty;
  if (write) {
    writeText(run.dir / "evaluation.json", evaluation::evaluationToJson(eval, p.truth, report.detections).dump(2) + "\n");
    json record{{"args", p.args}, {"chain", p.chain_text}, {"resolved", outcome.resolved}};
    writeText(run.dir / "experiment_run.json", record.dump(2) + "\n");
  }
}

// Whether an earlier call finished this run with the same command and chain (then it is
// scored from its files, not run again).
bool finishedBefore(const PlannedRun& run, const Prepared& p, const evaluation::DetectionMatcher& matcher,
                    RunOutcome& outcome) {
  try {
    if (!fs::exists(run.dir / "report.json") || !fs::exists(run.dir / "evaluation.json")) return false;
    const json record = json::parse(readText(run.dir / "experiment_run.json"));
    if (record.at("args") != json(p.args) || record.at("chain") != p.chain_text) return false;
    scoreRun(run, p, matcher, outcome, false);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// A finished worker's outcome: scored when it exited 0, otherwise failed with why (how it
// ended and the last line of its log).
void recordWorker(const ProcessResult& r, const std::string& log_file, const PlannedRun& run, const Prepared& p,
                  const evaluation::DetectionMatcher& matcher, RunOutcome& outcome) {
  if (r.ok()) {
    try {
      scoreRun(run, p, matcher, outcome, true);
      outcome.status = RunStatus::Done;
    } catch (const std::exception& e) {
      outcome.status = RunStatus::Failed;
      outcome.error = e.what();
    }
  } else {
    outcome.status = RunStatus::Failed;
    const std::string last = lastLine(log_file);
    outcome.error = !r.error.empty() ? r.error
                    : r.signal    ? "worker killed by signal " + std::to_string(r.signal)
                                  : "dingdent run exited " + std::to_string(r.exit_code);
    if (!last.empty() && r.error.empty()) outcome.error += ": " + last;
  }
  if (outcome.status == RunStatus::Failed) log::warn("experiment: " + run.scan.name + ": " + outcome.error);
}

// Merge mode: a run a shard finished is scored from its copied folder (and its records are
// rewritten for this folder, so that a later unsharded call resumes it); a run a shard failed
// keeps the shard's error. The chain it ran must be this merge's.
void recordMerged(const cluster::ShardItem& item, const PlannedRun& run, const Prepared& p,
                  const evaluation::DetectionMatcher& matcher, RunOutcome& outcome) {
  outcome.ran = item.ran;
  if (item.status == "failed") {
    outcome.status = RunStatus::Failed;
    outcome.error = item.error;
    return;
  }
  try {
    const json record = json::parse(readText(run.dir / "experiment_run.json"));
    if (record.at("chain") != p.chain_text) throw InputError((run.dir / "experiment_run.json").string(), "was run with another chain");
    scoreRun(run, p, matcher, outcome, true);
    outcome.status = item.ran ? RunStatus::Done : RunStatus::Resumed;
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(run.dir.string(), std::string("a shard's finished run cannot be read: ") + e.what());
  }
}

void checkMergedIds(const RunPlan& plan, const fs::path& output_dir, const std::vector<cluster::ShardItem>& items) {
  if (items.size() != plan.runs.size())
    throw InputError("merge", "the shards hold " + std::to_string(items.size()) + " runs, the experiment plans " +
                                  std::to_string(plan.runs.size()));
  for (std::size_t i = 0; i < items.size(); ++i)
    if (items[i].id != runId(plan.runs[i], output_dir))
      throw InputError("merge", "the shards' run " + std::to_string(i) + " is " + items[i].id + ", the experiment's is " +
                                    runId(plan.runs[i], output_dir));
}

}  // namespace

ExperimentResult ExperimentRunner::run(const ExperimentSpec& spec, const fs::path& output_dir) const {
  ExperimentResult result;
  result.spec = spec;
  result.output_dir = output_dir;
  result.plan = planExperiment(spec, output_dir);
  const RunPlan& plan = result.plan;
  result.outcomes.resize(plan.runs.size());
  result.selected = merging_ ? std::vector<bool>(plan.runs.size(), true) : shardRuns(plan, shard_);
  if (merging_) checkMergedIds(plan, output_dir, merged_);

  std::error_code ec;
  fs::create_directories(output_dir / "chains", ec);
  if (ec) throw InputError(output_dir.string(), "cannot create the output folder (" + ec.message() + ")");
  const ChainFiles chains = writeChainFiles(spec, output_dir, default_chain_);

  std::vector<Prepared> prepared(plan.runs.size());
  evaluation::DetectionMatcher matcher;
  matcher.setTolerance(spec.tolerance_mm);
  ProcessPool pool;
  pool.setJobs(jobs_);
  // Workers need no display; without one `dingdent run` also skips its inspection report.
  pool.setUnsetEnvironment({"DISPLAY", "WAYLAND_DISPLAY"});
  // Wave 0: runs that need nothing; wave 1: offset sweeps, after their base runs.
  for (int wave = 0; wave < 2; ++wave) {
    std::vector<std::size_t> todo;
    std::vector<ProcessJob> jobs;
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (plan.runs[i].base_run.has_value() != (wave == 1) || !result.selected[i]) continue;
      if (!prepareRun(spec, plan, i, chains, result.outcomes, prepared[i])) continue;
      if (merging_) {
        recordMerged(merged_[i], plan.runs[i], prepared[i], matcher, result.outcomes[i]);
        continue;
      }
      if (finishedBefore(plan.runs[i], prepared[i], matcher, result.outcomes[i])) {
        result.outcomes[i].status = RunStatus::Resumed;
        continue;
      }
      fs::create_directories(plan.runs[i].dir.parent_path(), ec);
      ProcessJob job;
      job.argv.push_back(exe_.string());
      job.argv.insert(job.argv.end(), prepared[i].args.begin(), prepared[i].args.end());
      job.log = plan.runs[i].dir.string() + ".log";
      todo.push_back(i);
      jobs.push_back(std::move(job));
    }
    log::Progress progress("experiment " + spec.name + (wave ? " (offset sweeps)" : ""), jobs.size());
    std::size_t done = 0;
    pool.run(jobs, [&](std::size_t j, const ProcessResult& r) {
      const std::size_t i = todo[j];
      ++result.executed;
      result.outcomes[i].ran = true;
      recordWorker(r, jobs[j].log, plan.runs[i], prepared[i], matcher, result.outcomes[i]);
      progress.update(++done);
    });
    progress.finish();
  }
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    if (!result.selected[i]) continue;
    if (merging_ && result.outcomes[i].ran) ++result.executed;  // by the shards, counted as the unsharded call would
    if (result.outcomes[i].status == RunStatus::Resumed) ++result.resumed;
    if (result.outcomes[i].status == RunStatus::Failed) ++result.failed;
  }
  return result;
}

}  // namespace dingdent::experiment
