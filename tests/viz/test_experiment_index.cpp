// `dingdent experiment` writes OUT/index.html: a row per run (chain/point/set/scan) with its
// thumbnail (the chain keeps its writers: mesh.ply) and a relative link to its report.html.
#include <gtest/gtest.h>

#include "../cli/cli_fixture.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;

TEST(ExperimentIndex, ListsEveryRunWithAThumbnailAndAWorkingLink) {
  TempDir dir;
  fs::create_directories(dir / "scans");
  const fs::path chapter = sourceDir() / "scans" / "chapter";
  const std::vector<std::string> names = {"artificial_flat_small_dent", "artificial_curved_small_dent"};
  for (const auto& name : names)
    for (const char* ext : {".ply", ".truth.json"}) fs::copy_file(chapter / (name + ext), dir / "scans" / (name + ext));
  writeTextFile(dir / "exp.yaml", "name: index\nchains:\n  - {name: default, keep_writers: true}\nscan_sets:\n  - {name: small, path: scans}\n");
  const auto r = runCommand("env -u DISPLAY " + quote(dingdentBinary()) + " -q experiment " + quote(dir / "exp.yaml") +
                            " --output " + quote(dir / "out"));
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const std::string html = readTextFile(dir / "out" / "index.html");
  std::size_t rows = 0;
  for (std::size_t p = html.find("<tr class=\"run\">"); p != std::string::npos; p = html.find("<tr class=\"run\">", p + 1)) ++rows;
  EXPECT_EQ(rows, names.size());
  for (const auto& name : names) {
    const fs::path run = dir / "out" / "runs" / "default" / "base" / "small" / name;
    ASSERT_TRUE(fs::is_regular_file(run / "report.html")) << run;
    const std::string href = "href=\"" + fs::relative(run / "report.html", dir / "out").generic_string() + "\"";
    EXPECT_NE(html.find(href), std::string::npos) << href;
  }
  std::size_t thumbnails = 0;
  for (std::size_t p = html.find("src=\"data:image/png;base64,"); p != std::string::npos; p = html.find("src=\"data:image/png;base64,", p + 1))
    ++thumbnails;
  EXPECT_EQ(thumbnails, names.size());
}

}  // namespace
}  // namespace dingdent::test
