#include "test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>

namespace dingdent::test {
namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  std::random_device rd;
  path_ = fs::temp_directory_path() /
          ("dingdent-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" +
           std::to_string(rd() % 100000));
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
  fs::remove_all(path_, ec);
}

fs::path sourceDir() { return fs::path(DINGDENT_SOURCE_DIR); }

fs::path sharedDataDir() {
  if (const char* env = std::getenv("DINGDENT_SHARED_DATA")) return fs::exists(env) ? fs::path(env) : fs::path();
  const fs::path p(DINGDENT_SHARED_DATA);
  return fs::exists(p) ? p : fs::path();
}

fs::path dingdentBinary() { return fs::path(DINGDENT_BINARY); }

CommandResult runCommand(const std::string& command_line) {
  TempDir dir;
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string full = command_line + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(full.c_str());
  CommandResult result;
  if (status != -1 && WIFEXITED(status)) {
    result.exit_code = WEXITSTATUS(status);
    // /bin/sh reports a child killed by a signal as 128 + signal.
    if (result.exit_code > 128 && result.exit_code < 160) result.signal = result.exit_code - 128;
  } else if (status != -1 && WIFSIGNALED(status)) {
    result.signal = WTERMSIG(status);
  }
  result.out = readTextFile(out);
  result.err = readTextFile(err);
  return result;
}

void writeTextFile(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

std::string readTextFile(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

geometry::TriangleMesh makeGridMesh(int n, float h) {
  geometry::TriangleMesh mesh;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) mesh.vertices.emplace_back(i * h, j * h, 0.0f);
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      mesh.triangles.emplace_back(a, b, d);
      mesh.triangles.emplace_back(a, d, c);
    }
  return mesh;
}

}  // namespace dingdent::test
