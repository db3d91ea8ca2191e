#include "dingdent/common/stop_signals.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include "dingdent/common/log.h"
#include "dingdent/common/temporary_output.h"

namespace dingdent::stop {
namespace {

const int kStopSignals[] = {SIGTERM, SIGINT, SIGHUP};
// How long children get to clean up after the forwarded signal before SIGKILL.
constexpr auto kChildGrace = std::chrono::seconds(10);

std::atomic<bool> g_requested{false};
bool g_forked_worker = false;  // a fork()ed worker: its parent prints the one line
int g_pipe[2] = {-1, -1};

void onSignal(int signal) {
  const int saved = errno;
  const unsigned char byte = static_cast<unsigned char>(signal);
  if (g_pipe[1] >= 0) {
    const ssize_t n = ::write(g_pipe[1], &byte, 1);
    (void)n;  // nothing to do about a full pipe: a signal is already waiting in it
  }
  errno = saved;
}

// This process's children, from /proc (the pool, synth's workers, Xvfb: whoever started them).
std::vector<pid_t> childProcesses() {
  std::vector<pid_t> children;
  const pid_t self = ::getpid();
  DIR* proc = ::opendir("/proc");
  if (!proc) return children;
  while (const dirent* entry = ::readdir(proc)) {
    const long pid = std::strtol(entry->d_name, nullptr, 10);
    if (pid <= 0) continue;
    std::ifstream stat(std::string("/proc/") + entry->d_name + "/stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // "pid (comm) state ppid ...": comm may hold spaces and parentheses, so from the last ')'.
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == self && state != 'Z') children.push_back(static_cast<pid_t>(pid));
  }
  ::closedir(proc);
  return children;
}

// Forwards the signal to the children and waits for them to finish cleaning up; kills the
// ones that take longer than kChildGrace. Children that start meanwhile (a pool that had
// not yet seen requested()) get the signal too.
void stopChildren(int signal) {
  const auto deadline = std::chrono::steady_clock::now() + kChildGrace;
  std::vector<pid_t> signalled;
  for (;;) {
    const std::vector<pid_t> children = childProcesses();
    if (children.empty()) return;
    const bool late = std::chrono::steady_clock::now() > deadline;
    for (const pid_t child : children) {
      bool seen = false;
      for (const pid_t s : signalled) seen = seen || s == child;
      if (late) ::kill(child, SIGKILL);
      else if (!seen) ::kill(child, signal), signalled.push_back(child);
      ::waitpid(child, nullptr, WNOHANG);  // reaps it if the pool has not (its wait4 then moves on)
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// From here on this thread speaks for the process: the others may still run for a moment
// (a batch loop seeing its workers end, a stage finishing), so their output is sent to
// /dev/null and the one line goes to the original stderr.
void stopProcess(int signal) {
  g_requested = true;
  log::stopForExit();
  std::fflush(stdout);
  const int stderr_copy = ::dup(STDERR_FILENO);
  const int devnull = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (devnull >= 0) {
    ::dup2(devnull, STDOUT_FILENO);
    ::dup2(devnull, STDERR_FILENO);
  }
  stopChildren(signal);
  detail::removeRegisteredTemporariesAndLock();
  if (!g_forked_worker && stderr_copy >= 0) {
    const std::string line = "dingdent: stopped by " + signalName(signal) + ": unfinished output removed\n";
    const ssize_t n = ::write(stderr_copy, line.data(), line.size());
    (void)n;
  }
  ::_exit(128 + signal);
}

void waitForSignal() {
  unsigned char byte = 0;
  for (;;) {
    const ssize_t n = ::read(g_pipe[0], &byte, 1);
    if (n == 1) stopProcess(byte);
    if (n < 0 && errno == EINTR) continue;
    return;  // the pipe is gone: nothing left to wait for
  }
}

void startWaiting() {
  if (::pipe2(g_pipe, O_CLOEXEC) != 0) return;  // without a pipe the signals keep their default action
  std::thread(waitForSignal).detach();
  struct sigaction action {};
  action.sa_handler = onSignal;
  action.sa_flags = SA_RESTART;
  sigemptyset(&action.sa_mask);
  for (const int s : kStopSignals) ::sigaction(s, &action, nullptr);
}

}  // namespace

void restartInForkedWorker() {
  ::close(g_pipe[0]);
  ::close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
  g_requested = false;
  g_forked_worker = true;
  detail::forgetRegisteredTemporaries();
  startWaiting();
}

void installSignalHandling() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  startWaiting();
}

bool requested() { return g_requested; }

void waitIfStopping() {
  while (g_requested) std::this_thread::sleep_for(std::chrono::seconds(1));  // the stop thread calls _exit
}

std::string signalName(int signal) {
  switch (signal) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
}

}  // namespace dingdent::stop
