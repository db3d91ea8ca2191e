#include "dingdent/common/log.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <vector>

namespace dingdent::log {
namespace {
std::atomic<Level> g_level{Level::Normal};
std::mutex g_mutex;
bool g_held = false;
std::vector<std::string> g_kept;
void emit(const std::string& text) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_held) g_kept.push_back(text);
  else std::cerr << text << '\n';
}
}  // namespace

void setLevel(Level level) { g_level = level; }

void hold() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_held = true;
}

void discardHeld() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_held = false;
  g_kept.clear();
}

void release() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_held = false;
  for (const auto& text : g_kept) std::cerr << text << '\n';
  g_kept.clear();
}
Level level() { return g_level; }

void stopForExit() {
  g_mutex.lock();  // never unlocked: the process is about to _exit
  std::cerr.flush();
}

void info(const std::string& message) {
  if (g_level >= Level::Normal) emit(message);
}
void detail(const std::string& message) {
  if (g_level >= Level::Verbose) emit(message);
}
void warn(const std::string& message) {
  if (g_level >= Level::Normal) emit("warning: " + message);
}

void progress(const std::string& message) {
  if (g_level >= Level::Verbose || (g_level >= Level::Normal && isatty(STDERR_FILENO))) emit(message);
}

Progress::Progress(std::string label, std::size_t total)
    : label_(std::move(label)), total_(total),
      enabled_(g_level >= Level::Verbose || (g_level >= Level::Normal && isatty(STDERR_FILENO))) {}

void Progress::update(std::size_t done) {
  if (!enabled_ || total_ == 0) return;
  const int percent = static_cast<int>(100.0 * static_cast<double>(done) / static_cast<double>(total_));
  if (percent >= last_percent_ + 10 || (percent == 100 && last_percent_ != 100)) {
    last_percent_ = percent;
    std::lock_guard<std::mutex> lock(g_mutex);
    std::cerr << "  " << label_ << ": " << percent << "%\n";
  }
}

void Progress::finish() { update(total_); }

}  // namespace dingdent::log
