// `dingdent batch` writes OUT_DIR/index.html: a row per scan (a failed one too), each scan's
// thumbnail embedded and a link to its report.html that resolves from the index's folder.
#include <gtest/gtest.h>

#include "../cli/cli_fixture.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;

TEST(BatchIndex, ListsEveryScanWithAThumbnailAndAWorkingLink) {
  TempDir dir;
  fs::create_directory(dir / "scans");
  writeTextFile(dir / "scans" / "a_plane.xyz", planeXyz(false));
  writeTextFile(dir / "scans" / "b_plane.xyz", planeXyz(true));
  writeTextFile(dir / "scans" / "c_broken.xyz", "1 2\n");
  const auto r = runDingdent("batch " + quote(dir / "scans") + " --output " + quote(dir / "out"));
  ASSERT_EQ(r.exit_code, 1) << "c_broken fails\n" << r.err;
  const std::string html = readTextFile(dir / "out" / "index.html");
  std::size_t rows = 0;
  for (std::size_t p = html.find("<tr class=\"run\">"); p != std::string::npos; p = html.find("<tr class=\"run\">", p + 1)) ++rows;
  EXPECT_EQ(rows, 3u);
  for (const char* name : {"a_plane", "b_plane"}) {
    const std::string href = std::string("href=\"") + name + "/report.html\"";
    EXPECT_NE(html.find(href), std::string::npos) << href;
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / name / "report.html")) << name;
    EXPECT_TRUE(fs::is_regular_file(dir / "out" / name / "thumbnail.png")) << name;
  }
  std::size_t thumbnails = 0;
  for (std::size_t p = html.find("src=\"data:image/png;base64,"); p != std::string::npos; p = html.find("src=\"data:image/png;base64,", p + 1))
    ++thumbnails;
  EXPECT_EQ(thumbnails, 2u);
  EXPECT_NE(html.find("c_broken.xyz"), std::string::npos);
  EXPECT_NE(html.find(">failed: "), std::string::npos);
}

}  // namespace
}  // namespace dingdent::test
