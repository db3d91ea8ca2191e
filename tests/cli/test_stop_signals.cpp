// Stopping a run with a signal, through the dingdent binary: SIGTERM, SIGINT and SIGHUP
// end it with 128 + the signal and one line on stderr, and leave neither the temporary
// output folder nor a final one; a batch's workers are stopped with it; a temporary left by
// a process that is gone (SIGKILL) is removed by the next run writing into the same folder.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <random>
#include <thread>

#include "cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

// A noisy, gently curved 300 x 300 mm sheet at 0.5 mm spacing (360 000 points): the
// default chain needs several seconds on it, long enough to be stopped half-way.
void writeLargeScan(const fs::path& path) {
  std::mt19937 rng(18);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  std::ofstream out(path);
  for (int j = 0; j < 600; ++j)
    for (int i = 0; i < 600; ++i) {
      const float x = 0.5f * i, y = 0.5f * j;
      out << x << ' ' << y << ' ' << 0.0005f * (x - 150) * (x - 150) + noise(rng) << '\n';
    }
}

// dingdent with `args`, stdout and stderr into files in `dir`; returns its pid.
pid_t startDingdent(const std::vector<std::string>& args, const fs::path& dir) {
  const std::string binary = dingdentBinary().string();
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(o, 1);
  ::dup2(e, 2);
  std::vector<char*> argv{const_cast<char*>(binary.c_str())};
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(binary.c_str(), argv.data());
  ::_exit(127);
}

// Waits until `path` (a glob-free name: any entry of `folder` that starts with `prefix`)
// exists; false after `seconds`.
bool waitForEntry(const fs::path& folder, const std::string& prefix, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().filename().string().rfind(prefix, 0) == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

std::vector<std::string> entriesContaining(const fs::path& folder, const std::string& part) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(folder))
    if (e.path().filename().string().find(part) != std::string::npos) found.push_back(e.path().string());
  return found;
}

// Processes (other than zombies) whose command line mentions `text`.
int processesMentioning(const std::string& text) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = readTextFile(e.path() / "cmdline"), stat = readTextFile(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z') continue;
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    n += cmdline.find(text) != std::string::npos ? 1 : 0;
  }
  return n;
}

class StopSignals : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    scan_dir_ = new TempDir;
    writeLargeScan(*scan_dir_ / "large.xyz");
  }
  static void TearDownTestSuite() { delete scan_dir_; }
  static fs::path largeScan() { return *scan_dir_ / "large.xyz"; }

  // Runs `dingdent -q run large.xyz --output DIR/out`, sends `signal` once the run has
  // created its temporary folder and a stage is running, and checks how it ended.
  void expectCleanStop(int signal, const std::string& name) {
    SCOPED_TRACE(name);
    TempDir dir;
    const pid_t pid = startDingdent({"-q", "run", largeScan().string(), "--output", (dir / "out").string()}, dir.path());
    ASSERT_GT(pid, 0);
    const bool started = waitForEntry(dir.path(), ".out.tmp-", 120.0);
    if (started) std::this_thread::sleep_for(std::chrono::milliseconds(700));
    ::kill(pid, signal);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(started) << "the run never created its temporary folder: " << readTextFile(dir / "stderr");
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << " instead of stopping cleanly";
    EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
    const std::string err = readTextFile(dir / "stderr");
    EXPECT_EQ(err, "dingdent: stopped by " + name + ": unfinished output removed\n");
    EXPECT_FALSE(fs::exists(dir / "out")) << "a stopped run must leave no output folder";
    EXPECT_TRUE(entriesContaining(dir.path(), ".tmp-").empty()) << entriesContaining(dir.path(), ".tmp-").front();
  }

  static TempDir* scan_dir_;
};
TempDir* StopSignals::scan_dir_ = nullptr;

TEST_F(StopSignals, SigtermStopsARunWith143) { expectCleanStop(SIGTERM, "SIGTERM"); }
TEST_F(StopSignals, SigintStopsARunWith130) { expectCleanStop(SIGINT, "SIGINT"); }
TEST_F(StopSignals, SighupStopsARunWith129) { expectCleanStop(SIGHUP, "SIGHUP"); }

// The batch's workers (one `dingdent run` per scan) get the signal too: none is left
// running, none leaves a temporary folder, and no scan is started after the signal.
TEST_F(StopSignals, SigtermStopsABatchAndItsWorkers) {
  TempDir dir;
  fs::create_directories(dir / "in");
  fs::create_symlink(largeScan(), dir / "in" / "a.xyz");
  fs::create_symlink(largeScan(), dir / "in" / "b.xyz");
  fs::create_symlink(largeScan(), dir / "in" / "c.xyz");  // waits for a free job: never started
  const pid_t pid = startDingdent({"-q", "batch", (dir / "in").string(), "--output", (dir / "out").string(), "-j", "2"},
                                  dir.path());
  ASSERT_GT(pid, 0);
  fs::create_directories(dir / "out");
  const bool started = waitForEntry(dir / "out", ".a.tmp-", 120.0) && waitForEntry(dir / "out", ".b.tmp-", 120.0);
  if (started) std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(started) << "the workers never created their temporary folders";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_EQ(readTextFile(dir / "stderr"), "dingdent: stopped by SIGTERM: unfinished output removed\n");
  EXPECT_EQ(processesMentioning((dir / "out").string()), 0) << "a worker outlived the batch";
  EXPECT_TRUE(entriesContaining(dir / "out", ".tmp-").empty()) << entriesContaining(dir / "out", ".tmp-").front();
  EXPECT_FALSE(fs::exists(dir / "out" / "a" / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "out" / "c.log")) << "a scan was started after the signal";
  // Each worker was stopped by the forwarded signal, and said so in its log.
  EXPECT_NE(readTextFile(dir / "out" / "a.log").find("stopped by SIGTERM"), std::string::npos) << readTextFile(dir / "out" / "a.log");
}

// An experiment stopped while its workers run: exit 143, the one line, no results table
// (results.csv, results_scans.csv, results.md would list the stopped runs as failed), and no
// run left half-written: a run folder is complete (report.json and evaluation.json) or absent.
TEST_F(StopSignals, SigtermStopsAnExperimentWithoutHalfWrittenResults) {
  TempDir dir;
  fs::create_directories(dir / "scans");
  fs::create_symlink(largeScan(), dir / "scans" / "large.xyz");
  writeTextFile(dir / "scans" / "large.truth.json",
                R"({"deformations": [{"type": "dent", "center": [150, 150, 0], "radius_mm": 10, "depth_mm": 1}],
                    "operator": {"min_size_mm": 5, "max_size_mm": 50}})");
  writeTextFile(dir / "exp.yaml", R"(
name: stopped
chains:
  - {name: default}
scan_sets:
  - {name: large, path: scans}
sweeps:
  - {parameter: analysis.octree.cell_fraction, values: [1.0, 0.9, 0.8]}
)");
  const fs::path out = dir / "out";
  const pid_t pid = startDingdent({"-q", "experiment", (dir / "exp.yaml").string(), "--jobs", "1", "--no-plot", "--output",
                                   out.string()},
                                  dir.path());
  ASSERT_GT(pid, 0);
  // The first worker's temporary run folder, somewhere under out/runs/.
  bool started = false;
  for (int i = 0; i < 6000 && !started; ++i) {
    std::error_code ec;
    if (fs::exists(out / "runs", ec))
      for (fs::recursive_directory_iterator it(out / "runs", ec), end; !ec && it != end && !started; it.increment(ec))
        started = it->path().filename().string().find(".tmp-") != std::string::npos;
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (started) std::this_thread::sleep_for(std::chrono::milliseconds(700));
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(started) << "no worker created its temporary folder: " << readTextFile(dir / "stderr");
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << " instead of stopping cleanly";
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_EQ(readTextFile(dir / "stderr"), "dingdent: stopped by SIGTERM: unfinished output removed\n");
  for (const char* table : {"results.csv", "results_scans.csv", "results.md"})
    EXPECT_FALSE(fs::exists(out / table)) << table << " written for a stopped experiment";
  EXPECT_TRUE(entriesContaining(out, ".tmp-").empty()) << entriesContaining(out, ".tmp-").front();
  EXPECT_EQ(processesMentioning(out.string()), 0) << "a worker outlived the experiment";
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.path().filename() == "report.json") EXPECT_TRUE(fs::exists(e.path().parent_path() / "evaluation.json")) << e.path();
}

// SIGKILL cannot be caught: the temporary folder stays. The next run writing into the same
// folder removes it because its process is gone, and leaves a live process's alone.
TEST(StaleTemporaries, ARunRemovesThoseOfProcessesThatAreGone) {
  TempDir dir;
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ASSERT_GT(gone, 0);
  ASSERT_EQ(::waitpid(gone, nullptr, 0), gone);
  const fs::path stale = dir / (".x.tmp-" + std::to_string(gone));
  const fs::path stale_file = dir / (".scan.tmp-" + std::to_string(gone) + ".ply");
  const fs::path live = dir / (".y.tmp-" + std::to_string(::getpid()));
  fs::create_directories(stale / "sub");
  writeTextFile(stale / "sub" / "report.json", "{");
  writeTextFile(stale_file, "ply");
  fs::create_directories(live);
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  const auto r = runDingdent("-q run " + quote(dir / "panel.xyz") + " --output " + quote(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(stale)) << "the dead process's folder should have been removed";
  EXPECT_FALSE(fs::exists(stale_file));
  EXPECT_TRUE(fs::exists(live)) << "a live process's temporary must stay";
  EXPECT_TRUE(fs::exists(dir / "out" / "report.json"));
}

}  // namespace
