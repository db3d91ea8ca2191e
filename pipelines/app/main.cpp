// dingdent: finds dings and dents on body panels in 3D scans. See README.md and docs/.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <new>

#include <unistd.h>

#include "commands.h"
#include "dingdent/common/error.h"
#include "dingdent/common/log.h"
#include "dingdent/common/parallel.h"
#include "dingdent/common/printable.h"
#include "dingdent/common/progress.h"
#include "dingdent/common/stop_signals.h"
#include "dingdent/pipeline/version.h"

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace {
// The chain allocates and frees arrays of tens of MB stage after stage (clouds, meshes,
// grids). glibc serves every block above its mmap threshold (at most 32 MB) with a fresh
// mmap and unmaps it on free, so each new array is faulted in and zeroed page by page again:
// on the 1 M-point bench scan about 110 000 extra page faults, ~0.3 s of system time and
// ~0.2 s of user time (cache misses on fresh pages). Here large blocks come from the heap
// like small ones and freed memory stays for reuse (peak RSS unchanged: the peak is touched
// anyway). Threads' arenas still fall back to mmap for blocks larger than their heaps, and
// the main heap falls back to mmap when it cannot grow. Placement only, no result changes.
void keepFreedMemoryForReuse() {
#ifdef __GLIBC__
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}
// Runs the chosen command; what it throws becomes the one error line and exit 2.
int runAction(const dingdent::app::Action& action) {
  using namespace dingdent;
  try {
    return action ? action() : 0;
  } catch (const InputError& e) {
    std::cerr << errorLine(e.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "dingdent: error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << errorLine(std::string("internal error: ") + e.what()) << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace dingdent;
  keepFreedMemoryForReuse();
  stop::installSignalHandling();  // SIGTERM, SIGINT, SIGHUP: temporaries removed, exit 128 + signal
  CLI::App app{"dingdent " + std::string(pipeline::kVersion) +
               ": finds dings and dents on automotive body panels in 3D scans, without a CAD model."};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet/--verbose work after the subcommand too
  app.set_version_flag("--version", std::string("dingdent ") + pipeline::kVersion);
  bool quiet = false, verbose = false;
  app.add_flag("-q,--quiet", quiet, "only errors on stderr")->group("Output");
  app.add_flag("-v,--verbose", verbose, "more detail on stderr")->group("Output");
  int threads = 0;
  app.add_option("--threads", threads,
                 "threads for the parallel loops (default: OMP_NUM_THREADS, else every core this process "
                 "may use); results do not depend on it")
      ->check(CLI::Range(1, 4096))
      ->group("Performance");

  app::Action action;
  app::addRunCommand(app, action);
  app::addValidateCommand(app, action);
  app::addStagesCommand(app, action);
  app::addSynthCommand(app, action);
  app::addEvaluateCommand(app, action);
  app::addEvaluateSuiteCommand(app, action);
  app::addReconstructCommand(app, action);
  app::addBatchCommand(app, action);
  app::addViewCommand(app, action);
  app::addSnapshotCommand(app, action);
  app::addExperimentCommand(app, action);
  app::addFitCertaintyCommand(app, action);
  app::addMergeCommand(app, action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help, --help-all, --version (CLI11's CallForHelp is a Success)
  } catch (const CLI::ParseError& e) {
    std::cerr << errorLine(std::string(e.what()) + " (see dingdent --help)") << "\n";
    return 2;
  }
  setThreadCount(threads);  // 0: not given
  log::setLevel(quiet ? log::Level::Quiet : verbose ? log::Level::Verbose : log::Level::Normal);
  log::detail("parallel loops on " + std::to_string(threadCount()) + " threads");
  if (::isatty(STDERR_FILENO)) progress::setOutput(progress::Output::Terminal);  // a person is watching
  const int code = runAction(action);
  stop::waitIfStopping();  // a stop signal arrived: its thread ends the process
  return code;
}
