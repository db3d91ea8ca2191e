// A stop signal reaches the workers of a process pool: a child of this test installs the
// signal handling and runs a pool of long jobs; SIGTERM to it must end it with 143 soon,
// with its running workers stopped and no job started after the signal.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "dingdent/common/stop_signals.h"
#include "dingdent/experiment/process_pool.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

// Processes (not zombies) whose command line holds `text`.
int processesMentioning(const std::string& text) {
  int n = 0;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = dingdent::test::readTextFile(e.path() / "cmdline");
    const std::string stat = dingdent::test::readTextFile(e.path() / "stat");
    const auto close = stat.rfind(')');
    if (close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z') continue;
    for (char& c : cmdline) c = c == '\0' ? ' ' : c;
    n += cmdline.find(text) != std::string::npos ? 1 : 0;
  }
  return n;
}

TEST(StopSignalsPool, SigtermStopsThePoolsWorkersAndStartsNoMore) {
  dingdent::test::TempDir dir;
  // A sleep whose argument is unique to this test, so its processes can be found.
  const std::string seconds = "61." + std::to_string(::getpid() % 1000);
  const pid_t runner = ::fork();
  if (runner == 0) {
    dingdent::stop::installSignalHandling();
    std::vector<dingdent::experiment::ProcessJob> jobs;
    for (int i = 0; i < 6; ++i) jobs.push_back({{"/bin/sleep", seconds}, dir / ("job" + std::to_string(i) + ".log")});
    dingdent::experiment::ProcessPool pool;
    pool.setJobs(2);
    pool.run(jobs, [](std::size_t, const dingdent::experiment::ProcessResult&) {});
    dingdent::stop::waitIfStopping();
    ::_exit(0);
  }
  ASSERT_GT(runner, 0);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (processesMentioning("sleep " + seconds) < 2 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const bool started = processesMentioning("sleep " + seconds) == 2;
  ::kill(runner, SIGTERM);
  const auto signalled = std::chrono::steady_clock::now();
  int status = 0;
  ASSERT_EQ(::waitpid(runner, &status, 0), runner);
  const double seconds_to_stop = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  ASSERT_TRUE(started) << "the pool never had its two workers running";
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 143);
  EXPECT_LT(seconds_to_stop, 8.0) << "the workers were not stopped by the forwarded signal (10 s grace, then SIGKILL)";
  EXPECT_EQ(processesMentioning("sleep " + seconds), 0) << "a worker outlived the pool";
  // Jobs 0 and 1 ran; none was started after the signal (a started job truncates its log).
  for (int i = 2; i < 6; ++i) EXPECT_FALSE(fs::exists(dir / ("job" + std::to_string(i) + ".log"))) << "job " << i << " started";
}

}  // namespace
