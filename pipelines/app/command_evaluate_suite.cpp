// dingdent evaluate-suite DIR... [--config FILE.yaml] [--jobs N]: runs the chain on every scan
// in each DIR that has a NAME.truth.json (with the truth's operator size range, viewpoint and
// units), scores each, and writes per DIR suite.md and suite.csv (one row per scan and a total
// row, over all truths and over the target scope) and each scan's matches, misses and false
// alarms to runs/NAME/evaluation.json; with one DIR into OUT itself, with several into
// OUT/<DIR name>/. Over all DIRs side by side (train | test): OUT/scores.md (the summary with
// intervals, certainty AUROC and calibration, measurement errors, time and memory, then the
// per-condition tables), OUT/summary.csv, OUT/conditions.csv, OUT/<set>-detections.csv and
// the reliability diagram OUT/reliability.png (corpus_scores.h says what each figure means).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "text_file.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/evaluation/corpus_scores.h"
#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/evaluation_json.h"
#include "dingdent/evaluation/suite_table.h"
#include "dingdent/experiment/process_pool.h"
#include "dingdent/experiment/reliability_plot.h"
#include "dingdent/pipeline/scan_run.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

struct SuiteArgs {
  std::vector<std::string> dirs;
  std::string config, output;
  std::vector<std::string> overrides;
  double tolerance_mm = 2.0;
  bool subprocess = false;
  bool withhold_viewpoint = false;  // the runs decide the outside from the scan alone
  int jobs = 1;
};

struct SuiteScan {
  std::string name;
  fs::path truth_path;
  fs::path scan_path;  // empty when no scan file sits beside the truth
};

std::vector<SuiteScan> findScans(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir.string(), "is not a folder");
  std::vector<SuiteScan> scans;
  const std::string suffix = ".truth.json";
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string file = entry.path().filename().string();
    if (!entry.is_regular_file() || file.size() <= suffix.size() ||
        file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    SuiteScan s;
    s.name = file.substr(0, file.size() - suffix.size());
    s.truth_path = entry.path();
    scans.push_back(s);
  }
  if (scans.empty()) throw InputError(dir.string(), "holds no NAME.truth.json files (make some with dingdent synth)");
  std::sort(scans.begin(), scans.end(), [](const SuiteScan& a, const SuiteScan& b) { return a.name < b.name; });
  return scans;
}

fs::path scanBeside(const SuiteScan& s, const evaluation::GroundTruth& truth) {
  const fs::path dir = s.truth_path.parent_path();
  if (!truth.scan.empty() && fs::exists(dir / truth.scan)) return dir / truth.scan;
  for (const char* ext : {".ply", ".pcd", ".obj", ".stl", ".xyz", ".txt"})
    if (fs::exists(dir / (s.name + ext))) return dir / (s.name + ext);
  return {};
}

std::string formatVector(const Eigen::Vector3d& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.4f,%.4f,%.4f", v.x(), v.y(), v.z());
  return buffer;
}

double minSize(const evaluation::GroundTruth& t) { return t.min_size_mm > 0.0 ? t.min_size_mm : 5.0; }
double maxSize(const evaluation::GroundTruth& t) { return t.max_size_mm > 0.0 ? t.max_size_mm : 50.0; }

// Runs the chain on one scan in this process; the report lands in run_dir/report.json.
void runInProcess(const SuiteArgs& args, const fs::path& scan, const evaluation::GroundTruth& truth, const fs::path& run_dir) {
  pipeline::ScanRunOptions options;
  options.input = scan.string();
  if (!args.config.empty()) options.config_path = args.config;
  options.output_dir = run_dir.string();
  if (truth.viewpoint && !args.withhold_viewpoint) options.viewpoint = truth.viewpoint->cast<float>();
  options.min_size_mm = minSize(truth);
  options.max_size_mm = maxSize(truth);
  options.unit_scale = truth.units == "m" ? 1000.0 : 1.0;
  options.units_given = true;  // the truth file says which units its scan is in
  options.units_name = truth.units;
  options.overrides = args.overrides;
  pipeline::runScan(options);
}

// The same as a `dingdent run` command line, for a child process: a crash in one scan stays
// one row, and the child's time and peak memory are its own.
std::vector<std::string> runCommand(const SuiteArgs& args, const fs::path& self, const fs::path& scan,
                                    const evaluation::GroundTruth& truth, const fs::path& run_dir) {
  auto text = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  std::vector<std::string> argv{self.string(), "-q", "run", scan.string(), "--output", run_dir.string(),
                                "--min-size", text(minSize(truth)), "--max-size", text(maxSize(truth)),
                                "--units", truth.units, "--no-html"};  // as in-process runs: no inspection page
  if (truth.viewpoint && !args.withhold_viewpoint) argv.insert(argv.end(), {"--viewpoint", formatVector(*truth.viewpoint)});
  if (!args.config.empty()) argv.insert(argv.end(), {"--config", args.config});
  for (const std::string& o : args.overrides) argv.insert(argv.end(), {"--set", o});
  return argv;
}

std::string lastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string last, line;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// One scan of a set, from its truth to its score.
struct PendingScan {
  SuiteScan scan;
  evaluation::GroundTruth truth;
  fs::path scan_path, run_dir;
  evaluation::SuiteRow row;
  evaluation::SceneScore score;
  bool ready = false;  // truth read and scan found: it can run
};

PendingScan prepare(const SuiteScan& s, const fs::path& runs, const evaluation::DetectionMatcher& matcher) {
  PendingScan p;
  p.scan = s;
  p.row.scan = p.score.scene = s.name;
  try {
    p.truth = evaluation::readGroundTruth(s.truth_path.string());
    p.score.truth = p.truth;
    p.row.metrics.truths = p.truth.deformations.size();
    p.score.result = matcher.match(p.truth, {});  // the truth counts, should the run fail
    p.row.target = p.score.result.target;
    p.scan_path = scanBeside(s, p.truth);
    if (p.scan_path.empty()) throw InputError(s.truth_path.string(), "no scan file " + s.name + ".<ply|pcd|obj|stl|xyz> beside it");
    p.run_dir = runs / s.name;
    p.ready = true;
  } catch (const std::exception& e) {
    p.row.error = p.score.error = e.what();
    log::warn("evaluate-suite: " + s.name + ": " + p.row.error);
  }
  return p;
}

// Reads the run's report and scores it; a missing or bad report makes the row failed.
void score(PendingScan& p, const evaluation::DetectionMatcher& matcher, const evaluation::GroundTruth& truth) {
  try {
    const evaluation::DetectionReport report = evaluation::readDetectionReport((p.run_dir / "report.json").string());
    const evaluation::EvaluationResult result = matcher.match(truth, report.detections);
    p.row.metrics = result.metrics;
    p.row.target = result.target;
    p.row.ran = p.score.ran = true;
    p.score.detections = report.detections;
    p.score.result = result;
    std::ofstream(p.run_dir / "evaluation.json", std::ios::binary)
        << evaluation::evaluationToJson(result, truth, report.detections).dump(2) << "\n";
  } catch (const std::exception& e) {
    p.row.error = p.score.error = e.what();
    log::warn("evaluate-suite: " + p.scan.name + ": " + p.row.error);
  }
}

void runPending(const SuiteArgs& args, std::vector<PendingScan>& pending, const evaluation::DetectionMatcher& matcher) {
  if (args.jobs <= 1 && !args.subprocess) {
    for (PendingScan& p : pending) {
      if (!p.ready) continue;
      log::info("evaluate-suite: " + p.scan.name);
      const auto start = std::chrono::steady_clock::now();
      try {
        runInProcess(args, p.scan_path, p.truth, p.run_dir);
        score(p, matcher, p.truth);
      } catch (const std::exception& e) {
        p.row.error = p.score.error = e.what();
        log::warn("evaluate-suite: " + p.scan.name + ": " + p.row.error);
      }
      p.row.seconds = p.score.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    return;
  }
  // (Resolved here: /proc/self/exe is this dingdent.)
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("--jobs", "cannot find the dingdent executable (" + ec.message() + ")");
  std::vector<experiment::ProcessJob> jobs;
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < pending.size(); ++i) {
    if (!pending[i].ready) continue;
    jobs.push_back({runCommand(args, self, pending[i].scan_path, pending[i].truth, pending[i].run_dir),
                    pending[i].run_dir.string() + ".log"});
    owner.push_back(i);
  }
  experiment::ProcessPool pool;
  pool.setJobs(std::max(1, args.jobs));
  pool.setUnsetEnvironment({"DISPLAY"});
  log::Progress progress("evaluate-suite", jobs.size());
  std::size_t done = 0;
  pool.run(jobs, [&](std::size_t j, const experiment::ProcessResult& r) {
    PendingScan& p = pending[owner[j]];
    p.row.seconds = p.score.seconds = r.seconds;
    if (r.max_rss_kb > 0) p.score.peak_mb = r.max_rss_kb / 1024.0;
    if (r.ok()) {
      score(p, matcher, p.truth);
    } else {
      const std::string last = lastLine(jobs[j].log);
      p.row.error = p.score.error = p.scan_path.filename().string() + ": dingdent run failed (" +
                                    (r.signal ? "signal " + std::to_string(r.signal) : !r.error.empty() ? r.error : "exit " + std::to_string(r.exit_code)) +
                                    ")" + (last.empty() ? std::string() : ": " + last);
      log::warn("evaluate-suite: " + p.scan.name + ": " + p.row.error);
    }
    progress.update(++done);
  });
  progress.finish();
}

// Says whether the runs were told the outside: type accuracy means something else without it.
std::string viewpointNote(const SuiteArgs& args) {
  return args.withhold_viewpoint ? " Viewpoint withheld (--withhold-viewpoint): each run found the outside from the scan."
                                 : " Each run was given the truth's viewpoint.";
}

std::string suiteMarkdown(const SuiteArgs& args, const fs::path& dir, const evaluation::SuiteTable& table) {
  std::ostringstream md;
  md << "# dingdent evaluate-suite: " << dir.filename().string() << "\n\n"
     << "Chain: " << (args.config.empty() ? std::string("built-in default") : fs::path(args.config).filename().string())
     << "; a detection matches a truth within radius + " << args.tolerance_mm << " mm of its centre." << viewpointNote(args)
     << "\n\n"
     << table.markdown() << "\n## Target scope\n\n"
     << "The issue's target (recall, precision >= 0.95, type accuracy >= 0.98) covers the truths whose diameter "
        "lies within the scan's operator range and whose depth is at least "
     << evaluation::kTargetDepthToNoise
     << " x the scanner's noise sigma (from the truth file). A detection matched to an out-of-scope truth counts "
        "neither as a true nor as a false positive; an out-of-scope truth left unfound is not a miss.\n\n"
     << table.targetMarkdown();
  return md.str();
}

// One set (folder) of scans: run, score, write its suite tables.
evaluation::CorpusScores runSet(const SuiteArgs& args, const fs::path& dir, const fs::path& out, std::string& markdown) {
  const std::vector<SuiteScan> scans = findScans(dir);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw InputError(out.string(), "cannot create the output folder (" + ec.message() + ")");
  evaluation::DetectionMatcher matcher;
  matcher.setTolerance(args.tolerance_mm);
  std::vector<PendingScan> pending;
  for (const SuiteScan& s : scans) pending.push_back(prepare(s, out / "runs", matcher));
  runPending(args, pending, matcher);
  evaluation::SuiteTable table;
  evaluation::CorpusScores scores;
  for (PendingScan& p : pending) {
    table.add(p.row);
    scores.add(p.score);
  }
  markdown = suiteMarkdown(args, dir, table);
  writeTextAtomically(out / "suite.md", markdown);
  writeTextAtomically(out / "suite.csv", table.csv());
  return scores;
}

std::string setName(const fs::path& dir) {
  const std::string name = fs::absolute(dir).lexically_normal().filename().string();
  return name.empty() ? std::string("scans") : name;
}

void writeScores(const SuiteArgs& args, const std::vector<std::string>& names, const std::vector<evaluation::CorpusScores>& sets,
                 const fs::path& out) {
  std::vector<evaluation::CorpusSummary> summaries;
  std::vector<std::vector<evaluation::ConditionRow>> conditions;
  std::vector<experiment::CalibrationSeries> series;
  for (std::size_t i = 0; i < sets.size(); ++i) {
    summaries.push_back(sets[i].summary());
    conditions.push_back(sets[i].conditions());
    series.push_back({names[i], summaries.back().calibration});
    writeTextAtomically(out / (names[i] + "-detections.csv"), evaluation::detectionsCsv(sets[i]));
  }
  experiment::ReliabilityPlot plot;
  plot.setTitle("certainty calibration");
  plot.setSeries(series);
  const auto outcome = plot.render(out / "reliability.png");
  std::ostringstream md;
  md << "# Scores with their uncertainty\n\n"
     << "Chain: " << (args.config.empty() ? std::string("built-in default") : fs::path(args.config).filename().string())
     << "." << viewpointNote(args) << " Detection figures over the target scope (diameter within the operator's range, depth >= "
     << evaluation::kTargetDepthToNoise << " x the noise sigma and >= " << evaluation::kTargetDepthToRipple
     << " x the ripple amplitude); recall and precision with 95% Wilson intervals, F1 with a "
        "95% bootstrap over scenes; certainty: AUROC of true against false detections and the expected calibration "
        "error over 10 bins (the reliability diagram: "
     << (outcome.written ? "`reliability.png`" : "not drawn: " + outcome.problem) << ").\n\n"
     << evaluation::summaryMarkdown(names, summaries) << "\n## By condition\n\n"
     << "Scene conditions: recall and precision of the scenes with the label. Deformation conditions: recall of the "
        "in-scope deformations with the label, and how many of all deformations with it were reported (for the "
        "`size` labels below and above the range, every one reported is one the operator did not ask for).\n"
     << evaluation::conditionsMarkdown(names, conditions);
  writeTextAtomically(out / "scores.md", md.str());
  writeTextAtomically(out / "summary.csv", evaluation::summaryCsv(names, summaries));
  writeTextAtomically(out / "conditions.csv", evaluation::conditionsCsv(names, conditions));
}

int runSuite(const SuiteArgs& args) {
  if (!(args.tolerance_mm >= 0.0) || !std::isfinite(args.tolerance_mm))
    throw InputError("--tolerance", "must be a non-negative number of mm");
  if (args.jobs < 1) throw InputError("--jobs", "must be at least 1");
  std::vector<std::string> names;
  for (const std::string& d : args.dirs) {
    names.push_back(setName(d));
    for (std::size_t i = 0; i + 1 < names.size(); ++i)
      if (names[i] == names.back()) throw InputError(d, "two folders named '" + names.back() + "': their tables would collide");
  }
  const fs::path out = !args.output.empty() ? fs::path(args.output)
                       : args.dirs.size() == 1 ? fs::path("out") / ("suite-" + names.front())
                                               : fs::path("out") / "suite";
  std::vector<evaluation::CorpusScores> sets;
  std::string all_markdown;
  for (std::size_t i = 0; i < args.dirs.size(); ++i) {
    std::string markdown;
    sets.push_back(runSet(args, args.dirs[i], args.dirs.size() == 1 ? out : out / names[i], markdown));
    all_markdown += markdown;
  }
  writeScores(args, names, sets, out);
  std::printf("%s\ntables: %s, %s\n", all_markdown.c_str(), (out / "suite.md").string().c_str(), (out / "scores.md").string().c_str());
  return 0;
}

}  // namespace

void addEvaluateSuiteCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SuiteArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate-suite",
                                     "run the chain on every scan in DIR with a NAME.truth.json and tabulate the scores");
  cmd->add_option("dir", args->dirs, "folder(s) of scans and their NAME.truth.json (e.g. from dingdent synth); several: side by side")->required();
  cmd->add_option("--config", args->config, "chain YAML (default: the built-in default chain)");
  cmd->add_option("-o,--output", args->output, "where suite.md, suite.csv and runs/NAME/ go (default: out/suite-<DIR name>)");
  cmd->add_option("--set", args->overrides, "override a parameter for every run: stage.key=value; repeatable");
  cmd->add_option("--tolerance", args->tolerance_mm, "match radius beyond each truth's radius, mm")->capture_default_str();
  cmd->add_flag("--withhold-viewpoint", args->withhold_viewpoint,
                "do not pass the truth's viewpoint: each run finds the outside from the scan itself (measures that)");
  cmd->add_flag("--subprocess", args->subprocess, "run each scan in its own dingdent process (a crash stays one row)");
  cmd->add_option("-j,--jobs", args->jobs, "scans run at the same time, each in its own process (measures its memory)")->capture_default_str();
  cmd->callback([args, &action] { action = [args] { return runSuite(*args); }; });
}

}  // namespace dingdent::app
