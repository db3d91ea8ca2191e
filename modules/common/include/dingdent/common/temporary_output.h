#pragma once
// Output written under a temporary name beside its final place and renamed there when
// complete, so that a stopped or failed command leaves nothing half-written. The names
// carry the writer's process id (".NAME.tmp-PID", ".NAME.tmp-PID.EXT" for files whose
// writers go by the extension): a later command writing into the same folder removes
// those whose process is gone (a run killed with SIGKILL, a machine that lost power).
// While registered here, a temporary is also removed when a stop signal arrives
// (stop_signals.h).
#include <filesystem>
#include <functional>
#include <string>

namespace dingdent {

// parent(final)/.NAME.tmp-PID, or .STEM.tmp-PID.EXT when keep_extension is set.
std::filesystem::path temporaryPathFor(const std::filesystem::path& final_path, bool keep_extension = false);

// Removes the entries of `folder` named as temporaryPathFor names them whose process no
// longer exists (on this machine: a process id is only meaningful in one pid namespace).
// Returns how many were removed; never throws.
int sweepStaleTemporaries(const std::filesystem::path& folder);

// One temporary file or folder, registered for removal on a stop signal from construction
// until commit() or destruction. Destroyed without commit() (an exception, a failed
// write), it removes the temporary.
class TemporaryOutput {
public:
  explicit TemporaryOutput(std::filesystem::path path);
  ~TemporaryOutput();
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Runs move_into_place (the rename) while no stop signal can remove the temporary, then
  // forgets it. What move_into_place throws is passed on; the temporary is then removed.
  void commit(const std::function<void()>& move_into_place);

private:
  std::filesystem::path path_;
  bool registered_ = false;
};

namespace detail {
// For the stop-signal handler: removes every registered temporary and keeps the registry
// locked, so that no commit can begin afterwards. Called once, just before the process exits.
int removeRegisteredTemporariesAndLock();
// For a fork()ed child: the parent's temporaries are the parent's to remove.
void forgetRegisteredTemporaries();
}  // namespace detail

}  // namespace dingdent
