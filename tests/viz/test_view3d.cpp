// report.html's 3D view data (decoded as the browser decodes it), the run's thumbnail and
// the batch/experiment index. The view in a real browser: tests/viz/browser.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <set>

#include "dingdent/viz/run_index.h"
#include "dingdent/viz/run_report.h"
#include "dingdent/viz/run_thumbnail.h"
#include "viz_test_support.h"

namespace dingdent::test {
namespace {
namespace fs = std::filesystem;

std::string unbase64(const std::string& text) {
  static const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    const auto v = alphabet.find(c);
    if (v == std::string::npos) throw std::runtime_error("not base64");
    buffer = (buffer << 6) | static_cast<unsigned>(v);
    if ((bits += 6) >= 8) out += static_cast<char>((buffer >> (bits -= 8)) & 0xff);
  }
  return out;
}

template <typename T>
std::vector<T> typed(const std::string& b64) {
  const std::string raw = unbase64(b64);
  std::vector<T> out(raw.size() / sizeof(T));
  std::memcpy(out.data(), raw.data(), out.size() * sizeof(T));
  return out;
}

std::string between(const std::string& text, const std::string& open, const std::string& close) {
  const auto a = text.find(open);
  if (a == std::string::npos) return {};
  const auto b = text.find(close, a + open.size());
  return b == std::string::npos ? std::string() : text.substr(a + open.size(), b - a - open.size());
}

viz::RunReportResult pageWithoutImages() {
  viz::RunReportOptions options;
  options.images = viz::RunReportOptions::Images::Skip;
  return viz::writeRunReport(knownRunDir(), options);
}

TEST(View3d, ThePageCarriesTheMeshColouredByDeviationAndAMarkerPerTableRow) {
  const auto run = knownRun();
  const auto result = pageWithoutImages();
  const std::string html = readTextFile(result.path);
  if (!result.view3d) {  // the build had no three.js: one line says so, and this test fails
    EXPECT_NE(html.find("id=\"view3d-unavailable\">The 3D view is not available: "), std::string::npos);
    FAIL() << "no 3D view: " << result.view3d_note;
  }
  const auto data = nlohmann::json::parse(between(html, "<script type=\"application/json\" id=\"view3d-data\">", "</script>"));
  const auto positions = typed<std::uint16_t>(data["positions"]);
  const auto scalar = typed<std::uint16_t>(data["scalar"]);
  const auto triangles = typed<std::uint32_t>(data["triangles"]);
  ASSERT_EQ(positions.size(), 3 * run->mesh->vertexCount());  // small: not reduced
  ASSERT_EQ(scalar.size(), run->mesh->vertexCount());
  ASSERT_EQ(triangles.size(), 3 * run->mesh->triangleCount());
  EXPECT_EQ(result.view3d_triangles, run->mesh->triangleCount());
  // Every run's mesh.ply carries the deviation (writers.ply), so the page colours by it.
  ASSERT_EQ(run->vertex_deviation.size(), run->mesh->vertexCount());
  EXPECT_EQ(data["colors"]["by"], "deviation");
  EXPECT_EQ(data["colors"]["table"].size(), 256u);
  // The scalar decodes to the run's deviation within one quantisation step.
  const float lo = data["scalar_range"][0], hi = data["scalar_range"][1];
  for (std::size_t i = 0; i < scalar.size(); i += 97)
    ASSERT_NEAR(lo + (hi - lo) * scalar[i] / 65535.0f, run->vertex_deviation[i], (hi - lo) / 65535.0f + 1e-6f) << i;
  // One marker per kept and per rejected deformation, each with its table row.
  std::set<std::string> keys, rows;
  for (const auto& m : data["markers"]) keys.insert(m["key"].get<std::string>());
  const std::string attr = "\" data-marker=\"";  // after the row's id
  for (std::size_t p = html.find(attr); p != std::string::npos; p = html.find(attr, p + 1))
    rows.insert(html.substr(p + attr.size(), html.find('"', p + attr.size()) - p - attr.size()));
  EXPECT_EQ(keys.size(), run->deformations.size());
  EXPECT_EQ(keys, rows);
  for (const auto& item : run->deformations)
    EXPECT_EQ(keys.count((item.kept ? "d" : "r") + std::to_string(item.d.id)), 1u) << item.d.id;
  EXPECT_NE(html.find("<script type=\"importmap\">{\"imports\":{\"three\":\"data:text/javascript;base64,"), std::string::npos);
  EXPECT_NE(html.find("id=\"view3d-rejected\""), std::string::npos);
  EXPECT_EQ(result.bytes, html.size());
}

// A copy of the known run whose mesh.ply also has the vertex property "deviation" (mm).
fs::path runWithDeviation(const TempDir& dir, std::vector<float>& deviation) {
  const auto run = knownRun();
  const fs::path copy = dir / "run";
  fs::create_directories(copy);
  fs::copy_file(knownRunDir() / "report.json", copy / "report.json");
  const auto& mesh = *run->mesh;
  std::ostringstream ply;
  ply << "ply\nformat ascii 1.0\nelement vertex " << mesh.vertexCount()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty float s\nproperty float deviation\n"
      << "element face " << mesh.triangleCount() << "\nproperty list uchar int vertex_indices\nend_header\n";
  deviation.clear();
  for (std::size_t i = 0; i < mesh.vertexCount(); ++i) {
    const auto& v = mesh.vertices[i];
    deviation.push_back(0.01f * v.x() - 0.4f);
    ply << v.x() << " " << v.y() << " " << v.z() << " " << run->vertex_s[i] << " " << deviation.back() << "\n";
  }
  for (const auto& t : mesh.triangles) ply << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  writeTextFile(copy / "mesh.ply", ply.str());
  return copy;
}

TEST(View3d, ColoursByTheVertexDeviationWhenTheMeshHasOne) {
  TempDir dir;
  std::vector<float> deviation;
  const fs::path run_dir = runWithDeviation(dir, deviation);
  const auto run = viz::loadRunFolder(run_dir);
  ASSERT_EQ(run.vertex_deviation.size(), deviation.size());
  for (std::size_t i = 0; i < deviation.size(); i += 101) EXPECT_NEAR(run.vertex_deviation[i], deviation[i], 1e-4f);
  viz::RunReportOptions options;
  options.images = viz::RunReportOptions::Images::Skip;
  const auto result = viz::writeRunReport(run_dir, options);
  ASSERT_TRUE(result.view3d) << result.view3d_note;
  const std::string html = readTextFile(result.path);
  const auto data = nlohmann::json::parse(between(html, "<script type=\"application/json\" id=\"view3d-data\">", "</script>"));
  EXPECT_EQ(data["colors"]["by"], "deviation");
  const double extent = *std::max_element(deviation.begin(), deviation.end(), [](float a, float b) { return std::fabs(a) < std::fabs(b); });
  EXPECT_NEAR(data["colors"]["range"][1].get<double>(), std::fabs(extent), 1e-4);
  EXPECT_NEAR(data["colors"]["range"][0].get<double>(), -std::fabs(extent), 1e-4);  // symmetric: white is 0
  const auto scalar = typed<std::uint16_t>(data["scalar"]);
  const float lo = data["scalar_range"][0], hi = data["scalar_range"][1];
  ASSERT_EQ(scalar.size(), deviation.size());
  for (std::size_t i = 0; i < scalar.size(); i += 97)
    ASSERT_NEAR(lo + (hi - lo) * scalar[i] / 65535.0f, deviation[i], (hi - lo) / 65535.0f + 1e-4f) << i;
  EXPECT_NE(html.find("data-colour-by=\"deviation\""), std::string::npos);
}

TEST(View3d, TheThumbnailShowsThePanelAndItsDeformationsWithoutADisplay) {
  const auto run = knownRun();
  const Png png = decodePng(viz::runThumbnailPng(*run, 240, 160));
  ASSERT_EQ(png.width, 240);
  ASSERT_EQ(png.height, 160);
  // The background is (244, 244, 244); the panel covers most of the picture.
  const int background = png.countNear({244, 244, 244}, 2);
  EXPECT_LT(background, 240 * 160 / 2);
  // A dot in the dent's colour (cyan 0, 219, 255) and one in the ding's (magenta 237, 41, 209).
  EXPECT_GT(png.countNear({0, 219, 255}, 12), 5);
  EXPECT_GT(png.countNear({237, 41, 209}, 12), 5);
  // writeRunReport leaves it in the run folder, for index.html.
  fs::remove(knownRunDir() / "thumbnail.png");
  pageWithoutImages();
  ASSERT_TRUE(fs::is_regular_file(knownRunDir() / "thumbnail.png"));
  EXPECT_EQ(readPng(knownRunDir() / "thumbnail.png").width, 240);
}

TEST(RunIndex, OneRowPerScanWithItsThumbnailCountsAndARelativeLink) {
  pageWithoutImages();  // report.html and thumbnail.png in the run folder
  TempDir out;
  const fs::path failed_dir = out / "broken";
  const auto result = viz::writeRunIndex(out.path(), "batch test",
                                         {{"panel.ply", knownRunDir(), "ok", ""}, {"broken.ply", failed_dir, "failed", "x.ply: no points"}});
  ASSERT_EQ(result.path, out / "index.html");
  EXPECT_EQ(result.rows, 2u);
  EXPECT_EQ(result.with_report, 1u);
  EXPECT_EQ(result.thumbnails, 1u);
  const std::string html = readTextFile(result.path);
  std::size_t rows = 0;
  for (std::size_t p = html.find("<tr class=\"run\">"); p != std::string::npos; p = html.find("<tr class=\"run\">", p + 1)) ++rows;
  EXPECT_EQ(rows, 2u);
  const std::string link = fs::relative(knownRunDir() / "report.html", out.path()).generic_string();
  EXPECT_NE(html.find("href=\"" + link + "\""), std::string::npos) << link;
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  const auto report = knownRun()->report;
  EXPECT_NE(html.find("<td>" + std::to_string(report["deformations"].size()) + "</td><td>" +
                      std::to_string(report["rejected"].size()) + "</td>"),
            std::string::npos);
  EXPECT_NE(html.find("failed: x.ply: no points"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / ".index.html.tmp"));
}

}  // namespace
}  // namespace dingdent::test
