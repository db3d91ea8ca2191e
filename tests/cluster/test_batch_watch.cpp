// `dingdent batch --watch IN --output OUT`: each scan dropped into IN is run once when
// complete; a restart after SIGKILL neither redoes a finished scan nor loses one; SIGTERM
// ends it cleanly; marker mode waits for FILE.done.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "../cli/cli_fixture.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {
// Starts `dingdent -q batch --watch IN --output OUT ARGS...` in the background.
pid_t startWatcher(const fs::path& in, const fs::path& out, std::vector<std::string> extra) {
  std::vector<std::string> args = {dingdentBinary().string(), "-q", "batch", "--watch", in.string(), "--output", out.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// The files watch-state.json records as finished (none while it is not there yet).
std::vector<std::string> finishedFiles(const fs::path& out) {
  std::vector<std::string> files;
  try {
    const auto state = nlohmann::json::parse(readTextFile(out / "watch-state.json"));
    for (const auto& s : state.at("scans")) files.push_back(s.at("file").get<std::string>());
  } catch (const std::exception&) {
    // not written yet
  }
  return files;
}
std::size_t finishedScans(const fs::path& out) { return finishedFiles(out).size(); }

// Kills the background watcher when a failed assertion leaves the test early.
struct KillOnExit {
  pid_t pid;
  ~KillOnExit() {
    if (pid > 0 && ::kill(pid, SIGKILL) == 0) ::waitpid(pid, nullptr, 0);
  }
};

bool waitFor(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

// summary.csv: scan name -> how many rows, and the status of each.
std::map<std::string, std::vector<std::string>> summaryByScan(const fs::path& out) {
  std::map<std::string, std::vector<std::string>> rows;
  std::istringstream in(readTextFile(out / "summary.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "scan,status,deformations,seconds,error");
  while (std::getline(in, line)) {
    const auto c1 = line.find(',');
    rows[line.substr(0, c1)].push_back(line.substr(c1 + 1, line.find(',', c1 + 1) - c1 - 1));
  }
  return rows;
}
}  // namespace

TEST(BatchWatch, RestartAfterSigkillNeitherRedoesNorLosesAScan) {
  if (!fs::exists(dingdentBinary())) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  fs::create_directory(dir / "in");
  for (const char* name : {"a.xyz", "b.xyz", "c.xyz", "d.xyz"}) writeTextFile(dir / "in" / name, planeXyz(false));
  writeTextFile(dir / "in" / ".partial.xyz", "1 2");  // hidden: a scanner's temporary file
  const pid_t first = startWatcher(dir / "in", dir / "out", {"--watch-settle", "0.2", "--watch-poll", "0.1"});
  ASSERT_GT(first, 0);
  KillOnExit guard{first};
  ASSERT_TRUE(waitFor([&] { return finishedScans(dir / "out") >= 1; }, 120)) << "the first scan never finished";
  ::kill(first, SIGKILL);
  int status = 0;
  ::waitpid(first, &status, 0);
  guard.pid = -1;
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::size_t before = finishedScans(dir / "out");
  ASSERT_LT(before, 4u) << "all scans finished before the kill: the test did not test the restart";
  std::map<std::string, fs::file_time_type> stamps;
  for (const std::string& scan : finishedFiles(dir / "out")) {
    const fs::path report = dir / "out" / fs::path(scan).stem() / "report.json";
    ASSERT_TRUE(fs::exists(report)) << scan;
    stamps[scan] = fs::last_write_time(report);
  }
  EXPECT_EQ(stamps.size(), before);

  writeTextFile(dir / "in" / "e.xyz", planeXyz(true));  // dropped while the watcher was down
  const auto restart = runDingdent("-q batch --watch " + quote(dir / "in") + " --output " + quote(dir / "out") +
                                   " --watch-settle 0.2 --watch-poll 0.1 --watch-exit-when-idle 1");
  EXPECT_EQ(restart.exit_code, 0) << restart.err << restart.out;
  const auto rows = summaryByScan(dir / "out");
  EXPECT_EQ(rows.size(), 5u) << readTextFile(dir / "out" / "summary.csv");
  for (const char* name : {"a.xyz", "b.xyz", "c.xyz", "d.xyz", "e.xyz"}) {
    ASSERT_EQ(rows.count(name), 1u) << name << " lost\n" << readTextFile(dir / "out" / "summary.csv");
    EXPECT_EQ(rows.at(name), std::vector<std::string>{"ok"}) << name << " listed more than once, or failed";
  }
  for (const auto& [scan, stamp] : stamps)
    EXPECT_EQ(fs::last_write_time(dir / "out" / fs::path(scan).stem() / "report.json"), stamp) << scan << " was run again";
  EXPECT_FALSE(fs::exists(dir / "out" / ".partial")) << "a hidden file is not a scan";
}

TEST(BatchWatch, MarkerModeWaitsForTheMarkerAndSigtermEndsCleanly) {
  if (!fs::exists(dingdentBinary())) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  fs::create_directory(dir / "in");
  writeTextFile(dir / "in" / "scan.xyz", planeXyz(false));
  const pid_t watcher = startWatcher(dir / "in", dir / "out", {"--watch-ready", "marker", "--watch-poll", "0.1"});
  ASSERT_GT(watcher, 0);
  KillOnExit guard{watcher};
  ASSERT_TRUE(waitFor([&] { return fs::exists(dir / "out" / "summary.csv"); }, 30)) << "the watcher did not start";
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_FALSE(fs::exists(dir / "out" / "scan.log")) << "started before its marker";
  writeTextFile(dir / "in" / "scan.xyz.done", "");
  EXPECT_TRUE(waitFor([&] { return finishedScans(dir / "out") == 1; }, 120)) << "not run after its marker";
  ::kill(watcher, SIGTERM);
  int status = 0;
  ::waitpid(watcher, &status, 0);
  guard.pid = -1;
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "status " << status;
  EXPECT_EQ(summaryByScan(dir / "out").at("scan.xyz"), std::vector<std::string>{"ok"});
}

TEST(BatchWatch, WatchWithAnInputFolderOrAShardIsExitTwo) {
  if (!fs::exists(dingdentBinary())) GTEST_SKIP() << "skipped: the dingdent binary is not built";
  TempDir dir;
  fs::create_directory(dir / "in");
  const auto both = runDingdent("batch " + quote(dir / "in") + " --watch " + quote(dir / "in") + " --output " + quote(dir / "out"));
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_EQ(both.err.rfind("dingdent: error: --watch: ", 0), 0u) << both.err;
  const auto shard = runDingdent("batch --watch " + quote(dir / "in") + " --shard 0/2 --output " + quote(dir / "out"));
  EXPECT_EQ(shard.exit_code, 2);
  const auto none = runDingdent("batch --output " + quote(dir / "out"));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err.rfind("dingdent: error: batch: INPUT_DIR or --watch DIR is required", 0), 0u) << none.err;
}
