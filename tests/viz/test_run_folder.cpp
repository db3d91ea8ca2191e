// Reading a run folder's mesh.ply on the viewer side: the per-vertex segment label is an int
// property (writers.ply), or a float one in runs written before it wrote ints.
#include <gtest/gtest.h>

#include <algorithm>

#include "dingdent/io/scan_writer.h"
#include "dingdent/viz/run_folder.h"
#include "viz_test_support.h"

namespace dingdent::test {
namespace {

TEST(RunFolder, ReadsTheSegmentLabelWrittenAsAnIntOrAsAFloat) {
  const geometry::TriangleMesh mesh = makeGridMesh(6, 1.0f);
  const std::size_t n = mesh.vertices.size();
  io::VertexScalar s{"s", {}}, label{"segment", {}};
  for (std::size_t i = 0; i < n; ++i) {
    s.values.push_back(0.5f * float(i));
    label.values.push_back(float(i % 4));
  }
  for (const bool integer : {true, false}) {
    SCOPED_TRACE(integer ? "int segment" : "float segment");
    TempDir dir;
    writeTextFile(dir / "report.json", R"({"deformations": []})");
    label.integer = integer;
    io::MeshExtras extras;
    extras.scalars = {s, label};
    io::writeMesh((dir / "mesh.ply").string(), mesh, extras);
    const std::string header = readTextFile(dir / "mesh.ply").substr(0, 400);
    EXPECT_NE(header.find(integer ? "property int segment\n" : "property float segment\n"), std::string::npos);
    const viz::RunFolder run = viz::loadRunFolder(dir.path());
    ASSERT_TRUE(run.mesh);
    EXPECT_EQ(run.mesh->vertices.size(), n);
    EXPECT_EQ(run.vertex_s, s.values);
    EXPECT_EQ(run.vertex_segment, label.values);
  }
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
