#include "batch_watch.h"

#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "text_file.h"
#include "dingdent/common/error.h"

namespace dingdent::app {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
extern "C" void requestStop(int) { g_stop = 1; }

// SIGTERM and SIGINT set a flag; without SA_RESTART the poll's sleep and waitpid return early.
void catchStopSignals() {
  struct sigaction action {};
  action.sa_handler = requestStop;
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGTERM, &action, nullptr);
  ::sigaction(SIGINT, &action, nullptr);
}

// The finished scans, in the order they finished: the state file and the summary's rows.
struct WatchState {
  std::string watched;
  std::vector<ScanJob> scans;
  std::set<std::string> files, names;

  void add(const ScanJob& job) {
    scans.push_back(job);
    files.insert(job.input.filename().string());
    names.insert(job.name);
  }
};

WatchState loadState(const BatchSetup& setup) {
  WatchState state;
  state.watched = fs::absolute(setup.input_dir).lexically_normal().string();
  const fs::path path = setup.output_dir / kWatchStateName;
  std::ifstream in(path, std::ios::binary);
  if (!in) return state;
  try {
    const json j = json::parse(in);
    if (j.at("watched").get<std::string>() != state.watched)
      throw InputError(path.string(), "records another watched folder: " + j.at("watched").get<std::string>());
    for (const json& s : j.at("scans")) {
      ScanJob job;
      job.input = setup.input_dir / s.at("file").get<std::string>();
      job.name = s.at("name").get<std::string>();
      job.status = s.at("status").get<std::string>();
      job.deformations = s.at("deformations").get<long long>();
      job.seconds = s.at("seconds").get<double>();
      job.error = s.at("error").get<std::string>();
      state.add(job);
    }
  } catch (const json::exception& e) {
    throw InputError(path.string(), std::string("malformed: ") + e.what());
  }
  return state;
}

// The state first, then the summary made from it: a kill between the two leaves a state the
// restart makes the summary from again.
void saveState(const BatchSetup& setup, const WatchState& state) {
  json scans = json::array();
  for (const ScanJob& j : state.scans)
    scans.push_back({{"file", j.input.filename().string()}, {"name", j.name}, {"status", j.status},
                     {"deformations", j.deformations}, {"seconds", j.seconds}, {"error", j.error}});
  writeTextAtomically(setup.output_dir / kWatchStateName, json{{"watched", state.watched}, {"scans", scans}}.dump(2) + "\n");
  writeSummary(setup.output_dir, state.scans);
}

// A file seen but not yet complete: what it looked like, and since when.
struct Candidate {
  std::uintmax_t size = 0;
  fs::file_time_type mtime;
  Clock::time_point since;
};

class FolderWatcher {
public:
  FolderWatcher(const BatchArgs& args, const BatchSetup& setup) : args_(args), setup_(setup), state_(loadState(setup)) {}
  int run();

private:
  void reap(bool record);
  std::vector<fs::path> readyFiles();
  void start(const fs::path& file);
  void stopRunning();

  const BatchArgs& args_;
  const BatchSetup& setup_;
  WatchState state_;
  std::map<std::string, Candidate> waiting_;  // by file name
  std::map<pid_t, ScanJob> running_;
};

// Finished scan processes: recorded (state, summary) unless the watcher is stopping them.
void FolderWatcher::reap(bool record) {
  int status = 0;
  pid_t pid;
  while ((pid = ::waitpid(-1, &status, WNOHANG)) > 0) {
    const auto it = running_.find(pid);
    if (it == running_.end()) continue;
    if (record) {
      finishScan(it->second, status, setup_);
      state_.add(it->second);
      saveState(setup_, state_);
    }
    running_.erase(it);
  }
}

// The scan files not finished, not running, and complete now; the rest wait in waiting_.
std::vector<fs::path> FolderWatcher::readyFiles() {
  std::set<std::string> busy;
  for (const auto& [pid, job] : running_) busy.insert(job.input.filename().string());
  std::vector<fs::path> ready;
  std::map<std::string, Candidate> still_waiting;
  std::error_code ec;
  for (fs::directory_iterator it(setup_.input_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string file = it->path().filename().string();
    std::error_code file_ec;
    if (file.empty() || file[0] == '.' || !it->is_regular_file(file_ec) || !isScanFile(it->path())) continue;
    if (state_.files.count(file) || busy.count(file)) continue;
    if (args_.watch_ready == "marker") {
      if (fs::exists(it->path().string() + ".done", file_ec)) ready.push_back(it->path());
      else still_waiting[file] = Candidate{};
      continue;
    }
    Candidate now{fs::file_size(it->path(), file_ec), fs::last_write_time(it->path(), file_ec), Clock::now()};
    if (file_ec) continue;  // gone meanwhile
    const auto seen = waiting_.find(file);
    if (seen != waiting_.end() && seen->second.size == now.size && seen->second.mtime == now.mtime) {
      now.since = seen->second.since;
      if (std::chrono::duration<double>(Clock::now() - now.since).count() >= args_.watch_settle) {
        ready.push_back(it->path());
        continue;
      }
    }
    still_waiting[file] = now;
  }
  waiting_ = std::move(still_waiting);
  std::sort(ready.begin(), ready.end());
  return ready;
}

void FolderWatcher::start(const fs::path& file) {
  ScanJob job;
  job.input = file;
  job.name = file.stem().string();
  bool taken = state_.names.count(job.name) > 0;
  for (const auto& [pid, other] : running_) taken = taken || other.name == job.name;
  if (taken) job.name = file.filename().string();  // a.ply after a.pcd: a.ply/
  job.index = static_cast<long long>(state_.scans.size() + running_.size());
  job.start = Clock::now();
  job.pid = startScan(job, setup_);
  if (job.pid < 0) {
    job.status = "failed";
    job.error = std::string("cannot start a process: ") + std::strerror(errno);
    state_.add(job);
    saveState(setup_, state_);
    return;
  }
  running_[job.pid] = job;
}

// SIGTERM or SIGINT: the running scans are stopped and not recorded, so the next start runs them.
void FolderWatcher::stopRunning() {
  for (const auto& [pid, job] : running_) ::kill(pid, SIGTERM);
  while (!running_.empty()) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0 && errno != EINTR) break;
    if (pid > 0) running_.erase(pid);
  }
}

int FolderWatcher::run() {
  catchStopSignals();
  saveState(setup_, state_);  // the summary of what an earlier start finished, before anything new
  std::fprintf(stderr, "watching %s (%zu scans done before)\n", setup_.input_dir.string().c_str(), state_.scans.size());
  Clock::time_point idle_since = Clock::now();
  while (!g_stop) {
    reap(true);
    for (const fs::path& file : readyFiles()) {
      if (g_stop || running_.size() >= static_cast<std::size_t>(args_.jobs)) break;
      start(file);
    }
    if (!running_.empty() || !waiting_.empty()) idle_since = Clock::now();
    else if (args_.watch_idle_exit > 0 &&
             std::chrono::duration<double>(Clock::now() - idle_since).count() >= args_.watch_idle_exit)
      break;
    std::this_thread::sleep_for(std::chrono::duration<double>(args_.watch_poll));
  }
  if (g_stop) stopRunning();
  std::size_t failed = 0;
  for (const ScanJob& j : state_.scans) failed += j.status == "failed";
  std::printf("%zu scan%s done (%zu failed); summary: %s\n", state_.scans.size(), state_.scans.size() == 1 ? "" : "s", failed,
              (setup_.output_dir / "summary.csv").string().c_str());
  return g_stop || failed == 0 ? 0 : 1;
}
}  // namespace

int watchFolder(const BatchArgs& args, const BatchSetup& setup) {
  if (!(args.watch_settle >= 0 && args.watch_settle <= 3600)) throw InputError("--watch-settle", "must be in [0, 3600] seconds");
  if (!(args.watch_poll >= 0.01 && args.watch_poll <= 60)) throw InputError("--watch-poll", "must be in [0.01, 60] seconds");
  if (!(args.watch_idle_exit >= 0)) throw InputError("--watch-exit-when-idle", "must be at least 0 seconds");
  FolderWatcher watcher(args, setup);
  return watcher.run();
}

}  // namespace dingdent::app
