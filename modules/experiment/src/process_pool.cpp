#include "dingdent/experiment/process_pool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <chrono>
#include <map>

#include "dingdent/common/stop_signals.h"

extern char** environ;

namespace dingdent::experiment {
namespace {

// Starts one job; returns its pid, or -1 with result.error set.
pid_t start(const ProcessJob& job, char* const* envp, ProcessResult& result) {
  if (job.argv.empty()) {
    result.error = "empty command";
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  for (const std::string& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    result.error = std::string("cannot start ") + argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

}  // namespace

void ProcessPool::run(const std::vector<ProcessJob>& jobs,
                      const std::function<void(std::size_t, const ProcessResult&)>& on_done) const {
  std::vector<char*> envp;
  for (char** e = environ; e && *e; ++e) {
    bool keep = true;
    for (const std::string& name : unset_)
      if (std::strncmp(*e, name.c_str(), name.size()) == 0 && (*e)[name.size()] == '=') keep = false;
    if (keep) envp.push_back(*e);
  }
  envp.push_back(nullptr);
  struct Running {
    std::size_t index;
    std::chrono::steady_clock::time_point start;
  };
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while ((next < jobs.size() && !stop::requested()) || !running.empty()) {  // a stop signal: no new jobs
    while (next < jobs.size() && static_cast<int>(running.size()) < jobs_ && !stop::requested()) {
      ProcessResult result;
      const pid_t pid = start(jobs[next], envp.data(), result);
      if (pid < 0) on_done(next, result);
      else running[pid] = {next, std::chrono::steady_clock::now()};
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    struct rusage usage {};
    const pid_t pid = wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;  // no children left that we know of (should not happen)
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;  // some other child of this process
    ProcessResult result;
    if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
    else if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.start).count();
    result.max_rss_kb = static_cast<long>(usage.ru_maxrss);  // Linux: kilobytes
    const std::size_t index = it->second.index;
    running.erase(it);
    on_done(index, result);
  }
}

}  // namespace dingdent::experiment
