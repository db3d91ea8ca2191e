#include "batch_support.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "option_values.h"
#include "text_file.h"
#include "dingdent/common/error.h"
#include "dingdent/common/format.h"
#include "dingdent/common/parallel.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/memory_estimate.h"
#include "dingdent/pipeline/scan_run.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The extensions readScan accepts, from its own list (".pcd, .ply, ...").
const std::set<std::string>& scanExtensions() {
  static const std::set<std::string> extensions = [] {
    std::set<std::string> out;
    std::stringstream ss(io::supportedScanExtensions());
    std::string part;
    while (std::getline(ss, part, ',')) {
      part.erase(0, part.find_first_not_of(' '));
      if (!part.empty()) out.insert(lower(part));
    }
    return out;
  }();
  return extensions;
}

// The child's one-line error: the last "dingdent: error: " line of its log.
std::string lastError(const fs::path& log) {
  std::ifstream in(log);
  std::string line, found;
  const std::string prefix = "dingdent: error: ";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) found = line.substr(prefix.size());
  return found;
}

// A summary.csv cell: one line per scan, so an error's line breaks become spaces.
std::string csvField(const std::string& s) { return csvCell(s, CsvNewlines::AsSpaces); }

std::string describeStatus(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    std::string text = "killed by signal " + std::to_string(sig);
    if (const char* name = ::strsignal(sig)) text += std::string(" (") + name + ")";
    if (sig == SIGKILL) text += "; out of memory?";
    return text;
  }
  return "exit code " + std::to_string(WEXITSTATUS(status));
}
}  // namespace

BatchSetup setupBatch(const BatchArgs& a, const std::string& input_dir) {
  std::error_code ec;
  if (!fs::is_directory(input_dir, ec)) throw InputError(input_dir, "is not a folder");
  if (a.jobs < 1 || a.jobs > 1024) throw InputError("--jobs", "must be in [1, 1024]");
  pipeline::checkSizeRange(a.min_size, a.max_size);
  if (!a.viewpoint.empty()) parseXyzOption(a.viewpoint, "--viewpoint");  // checked here, passed on as text
  pipeline::Chain chain = a.config.empty() ? pipeline::loadChainText(pipeline::defaultChainYaml(), "<built-in default chain>")
                                           : pipeline::loadChainFile(a.config);
  for (const auto& o : a.overrides) pipeline::applyOverride(chain, o);
  // The memory budget is the whole batch's: each of the N concurrent scans gets 1/N of it.
  const std::uint64_t budget = a.max_memory.empty() ? pipeline::defaultMaxMemoryBytes() : pipeline::parseMemorySize(a.max_memory);
  BatchSetup setup;
  setup.progress_json = a.progress == "json";
  setup.input_dir = input_dir;
  setup.output_dir = a.output_dir;
  const fs::path& out_dir = setup.output_dir;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) throw InputError(a.output_dir, "exists and is not a folder");
  if (fs::equivalent(out_dir, input_dir, ec)) throw InputError(a.output_dir, "is the input folder");
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir, ec)) throw InputError(a.output_dir, "cannot create the folder: " + ec.message());

  std::vector<std::string>& common = setup.run_args;
  if (!a.config.empty()) common.insert(common.end(), {"--config", fs::absolute(a.config).string()});
  if (!a.viewpoint.empty()) common.insert(common.end(), {"--viewpoint", a.viewpoint});
  char number[64];
  std::snprintf(number, sizeof number, "%.17g", a.min_size);
  common.insert(common.end(), {"--min-size", number});
  std::snprintf(number, sizeof number, "%.17g", a.max_size);
  common.insert(common.end(), {"--max-size", number});
  if (a.units != "mm") common.insert(common.end(), {"--units", a.units});  // mm: each scan's header may state its own
  common.insert(common.end(), {"--max-memory", std::to_string(budget / static_cast<std::uint64_t>(a.jobs))});
  for (const auto& o : a.overrides) common.insert(common.end(), {"--set", o});
  // The threads of the whole batch (dingdent::threadCount's rule: --threads, OMP_NUM_THREADS,
  // the cores) shared among its concurrent scans.
  common.insert(common.end(), {"--threads", std::to_string(std::max(1, threadCount() / a.jobs))});
  return setup;
}

bool isScanFile(const fs::path& file) { return scanExtensions().count(lower(file.extension().string())) > 0; }

std::vector<ScanJob> listScans(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    if (isScanFile(it->path())) files.push_back(it->path());
  }
  if (ec) throw InputError(dir.string(), "cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  std::map<std::string, int> stems;
  for (const auto& f : files) ++stems[f.stem().string()];
  std::vector<ScanJob> jobs;
  for (const auto& f : files) {
    ScanJob job;
    job.input = f;
    job.name = stems[f.stem().string()] > 1 ? f.filename().string() : f.stem().string();
    job.index = static_cast<long long>(jobs.size());
    jobs.push_back(job);
  }
  return jobs;
}

long long countDeformations(const fs::path& report) {
  try {
    std::ifstream in(report);
    const auto json = nlohmann::json::parse(in);
    return static_cast<long long>(json.at("deformations").size());
  } catch (const std::exception&) {
    return -1;
  }
}

std::string summaryRow(const ScanJob& j) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%.2f", j.seconds);
  return csvField(j.input.filename().string()) + "," + j.status + "," +
         (j.deformations >= 0 ? std::to_string(j.deformations) : std::string()) + "," + seconds + "," + csvField(j.error) +
         "\n";
}

void writeSummary(const fs::path& out_dir, const std::vector<ScanJob>& jobs) {
  std::string text = kSummaryHeader;
  for (const auto& j : jobs) text += summaryRow(j);
  writeTextAtomically(out_dir / "summary.csv", text);
}

pid_t startScan(const ScanJob& job, const BatchSetup& setup) {
  std::vector<std::string> args = {"dingdent", "run", job.input.string(), "--output", (setup.output_dir / job.name).string()};
  args.insert(args.end(), setup.run_args.begin(), setup.run_args.end());
  constexpr int kProgressFd = 3;  // the batch's stderr, in the child
  if (setup.progress_json) {
    for (const char* a : {"--progress", "json", "--progress-fd", "3", "--progress-scan"}) args.emplace_back(a);
    args.push_back(std::to_string(job.index) + ":" + job.input.filename().string());
  }
  const std::string log = (setup.output_dir / (job.name + ".log")).string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;  // the parent, or -1
  // The child: only async-signal-safe calls until exec. It dies with the batch (a killed
  // watcher must not leave a scan writing into a folder its restart writes again).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(127);  // the batch died before prctl
  if (setup.progress_json) ::dup2(2, kProgressFd);  // before the log takes fd 2 (and may take fd 3)
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
  }
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv("/proc/self/exe", argv.data());
  ::_exit(127);
}

void finishScan(ScanJob& job, int status, const BatchSetup& setup) {
  std::error_code ec;
  job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
  const fs::path report = setup.output_dir / job.name / "report.json";
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(report, ec)) {
    job.status = "ok";
    job.deformations = countDeformations(report);
  } else {
    job.status = "failed";
    job.error = lastError(setup.output_dir / (job.name + ".log"));
    if (job.error.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 2) {
      const std::string how = describeStatus(status);
      job.error = job.error.empty() ? how : job.error + " (" + how + ")";
    }
  }
  if (setup.progress_json) {
    nlohmann::json line = {{"scan_index", job.index}, {"scan", job.input.filename().string()}, {"status", job.status},
                           {"seconds", std::round(job.seconds * 1000.0) / 1000.0}};
    if (job.status == "ok") line["deformations"] = job.deformations;
    if (!job.error.empty()) line["error"] = job.error;
    std::fprintf(stderr, "%s\n", line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).c_str());
    std::fflush(stderr);
    return;
  }
  std::fprintf(stderr, "[%s] %s%s%s\n", job.status.c_str(), job.input.filename().string().c_str(),
               job.error.empty() ? "" : ": ", job.error.c_str());
}

}  // namespace dingdent::app
