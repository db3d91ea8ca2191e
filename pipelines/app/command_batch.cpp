// dingdent batch INPUT_DIR --output OUT_DIR [--jobs N] [run's options]: every scan of a folder,
// N at a time, each in its own process (`/proc/self/exe run ...`), so a crash or an
// out-of-memory kill is one failed scan and the rest continue. Resumable: a scan whose
// OUT_DIR/<stem>/report.json exists is skipped. OUT_DIR/summary.csv lists every scan; each
// scan's log is OUT_DIR/<stem>.log. Exit 0: all ok, 1: some failed, 2: bad arguments.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "option_values.h"
#include "dingdent/common/error.h"
#include "dingdent/common/stop_signals.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/pipeline/chain.h"
#include "dingdent/pipeline/memory_estimate.h"
#include "dingdent/pipeline/scan_run.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;

struct BatchArgs {
  std::string input_dir, output_dir, config, viewpoint, units = "mm", max_memory;
  double min_size = 5.0, max_size = 50.0;
  int jobs = 1;
  std::vector<std::string> overrides;
};

struct ScanJob {
  fs::path input;
  std::string name;  // the output folder's name: the stem, or the file name when stems collide
  std::string status = "pending";  // ok, skipped, failed
  long long deformations = -1;
  double seconds = 0.0;
  std::string error;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
};

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// The extensions readScan accepts, from its own list (".pcd, .ply, ...").
std::set<std::string> scanExtensions() {
  std::set<std::string> out;
  std::stringstream ss(io::supportedScanExtensions());
  std::string part;
  while (std::getline(ss, part, ',')) {
    part.erase(0, part.find_first_not_of(' '));
    if (!part.empty()) out.insert(lower(part));
  }
  return out;
}

// The scans of the folder (not recursive), sorted by file name, so the summary's order and
// the output names never depend on the directory's order or on --jobs.
std::vector<ScanJob> listScans(const fs::path& dir) {
  const auto extensions = scanExtensions();
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code type_ec;
    if (!it->is_regular_file(type_ec)) continue;
    if (extensions.count(lower(it->path().extension().string()))) files.push_back(it->path());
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

// The child's one-line error: the last "dingdent: error: " line of its log.
std::string lastError(const fs::path& log) {
  std::ifstream in(log);
  std::string line, found;
  const std::string prefix = "dingdent: error: ";
  while (std::getline(in, line))
    if (line.rfind(prefix, 0) == 0) found = line.substr(prefix.size());
  return found;
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

void writeSummary(const fs::path& out_dir, const std::vector<ScanJob>& jobs) {
  const fs::path tmp = out_dir / (".summary.csv.tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp);
    out << "scan,status,deformations,seconds,error\n";
    for (const auto& j : jobs) {
      char seconds[32];
      std::snprintf(seconds, sizeof seconds, "%.2f", j.seconds);
      out << csvField(j.input.filename().string()) << "," << j.status << ","
          << (j.deformations >= 0 ? std::to_string(j.deformations) : std::string()) << "," << seconds << ","
          << csvField(j.error) << "\n";
    }
    if (!out) throw InputError((out_dir / "summary.csv").string(), "cannot write the summary");
  }
  std::error_code ec;
  fs::rename(tmp, out_dir / "summary.csv", ec);
  if (ec) throw InputError((out_dir / "summary.csv").string(), "cannot write the summary: " + ec.message());
}

// Starts `/proc/self/exe run <scan> --output OUT_DIR/<name> ...`, stdout and stderr into
// OUT_DIR/<name>.log.
pid_t startScan(const ScanJob& job, const std::vector<std::string>& common_args, const fs::path& out_dir,
                const std::string& omp_threads) {
  std::vector<std::string> args = {"dingdent", "run", job.input.string(), "--output", (out_dir / job.name).string()};
  args.insert(args.end(), common_args.begin(), common_args.end());
  const std::string log = (out_dir / (job.name + ".log")).string();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;  // the parent, or -1
  // The child: only async-signal-safe calls until exec.
  const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd >= 0) {
    ::dup2(fd, 1);
    ::dup2(fd, 2);
  }
  if (!omp_threads.empty()) ::setenv("OMP_NUM_THREADS", omp_threads.c_str(), 0);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv("/proc/self/exe", argv.data());
  ::_exit(127);
}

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

int runBatch(const BatchArgs& a) {
  // Everything that would make every scan fail is checked once, up front (exit 2).
  std::error_code ec;
  if (!fs::is_directory(a.input_dir, ec)) throw InputError(a.input_dir, "is not a folder");
  if (a.jobs < 1 || a.jobs > 1024) throw InputError("--jobs", "must be in [1, 1024]");
  pipeline::checkSizeRange(a.min_size, a.max_size);
  if (!a.viewpoint.empty()) parseXyzOption(a.viewpoint, "--viewpoint");  // checked here, passed on as text
  pipeline::Chain chain = a.config.empty() ? pipeline::loadChainText(pipeline::defaultChainYaml(), "<built-in default chain>")
                                           : pipeline::loadChainFile(a.config);
  for (const auto& o : a.overrides) pipeline::applyOverride(chain, o);
  // The memory budget is the whole batch's: each of the N concurrent scans gets 1/N of it.
  const std::uint64_t budget = a.max_memory.empty() ? pipeline::defaultMaxMemoryBytes() : pipeline::parseMemorySize(a.max_memory);
  const fs::path out_dir = a.output_dir;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec)) throw InputError(a.output_dir, "exists and is not a folder");
  if (fs::equivalent(out_dir, a.input_dir, ec)) throw InputError(a.output_dir, "is the input folder");
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir, ec)) throw InputError(a.output_dir, "cannot create the folder: " + ec.message());

  std::vector<std::string> common;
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
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const std::string omp_threads = a.jobs > 1 ? std::to_string(std::max(1u, cores / static_cast<unsigned>(a.jobs))) : "";

  std::vector<ScanJob> jobs = listScans(a.input_dir);
  std::size_t next = 0, running = 0;
  std::map<pid_t, std::size_t> by_pid;
  const auto finish = [&](ScanJob& job, int status) {
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
    const fs::path report = out_dir / job.name / "report.json";
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(report, ec)) {
      job.status = "ok";
      job.deformations = countDeformations(report);
    } else {
      job.status = "failed";
      job.error = lastError(out_dir / (job.name + ".log"));
      if (job.error.empty() || !WIFEXITED(status) || WEXITSTATUS(status) != 2) {
        const std::string how = describeStatus(status);
        job.error = job.error.empty() ? how : job.error + " (" + how + ")";
      }
    }
    std::fprintf(stderr, "[%s] %s%s%s\n", job.status.c_str(), job.input.filename().string().c_str(),
                 job.error.empty() ? "" : ": ", job.error.c_str());
  };
  while (next < jobs.size() || running > 0) {
    while (next < jobs.size() && running < static_cast<std::size_t>(a.jobs) && !stop::requested()) {  // a stop signal: no new scans
      ScanJob& job = jobs[next++];
      if (fs::exists(out_dir / job.name / "report.json", ec)) {
        job.status = "skipped";
        job.deformations = countDeformations(out_dir / job.name / "report.json");
        continue;
      }
      job.start = std::chrono::steady_clock::now();
      job.pid = startScan(job, common, out_dir, omp_threads);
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
    finish(jobs[it->second], status);
    by_pid.erase(it);
    --running;
    writeSummary(out_dir, jobs);  // after every scan, so an interrupted batch still has one
  }
  writeSummary(out_dir, jobs);
  std::size_t ok = 0, skipped = 0, failed = 0;
  for (const auto& j : jobs) (j.status == "ok" ? ok : j.status == "skipped" ? skipped : failed) += 1;
  std::printf("%zu scan%s: %zu ok, %zu skipped, %zu failed; summary: %s\n", jobs.size(), jobs.size() == 1 ? "" : "s", ok,
              skipped, failed, (out_dir / "summary.csv").string().c_str());
  return failed ? 1 : 0;
}

}  // namespace

void addBatchCommand(CLI::App& app, Action& action) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand("batch", "run the chain on every scan of a folder, N at a time, one process each");
  cmd->add_option("input_dir", args->input_dir, "folder of scans (.pcd .ply .obj .stl .xyz .txt; not recursive)")->required();
  cmd->add_option("--output", args->output_dir, "output folder: <stem>/report.json, <stem>.log, summary.csv")->required();
  cmd->add_option("--jobs,-j", args->jobs, "scans run at the same time")->capture_default_str();
  cmd->add_option("--config", args->config, "chain YAML (default: the built-in default chain)");
  cmd->add_option("--viewpoint", args->viewpoint, "where the scanner stood, X,Y,Z in mm (every scan)");
  cmd->add_option("--min-size", args->min_size, "smallest deformation diameter of interest, mm")->capture_default_str();
  cmd->add_option("--max-size", args->max_size, "largest deformation diameter of interest, mm")->capture_default_str();
  cmd->add_option("--set", args->overrides, "override a parameter: stage.key=value; repeatable");
  cmd->add_option("--units", args->units, "units of the input coordinates")->check(CLI::IsMember({"mm", "m"}))->capture_default_str();
  cmd->add_option("--max-memory", args->max_memory, "memory of the whole batch, shared by the jobs (default: 75% of RAM)");
  cmd->callback([args, &action] { action = [args] { return runBatch(*args); }; });
}

}  // namespace dingdent::app
