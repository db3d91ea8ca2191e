#include "dingdent/common/progress.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "dingdent/common/log.h"

namespace dingdent::progress {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kJsonInterval = 0.5;      // seconds between JSON lines within a stage
constexpr double kTerminalAfter = 2.0;     // a stage shows progress on a terminal after this long
constexpr double kTerminalInterval = 2.0;  // and then at most this often

std::mutex g_mutex;
Output g_output = Output::None;
std::string g_stage;
std::size_t g_index = 0, g_count = 1;
double g_reported = 0.0;  // the last fraction written: what is written never decreases
bool g_chain_started = false;
Clock::time_point g_chain_start, g_stage_start, g_last_line;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// With g_mutex held.
void writeJson(double fraction) {
  g_reported = std::max(g_reported, std::clamp(fraction, 0.0, 1.0));
  const nlohmann::json line = {{"stage", g_stage}, {"fraction", g_reported},
                               {"seconds", std::round(since(g_chain_start) * 1000.0) / 1000.0}};
  std::fprintf(stderr, "%s\n", line.dump().c_str());
  std::fflush(stderr);
  g_last_line = Clock::now();
}

double overall(double stage_fraction) {
  return (static_cast<double>(g_index) + std::clamp(stage_fraction, 0.0, 1.0)) / static_cast<double>(g_count);
}

}  // namespace

void setOutput(Output output) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_output = output;
}

Output output() {
  std::lock_guard<std::mutex> lock(g_mutex);
  return g_output;
}

void beginStage(const std::string& name, std::size_t index, std::size_t count) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_output == Output::None) return;
  if (!g_chain_started) g_chain_start = Clock::now(), g_chain_started = true;
  g_stage = name;
  g_index = index;
  g_count = std::max<std::size_t>(count, 1);
  g_stage_start = g_last_line = Clock::now();
  if (g_output == Output::Json) writeJson(overall(0.0));
}

void endStage() {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_output == Output::Json) writeJson(overall(1.0));
}

void stageFraction(double fraction) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_output == Output::Json) {
    if (since(g_last_line) >= kJsonInterval) writeJson(overall(fraction));
  } else if (g_output == Output::Terminal) {
    if (since(g_stage_start) < kTerminalAfter || since(g_last_line) < kTerminalInterval) return;
    g_last_line = Clock::now();
    char text[64];
    std::snprintf(text, sizeof text, ": %.0f%% after %.0f s", 100.0 * std::clamp(fraction, 0.0, 1.0), since(g_stage_start));
    log::info("  " + g_stage + text);
  }
}

}  // namespace dingdent::progress
