// The command line: snapshot and view without a display fail cleanly (exit 2, one error
// line), never hang; run writes report.html unless --no-html, and succeeds without a display.
#include <gtest/gtest.h>

#include <chrono>

#include "viz_test_support.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;

std::string bin() { return "\"" + dingdentBinary().string() + "\""; }
std::string q(const fs::path& p) { return "\"" + p.string() + "\""; }

TEST(SnapshotCommand, NoDisplayIsExit2WithAClearError) {
  for (const char* cmd : {"snapshot", "view"}) {
    const auto start = std::chrono::steady_clock::now();
    const std::string extra = std::string(cmd) == "snapshot" ? " --output " + q(fs::temp_directory_path() / "never.png") : "";
    const auto r = runCommand("env -u DISPLAY " + bin() + " " + cmd + " " + q(knownRunDir()) + extra);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.err;
    EXPECT_NE(r.err.find("dingdent: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no display"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
  }
}

TEST(SnapshotCommand, NotARunFolderIsExit2) {
  TempDir dir;
  const auto r = runCommand(bin() + " snapshot " + q(dir.path()) + " --output " + q(dir / "x.png"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("report.json"), std::string::npos) << r.err;
}

TEST(SnapshotCommand, WritesThePngOfTheSizeAskedFor) {
  DINGDENT_REQUIRE_DISPLAY();
  TempDir dir;
  const auto r = runCommand(bin() + " snapshot " + q(knownRunDir()) + " --output " + q(dir / "one.png") +
                            " --deformation 1 --size 500x300");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Png png = readPng(dir / "one.png");
  EXPECT_EQ(png.width, 500);
  EXPECT_EQ(png.height, 300);
  const auto bad = runCommand(bin() + " snapshot " + q(knownRunDir()) + " --output " + q(dir / "two.png") + " --size 5x5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--size"), std::string::npos) << bad.err;
}

TEST(RunCommand, WritesReportHtmlWithoutADisplayAndNotWithNoHtml) {
  TempDir dir;
  const fs::path input = knownRunDir().parent_path() / "panel.ply";
  const fs::path chain = knownRunDir().parent_path() / "chain.yaml";
  const std::string args = " run " + q(input) + " --config " + q(chain) + " --min-size 10 --max-size 40 --viewpoint 60,60,500";
  const auto r = runCommand("env -u DISPLAY " + bin() + args + " --output " + q(dir / "a"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir / "a" / "report.html"));
  const std::string html = readTextFile(dir / "a" / "report.html");
  EXPECT_NE(html.find("id=\"images-skipped\""), std::string::npos);
  EXPECT_NE(r.err.find("without images"), std::string::npos) << r.err;

  const auto n = runCommand("env -u DISPLAY " + bin() + args + " --no-html --output " + q(dir / "b"));
  ASSERT_EQ(n.exit_code, 0) << n.err;
  EXPECT_TRUE(fs::exists(dir / "b" / "report.json"));
  EXPECT_FALSE(fs::exists(dir / "b" / "report.html"));
}

TEST(RunCommand, HtmlImagesStartsItsOwnVirtualDisplay) {
  if (std::string why; !ensureDisplay(&why)) GTEST_SKIP() << "skipped: " << why;
  TempDir dir;
  const fs::path input = knownRunDir().parent_path() / "panel.ply";
  const fs::path chain = knownRunDir().parent_path() / "chain.yaml";
  const auto r = runCommand("env -u DISPLAY " + bin() + " run " + q(input) + " --config " + q(chain) +
                            " --min-size 10 --max-size 40 --viewpoint 60,60,500 --html-images --output " + q(dir / "c"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string html = readTextFile(dir / "c" / "report.html");
  EXPECT_EQ(html.find("images-skipped"), std::string::npos) << r.err;
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
}

}  // namespace
}  // namespace dingdent::test
