#pragma once
// What `dingdent batch` over a folder, its --shard and its --watch mode share: the options,
// the checks made once before any scan, and one scan as a `/proc/self/exe run ...` process
// with its summary.csv row.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace dingdent::app {

struct BatchArgs {
  std::string input_dir, output_dir, config, viewpoint, units = "mm", max_memory;
  double min_size = 5.0, max_size = 50.0;
  int jobs = 1;
  std::vector<std::string> overrides;
  std::string shard;            // "K/N": every N-th scan of the sorted list, from the K-th (0-based)
  std::string watch_dir;        // --watch: the folder a scanner drops files into
  double watch_idle_exit = 0;   // --watch-exit-when-idle SECONDS (0: until SIGTERM or SIGINT)
  double watch_settle = 2.0;    // --watch-settle: a file is complete when unchanged this long
  std::string watch_ready = "stable";  // "stable" (size and time unchanged) or "marker" (FILE.done)
  double watch_poll = 0.5;      // --watch-poll SECONDS
  std::string progress;         // "json": each scan's progress lines on the batch's stderr
};

// The checked setup: everything that would make every scan fail is checked once, up front
// (InputError, exit 2).
struct BatchSetup {
  std::filesystem::path input_dir, output_dir;
  std::vector<std::string> run_args;  // `run`'s options after INPUT --output DIR, the same for every scan
  // --progress json: each scan's process writes its progress lines, with its index and name,
  // to the batch's stderr (fd 3 in the child), and a finished scan is a JSON line too.
  bool progress_json = false;
};
BatchSetup setupBatch(const BatchArgs& args, const std::string& input_dir);

struct ScanJob {
  std::filesystem::path input;
  std::string name;  // the output folder's name: the stem, or the file name when stems collide
  std::string status = "pending";  // ok, skipped, failed
  long long deformations = -1;
  double seconds = 0.0;
  std::string error;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  long long index = -1;  // its place in the sorted folder (a watched folder: in arrival order)
};

// Whether readScan takes the file, by its extension.
bool isScanFile(const std::filesystem::path& file);
// The scans of the folder (not recursive), sorted by file name, so the summary's order and
// the output names never depend on the directory's order or on --jobs.
std::vector<ScanJob> listScans(const std::filesystem::path& dir);
long long countDeformations(const std::filesystem::path& report);

// Starts `/proc/self/exe run <scan> --output OUT_DIR/<name> ...`, stdout and stderr into
// OUT_DIR/<name>.log; the process is killed if the batch dies. -1 when it cannot start.
pid_t startScan(const ScanJob& job, const BatchSetup& setup);
// Records a finished scan's process (waitpid's status): ok with its deformations, or failed
// with its one-line error; prints "[status] file".
void finishScan(ScanJob& job, int status, const BatchSetup& setup);

inline constexpr const char* kSummaryHeader = "scan,status,deformations,seconds,error\n";
// The scan's summary.csv line, with its '\n'.
std::string summaryRow(const ScanJob& job);
// OUT_DIR/summary.csv, atomically.
void writeSummary(const std::filesystem::path& out_dir, const std::vector<ScanJob>& jobs);

}  // namespace dingdent::app
