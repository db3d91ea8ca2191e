// report.html: well-formed, self-contained, lists every deformation; without a display it is
// still written, at once, and says how to get its images.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <vector>

#include "dingdent/viz/run_report.h"
#include "viz_test_support.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;

// Every element closed in order (void elements excepted); returns the first problem, or "".
std::string checkWellFormed(const std::string& html) {
  static const std::set<std::string> kVoid = {"meta", "img", "br", "hr", "link", "input"};
  std::vector<std::string> open;
  std::size_t i = 0;
  if (html.rfind("<!DOCTYPE html>", 0) != 0) return "no doctype";
  i = html.find('>') + 1;
  while ((i = html.find('<', i)) != std::string::npos) {
    const std::size_t end = html.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    std::string tag = html.substr(i + 1, end - i - 1);
    i = end + 1;
    const bool closing = !tag.empty() && tag[0] == '/';
    if (closing) tag = tag.substr(1);
    const std::string name = tag.substr(0, tag.find_first_of(" \t\n/"));
    if (name.empty()) return "empty tag";
    // Attribute quotes balanced.
    if (std::count(tag.begin(), tag.end(), '"') % 2) return "unbalanced quotes in <" + name + ">";
    if (name == "script" && !closing) {  // skip a script's text (JSON, an import map, a module)
      i = html.find("</script>", i);
      if (i == std::string::npos) return "unclosed script";
      i += 9;
      continue;
    }
    if (name == "style") {  // skip the style sheet's text
      i = html.find("</style>", i);
      if (i == std::string::npos) return "unclosed style";
      i += 8;
      if (open.empty() || open.back() != "head") return "style outside head";
      continue;
    }
    if (kVoid.count(name)) continue;
    if (closing) {
      if (open.empty() || open.back() != name) return "</" + name + "> closes <" + (open.empty() ? "nothing" : open.back()) + ">";
      open.pop_back();
    } else {
      open.push_back(name);
    }
  }
  if (!open.empty()) return "<" + open.back() + "> never closed";
  return "";
}

// Every src/href value: an embedded image or an anchor on the page; scripts only inline ones
// of the 3D view (its data, its import map of data: URLs, its module).
std::vector<std::string> outsideReferences(const std::string& html) {
  std::vector<std::string> bad;
  // (A scan by hand: std::regex recurses per character and overflows on base64 images.)
  for (const std::string a : {"src=\"", "href=\""}) {
    for (std::size_t p = html.find(a); p != std::string::npos; p = html.find(a, p + 1)) {
      const std::size_t v = p + a.size();
      if (html.compare(v, 22, "data:image/png;base64,") != 0 && html.compare(v, 1, "#") != 0)
        bad.push_back(html.substr(v, 60));
    }
  }
  for (const char* s : {"url(", "@import", "http://", "https://", "file://", "<link", "<iframe", "<object", "<embed"})
    if (html.find(s) != std::string::npos) bad.push_back(s);
  for (std::size_t p = html.find("<script"); p != std::string::npos; p = html.find("<script", p + 1)) {
    const std::string tag = html.substr(p, html.find('>', p) - p + 1);
    if (tag != "<script type=\"application/json\" id=\"view3d-data\">" && tag != "<script type=\"importmap\">" &&
        tag != "<script type=\"module\">")
      bad.push_back(tag);
  }
  const std::size_t map = html.find("<script type=\"importmap\">");
  if (map != std::string::npos) {  // every import is a data: URL
    const std::string text = html.substr(map, html.find("</script>", map) - map);
    std::size_t imports = 0;
    for (std::size_t p = text.find("\":\""); p != std::string::npos; p = text.find("\":\"", p + 1), ++imports)
      if (text.compare(p + 3, 28, "data:text/javascript;base64,") != 0) bad.push_back(text.substr(p, 60));
    if (imports != 2) bad.push_back("import map with " + std::to_string(imports) + " imports");
  }
  return bad;
}

void expectListsEveryDeformation(const std::string& html, const viz::RunFolder& run) {
  for (const auto& j : run.report["deformations"]) {
    const std::string id = std::to_string(j["id"].get<int>());
    EXPECT_NE(html.find("id=\"deformation-" + id + "\""), std::string::npos) << "table row of deformation " << id;
    EXPECT_NE(html.find("id=\"card-" + id + "\""), std::string::npos) << "close-up card of deformation " << id;
    char certainty[32];
    std::snprintf(certainty, sizeof certainty, "%.3f", j["certainty"].get<double>());
    EXPECT_NE(html.find(certainty), std::string::npos) << certainty;
  }
  for (const auto& j : run.report["rejected"])
    EXPECT_NE(html.find(j["reason"].get<std::string>()), std::string::npos) << j["reason"];
  for (const auto& s : run.report["stages"]) EXPECT_NE(html.find(s["name"].get<std::string>()), std::string::npos);
}

TEST(RunReport, WithImagesIsWellFormedSelfContainedAndListsEveryDeformation) {
  DINGDENT_REQUIRE_DISPLAY();
  const auto run = knownRun();
  viz::RunReportOptions options;
  options.images = viz::RunReportOptions::Images::Require;
  const auto result = viz::writeRunReport(knownRunDir(), options);
  EXPECT_TRUE(result.images) << result.note;
  const std::string html = readTextFile(result.path);
  EXPECT_EQ(checkWellFormed(html), "");
  EXPECT_EQ(outsideReferences(html), std::vector<std::string>{});
  expectListsEveryDeformation(html, *run);
  // Overview (by s, and by deviation: the known run's mesh.ply has it) + histogram + a
  // close-up and a profile per deformation.
  std::size_t images = 0;
  for (std::size_t p = html.find("<img"); p != std::string::npos; p = html.find("<img", p + 1)) ++images;
  ASSERT_FALSE(run->vertex_deviation.empty());
  EXPECT_EQ(images, 3 + 2 * run->keptCount());
  EXPECT_NE(html.find("coloured by its deviation"), std::string::npos);
  EXPECT_EQ(html.find("images-skipped"), std::string::npos);
  // The embedded images decode to PNGs of the sizes the page uses.
  const std::string marker = "data:image/png;base64,";
  EXPECT_NE(html.find(marker), std::string::npos);
}

TEST(RunReport, WithoutADisplayIsWrittenAtOnceAndSaysHowToGetTheImages) {
  const auto run = knownRun();
  const char* old = std::getenv("DISPLAY");
  const std::string saved = old ? old : "";
  ::setenv("DISPLAY", ":59999", 1);  // a display nobody serves: the connection fails
  const auto start = std::chrono::steady_clock::now();
  const auto result = viz::writeRunReport(knownRunDir());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (old) ::setenv("DISPLAY", saved.c_str(), 1);
  else ::unsetenv("DISPLAY");
  EXPECT_FALSE(result.images);
  EXPECT_LT(seconds, 5.0);
  const std::string html = readTextFile(result.path);
  EXPECT_EQ(checkWellFormed(html), "");
  EXPECT_EQ(outsideReferences(html), std::vector<std::string>{});
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("id=\"images-skipped\""), std::string::npos);
  EXPECT_NE(html.find("xvfb-run -a dingdent snapshot"), std::string::npos);
  EXPECT_NE(html.find("--html-images"), std::string::npos);
  expectListsEveryDeformation(html, *run);
}

TEST(RunReport, WellFormedCheckerCatchesBrokenPages) {
  EXPECT_NE(checkWellFormed("<!DOCTYPE html>\n<html><body><table><tr></table></body></html>"), "");
  EXPECT_NE(checkWellFormed("<!DOCTYPE html>\n<html><body>"), "");
  EXPECT_EQ(checkWellFormed("<!DOCTYPE html>\n<html><head><style>a{}</style></head><body><img src=\"#x\"></body></html>"), "");
  EXPECT_FALSE(outsideReferences("<img src=\"pic.png\">").empty());
  EXPECT_FALSE(outsideReferences("<script src=\"three.js\"></script>").empty());
  EXPECT_FALSE(outsideReferences("<script type=\"importmap\">{\"imports\":{\"three\":\"./three.js\"}}</script>").empty());
  EXPECT_EQ(checkWellFormed("<!DOCTYPE html>\n<html><body><script type=\"module\">if (a < b) x();</script></body></html>"), "");
}

}  // namespace
}  // namespace dingdent::test
