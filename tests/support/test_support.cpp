#include "test_support.h"

#include <iconv.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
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

::testing::AssertionResult isPrintableLine(const std::string& line, std::size_t max_chars) {
  iconv_t to_utf32 = iconv_open("UTF-32LE", "UTF-8");
  if (to_utf32 == reinterpret_cast<iconv_t>(-1)) return ::testing::AssertionFailure() << "iconv cannot convert UTF-8";
  std::vector<char> in(line.begin(), line.end()), out(4 * line.size() + 4);
  char* in_at = in.data();
  char* out_at = out.data();
  std::size_t in_left = in.size(), out_left = out.size();
  const std::size_t rc = iconv(to_utf32, &in_at, &in_left, &out_at, &out_left);
  iconv_close(to_utf32);
  if (rc == static_cast<std::size_t>(-1))
    return ::testing::AssertionFailure() << "not valid UTF-8 at byte " << (in_at - in.data()) << ": " << line;
  const std::size_t chars = (out.size() - out_left) / 4;
  if (chars > max_chars) return ::testing::AssertionFailure() << chars << " characters, more than " << max_chars << ": " << line;
  for (std::size_t k = 0; k < chars; ++k) {
    std::uint32_t code = 0;
    for (int b = 3; b >= 0; --b) code = (code << 8) | static_cast<unsigned char>(out[4 * k + b]);
    if (code < 0x20 || code == 0x7F || (code >= 0x80 && code < 0xA0) || code == 0x2028 || code == 0x2029)
      return ::testing::AssertionFailure() << "control character U+" << std::hex << code << " at character " << std::dec << k
                                           << ": " << line;
  }
  return ::testing::AssertionSuccess();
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
  addGridTriangles(mesh, n, n);
  return mesh;
}

}  // namespace dingdent::test
