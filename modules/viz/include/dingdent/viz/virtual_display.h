#pragma once
// A private Xvfb server for rendering without a screen (what `xvfb-run -a` does, in-process):
// started on a free display number (Xvfb -displayfd), DISPLAY pointed at it while the object
// lives, the server killed and DISPLAY restored when it dies. Never waits longer than the
// timeout for the server to come up.
#include <string>
#include <sys/types.h>

namespace dingdent::viz {

class VirtualDisplay {
public:
  VirtualDisplay() = default;
  ~VirtualDisplay();
  VirtualDisplay(const VirtualDisplay&) = delete;
  VirtualDisplay& operator=(const VirtualDisplay&) = delete;

  void setTimeout(double seconds) { timeout_s_ = seconds; }

  // True when the server is up and DISPLAY names it. On false, problem() says why (Xvfb not
  // installed, it did not start in time, ...).
  bool start();
  void stop();
  bool running() const { return pid_ > 0; }
  const std::string& display() const { return display_; }
  const std::string& problem() const { return problem_; }

  // The Xvfb executable on PATH, or empty.
  static std::string findXvfb();

private:
  double timeout_s_ = 15.0;
  pid_t pid_ = -1;
  std::string display_, problem_, saved_display_;
  bool had_display_ = false;
};

}  // namespace dingdent::viz
