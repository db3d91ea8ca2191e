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

}  // namespace

ExperimentResult ExperimentRunner::run(const ExperimentSpec& spec, const fs::path& output_dir) const {
  ExperimentResult result;
  result.spec = spec;
  result.output_dir = output_dir;
  result.plan = planExperiment(spec, output_dir);
  const RunPlan& plan = result.plan;
  result.outcomes.resize(plan.runs.size());

  std::error_code ec;
  fs::create_directories(output_dir / "chains", ec);
  if (ec) throw InputError(output_dir.string(), "cannot create the output folder (" + ec.message() + ")");
  // One chain file per chain, checked by a worker when it loads it.
  std::vector<fs::path> chain_files;
  std::vector<std::string> chain_texts;
  for (const ChainSpec& c : spec.chains) {
    const std::string base = c.config.empty() ? default_chain_ : readText(c.config);
    const std::string source = c.config.empty() ? std::string("the built-in default chain") : c.config.filename().string();
    const std::string text = makeChainVariant(base, source, c);
    const fs::path file = fs::absolute(output_dir / "chains" / (c.name + ".yaml"));
    writeText(file, text);
    chain_files.push_back(file);
    chain_texts.push_back(text);
  }

  std::vector<Prepared> prepared(plan.runs.size());
  std::vector<bool> ready(plan.runs.size(), false);
  auto prepare = [&](std::size_t i) {
    const PlannedRun& run = plan.runs[i];
    const SweepPoint& point = plan.points[run.point];
    RunOutcome& outcome = result.outcomes[i];
    Prepared& p = prepared[i];
    try {
      p.truth = evaluation::readGroundTruth(run.scan.truth.string());
      outcome.metrics.truths = p.truth.deformations.size();
      outcome.target.metrics.truths = 0;
      for (const auto& d : p.truth.deformations) {
        if (evaluation::inTargetScope(d, p.truth)) ++outcome.target.metrics.truths;
        else ++outcome.target.out_of_scope_truths;
      }
      outcome.certainties.assign(p.truth.deformations.size(), std::numeric_limits<double>::quiet_NaN());
      if (run.scan.scan.empty()) throw InputError(run.scan.truth.string(), "no scan file " + run.scan.name + ".<ply|pcd|obj|stl|xyz> beside it");
      const double min_size = p.truth.min_size_mm > 0 ? p.truth.min_size_mm : 5.0;
      const double max_size = p.truth.max_size_mm > 0 ? p.truth.max_size_mm : 50.0;
      p.args = {"-q", "run", fs::absolute(run.scan.scan).string(), "--output", fs::absolute(run.dir).string(),
                "--min-size", number(min_size), "--max-size", number(max_size), "--config", chain_files[run.chain].string()};
      if (p.truth.viewpoint) {
        const auto& v = *p.truth.viewpoint;
        p.args.push_back("--viewpoint");
        p.args.push_back(number(v.x()) + "," + number(v.y()) + "," + number(v.z()));
      }
      for (const std::string& s : spec.chains[run.chain].set) p.args.insert(p.args.end(), {"--set", s});
      for (const std::string& s : point.set) p.args.insert(p.args.end(), {"--set", s});
      for (std::size_t k = 0; k < point.values.size(); ++k) {
        std::string value = point.values[k].second;
        if (!point.offset_from[k].empty()) {
          const RunOutcome& base = result.outcomes[*run.base_run];
          if (base.status == RunStatus::Failed) throw InputError(run.scan.name, "its base run failed: " + base.error);
          const json report = json::parse(readText(plan.runs[*run.base_run].dir / "report.json"));
          const double v = std::clamp(reportValue(report, point.offset_from[k]) + std::strtod(value.c_str(), nullptr),
                                      point.clamp[k].first, point.clamp[k].second);
          value = number(v);
          const auto dot = point.values[k].first.rfind('.');
          outcome.resolved += (outcome.resolved.empty() ? "" : ", ") + point.values[k].first.substr(dot + 1) + "=" + value;
        }
        p.args.insert(p.args.end(), {"--set", point.values[k].first + "=" + value});
      }
      p.chain_text = chain_texts[run.chain];
      ready[i] = true;
    } catch (const std::exception& e) {
      outcome.status = RunStatus::Failed;
      outcome.error = e.what();
    }
  };

  evaluation::DetectionMatcher matcher;
  matcher.setTolerance(spec.tolerance_mm);
  // Scores a finished run; false (with the outcome failed) when its report cannot be read.
  auto score = [&](std::size_t i, bool write) {
    const PlannedRun& run = plan.runs[i];
    RunOutcome& outcome = result.outcomes[i];
    const fs::path report_path = run.dir / "report.json";
    const evaluation::DetectionReport report = evaluation::readDetectionReport(report_path.string());
    const json raw = json::parse(readText(report_path));
    outcome.rejected = raw.value("rejected", json::array()).size();
    outcome.seconds = 0.0;
    for (const json& s : raw.value("stages", json::array())) outcome.seconds += s.value("ms", 0.0) / 1000.0;
    const evaluation::EvaluationResult eval = matcher.match(prepared[i].truth, report.detections);
    outcome.metrics = eval.metrics;
    outcome.target = eval.target;
    for (const evaluation::Match& m : eval.matches) outcome.certainties[m.truth] = report.detections[m.detection].certainty;
    if (write) {
      writeText(run.dir / "evaluation.json", evaluation::evaluationToJson(eval, prepared[i].truth, report.detections).dump(2) + "\n");
      json record{{"args", prepared[i].args}, {"chain", prepared[i].chain_text}, {"resolved", outcome.resolved}};
      writeText(run.dir / "experiment_run.json", record.dump(2) + "\n");
    }
  };
  auto finished = [&](std::size_t i) {
    const PlannedRun& run = plan.runs[i];
    try {
      if (!fs::exists(run.dir / "report.json") || !fs::exists(run.dir / "evaluation.json")) return false;
      const json record = json::parse(readText(run.dir / "experiment_run.json"));
      if (record.at("args") != json(prepared[i].args) || record.at("chain") != prepared[i].chain_text) return false;
      score(i, false);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };

  ProcessPool pool;
  pool.setJobs(jobs_);
  // Workers need no display; without one `dingdent run` also skips its inspection report.
  pool.setUnsetEnvironment({"DISPLAY", "WAYLAND_DISPLAY"});
  // Wave 0: runs that need nothing; wave 1: offset sweeps, after their base runs.
  for (int wave = 0; wave < 2; ++wave) {
    std::vector<std::size_t> todo;
    std::vector<ProcessJob> jobs;
    for (std::size_t i = 0; i < plan.runs.size(); ++i) {
      if (plan.runs[i].base_run.has_value() != (wave == 1)) continue;
      prepare(i);
      if (!ready[i]) continue;
      if (finished(i)) {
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
      RunOutcome& outcome = result.outcomes[i];
      ++result.executed;
      if (r.ok()) {
        try {
          score(i, true);
          outcome.status = RunStatus::Done;
        } catch (const std::exception& e) {
          outcome.status = RunStatus::Failed;
          outcome.error = e.what();
        }
      } else {
        outcome.status = RunStatus::Failed;
        const std::string last = lastLine(jobs[j].log);
        outcome.error = !r.error.empty() ? r.error
                        : r.signal    ? "worker killed by signal " + std::to_string(r.signal)
                                      : "dingdent run exited " + std::to_string(r.exit_code);
        if (!last.empty() && r.error.empty()) outcome.error += ": " + last;
      }
      if (outcome.status == RunStatus::Failed) log::warn("experiment: " + plan.runs[i].scan.name + ": " + outcome.error);
      progress.update(++done);
    });
    progress.finish();
  }
  for (const RunOutcome& o : result.outcomes) {
    if (o.status == RunStatus::Resumed) ++result.resumed;
    if (o.status == RunStatus::Failed) ++result.failed;
  }
  return result;
}

}  // namespace dingdent::experiment
