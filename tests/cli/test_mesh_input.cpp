// A scanner's own mesh export holds its stray samples as spikes: a vertex millimetres off the
// panel, triangulated with its grid neighbours. The default chain judges a mesh input's
// vertices by the same statistical test as a cloud's points and drops the spikes with their
// triangles; left in, smoothing spreads each into a bump as wide as a small ding (the corpus's
// test scene c0164: eight false reports at 1.7 mm spacing).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include "cli_fixture.h"
#include "dingdent/io/scan_writer.h"

using namespace dingdent;
using namespace dingdent::test;

namespace {

constexpr float kSpacing = 1.6f;
constexpr int kSide = 51;  // 80 x 80 mm
const Eigen::Vector2f kDent(24.0f, 40.0f);

// A noisy plane with one cosine dent (20 mm across, 0.5 mm deep), 12 spikes 4-8 mm off it and 4
// only 2.2-2.5 mm up (inside PCL's global threshold: the plane test finds them), each at least
// 20 mm from the dent, as a mesh of the scanner's grid.
geometry::TriangleMesh spikedPanel() {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  geometry::TriangleMesh mesh = makeGridMesh(kSide, kSpacing);
  for (auto& v : mesh.vertices) {
    const float r = (v.head<2>() - kDent).norm();
    if (r < 10.0f) v.z() -= 0.25f * (1.0f + std::cos(static_cast<float>(M_PI) * r / 10.0f));
    v.z() += noise(rng);
  }
  for (int k = 0; k < 12; ++k) {
    const int i = 27 + 3 * (k % 6), j = 8 + 6 * (k / 6) + 20 * (k % 2);
    mesh.vertices[static_cast<std::size_t>(j * kSide + i)].z() += (k % 2 ? -1.0f : 1.0f) * (4.0f + 0.33f * k);
  }
  for (int k = 0; k < 4; ++k) mesh.vertices[static_cast<std::size_t>((40 + 2 * k) * kSide + 10 + 9 * k)].z() += 2.2f + 0.1f * k;
  return mesh;
}

nlohmann::json runOn(const TempDir& dir, const std::string& extra, const std::string& name) {
  const auto out = dir / name;
  const auto r = runDingdent("-q run " + quote(dir / "panel.ply") + " --min-size 10 --max-size 40 --viewpoint 40,40,500 --no-html --output " +
                             quote(out) + extra);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "report.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(MeshInput, SpikesOfAScannersMeshAreDroppedAndTheDentIsTheOneReport) {
  TempDir dir;
  io::writeMesh((dir / "panel.ply").string(), spikedPanel());
  const nlohmann::json report = runOn(dir, "", "cleaned");
  const auto& stage = report["stages"][0];
  ASSERT_EQ(stage["name"], "filters.statistical_outlier");
  EXPECT_EQ(stage["stray_vertices"], 16) << stage.dump();
  EXPECT_EQ(stage["moved_onto_neighbours"], 16) << "a grid vertex has sound neighbours";
  EXPECT_FALSE(stage.contains("skipped")) << "a mesh input's vertices are judged, not skipped";
  ASSERT_EQ(report["deformations"].size(), 1u) << report["deformations"].dump();
  const auto& dent = report["deformations"][0];
  EXPECT_EQ(dent["type"], "dent");
  EXPECT_NEAR(dent["centroid"][0].get<double>(), kDent.x(), 2.0);
  EXPECT_NEAR(dent["centroid"][1].get<double>(), kDent.y(), 2.0);

  // The same panel through the default chain without the stage: the spikes stay, and some are
  // reported.
  std::ifstream chain_in(sourceDir() / "config" / "default.yaml");
  std::ostringstream without;
  for (std::string line; std::getline(chain_in, line);)
    if (line.find("filters.statistical_outlier") == std::string::npos) without << line << '\n';
  writeTextFile(dir / "without.yaml", without.str());
  const nlohmann::json blind = runOn(dir, " --config " + quote(dir / "without.yaml"), "uncleaned");
  ASSERT_NE(blind["stages"][0]["name"], "filters.statistical_outlier");
  EXPECT_GT(blind["deformations"].size(), 1u) << "the spikes are what this test is about";
}

// Where the smallest deformation asked for has fewer than two vertices on its upper half (here
// --min-size 4 at 1.6 mm spacing: 1.2), one vertex off the surface may be a whole deformation's
// top (the chapter's filtered car door, 10 mm dings at 4 mm spacing): the vertices are not
// judged, and the report says why.
TEST(MeshInput, VerticesAreNotJudgedWhereOneMayBeAWholeDeformation) {
  TempDir dir;
  io::writeMesh((dir / "panel.ply").string(), spikedPanel());
  const auto out = dir / "fine";
  const auto r = runDingdent("-q run " + quote(dir / "panel.ply") + " --min-size 4 --max-size 40 --viewpoint 40,40,500 --no-html --output " +
                             quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out / "report.json");
  const nlohmann::json stage = nlohmann::json::parse(in)["stages"][0];
  ASSERT_EQ(stage["name"], "filters.statistical_outlier");
  EXPECT_EQ(stage["stray_vertices"], 0) << stage.dump();
  EXPECT_LT(stage["min_size_upper_half_samples"].get<double>(), 2.0);
  EXPECT_TRUE(stage.contains("not_judged")) << stage.dump();
}

namespace {

// A scanner's mesh export over a patch it sampled sparsely: a noisy panel at 0.5 mm spacing
// with a cosine dent (16 mm across, 0.4 mm deep) in a patch 14 mm in radius where 40% of the
// samples were kept, triangles only where all three of a grid cell's corners were (the
// corpus's c0016: its dent read as pieces 1.6 mm wide, and missed). Dropped samples are gone
// from the file.
geometry::TriangleMesh meshWithASparsePatch(const Eigen::Vector2f& dent) {
  constexpr int side = 161;  // 80 x 80 mm
  geometry::TriangleMesh grid = makeGridMesh(side, 0.5f);
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  std::bernoulli_distribution kept(0.4);
  std::vector<int> index(grid.vertices.size(), -1);
  geometry::TriangleMesh mesh;
  for (std::size_t v = 0; v < grid.vertices.size(); ++v) {
    Eigen::Vector3f p = grid.vertices[v];
    const float r = (p.head<2>() - dent).norm();
    if (r < 14.0f && !kept(rng)) continue;
    if (r < 8.0f) p.z() -= 0.2f * (1.0f + std::cos(static_cast<float>(M_PI) * r / 8.0f));
    p.z() += noise(rng);
    index[v] = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(p);
  }
  for (const auto& t : grid.triangles)
    if (index[t[0]] >= 0 && index[t[1]] >= 0 && index[t[2]] >= 0) mesh.triangles.emplace_back(index[t[0]], index[t[1]], index[t[2]]);
  return mesh;
}

}  // namespace

// Where a given mesh's triangles leave an area of the smallest deformation asked for in pieces,
// its vertices are meshed again (the log says so) and the dent there is found whole; without a
// viewpoint the winding still gives the outside; an intact mesh is kept as it is.
TEST(MeshInput, AMeshInPiecesIsMeshedAgainAndItsDentFound) {
  TempDir dir;
  const Eigen::Vector2f dent(40.0f, 40.0f);
  io::writeMesh((dir / "panel.ply").string(), meshWithASparsePatch(dent));
  const auto out = dir / "lace";
  const auto r = runDingdent("run " + quote(dir / "panel.ply") + " --min-size 12 --max-size 30 --viewpoint 40,40,500 --no-html --output " +
                             quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("meshed again from its vertices"), std::string::npos) << r.err;
  std::ifstream in(out / "report.json");
  const nlohmann::json report = nlohmann::json::parse(in);
  bool meshed_here = false;
  for (const auto& stage : report["stages"])
    if (stage["name"] == "surface.ball_pivoting") meshed_here = !stage.contains("skipped");
  EXPECT_TRUE(meshed_here) << "the chain's own meshing ran";
  ASSERT_EQ(report["deformations"].size(), 1u) << report["deformations"].dump() << report["rejected"].dump();
  const auto& found = report["deformations"][0];
  EXPECT_EQ(found["type"], "dent");
  EXPECT_NEAR(found["centroid"][0].get<double>(), dent.x(), 2.0);
  EXPECT_NEAR(found["centroid"][1].get<double>(), dent.y(), 2.0);

  // Without a viewpoint the mesh's winding says which side is outside, also once its vertices
  // are a cloud: wound the other way (outside toward -z), the same dent is a ding.
  geometry::TriangleMesh flipped = meshWithASparsePatch(dent);
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  io::writeMesh((dir / "flipped.ply").string(), flipped);
  const auto unseen = dir / "lace-no-viewpoint";
  const auto r2 = runDingdent("-q run " + quote(dir / "flipped.ply") + " --min-size 12 --max-size 30 --no-html --output " + quote(unseen));
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  std::ifstream in2(unseen / "report.json");
  const nlohmann::json by_winding = nlohmann::json::parse(in2);
  EXPECT_EQ(by_winding["viewpoint_source"], "mesh winding");
  ASSERT_EQ(by_winding["deformations"].size(), 1u) << by_winding["deformations"].dump();
  EXPECT_EQ(by_winding["deformations"][0]["type"], "ding") << "the winding's outside, not +z";

  // The spiked panel's mesh is whole: kept, and the chain's meshing skipped.
  io::writeMesh((dir / "panel.ply").string(), spikedPanel());
  const nlohmann::json kept = runOn(dir, "", "whole");
  for (const auto& stage : kept["stages"])
    if (stage["name"] == "surface.ball_pivoting") EXPECT_TRUE(stage.contains("skipped")) << stage.dump();
}
