#include "dingdent/common/progress.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>

#include "dingdent/common/log.h"

namespace dingdent::progress {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kTerminalAfter = 2.0;     // a stage shows progress on a terminal after this long
constexpr double kTerminalInterval = 2.0;  // and then at most this often

std::mutex g_mutex;
Output g_output = Output::None;
double g_json_interval = 0.5;  // seconds between JSON lines within a stage
std::FILE* g_json_out = nullptr;  // nullptr: stderr
long long g_scan_index = -1;   // -1: no scan fields
std::string g_scan_name;
std::string g_stage;
std::size_t g_index = 0, g_count = 1;
double g_reported = 0.0;  // the last fraction written: what is written never decreases
bool g_chain_started = false;
Clock::time_point g_chain_start, g_stage_start, g_last_line;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// With g_mutex held.
void writeJson(double fraction) {
  g_reported = std::max(g_reported, std::clamp(fraction, 0.0, 1.0));
  nlohmann::json line = nlohmann::json::object();
  if (g_scan_index >= 0) line = {{"scan_index", g_scan_index}, {"scan", g_scan_name}};
  line["stage"] = g_stage;
  line["fraction"] = g_reported;
  line["seconds"] = std::round(since(g_chain_start) * 1000.0) / 1000.0;
  // One write per line: the scans of a batch share one stderr, and a line under PIPE_BUF
  // written at once is never interleaved with another's.
  const std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  std::FILE* out = g_json_out ? g_json_out : stderr;
  std::fwrite(text.data(), 1, text.size(), out);
  std::fflush(out);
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

void setJsonDescriptor(int fd) {
  std::lock_guard<std::mutex> lock(g_mutex);
  if (g_json_out) std::fclose(g_json_out);
  g_json_out = fd >= 0 ? ::fdopen(fd, "w") : nullptr;
  if (g_json_out) std::setvbuf(g_json_out, nullptr, _IOFBF, 1 << 14);  // flushed once per line
}

void setJsonScan(long long index, const std::string& name) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_scan_index = index;
  g_scan_name = name;
}

void setJsonInterval(double seconds) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_json_interval = std::max(0.0, seconds);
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
    if (since(g_last_line) >= g_json_interval) writeJson(overall(fraction));
  } else if (g_output == Output::Terminal) {
    if (since(g_stage_start) < kTerminalAfter || since(g_last_line) < kTerminalInterval) return;
    g_last_line = Clock::now();
    char text[64];
    std::snprintf(text, sizeof text, ": %.0f%% after %.0f s", 100.0 * std::clamp(fraction, 0.0, 1.0), since(g_stage_start));
    log::info("  " + g_stage + text);
  }
}

}  // namespace dingdent::progress
