// Reading a run folder's mesh.ply on the viewer side: the per-vertex segment label is an int
// property (writers.ply), or a float one in runs written before it wrote ints; the signed
// deviation from the local reference is a float property, absent in older runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dented_grid.h"
#include "dingdent/io/scan_writer.h"
#include "dingdent/pipeline/scan_run.h"
#include "dingdent/viz/run_folder.h"
#include "viz_test_support.h"

namespace dingdent::test {
namespace {

TEST(RunFolder, ReadsTheSegmentLabelWrittenAsAnIntOrAsAFloat) {
  const geometry::TriangleMesh mesh = makeGridMesh(6, 1.0f);
  const std::size_t n = mesh.vertices.size();
  io::VertexScalar s{"s", {}}, label{"segment", {}}, deviation{"deviation", {}};
  for (std::size_t i = 0; i < n; ++i) {
    s.values.push_back(0.5f * float(i));
    label.values.push_back(float(i % 4));
    deviation.values.push_back(0.01f * float(i) - 0.2f);
  }
  for (const bool integer : {true, false}) {
    SCOPED_TRACE(integer ? "int segment" : "float segment");
    TempDir dir;
    writeTextFile(dir / "report.json", R"({"deformations": []})");
    label.integer = integer;
    io::MeshExtras extras;
    extras.scalars = {s, deviation, label};
    io::writeMesh((dir / "mesh.ply").string(), mesh, extras);
    const std::string header = readTextFile(dir / "mesh.ply").substr(0, 400);
    EXPECT_NE(header.find(integer ? "property int segment\n" : "property float segment\n"), std::string::npos);
    const viz::RunFolder run = viz::loadRunFolder(dir.path());
    ASSERT_TRUE(run.mesh);
    EXPECT_EQ(run.mesh->vertices.size(), n);
    EXPECT_EQ(run.vertex_s, s.values);
    EXPECT_EQ(run.vertex_segment, label.values);
    EXPECT_EQ(run.vertex_deviation, deviation.values);
  }
}

TEST(RunFolder, AMeshWithoutDeviationLeavesItEmpty) {
  TempDir dir;
  writeTextFile(dir / "report.json", R"({"deformations": []})");
  io::MeshExtras extras;
  extras.scalars = {{"s", std::vector<float>(36, 0.1f)}};
  io::writeMesh((dir / "mesh.ply").string(), makeGridMesh(6, 1.0f), extras);
  const viz::RunFolder run = viz::loadRunFolder(dir.path());
  ASSERT_TRUE(run.mesh);
  EXPECT_EQ(run.vertex_s.size(), 36u);
  EXPECT_TRUE(run.vertex_deviation.empty());
}

// The known panel has a dent 1.5 mm deep and a ding 1.2 mm high: the written deviation is
// below the reference at the dent, above it at the ding, near zero on the flat around them.
TEST(KnownRun, MeshPlyHasTheSignedDeviationFromTheLocalReference) {
  auto run = knownRun();
  ASSERT_TRUE(run->mesh);
  ASSERT_EQ(run->vertex_deviation.size(), run->mesh->vertices.size());
  auto extreme = [&](float cx, float cy, bool lowest) {
    float best = 0.0f;
    for (std::size_t i = 0; i < run->mesh->vertices.size(); ++i) {
      const auto& p = run->mesh->vertices[i];
      if (std::hypot(p.x() - cx, p.y() - cy) > 4.0f) continue;
      best = lowest ? std::min(best, run->vertex_deviation[i]) : std::max(best, run->vertex_deviation[i]);
    }
    return best;
  };
  EXPECT_LT(extreme(40.0f, 40.0f, true), -1.0f);
  EXPECT_GT(extreme(82.0f, 78.0f, false), 0.8f);
  std::vector<float> far;
  for (std::size_t i = 0; i < run->mesh->vertices.size(); ++i) {
    const auto& p = run->mesh->vertices[i];
    if (std::hypot(p.x() - 30.0f, p.y() - 30.0f) > 25.0f && std::hypot(p.x() - 61.5f, p.y() - 58.5f) > 25.0f)
      far.push_back(std::abs(run->vertex_deviation[i]));
  }
  ASSERT_FALSE(far.empty());
  std::nth_element(far.begin(), far.begin() + far.size() / 2, far.end());
  EXPECT_LT(far[far.size() / 2], 0.1f);
}

// The default chain's analysis.residual measures the deviation; a chain without it gets the
// same reference fitted in writers.ply. Either way mesh.ply carries the same values.
TEST(Deviation, WritersPlyFitsTheSameReferenceAsAnalysisResidual) {
  TempDir dir;
  const auto mesh = makeDeformedGrid(101, 0.8f, {{40, 40, 20, -1.0f}}, 0.01f);
  io::writeMesh((dir / "panel.ply").string(), mesh);
  const std::string tail = "  - type: classification.weighted\n  - type: classification.bounds\n  - type: writers.ply\n    filename: mesh.ply\n";
  writeTextFile(dir / "with.yaml", "pipeline:\n  - type: analysis.octree\n  - type: segmentation.blobs\n  - type: analysis.residual\n    add: true\n" + tail);
  writeTextFile(dir / "without.yaml", "pipeline:\n  - type: analysis.octree\n  - type: segmentation.blobs\n" + tail);
  std::vector<std::vector<float>> deviation;
  for (const char* chain : {"with", "without"}) {
    pipeline::ScanRunOptions options;
    options.input = (dir / "panel.ply").string();
    options.config_path = (dir / (std::string(chain) + ".yaml")).string();
    options.output_dir = (dir / chain).string();
    options.viewpoint = Eigen::Vector3f(40, 40, 500);
    options.min_size_mm = 8;
    options.max_size_mm = 30;
    const viz::RunFolder run = viz::loadRunFolder(pipeline::runScan(options).output_dir);
    ASSERT_TRUE(run.mesh);
    ASSERT_EQ(run.vertex_deviation.size(), run.mesh->vertices.size()) << chain;
    deviation.push_back(run.vertex_deviation);
  }
  EXPECT_EQ(deviation[0], deviation[1]);
  EXPECT_LT(*std::min_element(deviation[0].begin(), deviation[0].end()), -0.7f);  // the dent, below
}

TEST(KnownRun, MeshPlyHasAnIntSegmentThatTheViewerReads) {
  const std::string bytes = readTextFile(knownRunDir() / "mesh.ply");
  const std::string header = bytes.substr(0, bytes.find("end_header\n"));
  EXPECT_NE(header.find("property int segment\n"), std::string::npos) << header;
  EXPECT_EQ(header.find("property float segment"), std::string::npos) << header;
  auto run = knownRun();
  ASSERT_TRUE(run->mesh);
  ASSERT_EQ(run->vertex_segment.size(), run->mesh->vertices.size());
  EXPECT_GT(*std::max_element(run->vertex_segment.begin(), run->vertex_segment.end()), 0.0f);
}

}  // namespace
}  // namespace dingdent::test
