// The real scan next to the project, when present: PCL's sample of a table with a mug
// (organised 640 x 480 stereo cloud, binary_compressed, metres, NaNs where stereo failed).
#include "dingdent/io/scan_reader.h"
#include "test_io_helpers.h"

namespace dingdent::test {
namespace {

TEST(SharedData, TableSceneMugStereo) {
  DINGDENT_REQUIRE_SHARED_DATA("table_scene_mug_stereo_textured.pcd");
  const std::string path = (sharedDataDir() / "table_scene_mug_stereo_textured.pcd").string();
  io::ScanReadOptions options;
  options.unit_scale = 1000.0;
  const io::Scan scan = io::readScan(path, options);
  EXPECT_EQ(scan.format, "pcd");
  EXPECT_TRUE(scan.organized);
  EXPECT_EQ(scan.source_width, 640u);
  EXPECT_EQ(scan.source_height, 480u);
  EXPECT_GT(scan.dropped_nonfinite, 0u) << "the stereo cloud has NaNs";
  EXPECT_EQ(scan.cloud->size() + scan.dropped_nonfinite, 640u * 480u);
  EXPECT_GE(scan.cloud->size(), 100000u);
  EXPECT_LT(scan.cloud->size(), 640u * 480u);
  EXPECT_FALSE(scan.has_normals);
  EXPECT_FALSE(scan.mesh);
  EXPECT_EQ(scan.cloud->height, 1u);
  ASSERT_TRUE(scan.viewpoint.has_value()) << "the file has a VIEWPOINT line";
  EXPECT_TRUE(scan.viewpoint->isZero());
  // Millimetres: a table scene seen from about a metre away.
  double zsum = 0.0;
  for (const auto& p : *scan.cloud) {
    ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    zsum += p.z;
  }
  const double zmean = zsum / double(scan.cloud->size());
  EXPECT_GT(zmean, 300.0);
  EXPECT_LT(zmean, 5000.0);
}

}  // namespace
}  // namespace dingdent::test
