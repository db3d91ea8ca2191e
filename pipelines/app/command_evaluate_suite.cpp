// dingdent evaluate-suite DIR [--config FILE.yaml]: runs the chain on every scan in DIR that
// has a NAME.truth.json (with the truth's operator size range and viewpoint), scores each,
// and writes OUT/suite.md and OUT/suite.csv (one row per scan and a total row, over all truths
// and over the target scope), and each scan's matches, misses and false alarms to
// OUT/runs/NAME/evaluation.json.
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
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/evaluation/detection_matcher.h"
#include "dingdent/evaluation/evaluation_json.h"
#include "dingdent/evaluation/suite_table.h"
#include "dingdent/pipeline/scan_run.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

struct SuiteArgs {
  std::string dir, config, output;
  std::vector<std::string> overrides;
  double tolerance_mm = 2.0;
  bool subprocess = false;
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

std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string formatVector(const Eigen::Vector3d& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "%.4f,%.4f,%.4f", v.x(), v.y(), v.z());
  return buffer;
}

// Runs the chain on one scan; the report lands in run_dir/report.json. Throws on failure.
void runOne(const SuiteArgs& args, const fs::path& scan, const evaluation::GroundTruth& truth, const fs::path& run_dir) {
  const double min_size = truth.min_size_mm > 0.0 ? truth.min_size_mm : 5.0;
  const double max_size = truth.max_size_mm > 0.0 ? truth.max_size_mm : 50.0;
  if (!args.subprocess) {
    pipeline::ScanRunOptions options;
    options.input = scan.string();
    if (!args.config.empty()) options.config_path = args.config;
    options.output_dir = run_dir.string();
    if (truth.viewpoint) options.viewpoint = truth.viewpoint->cast<float>();
    options.min_size_mm = min_size;
    options.max_size_mm = max_size;
    options.overrides = args.overrides;
    pipeline::runScan(options);
    return;
  }
  // A separate process per scan: a crash in one scan cannot take the suite down.
  // (Resolved here: inside the shell, /proc/self/exe would be the shell.)
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError("--subprocess", "cannot find the dingdent executable (" + ec.message() + ")");
  std::ostringstream cmd;
  cmd << shellQuote(self.string()) << " -q run " << shellQuote(scan.string()) << " --output " << shellQuote(run_dir.string())
      << " --min-size " << min_size << " --max-size " << max_size;
  if (truth.viewpoint) cmd << " --viewpoint " << formatVector(*truth.viewpoint);
  if (!args.config.empty()) cmd << " --config " << shellQuote(args.config);
  for (const std::string& o : args.overrides) cmd << " --set " << shellQuote(o);
  const fs::path log_path = run_dir.string() + ".log";
  cmd << " >" << shellQuote(log_path.string()) << " 2>&1";
  const int status = std::system(cmd.str().c_str());
  if (status != 0) {
    std::ifstream in(log_path);
    std::string last, line;
    while (std::getline(in, line))
      if (!line.empty()) last = line;
    throw InputError(scan.filename().string(), "dingdent run failed (status " + std::to_string(status) + ")" +
                                                   (last.empty() ? std::string() : ": " + last));
  }
}

int runSuite(const SuiteArgs& args) {
  if (!(args.tolerance_mm >= 0.0) || !std::isfinite(args.tolerance_mm))
    throw InputError("--tolerance", "must be a non-negative number of mm");
  const fs::path dir(args.dir);
  const std::vector<SuiteScan> scans = findScans(dir);
  const fs::path out = args.output.empty() ? fs::path("out") / ("suite-" + fs::absolute(dir).lexically_normal().filename().string())
                                           : fs::path(args.output);
  std::error_code ec;
  fs::create_directories(out / "runs", ec);
  if (ec) throw InputError(out.string(), "cannot create the output folder (" + ec.message() + ")");

  evaluation::DetectionMatcher matcher;
  matcher.setTolerance(args.tolerance_mm);
  evaluation::SuiteTable table;
  for (const SuiteScan& s : scans) {
    evaluation::SuiteRow row;
    row.scan = s.name;
    const auto start = std::chrono::steady_clock::now();
    try {
      const evaluation::GroundTruth truth = evaluation::readGroundTruth(s.truth_path.string());
      row.metrics.truths = truth.deformations.size();
      row.target = matcher.match(truth, {}).target;  // the truth counts, should the run fail
      const fs::path scan = scanBeside(s, truth);
      if (scan.empty()) throw InputError(s.truth_path.string(), "no scan file " + s.name + ".<ply|pcd|obj|stl|xyz> beside it");
      const fs::path run_dir = out / "runs" / s.name;
      log::info("evaluate-suite: " + s.name);
      runOne(args, scan, truth, run_dir);
      const evaluation::DetectionReport report = evaluation::readDetectionReport((run_dir / "report.json").string());
      const evaluation::EvaluationResult result = matcher.match(truth, report.detections);
      row.metrics = result.metrics;
      row.target = result.target;
      row.ran = true;
      std::ofstream(run_dir / "evaluation.json", std::ios::binary)
          << evaluation::evaluationToJson(result, truth, report.detections).dump(2) << "\n";
    } catch (const std::exception& e) {
      row.error = e.what();
      log::warn("evaluate-suite: " + s.name + ": " + row.error);
    }
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    table.add(row);
  }

  std::ostringstream md;
  md << "# dingdent evaluate-suite: " << dir.filename().string() << "\n\n"
     << "Chain: " << (args.config.empty() ? std::string("built-in default") : fs::path(args.config).filename().string())
     << "; a detection matches a truth within radius + " << args.tolerance_mm << " mm of its centre.\n\n"
     << table.markdown() << "\n## Target scope\n\n"
     << "The issue's target (recall, precision >= 0.95, type accuracy >= 0.98) covers the truths whose diameter "
        "lies within the scan's operator range and whose depth is at least "
     << evaluation::kTargetDepthToNoise
     << " x the scanner's noise sigma (from the truth file). A detection matched to an out-of-scope truth counts "
        "neither as a true nor as a false positive; an out-of-scope truth left unfound is not a miss.\n\n"
     << table.targetMarkdown();
  {
    std::ofstream f(out / "suite.md", std::ios::binary);
    f << md.str();
    if (!f) throw InputError((out / "suite.md").string(), "cannot write");
  }
  {
    std::ofstream f(out / "suite.csv", std::ios::binary);
    f << table.csv();
    if (!f) throw InputError((out / "suite.csv").string(), "cannot write");
  }
  std::printf("%s\ntables: %s, %s\n", md.str().c_str(), (out / "suite.md").string().c_str(), (out / "suite.csv").string().c_str());
  return 0;
}

}  // namespace

void addEvaluateSuiteCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<SuiteArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate-suite",
                                     "run the chain on every scan in DIR with a NAME.truth.json and tabulate the scores");
  cmd->add_option("dir", args->dir, "folder of scans and their NAME.truth.json (e.g. from dingdent synth)")->required();
  cmd->add_option("--config", args->config, "chain YAML (default: the built-in default chain)");
  cmd->add_option("-o,--output", args->output, "where suite.md, suite.csv and runs/NAME/ go (default: out/suite-<DIR name>)");
  cmd->add_option("--set", args->overrides, "override a parameter for every run: stage.key=value; repeatable");
  cmd->add_option("--tolerance", args->tolerance_mm, "match radius beyond each truth's radius, mm")->capture_default_str();
  cmd->add_flag("--subprocess", args->subprocess, "run each scan in its own dingdent process (a crash stays one row)");
  cmd->callback([args, &action] { action = [args] { return runSuite(*args); }; });
}

}  // namespace dingdent::app
