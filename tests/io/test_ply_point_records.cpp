// Binary little-endian PLY points (what scanners and PCL's writer write) are read as records in
// one go rather than through PCL's reader: the values as written, whatever the property types
// and their order, also with PCL's camera element after the vertices.
#include <gtest/gtest.h>
#include <pcl/io/ply_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>

#include "dingdent/io/scan_reader.h"
#include "test_support.h"

using namespace dingdent;
using dingdent::test::TempDir;

namespace {

TEST(PlyPointRecords, PclsBinaryPointsAreReadValueForValue) {
  TempDir dir;
  pcl::PointCloud<pcl::PointNormal> cloud;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-100.0f, 100.0f);
  for (int i = 0; i < 5000; ++i) {
    pcl::PointNormal p;
    p.x = u(rng), p.y = u(rng), p.z = u(rng) / 10.0f;
    p.normal_x = 0.0f, p.normal_y = 0.6f, p.normal_z = 0.8f, p.curvature = 0.0f;
    cloud.push_back(p);
  }
  ASSERT_EQ(pcl::io::savePLYFileBinary((dir / "binary.ply").string(), cloud), 0);
  const io::Scan binary = io::readScan((dir / "binary.ply").string());
  EXPECT_TRUE(binary.has_normals);
  ASSERT_EQ(binary.cloud->size(), cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto &p = (*binary.cloud)[i], &q = cloud[i];
    ASSERT_EQ(p.x, q.x) << i;
    ASSERT_EQ(p.y, q.y) << i;
    ASSERT_EQ(p.z, q.z) << i;
    ASSERT_EQ(p.normal_y, q.normal_y) << i;
    ASSERT_EQ(p.normal_z, q.normal_z) << i;
  }
}

// Mixed types before, between and after x y z: offsets and conversions follow the header.
TEST(PlyPointRecords, MixedPropertyTypesAsInTheHeader) {
  TempDir dir;
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty uchar intensity\nproperty double x\n"
      "property short flags\nproperty float y\nproperty int z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "element face 0\nproperty list uchar int vertex_indices\nend_header\n";
  std::ofstream out(dir / "mixed.ply", std::ios::binary);
  out << header;
  const double xs[3] = {1.25, -2.5, 1e3};
  const float ys[3] = {0.5f, 7.0f, -3.75f};
  const std::int32_t zs[3] = {-4, 0, 12};
  for (int i = 0; i < 3; ++i) {
    const unsigned char intensity = static_cast<unsigned char>(200 + i);
    const std::int16_t flags = static_cast<std::int16_t>(-i);
    const float n[3] = {0.0f, 0.0f, 1.0f};
    out.write(reinterpret_cast<const char*>(&intensity), 1);
    out.write(reinterpret_cast<const char*>(&xs[i]), 8);
    out.write(reinterpret_cast<const char*>(&flags), 2);
    out.write(reinterpret_cast<const char*>(&ys[i]), 4);
    out.write(reinterpret_cast<const char*>(&zs[i]), 4);
    out.write(reinterpret_cast<const char*>(n), 12);
  }
  out.close();
  const io::Scan scan = io::readScan((dir / "mixed.ply").string());
  ASSERT_EQ(scan.cloud->size(), 3u);
  EXPECT_TRUE(scan.has_normals);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ((*scan.cloud)[i].x, static_cast<float>(xs[i]));
    EXPECT_EQ((*scan.cloud)[i].y, ys[i]);
    EXPECT_EQ((*scan.cloud)[i].z, static_cast<float>(zs[i]));
    EXPECT_EQ((*scan.cloud)[i].normal_z, 1.0f);
  }
}

}  // namespace
