// The error line of a damaged file, through the dingdent binary: whatever bytes the file
// held, stderr is exactly one line of valid, printable UTF-8 of bounded length (tokens are
// quoted escaped and capped, dingdent/common/printable.h), and the exit status is 2.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "../cli/cli_fixture.h"
#include "dingdent/common/printable.h"

using namespace dingdent::test;
namespace fs = std::filesystem;

namespace {

// The one error line of `r` (the whole of stderr), checked.
void expectOneCleanErrorLine(const CommandResult& r, const std::string& label) {
  SCOPED_TRACE(label);
  EXPECT_EQ(r.signal, 0) << "crashed";
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_EQ(lineCount(r.err), 1);
  const std::string line = r.err.substr(0, r.err.size() - 1);
  EXPECT_EQ(line.rfind("dingdent: error: ", 0), 0u) << line;
  EXPECT_TRUE(isPrintableLine(line, dingdent::kErrorLineChars));
}

// A comment long enough that a few control bytes do not make the file look binary (the
// readers' test): the damaged token then reaches the error message.
const std::string kPadding(3000, '-');

std::string objWithFaceToken(const std::string& token) {
  return "# " + kPadding + "\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 " + token + "\n";
}

TEST(ErrorLines, TokensWithControlBytesAndInvalidUtf8AreEscaped) {
  TempDir dir;
  const std::string nasty = "3\x1B[2J\x07\xFF\xC3(\x7F";
  writeTextFile(dir / "controls.obj", objWithFaceToken(nasty));
  const auto r = runDingdent("-q run " + quote(dir / "controls.obj") + " --output " + quote(dir / "out"));
  expectOneCleanErrorLine(r, "controls.obj");
  EXPECT_NE(r.err.find("'3\\x1B[2J\\x07\\xFF\\xC3(\\x7F' is not a vertex reference"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is not a vertex reference"), std::string::npos) << r.err;
}

TEST(ErrorLines, LongTokensAreCapped) {
  TempDir dir;
  writeTextFile(dir / "long.xyz", "1 2 3\n4 5 " + std::string(5000, 'q') + "\n");
  const auto r = runDingdent("-q run " + quote(dir / "long.xyz") + " --output " + quote(dir / "out"));
  expectOneCleanErrorLine(r, "long.xyz");
  EXPECT_NE(r.err.find("'" + std::string(dingdent::kQuotedTokenChars, 'q') + "...' is not a number"), std::string::npos)
      << r.err;
}

// Random bytes written over the tokens of small text and binary scans of every format,
// as a damaged transfer would leave them: none may crash, and every line must be clean.
TEST(ErrorLines, MutatedFilesOfEveryFormat) {
  TempDir dir;
  const std::string good[] = {
      "ply\nformat ascii 1.0\ncomment " + kPadding + "\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n",
      "# .PCD v0.7 " + kPadding + "\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n",
      objWithFaceToken("3"),
      "solid s\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid s\n",
      "# " + kPadding + "\n0 0 0\n1 0 0\n0 1 0\n"};
  const char* const extensions[] = {".ply", ".pcd", ".obj", ".stl", ".xyz"};
  std::mt19937 rng(18);
  int rejected = 0;
  for (int f = 0; f < 5; ++f)
    for (int k = 0; k < 4; ++k) {
      std::string bytes = good[f];
      // A run of 1-6 random bytes from the control, DEL/C1 and invalid-UTF-8 ranges, in the
      // scan's records after the padding.
      const std::size_t start = bytes.size() > kPadding.size() ? bytes.find(kPadding) + kPadding.size() : 0;
      const std::size_t at = start + rng() % (bytes.size() - start);
      const std::size_t length = 1 + rng() % 6;
      for (std::size_t b = 0; b < length && at + b < bytes.size(); ++b)
        bytes[at + b] = static_cast<char>(k % 2 ? 0x80 + rng() % 0x80 : rng() % 0x20);
      const std::string name = "m" + std::to_string(f) + "_" + std::to_string(k) + extensions[f];
      writeTextFile(dir / name, bytes);
      const auto r = runDingdent("-q run " + quote(dir / name) + " --output " + quote(dir / ("out_" + name)));
      EXPECT_EQ(r.signal, 0) << name << " crashed";
      if (r.exit_code == 0) continue;  // a byte in a comment or whitespace can leave the file readable
      ++rejected;
      expectOneCleanErrorLine(r, name);
    }
  EXPECT_GE(rejected, 10) << "too few mutated files were rejected to have checked their error lines";
}

}  // namespace
