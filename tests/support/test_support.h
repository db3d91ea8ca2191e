#pragma once
// Shared helpers for dingdent's tests: temporary folders, the real data folder, the
// dingdent binary, and small synthetic geometry.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dingdent/geometry/triangle_mesh.h"
#include "grid_triangles.h"

namespace dingdent::test {

// A fresh, empty folder under the system temp dir, removed when the object dies.
class TempDir {
public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

std::filesystem::path sourceDir();
// ../shared/data, or an empty path when it is not there.
std::filesystem::path sharedDataDir();
std::filesystem::path dingdentBinary();

// Skips the current test, with a visible message, when ../shared/data/<file> is missing.
#define DINGDENT_REQUIRE_SHARED_DATA(file)                                                     \
  do {                                                                                          \
    if (::dingdent::test::sharedDataDir().empty() ||                                            \
        !std::filesystem::exists(::dingdent::test::sharedDataDir() / (file)))                   \
      GTEST_SKIP() << "skipped: ../shared/data/" << (file) << " is not present in this checkout"; \
  } while (0)

struct CommandResult {
  int exit_code = -1;      // -1 when killed by a signal
  int signal = 0;
  std::string out;
  std::string err;
};
// Runs the command line through /bin/sh, capturing stdout and stderr.
CommandResult runCommand(const std::string& command_line);

// Success when `line` is valid UTF-8 of printable characters only (no C0/C1 control, no DEL,
// no newline) and at most max_chars characters long. Checked with iconv, independently of
// the project's own escaping (dingdent/common/printable.h).
::testing::AssertionResult isPrintableLine(const std::string& line, std::size_t max_chars);

void writeTextFile(const std::filesystem::path& path, const std::string& text);
std::string readTextFile(const std::filesystem::path& path);

// A regular grid of n x n vertices with spacing h in the z = 0 plane, 2 (n-1)^2 triangles
// wound counter-clockwise seen from +z.
geometry::TriangleMesh makeGridMesh(int n, float h);

}  // namespace dingdent::test
