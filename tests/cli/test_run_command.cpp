#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "cli_fixture.h"
#include "dingdent/io/scan_reader.h"
#include "dingdent/io/scan_writer.h"

using namespace dingdent;
using namespace dingdent::test;
namespace fs = std::filesystem;

TEST(RunCommand, FiltersOnlyChainWritesFilteredCloudAndEmptyReport) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false, 1.0f, 5));
  const fs::path out = dir / "run";
  const auto r = runDingdent("run " + quote(dir / "panel.xyz") + " --config " + quote(sourceDir() / "config/filters_only.yaml") +
                          " --output " + quote(out) + " --viewpoint 20,20,500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(readTextFile(out / "report.json"));
  EXPECT_EQ(report["schema"], "dingdent.report/1");
  EXPECT_EQ(report["units"], "mm");
  EXPECT_EQ(report["input"], (dir / "panel.xyz").string());
  EXPECT_TRUE(report["deformations"].is_array());
  EXPECT_TRUE(report["deformations"].empty());
  EXPECT_TRUE(report["rejected"].empty());
  ASSERT_EQ(report["stages"].size(), 4u);
  EXPECT_EQ(report["stages"][0]["name"], "filters.statistical_outlier");
  EXPECT_GE(report["stages"][0]["removed"].get<int>(), 5) << "the far outliers go";
  EXPECT_EQ(report["stages"][2]["tag"], "normals");
  EXPECT_TRUE(report["stages"][1]["ms"].is_number());

  const io::Scan filtered = io::readScan((out / "filtered.ply").string());
  EXPECT_TRUE(filtered.has_normals);
  EXPECT_GT(filtered.cloud->size(), 1000u);
  EXPECT_LT(filtered.cloud->size(), 6400u) << "the voxel grid thinned the cloud";
  for (const auto& p : *filtered.cloud) ASSERT_GT(p.normal_z, 0.95f) << "normals face the viewpoint";
  EXPECT_NE(r.out.find("0 deformations found"), std::string::npos) << r.out;
  // One log line per stage with counts and time.
  EXPECT_NE(r.err.find("filters.voxel_grid: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" ms)"), std::string::npos) << r.err;
}

TEST(RunCommand, BuiltInDefaultChainRunsWithoutConfigAndDefaultsOutputFolder) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  const auto r = runCommand("cd " + quote(dir.path()) + " && " + quote(dingdentBinary()) + " run panel.xyz");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "out/panel/report.json"));
  EXPECT_NE(r.err.find("no viewpoint given"), std::string::npos) << "the log says which orientation was used: " << r.err;
}

TEST(RunCommand, ViewpointOverridesTheFilesNormals) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(true, -1.0f));
  writeTextFile(dir / "write.yaml", "- type: writers.ply\n  filename: cloud.ply\n");
  auto r = runDingdent("run " + quote(dir / "panel.xyz") + " --config " + quote(dir / "write.yaml") + " --output " +
                    quote(dir / "a") + " --viewpoint 0,0,1000");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Scan a = io::readScan((dir / "a/cloud.ply").string());
  for (const auto& p : *a.cloud) ASSERT_GT(p.normal_z, 0.99f);
  // Without a viewpoint the file's own normals are kept.
  r = runDingdent("run " + quote(dir / "panel.xyz") + " --config " + quote(dir / "write.yaml") + " --output " + quote(dir / "b"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const io::Scan b = io::readScan((dir / "b/cloud.ply").string());
  for (const auto& p : *b.cloud) ASSERT_LT(p.normal_z, -0.99f);
  EXPECT_NE(r.err.find("file normals"), std::string::npos) << r.err;
}

TEST(RunCommand, MeshInputIsFlippedTowardTheViewpointAndSkipsMeshing) {
  TempDir dir;
  geometry::TriangleMesh mesh = makeGridMesh(20, 1.0f);
  for (auto& f : mesh.triangles) std::swap(f[1], f[2]);  // wound facing -z
  io::writeMesh((dir / "panel.ply").string(), mesh);
  writeTextFile(dir / "chain.yaml", "- type: filters.normals\n- type: writers.ply\n  filename: mesh.ply\n");
  const auto r = runDingdent("run " + quote(dir / "panel.ply") + " --config " + quote(dir / "chain.yaml") + " --output " +
                          quote(dir / "o") + " --viewpoint 10,10,100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("skipped (input is already a mesh)"), std::string::npos) << r.err;
  const io::Scan out = io::readScan((dir / "o/mesh.ply").string());
  ASSERT_TRUE(out.mesh);
  ASSERT_EQ(out.mesh->triangles.size(), mesh.triangles.size());
  for (std::size_t t = 0; t < out.mesh->triangles.size(); ++t) ASSERT_GT(out.mesh->faceNormalScaled(t).z(), 0.0f);
}

TEST(RunCommand, ARerunReplacesTheOutputFolderAndLeavesNoTemporaries) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  writeTextFile(dir / "write.yaml", "- type: writers.pcd\n  filename: a.pcd\n");
  ASSERT_EQ(runDingdent("run " + quote(dir / "panel.xyz") + " --config " + quote(dir / "write.yaml") + " --output " + quote(dir / "o")).exit_code, 0);
  writeTextFile(dir / "o" / "stale.txt", "from before");
  ASSERT_EQ(runDingdent("run " + quote(dir / "panel.xyz") + " --config " + quote(dir / "write.yaml") + " --output " + quote(dir / "o")).exit_code, 0);
  EXPECT_FALSE(fs::exists(dir / "o" / "stale.txt"));
  EXPECT_TRUE(fs::exists(dir / "o" / "a.pcd"));
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir.path())) entries += e.path().filename().string().rfind(".o.", 0) == 0 ? 1 : 0;
  EXPECT_EQ(entries, 0) << "no temporary folders left";
}

TEST(RunCommand, SetOverridesAParameterAndUnitsScaleMetres) {
  TempDir dir;
  writeTextFile(dir / "panel.xyz", planeXyz(false));
  const auto r = runDingdent("run " + quote(dir / "panel.xyz") + " --config " + quote(sourceDir() / "config/filters_only.yaml") +
                          " --output " + quote(dir / "o") + " --set filters.voxel_grid.leaf=2 --units m");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto report = nlohmann::json::parse(readTextFile(dir / "o/report.json"));
  EXPECT_EQ(report["stages"][1]["leaf_mm"], 2.0);
  // In metres the 40 mm plane is 40 m wide: 2 mm leaves keep every point.
  const io::Scan s = io::readScan((dir / "o/filtered.ply").string());
  float max_x = 0;
  for (const auto& p : *s.cloud) max_x = std::max(max_x, p.x);
  EXPECT_GT(max_x, 39000.0f);
  EXPECT_EQ(report["stages"][1]["in"], report["stages"][1]["out"]);
  EXPECT_EQ(report["stages"][1]["out"].get<std::string>(), std::to_string(s.cloud->size()) + " points");
}

TEST(CommandLine, ValidateStagesVersionHelp) {
  EXPECT_EQ(runDingdent("validate " + quote(sourceDir() / "config/filters_only.yaml")).exit_code, 0);
  const auto stages = runDingdent("stages");
  EXPECT_EQ(stages.exit_code, 0);
  EXPECT_NE(stages.out.find("filters.statistical_outlier"), std::string::npos);
  EXPECT_NE(stages.out.find("mean_k (int, default 16)"), std::string::npos) << stages.out;
  const auto version = runDingdent("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("dingdent 0."), std::string::npos);
  const auto help = runDingdent("run --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--min-size"), std::string::npos);
}
