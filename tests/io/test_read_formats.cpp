// Reading every format, ASCII and binary, with and without faces and normals.
#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cmath>
#include <limits>

#include "dingdent/io/scan_reader.h"
#include "test_io_helpers.h"

namespace dingdent::test {
namespace {

TestPoints withoutNormals(TestPoints t) {
  t.normals.clear();
  return t;
}
TestPoints withoutFaces(TestPoints t) {
  t.faces.clear();
  return t;
}

// The sample's faces fan-triangulated, as the reader should return them.
std::vector<Eigen::Vector3i> sampleTriangles() { return {{0, 1, 2}, {1, 3, 2}, {0, 2, 4}, {0, 4, 1}}; }

void expectSampleNormals(const io::Scan& scan) {
  const TestPoints t = samplePoints();
  ASSERT_TRUE(scan.has_normals);
  ASSERT_EQ(scan.cloud->size(), t.normals.size());
  for (std::size_t i = 0; i < t.normals.size(); ++i) {
    EXPECT_NEAR((*scan.cloud)[i].normal_x, t.normals[i].x(), 1e-6) << i;
    EXPECT_NEAR((*scan.cloud)[i].normal_y, t.normals[i].y(), 1e-6) << i;
    EXPECT_NEAR((*scan.cloud)[i].normal_z, t.normals[i].z(), 1e-6) << i;
  }
}

void expectSampleMesh(const io::Scan& scan, bool normals) {
  ASSERT_TRUE(scan.mesh) << "faces were not read";
  EXPECT_EQ(scan.mesh->triangles, sampleTriangles());
  ASSERT_EQ(scan.mesh->vertices.size(), samplePoints().points.size());
  for (std::size_t i = 0; i < scan.mesh->vertices.size(); ++i)
    EXPECT_LT((scan.mesh->vertices[i] - samplePoints().points[i]).norm(), 1e-6f) << i;
  EXPECT_EQ(scan.mesh->hasVertexNormals(), normals);
  EXPECT_EQ(scan.dropped_faces, 0u);
}

TEST(ReadPcd, AsciiPointsWithoutNormals) {
  TempDir dir;
  const auto path = writeFile(dir, "a.pcd", pcdAscii(withoutNormals(samplePoints())));
  const io::Scan scan = io::readScan(path);
  EXPECT_EQ(scan.format, "pcd");
  EXPECT_EQ(scan.path, path);
  expectSamePoints(samplePoints().points, scan);
  EXPECT_FALSE(scan.has_normals);
  EXPECT_FALSE(scan.mesh);
  EXPECT_FALSE(scan.organized);
  EXPECT_FALSE(scan.viewpoint.has_value()) << "no VIEWPOINT line, so no viewpoint";
  EXPECT_EQ(scan.dropped_nonfinite, 0u);
}

TEST(ReadPcd, AsciiWithNormals) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "a.pcd", pcdAscii(samplePoints())));
  expectSamePoints(samplePoints().points, scan);
  expectSampleNormals(scan);
}

TEST(ReadPcd, BinaryWithAndWithoutNormals) {
  TempDir dir;
  const io::Scan with = io::readScan(writeFile(dir, "n.pcd", pcdBinary(samplePoints())));
  expectSamePoints(samplePoints().points, with);
  expectSampleNormals(with);
  const io::Scan without = io::readScan(writeFile(dir, "p.pcd", pcdBinary(withoutNormals(samplePoints()))));
  expectSamePoints(samplePoints().points, without);
  EXPECT_FALSE(without.has_normals);
}

// PCL writes 0 0 0 1 0 0 0 when it knows no sensor: the run then trusts it only on an
// organised grid (pipeline/outside.h), so the reader says that it was the default.
TEST(ReadPcd, PclsDefaultViewpointIsMarkedAsSuch) {
  TempDir dir;
  const io::Scan def = io::readScan(writeFile(dir, "d.pcd", pcdAscii(samplePoints(), "VIEWPOINT 0 0 0 1 0 0 0\n")));
  ASSERT_TRUE(def.viewpoint.has_value());
  EXPECT_TRUE(def.viewpoint_default);
  const io::Scan turned = io::readScan(writeFile(dir, "t.pcd", pcdAscii(samplePoints(), "VIEWPOINT 0 0 0 0 1 0 0\n")));
  EXPECT_FALSE(turned.viewpoint_default) << "a rotated sensor at the origin is a real viewpoint";
}

TEST(ReadPcd, ViewpointLineIsReadAndScaled) {
  TempDir dir;
  const auto path = writeFile(dir, "v.pcd", pcdAscii(samplePoints(), "VIEWPOINT 0.5 -1 2 1 0 0 0\n"));
  const io::Scan scan = io::readScan(path);
  ASSERT_TRUE(scan.viewpoint.has_value());
  EXPECT_FLOAT_EQ(scan.viewpoint->x(), 0.5f);
  EXPECT_FLOAT_EQ(scan.viewpoint->y(), -1.0f);
  EXPECT_FLOAT_EQ(scan.viewpoint->z(), 2.0f);
  EXPECT_FALSE(scan.viewpoint_default);
  io::ScanReadOptions metres;
  metres.unit_scale = 1000.0;
  const io::Scan mm = io::readScan(path, metres);
  ASSERT_TRUE(mm.viewpoint.has_value());
  EXPECT_FLOAT_EQ(mm.viewpoint->x(), 500.0f);
  EXPECT_FLOAT_EQ(mm.viewpoint->z(), 2000.0f);
  // Binary data with a VIEWPOINT line too.
  const io::Scan bin = io::readScan(writeFile(dir, "vb.pcd", pcdBinary(samplePoints(), "VIEWPOINT 3 4 5 1 0 0 0\n")));
  ASSERT_TRUE(bin.viewpoint.has_value());
  EXPECT_FLOAT_EQ(bin.viewpoint->y(), 4.0f);
}

TEST(ReadPcd, DoubleAndIntegerFieldsAreConverted) {
  TempDir dir;
  std::string text = "VERSION 0.7\nFIELDS x y z intensity\nSIZE 8 8 8 2\nTYPE F F F U\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\n"
                     "POINTS 2\nDATA binary\n";
  for (double v : {1.25, -2.5, 3.0}) putBytes<double>(text, v);
  putBytes<std::uint16_t>(text, 7);
  for (double v : {4.0, 5.5, -6.0}) putBytes<double>(text, v);
  putBytes<std::uint16_t>(text, 9);
  const io::Scan scan = io::readScan(writeFile(dir, "d.pcd", text));
  expectSamePoints({{1.25f, -2.5f, 3.f}, {4.f, 5.5f, -6.f}}, scan);
}

TEST(ReadPcd, CompressedOrganisedCloudWithNaNs) {
  TempDir dir;
  pcl::PointCloud<pcl::PointXYZ> cloud(4, 3);  // width 4, height 3
  for (std::size_t i = 0; i < cloud.size(); ++i) cloud[i] = pcl::PointXYZ(float(i), float(i) * 0.5f, 1.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cloud[1].x = nan;
  cloud[5] = pcl::PointXYZ(nan, nan, nan);
  cloud.is_dense = false;
  cloud.sensor_origin_ = Eigen::Vector4f(1, 2, 3, 0);
  const auto path = (dir / "c.pcd").string();
  ASSERT_EQ(pcl::io::savePCDFileBinaryCompressed(path, cloud), 0);
  const io::Scan scan = io::readScan(path);
  EXPECT_TRUE(scan.organized);
  EXPECT_EQ(scan.source_width, 4u);
  EXPECT_EQ(scan.source_height, 3u);
  EXPECT_EQ(scan.dropped_nonfinite, 2u);
  ASSERT_EQ(scan.cloud->size(), 10u);
  EXPECT_EQ(scan.cloud->height, 1u);
  EXPECT_TRUE(scan.cloud->is_dense);
  EXPECT_FLOAT_EQ((*scan.cloud)[1].x, 2.0f);  // points 1 was dropped: index 1 is file point 2
  EXPECT_FLOAT_EQ((*scan.cloud)[4].x, 6.0f);  // and file point 5 too
  ASSERT_TRUE(scan.viewpoint.has_value());
  EXPECT_FLOAT_EQ(scan.viewpoint->z(), 3.0f);
}

TEST(ReadPly, AsciiPointsOnly) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "p.ply", plyAscii(withoutFaces(withoutNormals(samplePoints())))));
  EXPECT_EQ(scan.format, "ply");
  expectSamePoints(samplePoints().points, scan);
  EXPECT_FALSE(scan.has_normals);
  EXPECT_FALSE(scan.mesh) << "a PLY without faces is a cloud";
}

TEST(ReadPly, AsciiPointsWithNormals) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "p.ply", plyAscii(withoutFaces(samplePoints()))));
  expectSampleNormals(scan);
  EXPECT_FALSE(scan.mesh);
}

TEST(ReadPly, AsciiMeshQuadIsFanTriangulated) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "m.ply", plyAscii(withoutNormals(samplePoints()))));
  expectSamePoints(samplePoints().points, scan);
  expectSampleMesh(scan, false);
}

TEST(ReadPly, AsciiMeshWithNormals) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "m.ply", plyAscii(samplePoints())));
  expectSampleMesh(scan, true);
  expectSampleNormals(scan);
  EXPECT_TRUE(scan.mesh->vertex_normals[3].isApprox(Eigen::Vector3f(0.6f, 0.8f, 0.f)));
}

TEST(ReadPly, BinaryLittleEndianMeshWithAndWithoutNormals) {
  TempDir dir;
  const io::Scan with = io::readScan(writeFile(dir, "n.ply", plyBinary(samplePoints())));
  expectSamePoints(samplePoints().points, with);
  expectSampleMesh(with, true);
  expectSampleNormals(with);
  const io::Scan without = io::readScan(writeFile(dir, "p.ply", plyBinary(withoutNormals(samplePoints()))));
  expectSampleMesh(without, false);
  EXPECT_FALSE(without.has_normals);
}

TEST(ReadPly, BinaryPointsOnly) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "p.ply", plyBinary(withoutFaces(samplePoints()))));
  expectSamePoints(samplePoints().points, scan);
  expectSampleNormals(scan);
  EXPECT_FALSE(scan.mesh);
}

TEST(ReadPly, BinaryBigEndian) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "b.ply", plyBinary(withoutNormals(samplePoints()), true)));
  expectSamePoints(samplePoints().points, scan);
  expectSampleMesh(scan, false);
}

TEST(ReadPly, DoubleCoordinates) {
  TempDir dir;
  std::string text = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                     "property double z\nend_header\n";
  for (double v : {1.5, 2.5, -3.5, 100.25, 0.0, 7.0}) putBytes<double>(text, v);
  const io::Scan scan = io::readScan(writeFile(dir, "d.ply", text));
  expectSamePoints({{1.5f, 2.5f, -3.5f}, {100.25f, 0.f, 7.f}}, scan);
}

TEST(ReadPly, VariantsOfTheFormat) {
  TempDir dir;
  const std::string v3 = "property float x\nproperty float y\nproperty float z\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  // Another element after the faces.
  const io::Scan edge = io::readScan(writeFile(dir, "a.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + v3 + face +
      "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0 1\n"));
  ASSERT_TRUE(edge.mesh);
  EXPECT_EQ(edge.mesh->triangles, std::vector<Eigen::Vector3i>{Eigen::Vector3i(0, 1, 2)});
  // Faces before vertices, a list property on vertices, an extra face property, int counts.
  const io::Scan first = io::readScan(writeFile(dir, "b.ply", "ply\nformat ascii 1.0\n" + face + "element vertex 3\n" + v3 +
      "end_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n"));
  expectSamePoints({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, first);
  ASSERT_TRUE(first.mesh);
  EXPECT_EQ(first.mesh->triangles.size(), 1u);
  const io::Scan list = io::readScan(writeFile(dir, "c.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + v3 +
      "property list uchar float tex\n" + face + "end_header\n0 0 0 2 1 1\n1 0 0 0\n0 1 0 1 5\n3 0 1 2\n"));
  expectSamePoints({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, list);
  const io::Scan extra = io::readScan(writeFile(dir, "d.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + v3 +
      "element face 1\nproperty list int int vertex_indices\nproperty uchar red\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 7\n"));
  ASSERT_TRUE(extra.mesh);
  EXPECT_EQ(extra.mesh->triangles.size(), 1u);
}

TEST(ReadObj, MeshWithoutNormals) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "m.obj", objText(withoutNormals(samplePoints()))));
  EXPECT_EQ(scan.format, "obj");
  expectSamePoints(samplePoints().points, scan, 1e-6f);
  expectSampleMesh(scan, false);
  EXPECT_FALSE(scan.has_normals);
}

TEST(ReadObj, MeshWithNormals) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "m.obj", objText(samplePoints())));
  expectSamePoints(samplePoints().points, scan, 1e-6f);
  expectSampleMesh(scan, true);
  expectSampleNormals(scan);
}

TEST(ReadObj, VerticesOnlyIsACloud) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "v.obj", objText(withoutFaces(withoutNormals(samplePoints())))));
  expectSamePoints(samplePoints().points, scan, 1e-6f);
  EXPECT_FALSE(scan.mesh);
}

void expectSampleStl(const io::Scan& scan) {
  EXPECT_EQ(scan.format, "stl");
  ASSERT_TRUE(scan.mesh);
  geometry::TriangleMesh expected;
  expected.vertices = samplePoints().points;
  expected.triangles = sampleTriangles();
  EXPECT_EQ(triangleSoup(*scan.mesh), triangleSoup(expected));
  EXPECT_EQ(scan.mesh->vertices.size(), 5u) << "STL corners are merged into shared vertices";
  EXPECT_EQ(scan.cloud->size(), scan.mesh->vertices.size());
  EXPECT_FALSE(scan.has_normals) << "STL carries face normals only";
}

TEST(ReadStl, Ascii) {
  TempDir dir;
  expectSampleStl(io::readScan(writeFile(dir, "a.stl", stlAscii(samplePoints()))));
}

TEST(ReadStl, Binary) {
  TempDir dir;
  expectSampleStl(io::readScan(writeFile(dir, "b.stl", stlBinary(samplePoints()))));
}

TEST(ReadStl, BinaryWhoseHeaderStartsWithSolid) {
  TempDir dir;
  std::string bytes = stlBinary(samplePoints());
  bytes.replace(0, 11, "solid  part");  // some exporters do this
  expectSampleStl(io::readScan(writeFile(dir, "s.stl", bytes)));
}

TEST(ReadXyz, ThreeColumns) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "p.xyz", xyzText(withoutNormals(samplePoints()))));
  EXPECT_EQ(scan.format, "xyz");
  expectSamePoints(samplePoints().points, scan);
  EXPECT_FALSE(scan.has_normals);
  EXPECT_FALSE(scan.mesh);
}

TEST(ReadXyz, SixColumnsGiveNormals) {
  TempDir dir;
  const io::Scan scan = io::readScan(writeFile(dir, "p.xyz", xyzText(samplePoints())));
  expectSamePoints(samplePoints().points, scan);
  expectSampleNormals(scan);
}

TEST(ReadXyz, CommentsBlankLinesCommasAndTxtExtension) {
  TempDir dir;
  const std::string text = "# exported by a scanner\n\n1 2 3   # first\r\n  \t\n4.5,5,6\n#7 8 9\n+1e1\t-2E-1 .5\n";
  const io::Scan scan = io::readScan(writeFile(dir, "p.TXT", text));
  expectSamePoints({{1.f, 2.f, 3.f}, {4.5f, 5.f, 6.f}, {10.f, -0.2f, 0.5f}}, scan);
}

TEST(ReadXyz, ByteOrderMarkIsSkipped) {
  TempDir dir;
  expectSamePoints({{1, 2, 3}}, io::readScan(writeFile(dir, "b.xyz", "\xEF\xBB\xBF" "1 2 3\n")));
}

TEST(ReadScan, UpperCaseExtensions) {
  TempDir dir;
  EXPECT_EQ(io::readScan(writeFile(dir, "A.PLY", plyBinary(samplePoints()))).format, "ply");
  EXPECT_EQ(io::readScan(writeFile(dir, "A.PCD", pcdBinary(samplePoints()))).format, "pcd");
  EXPECT_EQ(io::readScan(writeFile(dir, "A.OBJ", objText(samplePoints()))).format, "obj");
  EXPECT_EQ(io::readScan(writeFile(dir, "A.STL", stlBinary(samplePoints()))).format, "stl");
  EXPECT_EQ(io::readScan(writeFile(dir, "A.XYZ", xyzText(samplePoints()))).format, "xyz");
}

TEST(ReadScan, SupportedExtensionsAreListed) {
  const std::string s = io::supportedScanExtensions();
  for (const char* e : {".pcd", ".ply", ".obj", ".stl", ".xyz", ".txt"}) EXPECT_NE(s.find(e), std::string::npos) << e;
}

}  // namespace
}  // namespace dingdent::test
