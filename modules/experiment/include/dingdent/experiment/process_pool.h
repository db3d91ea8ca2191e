#pragma once
// Runs commands as child processes, at most N at a time, each with stdout and stderr in its
// own log file. A child that crashes is just a job with a signal: the caller goes on.
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dingdent::experiment {

struct ProcessJob {
  std::vector<std::string> argv;  // argv[0] is the executable's path (no PATH search)
  std::filesystem::path log;      // stdout + stderr; truncated
};

struct ProcessResult {
  int exit_code = -1;  // -1 when killed by a signal or not started
  int signal = 0;
  std::string error;   // why it could not be started
  double seconds = 0.0;  // wall time from start to exit
  long max_rss_kb = 0;   // the child's peak resident memory (wait4's ru_maxrss)
  bool ok() const { return exit_code == 0; }
};

class ProcessPool {
public:
  void setJobs(int jobs) { jobs_ = jobs < 1 ? 1 : jobs; }
  int jobs() const { return jobs_; }
  // Environment variables the children do not inherit (e.g. DISPLAY).
  void setUnsetEnvironment(std::vector<std::string> names) { unset_ = std::move(names); }
  // Runs every job; on_done(index, result) is called in this thread as each one ends.
  void run(const std::vector<ProcessJob>& jobs, const std::function<void(std::size_t, const ProcessResult&)>& on_done) const;

private:
  int jobs_ = 1;
  std::vector<std::string> unset_;
};

}  // namespace dingdent::experiment
