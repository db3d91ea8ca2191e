#include "dingdent/common/temporary_output.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <regex>
#include <set>

namespace dingdent {
namespace fs = std::filesystem;
namespace {

// Never destroyed: the stop thread may use them while the main thread is exiting.
std::mutex& registryMutex() {
  static auto* m = new std::mutex;
  return *m;
}
std::multiset<std::string>& registry() {
  static auto* paths = new std::multiset<std::string>;
  return *paths;
}

bool processGone(long pid) {
  if (pid <= 0 || pid == static_cast<long>(::getpid())) return false;
  return ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

// remove_all can race with a thread still writing into the folder (a file created after the
// folder was listed); a few attempts are enough.
void removeQuietly(const fs::path& path) {
  std::error_code ec;
  for (int attempt = 0; attempt < 5; ++attempt) {
    fs::remove_all(path, ec);
    if (!ec && !fs::exists(fs::symlink_status(path, ec))) return;
  }
}

}  // namespace

fs::path temporaryPathFor(const fs::path& final_path, bool keep_extension) {
  const fs::path parent = final_path.has_parent_path() ? final_path.parent_path() : fs::path(".");
  const std::string pid = std::to_string(::getpid());
  if (keep_extension && final_path.has_extension())
    return parent / ("." + final_path.stem().string() + ".tmp-" + pid + final_path.extension().string());
  return parent / ("." + final_path.filename().string() + ".tmp-" + pid);
}

int sweepStaleTemporaries(const fs::path& folder) {
  static const std::regex kTemporaryName(R"(^\..+\.tmp-([0-9]{1,9})(\.[A-Za-z0-9]+)?$)");
  int removed = 0;
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    std::smatch match;
    if (!std::regex_match(name, match, kTemporaryName) || !processGone(std::stol(match[1].str()))) continue;
    removeQuietly(it->path());
    ++removed;
  }
  return removed;
}

TemporaryOutput::TemporaryOutput(fs::path path) : path_(std::move(path)) {
  std::lock_guard<std::mutex> lock(registryMutex());
  registry().insert(path_.string());
  registered_ = true;
}

TemporaryOutput::~TemporaryOutput() {
  if (!registered_) return;
  std::lock_guard<std::mutex> lock(registryMutex());
  registry().erase(registry().find(path_.string()));
  removeQuietly(path_);
}

void TemporaryOutput::commit(const std::function<void()>& move_into_place) {
  std::lock_guard<std::mutex> lock(registryMutex());
  move_into_place();  // if it throws, the destructor removes the temporary
  registry().erase(registry().find(path_.string()));
  registered_ = false;
}

namespace detail {
int removeRegisteredTemporariesAndLock() {
  registryMutex().lock();  // never unlocked: the process exits next
  for (const auto& path : registry()) removeQuietly(path);
  return static_cast<int>(registry().size());
}
void forgetRegisteredTemporaries() {
  std::lock_guard<std::mutex> lock(registryMutex());
  registry().clear();
}
}  // namespace detail

}  // namespace dingdent
