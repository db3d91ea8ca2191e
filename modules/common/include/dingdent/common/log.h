#pragma once
// A tiny levelled logger on stderr. Hot loops never log: stages log once per call.
#include <sstream>
#include <string>

namespace dingdent::log {

enum class Level { Quiet = 0, Normal = 1, Verbose = 2 };

void setLevel(Level level);
Level level();

void info(const std::string& message);     // shown unless --quiet
void detail(const std::string& message);   // shown with --verbose
void warn(const std::string& message);     // shown unless --quiet, prefixed "warning: "
// Shown when stderr is a terminal (a person is watching) or with --verbose: progress that
// would only clutter a batch log.
void progress(const std::string& message);

// While held, info/detail/warn messages are kept back instead of printed: a command
// holds its preliminary messages until the input and the chain have been checked, so bad
// input yields exactly one line on stderr (the error). release() prints what was kept.
void hold();
void release();
void discardHeld();  // drops what was kept and stops holding

// For a process stopped by a signal (stop_signals.h): waits for a message being printed to
// end, then keeps every thread's later messages from being printed; never returns the lock.
void stopForExit();

// Progress for long stages: prints "<label>: NN%" at most every few percent, only when
// stderr is a terminal or verbose output is on, so logs from batch runs stay short.
class Progress {
public:
  Progress(std::string label, std::size_t total);
  void update(std::size_t done);
  void finish();

private:
  std::string label_;
  std::size_t total_;
  int last_percent_ = -1;
  bool enabled_;
};

}  // namespace dingdent::log
