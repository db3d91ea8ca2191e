#include "dingdent/viz/virtual_display.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <vector>

namespace dingdent::viz {

VirtualDisplay::~VirtualDisplay() { stop(); }

std::string VirtualDisplay::findXvfb() {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path && *path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const std::string candidate = dir + "/Xvfb";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

bool VirtualDisplay::start() {
  if (running()) return true;
  problem_.clear();
  const std::string xvfb = findXvfb();
  if (xvfb.empty()) {
    problem_ = "Xvfb is not installed (Debian/Ubuntu: apt-get install xvfb)";
    return false;
  }
  int fds[2];
  if (::pipe(fds) != 0) {
    problem_ = std::string("pipe: ") + std::strerror(errno);
    return false;
  }
  const std::string fd_text = std::to_string(fds[1]);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    problem_ = std::string("fork: ") + std::strerror(errno);
    return false;
  }
  if (pid == 0) {
    ::close(fds[0]);
    const int devnull = ::open("/dev/null", O_RDWR);
    if (devnull >= 0) {
      ::dup2(devnull, 0);
      ::dup2(devnull, 1);
      ::dup2(devnull, 2);
    }
    ::setpgid(0, 0);  // not in the terminal's foreground group: Ctrl-C reaches us, we stop it
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a crashed parent does not leave the server behind
    if (::getppid() == 1) ::_exit(127);
    ::execl(xvfb.c_str(), "Xvfb", "-displayfd", fd_text.c_str(), "-screen", "0", "1920x1200x24", "-nolisten", "tcp",
            "-noreset", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  pid_ = pid;
  // Xvfb writes the display number and a newline when it is ready.
  std::string number;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s_);
  bool done = false;
  while (!done) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
    if (left <= 0) break;
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(left));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    char buf[32];
    const ssize_t got = ::read(fds[0], buf, sizeof buf);
    if (got <= 0) break;
    for (ssize_t i = 0; i < got; ++i) {
      if (buf[i] == '\n') done = true;
      else if (buf[i] >= '0' && buf[i] <= '9') number += buf[i];
    }
  }
  ::close(fds[0]);
  if (!done || number.empty()) {
    problem_ = "Xvfb did not start within " + std::to_string(static_cast<int>(timeout_s_)) + " s";
    stop();
    return false;
  }
  display_ = ":" + number;
  const char* old = std::getenv("DISPLAY");
  had_display_ = old != nullptr;
  saved_display_ = old ? old : "";
  ::setenv("DISPLAY", display_.c_str(), 1);
  return true;
}

void VirtualDisplay::stop() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGTERM);
  int status = 0;
  for (int i = 0; i < 100; ++i) {  // up to 2 s, then SIGKILL
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      break;
    }
    ::usleep(20000);
  }
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  if (!display_.empty()) {
    if (had_display_) ::setenv("DISPLAY", saved_display_.c_str(), 1);
    else ::unsetenv("DISPLAY");
    display_.clear();
  }
}

}  // namespace dingdent::viz
